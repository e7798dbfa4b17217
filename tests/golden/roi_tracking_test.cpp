// ROI tracking on the rendered frames of the 6 s CI session (sim/scenarios/pc_short.json): every frame is searched
// in full and, when a pattern is tracked, also in its predicted windows (and, by a fourth harness, by the seeded
// tier: the predicted CCCs refined from their seeds, close to the full frame's CCCs and poses), and
// - every CCC the windows report is bit-identical to one of the full-frame search (the exactness the hardware-in-
//   the-loop comparisons rely on), and a tracking hit gives bit-identical poses;
// - the predicted windows contain the true CCC centres (projected from the sim's ground-truth pose) with the ring
//   around them, on still and moving frames;
// - the frames' noise floor is inside the exactness condition of roi_front_end.hpp (printed).
// And through the frame loop (runSession): a target that jumps between two frames falls back to the full-frame
// search in that frame and stays registered.
#include <gtest/gtest.h>

#include "synth_target.hpp"  // first: core/fixed_eigen.hpp before any Eigen header

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "golden_scenes.hpp"
#include "session/firmware_setup.hpp"
#include "session/session_runner.hpp"
#include "sim/render_pool.hpp"
#include "sim/scenario.hpp"
#include "sim/session_model.hpp"
#include "tracking_harness.hpp"
#include "vision/threshold.hpp"

namespace arreg {
namespace {

bool sameCcc(const vision::Ccc& a, const vision::Ccc& b) {
  return a.x == b.x && a.y == b.y && a.outerRadiusPx == b.outerRadiusPx && a.innerRadiusPx == b.innerRadiusPx &&
         a.kind == b.kind && a.contrast == b.contrast;
}

bool samePose(const pose::TargetPose& a, const pose::TargetPose& b) {
  return a.patternIndex == b.patternIndex && a.R == b.R && a.tMm == b.tMm && a.pointsPx == b.pointsPx;
}

/// Rotation angle between two Q32 rotations, degrees, and the distance between their translations, mm.
double rotationDiffDeg(const pose::TargetPose& a, const pose::TargetPose& b) {
  double tr = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) tr += a.R[r][c].raw() * 0x1p-32 * (b.R[r][c].raw() * 0x1p-32);
  return std::acos(std::clamp((tr - 1) / 2, -1.0, 1.0)) * 180 / 3.141592653589793;
}
double translationDiffMm(const pose::TargetPose& a, const pose::TargetPose& b) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow((a.tMm[i].raw() - b.tMm[i].raw()) * 0x1p-32, 2);
  return std::sqrt(d2);
}

double distancePx(const vision::Ccc& c, const Eigen::Vector2d& p) {
  return std::hypot(c.x.raw() * 0x1p-16 - p.x(), c.y.raw() * 0x1p-16 - p.y());
}

/// Seeded CCCs against the nearest full-frame CCC, and both against the nearest true centre.
struct SeedAgreement {
  int cccs = 0;
  double maxPx = 0, sumSq = 0, seededTruthSq = 0, fullTruthSq = 0;
  void add(const vision::Ccc& c, const std::vector<vision::Ccc>& full, const std::vector<Eigen::Vector2d>& truth) {
    const Eigen::Vector2d p(c.x.raw() * 0x1p-16, c.y.raw() * 0x1p-16);
    const vision::Ccc* nearest = nullptr;
    for (const vision::Ccc& f : full)
      if (nearest == nullptr || distancePx(f, p) < distancePx(*nearest, p)) nearest = &f;
    if (nearest == nullptr || truth.empty()) return;
    const double d = distancePx(*nearest, p);
    double ts = 1e9, tf = 1e9;
    for (const Eigen::Vector2d& q : truth) {
      ts = std::min(ts, distancePx(c, q));
      tf = std::min(tf, distancePx(*nearest, q));
    }
    ++cccs;
    maxPx = std::max(maxPx, d);
    sumSq += d * d;
    seededTruthSq += ts * ts;
    fullTruthSq += tf * tf;
  }
  double rmsToFull() const { return std::sqrt(sumSq / std::max(1, cccs)); }
  double rmsToTruth() const { return std::sqrt(seededTruthSq / std::max(1, cccs)); }
  double fullRmsToTruth() const { return std::sqrt(fullTruthSq / std::max(1, cccs)); }
};

struct Counts {
  int frames = 0, attempts = 0, hits = 0, windowCccs = 0, mismatches = 0, poseMismatches = 0;
  int warmHits = 0, warmPoses = 0;
  double warmMaxDeg = 0, warmMaxMm = 0;
  int truthChecked = 0, truthOutside = 0, movingChecked = 0;
  int maxNoiseFloor = 0;
  // the seeded tier (frontend/roi_seeds.hpp) against the full frame and the truth, over the same CCCs
  int seededAttempts = 0, seededHits = 0, seededPoses = 0;
  uint64_t seededRecentred = 0;
  SeedAgreement seeded;
  double seededMaxDeg = 0, seededMaxMm = 0;
};

class RoiTrackingSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    ASSERT_TRUE(sim::loadScenario(ARREG_SHORT_SCENARIO, scenario_, error)) << error;
    world_ = std::make_unique<sim::SessionModel>(scenario_);
    setup_ = std::make_unique<session::FirmwareSetup>();
    ASSERT_TRUE(session::buildFirmwareSetup(world_->scenario(), *setup_, error)) << error;
    run();
  }
  static void TearDownTestSuite() {
    world_.reset();
    setup_.reset();
  }

  /// Each of `h`'s poses against the full solve's of the same pattern: counted, the largest differences kept.
  static void comparePoses(const test::TrackingHarness& h, const std::vector<pose::TargetPose>& fullPoses, int& poses,
                           double& maxDeg, double& maxMm) {
    for (std::size_t i = 0; i < h.poseCount(); ++i)
      for (const pose::TargetPose& p : fullPoses) {
        if (p.patternIndex != h.pose(i).patternIndex) continue;
        ++poses;
        maxDeg = std::max(maxDeg, rotationDiffDeg(h.pose(i), p));
        maxMm = std::max(maxMm, translationDiffMm(h.pose(i), p));
      }
  }

  /// True centres (px) of the CCCs of every pattern `h` tracks that is in view at tS.
  static std::vector<Eigen::Vector2d> trueCentres(const test::TrackingHarness& h, double tS) {
    std::vector<Eigen::Vector2d> out;
    const auto& pred = h.prediction();
    for (std::size_t k = 0; k < pred.patterns.size(); ++k) {
      const std::string id = setup_->target.patterns[pred.patterns[k]].id.data();
      for (std::size_t o = 0; o < scenario_.objects.size(); ++o) {
        if (scenario_.objects[o].patternId != id || !world_->visible(o, tS)) continue;
        const sim::Pose pose = world_->cameraFromObject(o, tS);
        for (const Eigen::Vector2d& p : scenario_.pattern(id)->pointsMm)
          out.push_back(scenario_.camera.project(pose.apply(p)));
      }
    }
    return out;
  }

  /// The seeded tier: each of its CCCs against the nearest full-frame CCC and both against the nearest true centre;
  /// its poses against the full solve's.
  static void compareSeeded(test::TrackingHarness& seeded, const vision::LumaView& luma, uint64_t ns, double tS,
                            const std::vector<vision::Ccc>& full, const std::vector<pose::TargetPose>& fullPoses) {
    test::DetectTimes t;
    const bool hit = seeded.tracked(luma, ns, t);
    if (seeded.attempted()) ++counts_.seededAttempts;
    if (hit && seeded.seededHit()) {
      ++counts_.seededHits;
      const std::vector<Eigen::Vector2d> truth = trueCentres(seeded, tS);
      for (const vision::Ccc& c : seeded.cccs()) counts_.seeded.add(c, full, truth);
      comparePoses(seeded, fullPoses, counts_.seededPoses, counts_.seededMaxDeg, counts_.seededMaxMm);
    } else if (!hit) {
      (void)seeded.full(luma, t);
    }
    seeded.observe(ns);
    counts_.seededRecentred = seeded.recentred();
  }

  /// Checks that every predicted window of a tracked pattern holds its true CCC centres with the ring around them.
  static void checkTruth(const test::TrackingHarness& h, double tS, bool moving) {
    const auto& pred = h.prediction();
    for (std::size_t k = 0; k < pred.patterns.size(); ++k) {
      const std::string id = setup_->target.patterns[pred.patterns[k]].id.data();
      int obj = -1;
      for (std::size_t o = 0; o < scenario_.objects.size(); ++o)
        if (scenario_.objects[o].patternId == id && world_->visible(o, tS)) obj = int(o);
      if (obj < 0) continue;
      const sim::Pose pose = world_->cameraFromObject(std::size_t(obj), tS);
      const sim::TargetPattern* pat = scenario_.pattern(id);
      ASSERT_NE(pat, nullptr);
      for (const Eigen::Vector2d& p : pat->pointsMm) {
        const Eigen::Vector3d X = pose.apply(p);
        const Eigen::Vector2d px = scenario_.camera.project(X);
        const double r2 = scenario_.camera.fx * scenario_.ccc.outerRadiusMm / X.z();
        bool inside = false;
        for (const track::RoiWindow& w : pred.windows)
          inside = inside || (px.x() - r2 >= w.x0 && px.y() - r2 >= w.y0 && px.x() + r2 < w.x1 && px.y() + r2 < w.y1);
        ++counts_.truthChecked;
        if (moving) ++counts_.movingChecked;
        if (!inside) ++counts_.truthOutside;
      }
    }
  }

  static void compare(const test::TrackingHarness& tracked, const std::vector<vision::Ccc>& full,
                      const std::vector<pose::TargetPose>& poses, bool hit) {
    for (const vision::Ccc& c : tracked.cccs()) {
      ++counts_.windowCccs;
      bool found = false;
      for (const vision::Ccc& f : full) found = found || sameCcc(c, f);
      if (!found) ++counts_.mismatches;
    }
    if (!hit) return;
    for (std::size_t i = 0; i < tracked.poseCount(); ++i) {
      bool found = false;
      for (const pose::TargetPose& p : poses) found = found || samePose(tracked.pose(i), p);
      if (!found) ++counts_.poseMismatches;
    }
  }

  /// The warm-started tracker: its poses on a hit against the full solve's of the same frame.
  static void compareWarm(test::TrackingHarness& warm, const vision::LumaView& luma, uint64_t ns,
                          const std::vector<pose::TargetPose>& fullPoses) {
    test::DetectTimes t;
    const bool hit = warm.tracked(luma, ns, t);
    if (hit) {
      ++counts_.warmHits;
      comparePoses(warm, fullPoses, counts_.warmPoses, counts_.warmMaxDeg, counts_.warmMaxMm);
    } else {
      (void)warm.full(luma, t);
    }
    warm.observe(ns);
  }

  static void run() {
    sim::RenderPool pool(*world_, 2, 8);
    // three harnesses: one searches every frame in full, one tracks as the frame loop does with the pose's warm
    // start off (bit-exact poses), one with it on (as the frame loop runs by default)
    auto full = std::make_unique<test::TrackingHarness>(setup_->target, setup_->loop.camera, setup_->loop.roi);
    auto tracker =
        std::make_unique<test::TrackingHarness>(setup_->target, setup_->loop.camera, setup_->loop.roi, false);
    auto warm = std::make_unique<test::TrackingHarness>(setup_->target, setup_->loop.camera, setup_->loop.roi, true);
    auto seeded = std::make_unique<test::TrackingHarness>(setup_->target, setup_->loop.camera, setup_->loop.roi, true);
    seeded->seeds = true;
    full->timed = tracker->timed = warm->timed = seeded->timed = false;
    auto threshold = std::make_unique<vision::ThresholdOutput>();
    const vision::Params params = vision::Params::forGeometry(setup_->target.ccc);
    test::DetectTimes t;
    for (int k = 0; k < pool.frameCount(); ++k) {
      const sim::Image* im = pool.acquire(k);
      const vision::LumaView luma{im->pixels.data(), im->width, im->height, im->width, 1};
      const uint64_t ns = scenario_.frameTimeNs(k);
      const double tS = double(ns) * 1e-9;
      ++counts_.frames;
      (void)full->full(luma, t);
      std::vector<vision::Ccc> fullCccs(full->cccs().begin(), full->cccs().end());
      std::vector<pose::TargetPose> fullPoses;
      for (std::size_t i = 0; i < full->poseCount(); ++i) fullPoses.push_back(full->pose(i));
      (void)vision::run(vision::ThresholdInput{luma, &params}, *threshold);
      counts_.maxNoiseFloor = std::max<int>(counts_.maxNoiseFloor, threshold->noiseFloor);
      const bool hit = tracker->tracked(luma, ns, t);
      if (tracker->attempted()) {
        ++counts_.attempts;
        counts_.hits += hit ? 1 : 0;
        compare(*tracker, fullCccs, fullPoses, hit);
        checkTruth(*tracker, tS, !world_->stillAt(tS));
      }
      if (!hit) (void)tracker->full(luma, t);
      tracker->observe(ns);
      compareWarm(*warm, luma, ns, fullPoses);
      compareSeeded(*seeded, luma, ns, tS, fullCccs, fullPoses);
      pool.release(k);
    }
    std::printf(
        "frames %d, tracking attempts %d, hits %d; window CCCs %d, not in the full-frame result %d; "
        "pose mismatches %d; true centres checked %d (%d moving), outside their window %d; max noise "
        "floor %d\n",
        counts_.frames, counts_.attempts, counts_.hits, counts_.windowCccs, counts_.mismatches, counts_.poseMismatches,
        counts_.truthChecked, counts_.movingChecked, counts_.truthOutside, counts_.maxNoiseFloor);
    std::printf("warm-started poses: %d hits, %d poses; largest difference to the full solve %.2e deg, %.2e mm\n",
                counts_.warmHits, counts_.warmPoses, counts_.warmMaxDeg, counts_.warmMaxMm);
    const SeedAgreement& a = counts_.seeded;
    std::printf(
        "seeded tier: %d attempts, %d hits; %d CCCs (%llu re-centred), to the full frame's max %.4f px RMS %.4f px; to "
        "the "
        "truth RMS %.4f px (the full frame's same CCCs %.4f px); %d poses, largest difference to the full "
        "solve %.3f deg, %.3f mm\n",
        counts_.seededAttempts, counts_.seededHits, a.cccs, (unsigned long long)counts_.seededRecentred, a.maxPx,
        a.rmsToFull(), a.rmsToTruth(), a.fullRmsToTruth(), counts_.seededPoses, counts_.seededMaxDeg,
        counts_.seededMaxMm);
  }

  static inline sim::Scenario scenario_;
  static inline std::unique_ptr<sim::SessionModel> world_;
  static inline std::unique_ptr<session::FirmwareSetup> setup_;
  static inline Counts counts_;
};

TEST_F(RoiTrackingSession, TracksMostFrames) {
  EXPECT_GT(counts_.attempts, counts_.frames / 2) << "the short session shows a target most of the time";
  EXPECT_GE(counts_.hits * 100, counts_.attempts * 95) << "at most 5 % of tracking attempts fall back";
}

TEST_F(RoiTrackingSession, WindowCccsAreBitIdenticalToFullFrame) {
  ASSERT_GT(counts_.windowCccs, 0);
  EXPECT_EQ(counts_.mismatches, 0);
  EXPECT_EQ(counts_.poseMismatches, 0);
}

// The warm start refines last frame's pose instead of solving from scratch: the same minimum, within the
// refinement's stopping threshold (steps below 2^-20 rad and 2^-10 mm) amplified along a face-on target's weak
// direction.
TEST_F(RoiTrackingSession, WarmStartedPosesMatchTheFullSolve) {
  ASSERT_GT(counts_.warmPoses, counts_.frames / 2);
  EXPECT_LT(counts_.warmMaxDeg, 0.01);
  EXPECT_LT(counts_.warmMaxMm, 0.1);
}

// The seeded tier (the frame loop's default) refines the predicted CCCs without masks: close to the full frame's
// (its first pass starts from the prediction instead of the mask: max 0.006 px, RMS 0.002 px), as close
// to the truth, and nearly every attempt a hit.
TEST_F(RoiTrackingSession, SeededTierMatchesTheFullFrame) {
  const SeedAgreement& a = counts_.seeded;
  ASSERT_GT(a.cccs, 5 * counts_.frames / 2);
  EXPECT_GE(counts_.seededHits * 100, counts_.seededAttempts * 95);
  EXPECT_LT(a.maxPx, 0.02);
  EXPECT_LT(a.rmsToFull(), 0.005);
  EXPECT_LT(a.rmsToTruth(), a.fullRmsToTruth() * 1.05);
  EXPECT_LT(counts_.seededMaxDeg, 0.05);
  EXPECT_LT(counts_.seededMaxMm, 0.05);
}

TEST_F(RoiTrackingSession, NoiseFloorInsideTheExactnessCondition) {
  EXPECT_LE(counts_.maxNoiseFloor, vision::WindowThreshold::kMaxNoiseFloor);
}

TEST_F(RoiTrackingSession, PredictedWindowsHoldTheTrueCccs) {
  ASSERT_GT(counts_.movingChecked, 0) << "the short session has head motion";
  EXPECT_EQ(counts_.truthOutside, 0) << "of " << counts_.truthChecked;
}

/// The seeded tier on the golden scenes (tilt up to 65 deg, blur, noise, gradients, clutter: golden_scenes.hpp):
/// each target frame is searched in full twice (two still observations) and then tracked with the seeds from a
/// still prediction, so the seeds sit on the last centres and the scenes' spread of shapes and photometry is what
/// is tested. Its CCCs against the full frame's and both against the truth.
TEST(RoiSeededTier, GoldenScenesMatchTheFullFrame) {
  constexpr uint64_t kSeed = 9110;
  constexpr int kFrames = 120;
  constexpr uint64_t kFrameNs = 16666667;
  TargetModel model;
  test::fillDefaultModel(model);
  auto h = std::make_unique<test::TrackingHarness>(model, test::DCamera{}.toFixed(), track::RoiPredictorParams{}, true);
  h->seeds = true;
  h->timed = false;
  int posed = 0, attempts = 0, hits = 0;
  SeedAgreement a;
  test::DetectTimes t;
  for (int i = 0; i < kFrames; ++i) {
    const auto f = test::renderGoldenFrame(kSeed, i, true);
    if (!f) continue;
    const sim::Image& im = f->render.image;
    const vision::LumaView luma{im.pixels.data(), im.width, im.height, im.width, 1};
    const uint64_t t0 = uint64_t(i) * 10 * kFrameNs;  // a fresh track per scene (older than maxAgeNs)
    if (h->full(luma, t) == 0) {
      h->observe(t0);
      continue;
    }
    h->observe(t0);
    (void)h->full(luma, t);
    h->observe(t0 + kFrameNs);
    const std::vector<vision::Ccc> full(h->cccs().begin(), h->cccs().end());
    ++posed;
    const bool hit = h->tracked(luma, t0 + 2 * kFrameNs, t);
    attempts += h->attempted() ? 1 : 0;  // not when the windows would be too large (a close target)
    if (hit && h->seededHit()) ++hits;
    if (!h->seededHit()) {
      h->observe(t0 + 2 * kFrameNs);
      continue;
    }
    std::vector<Eigen::Vector2d> truth;
    for (const sim::CccTruth& c : f->render.cccs) truth.push_back(c.centrePx);
    for (const vision::Ccc& c : h->cccs()) a.add(c, full, truth);
    h->observe(t0 + 2 * kFrameNs);
  }
  std::printf(
      "golden scenes: %d posed, %d tracking attempts, %d seeded hits; %d CCCs, to the full frame's max %.4f "
      "px RMS %.4f px; to the truth RMS %.4f px (the full frame's %.4f px)\n",
      posed, attempts, hits, a.cccs, a.maxPx, a.rmsToFull(), a.rmsToTruth(), a.fullRmsToTruth());
  ASSERT_GT(attempts, kFrames / 2);
  EXPECT_GE(hits * 100, attempts * 95);
  // noise moves a small CCC's centre by a few hundredths when its second window shifts by a pixel (max 0.23 px,
  // RMS 0.041 px to the full frame's), and the seeded CCCs are nearly as close to the truth (0.058 against
  // 0.055 px RMS, the close targets' large rings included)
  EXPECT_LT(a.maxPx, 0.3);
  EXPECT_LT(a.rmsToFull(), 0.05);
  EXPECT_LT(a.rmsToTruth(), a.fullRmsToTruth() * 1.1);
}

/// The PC (and the cover on it) jumps 50 mm sideways between frames 48 and 49 (~70 px in the image).
TEST(RoiTrackingFallback, TargetJumpFallsBackToFullFrameAndStaysRegistered) {
  sim::Scenario sc;
  std::string error;
  ASSERT_TRUE(sim::loadScenario(ARREG_SHORT_SCENARIO, sc, error)) << error;
  sc.durationS = 1.2;
  const double jumpS = 0.5 * (double(sc.frameTimeNs(48)) + double(sc.frameTimeNs(49))) * 1e-9;
  sc.pc =
      sim::Trajectory({sim::Keyframe{0.0, {0, 0, 550}, {0, 0, 0}}, sim::Keyframe{jumpS - 1e-4, {0, 0, 550}, {0, 0, 0}},
                       sim::Keyframe{jumpS, {50, 0, 550}, {0, 0, 0}}, sim::Keyframe{2.0, {50, 0, 550}, {0, 0, 0}}});
  session::SessionOptions opt;
  opt.fullSearchPeriodFrames = 0;  // no scheduled full search to hide the fallback
  session::SessionResult r;
  ASSERT_TRUE(session::runSession(sc, opt, r, error)) << error;
  ASSERT_GT(r.frames.size(), 60u);
  for (int k = 40; k < 48; ++k) {
    EXPECT_TRUE(r.frames[std::size_t(k)].tracked) << "frame " << k;
    EXPECT_TRUE(r.frames[std::size_t(k)].seeded) << "by the seeded tier (the frame loop's default), frame " << k;
  }
  const session::FrameOutcome& jump = r.frames[49];
  EXPECT_TRUE(jump.trackingAttempted);
  EXPECT_FALSE(jump.tracked) << "the windows at the old place cannot hold the target";
  EXPECT_EQ(jump.status, app::TrackStatus::kRegistered) << "the full-frame fallback found it";
  EXPECT_EQ(jump.pattern, "A");
  EXPECT_GE(r.stats.trackingFallbacks, 1);
  for (int k = 51; k < 60; ++k) EXPECT_TRUE(r.frames[std::size_t(k)].tracked) << "tracking resumes, frame " << k;
}

}  // namespace
}  // namespace arreg
