// Acceptance test of the CCC front end on rendered frames (sim/): 640x480, the default target (pattern A or B:
// five white CCCs) with three black CCC fiducials, 300..1500 mm, tilt up to 65 deg, any roll, noise sigma up to 6,
// blur sigma up to 1.5 px, illumination gradient and vignetting, exposure gain 0.45..1.25, with and without clutter.
// Asserts: >= 99% of target CCCs with outer radius >= 5 px found within 1 px (same kind), centre error RMS
// <= 0.05 px, clutter-only frames give at most one false CCC per 50 frames. Prints recall by ring size. The bias
// windows (vision/bias_windows.hpp) against the whole kind-biased masks.
// Also compares with the paper's single global threshold on gradient / low-contrast frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "fixed_double.hpp"
#include "frontend/front_end.hpp"
#include "golden_scenes.hpp"

namespace arreg {
namespace {

constexpr uint64_t kSeed = 20261214;
constexpr int kTargetFrames = 320;
constexpr int kClutterFrames = 100;
constexpr double kMatchPx = 1.0;
constexpr double kMinRadiusPx = 5.0;

struct Tally {
  int truths = 0, found = 0;  // r2 >= 5 px
  double sqErr = 0.0;
  int bins[8] = {}, binsFound[8] = {};  // radius bins [0,1) .. [6,7), >= 7
  int falses = 0;
  double recall() const { return truths ? double(found) / truths : 0.0; }
  double rms() const { return found ? std::sqrt(sqErr / found) : 0.0; }
};

using CccList = StaticVector<vision::Ccc, limits::kMaxCccs>;

/// The most work one frame took (all masks and windows), against the frame budgets of limits.hpp.
struct MaxWork {
  uint32_t runs = 0, momentWork = 0, shapeTests = 0, biasSuspects = 0, biasWindows = 0;
};
MaxWork gMaxWork;

bool run(frontend::FrontEnd& fe, const sim::Image& img, CccList& out) {
  frontend::FrontEndStats stats;
  const bool ok =
      fe.run(ConstGreyView{img.pixels.data(), img.width, img.height, img.width}, CccGeometry{}, out, stats).isOk();
  gMaxWork.runs = std::max(gMaxWork.runs, stats.runs);
  gMaxWork.momentWork = std::max(gMaxWork.momentWork, stats.momentWork);
  gMaxWork.shapeTests = std::max(gMaxWork.shapeTests, stats.shapeTests);
  gMaxWork.biasSuspects = std::max(gMaxWork.biasSuspects, stats.biasSuspects);
  gMaxWork.biasWindows = std::max(gMaxWork.biasWindows, stats.biasWindows);
  return ok;
}

/// Matches detections to the truth (nearest of the same kind within kMatchPx) and tallies.
void score(const sim::RenderResult& r, const CccList& out, Tally& t) {
  std::vector<bool> used(out.size(), false);
  for (const sim::CccTruth& c : r.cccs) {
    if (!c.fullyInFrame) continue;
    int best = -1;
    double bestD = kMatchPx;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if ((out[k].kind == vision::CccKind::kWhite) != c.white || used[k]) continue;
      const double d = std::hypot(test::toDouble(out[k].x) - c.centrePx.x(), test::toDouble(out[k].y) - c.centrePx.y());
      if (d < bestD) {
        bestD = d;
        best = int(k);
      }
    }
    if (best >= 0) used[std::size_t(best)] = true;
    const int bin = std::min(7, int(c.outerRadiusPx));
    ++t.bins[bin];
    t.binsFound[bin] += best >= 0;
    if (c.outerRadiusPx >= kMinRadiusPx) {
      ++t.truths;
      if (best >= 0) {
        ++t.found;
        t.sqErr += bestD * bestD;
      }
    }
  }
  for (bool u : used) t.falses += u ? 0 : 1;
}

class CccAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { fe_ = new frontend::FrontEnd(); }
  static void TearDownTestSuite() { delete fe_; }
  static frontend::FrontEnd* fe_;
};
frontend::FrontEnd* CccAccuracy::fe_ = nullptr;

TEST_F(CccAccuracy, RecallRmsAndFalsePositives) {
  auto out = std::make_unique<CccList>();
  Tally target, clutter;
  int rendered = 0;
  for (int i = 0; i < kTargetFrames; ++i) {
    const auto f = test::renderGoldenFrame(kSeed, i, true);
    if (!f) continue;
    ++rendered;
    ASSERT_TRUE(run(*fe_, f->render.image, *out)) << "frame " << i;
    score(f->render, *out, target);
  }
  for (int i = 0; i < kClutterFrames; ++i) {
    const auto f = test::renderGoldenFrame(kSeed + 1, i, false);
    ASSERT_TRUE(f.has_value());
    ASSERT_TRUE(run(*fe_, f->render.image, *out)) << "clutter frame " << i;
    score(f->render, *out, clutter);
  }
  std::printf("target frames %d: recall (r2 >= %.0f px) %d/%d = %.4f, centre RMS %.4f px, false CCCs %d (%.3f/frame)\n",
              rendered, kMinRadiusPx, target.found, target.truths, target.recall(), target.rms(), target.falses,
              double(target.falses) / rendered);
  std::printf("clutter-only frames %d: false CCCs %d (%.3f/frame)\n", kClutterFrames, clutter.falses,
              double(clutter.falses) / kClutterFrames);
  std::printf("most work a frame: %u runs labelled (budget %u), %u moment-walk rows and runs (budget %u)\n",
              gMaxWork.runs, limits::labellingRunBudget(640, 480), gMaxWork.momentWork, limits::kMaxPairingMomentWork);
  std::printf(
      "  %u pairs through the moment tests (budget %u), %u bias suspects (budget %zu), %u bias windows (budget "
      "%zu)\n",
      gMaxWork.shapeTests, limits::kMaxPairingShapeTests, gMaxWork.biasSuspects, limits::kMaxBiasSuspects,
      gMaxWork.biasWindows, limits::kMaxBiasWindows);
  for (int b = 0; b < 8; ++b) {
    if (target.bins[b] == 0) continue;
    std::printf("  r2 %s%d px: %d/%d = %.3f\n", b == 7 ? ">= " : "in [", b, target.binsFound[b], target.bins[b],
                double(target.binsFound[b]) / target.bins[b]);
  }
  EXPECT_GE(target.recall(), 0.99);
  EXPECT_LE(target.rms(), 0.05);
  EXPECT_LE(clutter.falses, kClutterFrames / 50);
}

TEST_F(CccAccuracy, LocalThresholdBeatsTheGlobalBaseline) {
  // gradient / low-contrast frames: strong illumination gradient and dim exposure
  auto out = std::make_unique<CccList>();
  auto baseline = std::make_unique<frontend::FrontEnd>();
  vision::Params global;
  global.thresholdMode = vision::ThresholdMode::kGlobalFixed;
  baseline->setParams(global);
  auto adaptive =
      std::make_unique<frontend::FrontEnd>();  // a kinder baseline: one global threshold per frame, its mean
  Tally local, paper, perFrame;
  int frames = 0, baselineOverBudget = 0;
  for (int i = 0; i < 60; ++i) {
    sim::Rng rng(kSeed * 7 + uint64_t(i));
    // the scene of frame i under harsh light: gradient 0.6..0.9, gain 0.3..0.6
    const double gradient = 0.6 + 0.3 * rng.uniform(), gain = 0.3 + 0.3 * rng.uniform();
    const auto g = test::renderGoldenFrame(kSeed + 2, i, true, sim::CameraModel{}, gradient, gain);
    if (!g) continue;
    ++frames;
    ASSERT_TRUE(run(*fe_, g->render.image, *out));
    score(g->render, *out, local);
    ASSERT_TRUE(run(*baseline, g->render.image, *out));
    score(g->render, *out, paper);
    double mean = 0;
    for (uint8_t v : g->render.image.pixels) mean += v;
    vision::Params m = global;
    m.globalThreshold = uint8_t(mean / double(g->render.image.pixels.size()));
    adaptive->setParams(m);
    // a global threshold at the mean splits the flat noisy regions into specks: frames over the run budget
    // (limits::labellingRunBudget) fail as on the board, finding nothing
    baselineOverBudget += run(*adaptive, g->render.image, *out) ? 0 : 1;
    score(g->render, *out, perFrame);
  }
  std::printf(
      "harsh light, %d frames: recall local tiles %.4f (%d/%d), paper's global threshold 127 %.4f (%d/%d), "
      "global threshold at each frame's mean %.4f (%d/%d)\n",
      frames, local.recall(), local.found, local.truths, paper.recall(), paper.found, paper.truths, perFrame.recall(),
      perFrame.found, perFrame.truths);
  std::printf("  the mean-threshold baseline failed on %d frames over the run budget\n", baselineOverBudget);
  EXPECT_GT(local.recall(), paper.recall() + 0.2);
  EXPECT_GT(local.recall(), perFrame.recall() + 0.05);
  EXPECT_GE(local.recall(), 0.9);
  // measured: 28 of the 60 frames (the mean threshold's specks fill the run budget of a run per 16 px); more is a
  // regression in the labelling's run budget, not the baseline's expected weakness
  EXPECT_LE(baselineOverBudget, 28);
}

bool sameCcc(const vision::Ccc& a, const vision::Ccc& b) {
  return a.x == b.x && a.y == b.y && a.innerRadiusPx == b.innerRadiusPx && a.outerRadiusPx == b.outerRadiusPx &&
         a.kind == b.kind && a.contrast == b.contrast;
}

// Golden frame 26: two small black CCCs (r2 ~ 5 px, blur 1.35 px) whose mid-grey white rings fall below the mid
// level, so the mid-level mask holds one black blob there; its bias window's black-CCC mask gives both back.
TEST_F(CccAccuracy, BiasWindowsRecoverSwallowedRings) {
  const auto f = test::renderGoldenFrame(kSeed, 26, true);
  ASSERT_TRUE(f.has_value());
  auto out = std::make_unique<CccList>();
  auto midOnly = std::make_unique<frontend::FrontEnd>();
  vision::Params p;
  p.kindBiasedMasks = false;
  midOnly->setParams(p);
  auto near = [&](double x, double y) {
    int n = 0;
    for (const vision::Ccc& c : *out) {
      n += c.kind == vision::CccKind::kBlack && std::hypot(test::toDouble(c.x) - x, test::toDouble(c.y) - y) < 1.0;
    }
    return n;
  };
  ASSERT_TRUE(run(*midOnly, f->render.image, *out));
  EXPECT_EQ(near(103.4, 213.0) + near(89.4, 203.5), 0);
  frontend::FrontEndStats stats;
  const sim::Image& img = f->render.image;
  ASSERT_TRUE(
      fe_->run(ConstGreyView{img.pixels.data(), img.width, img.height, img.width}, CccGeometry{}, *out, stats).isOk());
  EXPECT_EQ(near(103.4, 213.0) + near(89.4, 203.5), 2);
  EXPECT_GT(stats.biasWindows, 0u);
}

// The biased masks labelled only in the bias windows (the default) against the whole biased masks, on 120 target
// frames of another seed: every CCC the windows give is one of the whole masks' CCCs, bit for bit, and they lose at
// most 0.5 % of those, in less than a third of the pixels.
TEST_F(CccAccuracy, BiasWindowsFindWhatTheWholeBiasedMasksFind) {
  auto windowed = std::make_unique<CccList>(), whole = std::make_unique<CccList>();
  auto wholeMasks = std::make_unique<frontend::FrontEnd>();
  vision::Params p;
  p.biasWindows = false;
  wholeMasks->setParams(p);
  int total = 0, lost = 0, frames = 0;
  uint64_t windowPixels = 0, framePixels = 0;
  for (int i = 0; i < 120; ++i) {
    const auto f = test::renderGoldenFrame(kSeed + 3, i, true);
    if (!f) continue;
    ++frames;
    const sim::Image& img = f->render.image;
    frontend::FrontEndStats stats;
    ASSERT_TRUE(
        fe_->run(ConstGreyView{img.pixels.data(), img.width, img.height, img.width}, CccGeometry{}, *windowed, stats)
            .isOk());
    windowPixels += stats.biasWindowPixels;
    framePixels += uint64_t(img.width) * uint64_t(img.height);
    ASSERT_TRUE(run(*wholeMasks, img, *whole));
    for (const vision::Ccc& c : *windowed) {
      bool inWhole = false;
      for (const vision::Ccc& w : *whole) inWhole = inWhole || sameCcc(c, w);
      EXPECT_TRUE(inWhole) << "frame " << i << ": a CCC the whole masks do not give";
    }
    for (const vision::Ccc& w : *whole) {
      bool inWindowed = false;
      for (const vision::Ccc& c : *windowed) inWindowed = inWindowed || sameCcc(c, w);
      lost += inWindowed ? 0 : 1;
    }
    total += int(whole->size());
  }
  std::printf("bias windows, %d frames: %d of %d CCCs of the whole biased masks lost, windows %.1f %% of the pixels\n",
              frames, lost, total, 100.0 * double(windowPixels) / double(framePixels));
  EXPECT_GT(total, 500);
  EXPECT_LE(lost * 200, total);
  EXPECT_LT(3 * windowPixels, framePixels);
}

}  // namespace
}  // namespace arreg
