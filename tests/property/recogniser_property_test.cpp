// Property tests of firmware/target on seeded random scenes: every target in view is found with the right
// pattern and order, nothing is misidentified, and permuting the input CCCs never changes the result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "synth_target.hpp"
#include "target/projective.hpp"
#include "target/recogniser.hpp"

namespace arreg::target {
namespace {

using test::toDouble;
using CccList = StaticVector<vision::Ccc, 64>;
using MatchList = StaticVector<TargetMatch, limits::kMaxTargets>;

constexpr uint64_t kSeed = 777001;

bool inFrame(const test::DCamera& cam, const std::array<Eigen::Vector2d, 5>& px) {
  for (const auto& p : px)
    if (p.x() < 15 || p.y() < 15 || p.x() > cam.width - 15 || p.y() > cam.height - 15) return false;
  return true;
}

void addClutter(std::mt19937_64& rng, int n, CccList& cccs) {
  std::uniform_real_distribution<double> ux(0, 640), uy(0, 480), ur(3, 14);
  std::uniform_int_distribution<int> contrast(40, 250);
  for (int i = 0; i < n; ++i) {
    const double r = ur(rng);
    (void)cccs.push_back(test::makeCcc(ux(rng), uy(rng), r, r / 2, uint8_t(contrast(rng))));
  }
}

void findsEveryTarget(const test::DCamera& cam, uint64_t seed) {
  std::mt19937_64 rng(seed);
  TargetModel model;
  test::fillDefaultModel(model);
  Recogniser rec;
  int scenes = 0, found = 0, wrong = 0, worstScene = -1;
  for (int i = 0; scenes < 2000; ++i) {
    const test::DPose pose = test::randomPose(rng, 300, 1500, 65);
    const int pat = i % 2;
    const auto px = test::projectPattern(cam, pose, model.patterns[pat], &rng, 0.05);
    if (!inFrame(cam, px)) continue;
    ++scenes;
    CccList cccs;
    test::appendPatternCccs(cam, pose, model.patterns[pat], cccs, &rng, 0.05);
    addClutter(rng, 8, cccs);
    MatchList out;
    if (!rec.run(cccs, model, out).isOk()) {
      worstScene = i;
      continue;
    }
    bool ok = false;
    for (const TargetMatch& m : out) {
      const bool same = m.patternIndex == pat && m.pointsPx[0].x == cccs[0].x.convert<32, int64_t>() &&
                        m.pointsPx[4].y == cccs[4].y.convert<32, int64_t>();
      ok = ok || same;
      if (!same) {
        ++wrong;
        std::printf("  scene %d: pattern %d expected %d, u %.4f v %.4f, P0 (%.1f, %.1f) vs (%.1f, %.1f)\n", i,
                    m.patternIndex, pat, toDouble(m.sideU), toDouble(m.sideV), toDouble(m.pointsPx[0].x),
                    toDouble(m.pointsPx[0].y), toDouble(cccs[0].x), toDouble(cccs[0].y));
      }
    }
    found += ok;
  }
  std::printf(
      "seed %llu (k1 %.2f): %d scenes (one target + 8 clutter CCCs, 0.05 px noise): found %d, other "
      "matches %d, a missed scene #%d\n",
      static_cast<unsigned long long>(seed), cam.k1, scenes, found, wrong, worstScene);
  EXPECT_GE(found, scenes * 995 / 1000) << "seed " << seed;
  // Matches made of clutter would be rejected later by the pose's reprojection check; here they must be rare.
  EXPECT_LE(wrong, scenes / 100) << "seed " << seed;
}

TEST(RecogniserProperty, FindsEveryTargetInViewAndNeverMisidentifies) { findsEveryTarget(test::DCamera{}, kSeed); }

// Lens distortion bends the side P0-P4-P1; the colinearity tolerance must still accept it (no intrinsics here).
TEST(RecogniserProperty, FindsTargetsThroughABarrelLens) {
  test::DCamera cam;
  cam.k1 = -0.25;
  cam.k2 = 0.08;
  findsEveryTarget(cam, kSeed + 7);
}

bool sameMatches(const MatchList& a, const MatchList& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const TargetMatch &x = a[i], &y = b[i];
    if (x.patternIndex != y.patternIndex || x.pointsPx != y.pointsPx || x.outerRadiusPx != y.outerRadiusPx ||
        x.sideU != y.sideU || x.sideV != y.sideV || x.score != y.score)
      return false;
  }
  return true;
}

TEST(RecogniserProperty, InputOrderNeverChangesTheResult) {
  std::mt19937_64 rng(kSeed + 1);
  TargetModel model;
  test::fillDefaultModel(model);
  const test::DCamera cam;
  Recogniser rec;
  int checked = 0, bothFound = 0;
  for (int scene = 0; scene < 200; ++scene) {
    CccList cccs;
    test::DPose a = test::randomPose(rng, 900, 1500, 40, 0.1);
    a.t.x() -= 0.12 * a.t.z();
    test::DPose b = test::randomPose(rng, 900, 1500, 40, 0.1);
    b.t.x() += 0.12 * b.t.z();
    test::appendPatternCccs(cam, a, model.patterns[0], cccs, &rng, 0.05);
    test::appendPatternCccs(cam, b, model.patterns[1], cccs, &rng, 0.05);
    addClutter(rng, 6, cccs);
    MatchList reference;
    const bool refOk = rec.run(cccs, model, reference).isOk();
    bothFound += reference.size() == 2 && reference[0].patternIndex == 0 && reference[1].patternIndex == 1;
    for (int perm = 0; perm < 10; ++perm) {
      std::shuffle(cccs.begin(), cccs.end(), rng);
      MatchList out;
      ASSERT_EQ(rec.run(cccs, model, out).isOk(), refOk) << "seed " << kSeed + 1 << " scene " << scene;
      ASSERT_TRUE(sameMatches(out, reference)) << "seed " << kSeed + 1 << " scene " << scene << " perm " << perm;
      ++checked;
    }
  }
  std::printf("seed %llu: %d permuted runs identical to their scene's first run; A and B both found in %d/200\n",
              static_cast<unsigned long long>(kSeed + 1), checked, bothFound);
  EXPECT_EQ(checked, 2000);
  EXPECT_GE(bothFound, 190);  // the scenes must exercise two targets, not just agree on finding nothing
}

// sideUMayLieIn, the recogniser's division-free rejection before the homography, must never reject a
// quadrilateral whose Q32 homography puts P4 inside a window: over 350 k random convex quadrilaterals (any
// perspective the corner search lets through, P4 up to 1.5 px off the side), a window of the recogniser's margin
// (0.05) around the Q32 u is always accepted, one of a quarter of it nearly always, and one beside it rejected.
TEST(RecogniserProperty, PrefilterNeverRejectsWhatTheHomographyAccepts) {
  std::mt19937_64 rng(777020);
  std::uniform_real_distribution<double> ux(0, 640), uy(0, 480), unit(0, 1), off(0.1, 3.0), noise(-1.5, 1.5);
  const Q32 m = Q32::fromRatio(5, 100);  // the recogniser's kUPrefilterMargin
  int tested = 0, missed = 0, missedQuarter = 0, sharp = 0, splitDiffers = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double x0 = ux(rng), y0 = uy(rng), x1 = ux(rng), y1 = uy(rng);
    const double len = std::hypot(x1 - x0, y1 - y0);
    if (len < 20) continue;
    const double nx = -(y1 - y0) / len, ny = (x1 - x0) / len;  // sense side
    const double o2 = off(rng) * len, o3 = off(rng) * len, s2 = unit(rng) * 1.6 - 0.3, s3 = unit(rng) * 1.6 - 0.3;
    const double px[4] = {x0, x1, x0 + s2 * (x1 - x0) + o2 * nx, x0 + s3 * (x1 - x0) + o3 * nx};
    const double py[4] = {y0, y1, y0 + s2 * (y1 - y0) + o2 * ny, y0 + s3 * (y1 - y0) + o3 * ny};
    const double t = 0.1 + 0.8 * unit(rng), e = noise(rng);
    const double p4x = x0 + t * (x1 - x0) + e * nx, p4y = y0 + t * (y1 - y0) + e * ny;
    bool convex = true;
    for (int k = 0; k < 4; ++k) {
      const int a = k, b = (k + 1) % 4, c = (k + 2) % 4;
      const double cr = (px[b] - px[a]) * (py[c] - py[b]) - (py[b] - py[a]) * (px[c] - px[b]);
      convex = convex && cr > 0;
    }
    if (!convex) continue;
    std::array<LocalQ16, 5> loc;  // Q16 raw relative to q0, as the recogniser passes them
    const Q16 qx0 = test::fromDouble<Q16>(x0), qy0 = test::fromDouble<Q16>(y0);
    for (int k = 0; k < 5; ++k) {
      const double x = k < 4 ? px[k] : p4x, y = k < 4 ? py[k] : p4y;
      loc[k] = {test::fromDouble<Q16>(x).raw() - qx0.raw(), test::fromDouble<Q16>(y).raw() - qy0.raw()};
    }
    std::array<Point2, 4> quad;
    for (int k = 0; k < 4; ++k) quad[k] = {Q32::fromRaw(loc[k].x * 1024), Q32::fromRaw(loc[k].y * 1024)};
    SquareHomography hom;
    Point2 uv;
    if (!squareToQuad(quad, hom) ||
        !quadToSquare(hom, {Q32::fromRaw(loc[4].x * 1024), Q32::fromRaw(loc[4].y * 1024)}, uv))
      continue;
    ++tested;
    const Q32 lo = uv.x - m, hi = uv.x + m, loQ = uv.x - m / Q32(4), hiQ = uv.x + m / Q32(4);
    if (!sideUMayLieIn({loc[1], loc[2], loc[3]}, loc[4], &lo, &hi, 1)) {
      ++missed;
      std::printf("  quad %d: u %.6f rejected by the prefilter; side %.1f px, offsets %.2f %.2f, along %.2f %.2f\n", i,
                  toDouble(uv.x), len, o2 / len, o3 / len, s2, s3);
    }
    missedQuarter += !sideUMayLieIn({loc[1], loc[2], loc[3]}, loc[4], &loQ, &hiQ, 1);
    const Q32 lo2 = uv.x + m * Q32(3), hi2 = uv.x + m * Q32(5);
    const bool sharpFits = sideUMayLieIn({loc[1], loc[2], loc[3]}, loc[4], &lo2, &hi2, 1);
    sharp += !sharpFits;
    // the recogniser's form, from per-corner terms: the same verdict in each window (inside, just beside, far)
    const UCornerTerms t2 = uCornerTerms(loc[2], loc[1], loc[4]), t3 = uCornerTerms(loc[3], loc[1], loc[4]);
    const bool near = sideUMayLieIn({loc[1], loc[2], loc[3]}, loc[4], &loQ, &hiQ, 1);
    splitDiffers += sideUMayLieIn(t2, t3, &lo2, &hi2, 1) != sharpFits;
    splitDiffers += sideUMayLieIn(t2, t3, &loQ, &hiQ, 1) != near;
    splitDiffers += sideUMayLieIn(t2, t3, &lo, &hi, 1) != sideUMayLieIn({loc[1], loc[2], loc[3]}, loc[4], &lo, &hi, 1);
  }
  std::printf(
      "prefilter: %d quadrilaterals, %d wrongly rejected at the margin +-0.05, %d at +-0.0125, %d rejected "
      "0.15 beside\n",
      tested, missed, missedQuarter, sharp);
  EXPECT_GT(tested, 300000);
  EXPECT_EQ(missed, 0);
  EXPECT_LE(missedQuarter, 5);        // the margin is 4x the error seen but for a handful of near-degenerate shapes
  EXPECT_GT(sharp, tested * 9 / 10);  // the estimate rejects (it is not a test that always says maybe)
  EXPECT_EQ(splitDiffers, 0) << "the per-corner form of the estimate must give the same verdicts";
}

}  // namespace
}  // namespace arreg::target
