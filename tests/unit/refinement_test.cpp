// Refinement accuracy on analytically rendered (supersampled) CCCs: fronto-parallel, with gradient and noise,
// and under real perspective, where the two-circle correction must remove the centroid bias.
#include "vision/refinement.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "core/work_model.hpp"
#include "fixed_double.hpp"
#include "stage_chain.hpp"
#include "vision/refinement_budget.hpp"

namespace arreg {
namespace {

struct Found {
  bool ok = false;
  double x = 0, y = 0, r1 = 0, r2 = 0;
  int contrast = 0;
  vision::CccKind kind{};
};

Found refine(test::StageChain& c, const test::TestImage& img) {
  Found f;
  if (!c.all(img) || c.cccs.size() != 1) return f;
  const auto& k = c.cccs[0];
  f = Found{true,
            test::toDouble(k.x),
            test::toDouble(k.y),
            test::toDouble(k.innerRadiusPx),
            test::toDouble(k.outerRadiusPx),
            k.contrast,
            k.kind};
  return f;
}

TEST(Refinement, FrontoParallelIsExact) {
  auto c = std::make_unique<test::StageChain>();
  std::mt19937 rng(7);
  std::printf("seed 7\n");
  std::uniform_real_distribution<double> frac(-0.5, 0.5);
  double sq = 0;
  int n = 0;
  for (double r2 : {5.0, 7.0, 12.0, 25.0, 40.0}) {
    for (bool white : {true, false}) {
      const double x = 100 + frac(rng), y = 90 + frac(rng);
      const auto img = test::paint(200, 180, {test::cccShape(x, y, r2 / 2, r2, white)}, {.supersample = 8});
      const Found f = refine(*c, img);
      ASSERT_TRUE(f.ok) << "r2 " << r2 << " white " << white;
      EXPECT_EQ(f.kind, white ? vision::CccKind::kWhite : vision::CccKind::kBlack);
      EXPECT_NEAR(f.x, x, 0.02) << "r2 " << r2;
      EXPECT_NEAR(f.y, y, 0.02) << "r2 " << r2;
      EXPECT_NEAR(f.r2, r2, 0.05 * r2 + 0.3);
      EXPECT_NEAR(f.r1, r2 / 2, 0.05 * r2 + 0.3);
      EXPECT_NEAR(f.contrast, 0.77 * 255, 25);
      sq += (f.x - x) * (f.x - x) + (f.y - y) * (f.y - y);
      ++n;
    }
  }
  std::printf("fronto-parallel RMS error %.4f px over %d\n", std::sqrt(sq / n), n);
}

TEST(Refinement, GradientNoiseAndLowContrast) {
  auto c = std::make_unique<test::StageChain>();
  std::mt19937 rng(11);
  std::printf("seed 11\n");
  std::uniform_real_distribution<double> frac(-0.5, 0.5);
  double sq = 0;
  int n = 0;
  for (int i = 0; i < 24; ++i) {
    const double r2 = 8 + 3 * (i % 6);
    const bool white = i % 2 == 0;
    const double x = 100 + frac(rng), y = 90 + frac(rng);
    const test::PaintOptions o{.supersample = 4,
                               .gain = (i % 3 == 0) ? 80.0 : 255.0,
                               .offset = 10,
                               .gradientX = 0.5,
                               .gradientY = -0.3,
                               .noiseSigma = 4,
                               .seed = uint32_t(i + 1)};
    const auto img = test::paint(200, 180, {test::cccShape(x, y, r2 / 2, r2, white)}, o);
    const Found f = refine(*c, img);
    ASSERT_TRUE(f.ok) << i;
    EXPECT_NEAR(f.x, x, 0.1) << i;
    EXPECT_NEAR(f.y, y, 0.1) << i;
    sq += (f.x - x) * (f.x - x) + (f.y - y) * (f.y - y);
    ++n;
  }
  const double rms = std::sqrt(sq / n);
  std::printf("gradient+noise RMS error %.4f px over %d\n", rms, n);
  EXPECT_LT(rms, 0.05);
}

/// A CCC on a plane tilted by `tiltDeg` about the x axis at distance z, seen by a 600 px pinhole camera whose
/// principal point is placed so the centre lands near (100, 100). Returns the true centre's image.
Eigen::Vector2d perspectiveImage(double tiltDeg, double z, double r2Mm, bool white, test::TestImage& img, double offX,
                                 double offY) {
  const double f = 600, t = tiltDeg * M_PI / 180;
  Eigen::Matrix3d K;
  K << f, 0, 100 + offX, 0, f, 100 + offY, 0, 0, 1;
  Eigen::Matrix3d Rt;  // columns r1, r2, t of [R | t] for plane points (X, Y, 0, 1)
  Rt << 1, 0, 30, 0, std::cos(t), -20, 0, std::sin(t), z;
  const Eigen::Matrix3d H = K * Rt, Hi = H.inverse();
  std::array<double, 9> hInv;
  for (int i = 0; i < 9; ++i) hInv[std::size_t(i)] = Hi(i / 3, i % 3);
  const auto shape = test::cccShape(0, 0, r2Mm / 2, r2Mm, white);
  img = test::paintPlanar(200, 200, hInv, [&](double X, double Y) { return shape(X, Y); }, {.supersample = 8});
  const Eigen::Vector3d c = H * Eigen::Vector3d(0, 0, 1);
  return c.hnormalized();
}

TEST(Refinement, PerspectiveBiasIsCorrected) {
  auto c = std::make_unique<test::StageChain>();
  auto uncorrected = std::make_unique<test::StageChain>();
  uncorrected->params.correctPerspective = false;  // p = e1: the plain centre-disc centroid
  double sqC = 0, sqU = 0;
  int n = 0;
  for (double tilt : {30.0, 50.0, 65.0}) {
    for (bool white : {true, false}) {
      test::TestImage img;
      const Eigen::Vector2d truth = perspectiveImage(tilt, 260, 12, white, img, -69, 46);
      const Found a = refine(*c, img), b = refine(*uncorrected, img);
      ASSERT_TRUE(a.ok && b.ok) << tilt;
      const double ec = std::hypot(a.x - truth.x(), a.y - truth.y());
      const double eu = std::hypot(b.x - truth.x(), b.y - truth.y());
      std::printf("tilt %.0f %s: r2 %.1f px, corrected error %.4f px, centre-disc centroid error %.4f px\n", tilt,
                  white ? "white" : "black", a.r2, ec, eu);
      EXPECT_LT(ec, 0.03);
      sqC += ec * ec;
      sqU += eu * eu;
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(sqC / n), 0.5 * std::sqrt(sqU / n));  // the correction removes most of the bias
}

TEST(Refinement, DropsLowContrastCandidates) {
  auto c = std::make_unique<test::StageChain>();
  c->params.minContrast = 60;
  const auto img = test::paint(200, 180, {test::cccShape(100, 90, 10, 20, true)}, {.supersample = 4, .gain = 60});
  ASSERT_TRUE(c->all(img));
  EXPECT_EQ(c->pairing.candidates.size(), 1u);
  EXPECT_EQ(c->cccs.size(), 0u);
  EXPECT_EQ(c->refineRejected, 1u);
}

// Large CCCs: the row walks sample rows (refinement_budget.hpp: the first pass always, the second pass's level
// planes from r2 ~ 47 px, its weights from r2 ~ 51 px); the centre stays exact. Past kMaxRefinedRadiusPx the
// candidate is rejected.
TEST(Refinement, LargeCccsWithSampledRowsStayExact) {
  auto c = std::make_unique<test::StageChain>();
  for (double r2 : {48.0, 75.0, 110.0}) {
    const double x = 200.3, y = 199.8;
    const auto img = test::paint(400, 400, {test::cccShape(x, y, r2 / 2, r2, true)}, {.supersample = 4});
    const Found f = refine(*c, img);
    ASSERT_TRUE(f.ok) << "r2 " << r2 << ": " << c->pairing.candidates.size() << " candidates, " << c->refineRejected
                      << " rejected, " << c->cccs.size() << " CCCs";
    // every second-pass weight row up to r2 ~ 51 px; past it the rows sampled at y0 + k stride alias the
    // centroid by a few hundredths of a pixel (r2 = 110 px: 0.031 px)
    const double tol = r2 < 51 ? 0.02 : 0.04;
    EXPECT_NEAR(f.x, x, tol) << "r2 " << r2;
    EXPECT_NEAR(f.y, y, tol) << "r2 " << r2;
    EXPECT_NEAR(f.r2, r2, 0.02 * r2) << "r2 " << r2;
  }
  const auto huge = test::paint(440, 440, {test::cccShape(220, 220, 70, 140, true)}, {.supersample = 2});
  ASSERT_TRUE(c->all(huge));
  EXPECT_EQ(c->cccs.size(), 0u) << "r2 140 px > kMaxRefinedRadiusPx";
  EXPECT_GE(c->refineRejected, 1u);
}

/// A seed (frontend/roi_seeds.hpp) of a round CCC of outer radius r2 at (x, y).
vision::CccCandidate seedAt(double x, double y, double r2) {
  vision::CccCandidate k;
  k.x = Q16::fromRaw(int32_t(std::llround(x * 65536)));
  k.y = Q16::fromRaw(int32_t(std::llround(y * 65536)));
  k.covXXQ8 = k.covYYQ8 = std::llround(r2 * r2 / 4 * 256);
  k.centreArea = std::llround(3.14159 * r2 * r2 / 4);
  k.ringArea = std::llround(3.14159 * r2 * r2) - k.centreArea;
  return k;
}

// Seeds (RefinementInput::seeds) skip the placing pass: one precise pass when the seed is within max(1/4, r2 / 24)
// = 0.5 px of the result, two when it is further, and rejected beyond maxRefineShiftRel r2; the centre as exact as
// from the mask.
TEST(Refinement, SeedsTakeOnePassOrTwo) {
  auto c = std::make_unique<test::StageChain>();
  const double x = 100.3, y = 89.8, r2 = 12;
  const auto img = test::paint(200, 180, {test::cccShape(x, y, r2 / 2, r2, true)}, {.supersample = 8});
  const Found mask = refine(*c, img);
  ASSERT_TRUE(mask.ok);
  struct Case {
    double dx, dy;
    bool refined;
    uint32_t recentred;
  };
  for (const Case k : {Case{0.1, -0.1, true, 0}, Case{0.3, -0.35, true, 0}, Case{0.6, 0.2, true, 1},
                       Case{1.5, 1.0, true, 1}, Case{-2.0, 0.5, true, 1}, Case{3.5, 0.0, false, 1}}) {
    StaticVector<vision::CccCandidate, 4> seeds;
    ASSERT_TRUE(seeds.push_back(seedAt(x + k.dx, y + k.dy, r2)));
    StaticVector<vision::Ccc, 4> cccs;
    vision::RefinementOutput out{&cccs};
    ASSERT_TRUE(
        vision::run(vision::RefinementInput{vision::LumaView::grey(img.cview()), &seeds, &c->params, true}, out));
    ASSERT_EQ(cccs.size(), k.refined ? 1u : 0u) << k.dx;
    EXPECT_EQ(out.recentred, k.recentred) << k.dx;
    if (!k.refined) continue;
    EXPECT_NEAR(test::toDouble(cccs[0].x), x, 0.02) << k.dx;
    EXPECT_NEAR(test::toDouble(cccs[0].y), y, 0.02) << k.dx;
    EXPECT_NEAR(test::toDouble(cccs[0].x), mask.x, 0.01) << k.dx;
    EXPECT_NEAR(test::toDouble(cccs[0].y), mask.y, 0.01) << k.dx;
    EXPECT_NEAR(test::toDouble(cccs[0].outerRadiusPx), mask.r2, 0.05) << k.dx;
  }
}

// A seed has no mask topology to reject a CCC that something covers: its level planes must be nearly flat. An
// occluder darker than the background over part of the ring, or up to the centre, is rejected; an illumination
// gradient of 0.5 across the image is not.
TEST(Refinement, SeedsUnderAnOccluderAreRejected) {
  auto c = std::make_unique<test::StageChain>();
  const double x = 100.3, y = 89.8, r2 = 14;
  auto refineSeedOf = [&](const test::TestImage& img) {
    StaticVector<vision::CccCandidate, 4> seeds;
    (void)seeds.push_back(seedAt(x, y, r2));
    StaticVector<vision::Ccc, 4> cccs;
    vision::RefinementOutput out{&cccs};
    (void)vision::run(vision::RefinementInput{vision::LumaView::grey(img.cview()), &seeds, &c->params, true}, out);
    return cccs.size();
  };
  for (double frac : {0.75, 0.5, 0.0, -0.5}) {  // the occluder covers x > x + frac r2
    auto occluder = [=](double px, double) { return px > x + frac * r2 ? 0.3 : -1.0; };
    const auto img = test::paint(200, 180, {occluder, test::cccShape(x, y, r2 / 2, r2, true)}, {.supersample = 4});
    EXPECT_EQ(refineSeedOf(img), 0u) << frac;
  }
  const auto lit = test::paint(200, 180, {test::cccShape(x, y, r2 / 2, r2, true)},
                               {.supersample = 4, .gradientX = 0.5, .gradientY = 0.3});
  EXPECT_EQ(refineSeedOf(lit), 1u);
}

vision::CccCandidate roundCandidate(double r2) {
  vision::CccCandidate k;
  k.x = Q16::fromRatio(320, 1);
  k.y = Q16::fromRatio(240, 1);
  k.covXXQ8 = k.covYYQ8 = std::llround(r2 * r2 / 4 * 256);
  return k;
}

std::unique_ptr<StaticVector<vision::CccCandidate, limits::kMaxCccCandidates>> nineList(std::size_t n) {
  auto list = std::make_unique<StaticVector<vision::CccCandidate, limits::kMaxCccCandidates>>();
  for (std::size_t i = 0; i < n; ++i) (void)list->push_back(roundCandidate(9));
  return list;
}

// The work bound (refinement_budget.hpp): a candidate's work grows with its size but is bounded (not monotone:
// a stride's step can save ~20 %), and a frame's
// budget keeps as many candidates as their work allows, in order.
TEST(RefinementBudget, WorkPerCandidateIsBoundedAndTheBudgetKeepsWhatFits) {
  const vision::Params p;
  for (double r2 = 4; r2 <= double(vision::kMaxRefinedRadiusPx); r2 += 4) {
    EXPECT_LE(vision::refinementPixels(roundCandidate(r2), p), 160000u) << "r2 " << r2;
  }
  const uint32_t nine = vision::refinementPixels(roundCandidate(9), p);
  EXPECT_GT(nine, 15000u);
  // a seed's two precise passes cost more than the placing pass and one precise pass, and under twice as much
  const uint32_t seedNine = vision::refinementPixels(roundCandidate(9), p, true);
  EXPECT_GT(seedNine, nine);
  EXPECT_LT(seedNine, 2 * nine);
  for (double r2 = 4; r2 <= double(vision::kMaxRefinedRadiusPx); r2 += 4) {
    EXPECT_LE(vision::refinementPixels(roundCandidate(r2), p, true), 300000u) << "r2 " << r2;
  }
  EXPECT_GT(vision::refinementPixels(roundCandidate(50), p), 3 * nine);
  // the pixel budget alone: 1.29 M holds 68 of r2 = 9 px in full
  const uint32_t budget = limits::refinementPixelBudget(640, 480);
  const uint32_t inFull = budget / nine;
  EXPECT_GE(inFull, 48u) << "the rings frame's candidates";
  auto list = nineList(inFull);
  auto all = vision::keepWithinRefinementBudget(*list, p, vision::RefinementBudget{budget, UINT32_MAX});
  EXPECT_EQ(all.dropped, 0u);
  EXPECT_EQ(all.precise, inFull);
  EXPECT_EQ(all.pixels, inFull * nine);
  std::printf("work r2 9 px: %u, placing pass %u, 640x480 budget %u\n", nine,
              vision::placingPassPixels(roundCandidate(9), p), budget);
}

// Over the budget, the coarse tier (refinement_budget.hpp): the most leading candidates that fit with the placing
// pass only, and of those the most leading ones that fit with the precise pass too; nothing more would fit.
void expectMaximalCoarseTier(const vision::RefinementKept& kept, std::size_t offered,
                             const vision::RefinementBudget& budget, const vision::Params& p) {
  const uint32_t whole = vision::refinementPixels(roundCandidate(9), p);
  const uint32_t placing = vision::placingPassPixels(roundCandidate(9), p);
  const uint32_t n = uint32_t(offered) - kept.dropped;
  auto fits = [&](uint64_t px, uint32_t count) {
    return px <= budget.pixels && (count == 0 || work::refinementWorkBound(uint32_t(px), count) <= budget.work);
  };
  ASSERT_LE(kept.precise, n);
  EXPECT_EQ(kept.pixels, kept.precise * whole + (n - kept.precise) * placing);
  EXPECT_EQ(kept.work, n == 0 ? 0u : work::refinementWorkBound(kept.pixels, n));
  EXPECT_TRUE(fits(kept.pixels, n));
  if (n < offered) {
    EXPECT_FALSE(fits(uint64_t(n + 1) * placing, n + 1)) << "one more would fit, coarse";
  }
  if (kept.precise < n) {
    EXPECT_FALSE(fits(kept.pixels + whole - placing, n)) << "one more would fit, precise";
  }
}

TEST(RefinementBudget, OverThePixelBudgetTheCoarseTierKeepsWhatFits) {
  const vision::Params p;
  const vision::RefinementBudget b{limits::refinementPixelBudget(640, 480), UINT32_MAX};
  auto list = nineList(limits::kMaxCccCandidates);
  const auto kept = vision::keepWithinRefinementBudget(*list, p, b);
  EXPECT_EQ(list->size(), limits::kMaxCccCandidates - kept.dropped);
  EXPECT_LT(kept.precise, list->size());
  EXPECT_GT(kept.precise, 0u);
  expectMaximalCoarseTier(kept, limits::kMaxCccCandidates, b, p);
  // seeds have no coarse tier: the leading ones that fit in full
  auto seeds = nineList(limits::kMaxCccCandidates);
  const uint32_t seedNine = vision::refinementPixels(roundCandidate(9), p, true);
  const auto s = vision::keepWithinRefinementBudget(*seeds, p, b, true);
  EXPECT_EQ(seeds->size(), b.pixels / seedNine);
  EXPECT_EQ(s.precise, seeds->size());
}

// The frame budget (core/limits.hpp): the refinement gets the instructions the labelling's bound leaves of the pool.
TEST(RefinementBudget, TheFrameBudgetKeepsWhatTheLabellingLeaves) {
  const vision::Params p;
  for (const uint32_t labelling : {0u, 800000u, 1400000u, 2000000u, work::kLabellingRefinementPool}) {
    auto list = nineList(48);
    const vision::RefinementBudget b = vision::frameRefinementBudget(640, 480, labelling);
    EXPECT_EQ(b.work, work::kLabellingRefinementPool - labelling);
    EXPECT_EQ(b.pixels, limits::refinementPixelBudget(640, 480));
    const auto kept = vision::keepWithinRefinementBudget(*list, p, b);
    EXPECT_LE(kept.work, b.work) << "labelling " << labelling;
    expectMaximalCoarseTier(kept, 48, b, p);
    std::printf("labelling bound %u: %zu of 48 r2 9 px kept, %u precise, refinement bound %u\n", labelling,
                list->size(), kept.precise, kept.work);
  }
  EXPECT_EQ(vision::frameRefinementBudget(640, 480, work::kLabellingRefinementPool + 1).work, 0u);
}

}  // namespace
}  // namespace arreg
