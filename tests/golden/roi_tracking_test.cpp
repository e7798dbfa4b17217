// ROI tracking on the rendered frames of the 6 s CI session (sim/scenarios/pc_short.json): every frame is searched
// in full and, when a pattern is tracked, also in its predicted windows, and
// - every CCC the windows report is bit-identical to one of the full-frame search (the exactness the hardware-in-
//   the-loop comparisons rely on), and a tracking hit gives bit-identical poses;
// - the predicted windows contain the true CCC centres (projected from the sim's ground-truth pose) with the ring
//   around them, on still and moving frames;
// - the frames' noise floor is inside the exactness condition of roi_front_end.hpp (printed).
// And through the frame loop (runSession): a target that jumps between two frames falls back to the full-frame
// search in that frame and stays registered.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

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

struct Counts {
  int frames = 0, attempts = 0, hits = 0, windowCccs = 0, mismatches = 0, poseMismatches = 0;
  int warmHits = 0, warmPoses = 0;
  double warmMaxDeg = 0, warmMaxMm = 0;
  int truthChecked = 0, truthOutside = 0, movingChecked = 0;
  int maxNoiseFloor = 0;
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
      for (std::size_t i = 0; i < warm.poseCount(); ++i)
        for (const pose::TargetPose& p : fullPoses) {
          if (p.patternIndex != warm.pose(i).patternIndex) continue;
          ++counts_.warmPoses;
          counts_.warmMaxDeg = std::max(counts_.warmMaxDeg, rotationDiffDeg(warm.pose(i), p));
          counts_.warmMaxMm = std::max(counts_.warmMaxMm, translationDiffMm(warm.pose(i), p));
        }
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
    auto tracker = std::make_unique<test::TrackingHarness>(setup_->target, setup_->loop.camera, setup_->loop.roi, false);
    auto warm = std::make_unique<test::TrackingHarness>(setup_->target, setup_->loop.camera, setup_->loop.roi, true);
    full->timed = tracker->timed = warm->timed = false;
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
      pool.release(k);
    }
    std::printf("frames %d, tracking attempts %d, hits %d; window CCCs %d, not in the full-frame result %d; "
                "pose mismatches %d; true centres checked %d (%d moving), outside their window %d; max noise "
                "floor %d\n",
                counts_.frames, counts_.attempts, counts_.hits, counts_.windowCccs, counts_.mismatches,
                counts_.poseMismatches, counts_.truthChecked, counts_.movingChecked, counts_.truthOutside,
                counts_.maxNoiseFloor);
    std::printf("warm-started poses: %d hits, %d poses; largest difference to the full solve %.2e deg, %.2e mm\n",
                counts_.warmHits, counts_.warmPoses, counts_.warmMaxDeg, counts_.warmMaxMm);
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

TEST_F(RoiTrackingSession, NoiseFloorInsideTheExactnessCondition) {
  EXPECT_LE(counts_.maxNoiseFloor, track::WindowThreshold::kMaxNoiseFloor);
}

TEST_F(RoiTrackingSession, PredictedWindowsHoldTheTrueCccs) {
  ASSERT_GT(counts_.movingChecked, 0) << "the short session has head motion";
  EXPECT_EQ(counts_.truthOutside, 0) << "of " << counts_.truthChecked;
}

/// The PC (and the cover on it) jumps 50 mm sideways between frames 48 and 49 (~70 px in the image).
TEST(RoiTrackingFallback, TargetJumpFallsBackToFullFrameAndStaysRegistered) {
  sim::Scenario sc;
  std::string error;
  ASSERT_TRUE(sim::loadScenario(ARREG_SHORT_SCENARIO, sc, error)) << error;
  sc.durationS = 1.2;
  const double jumpS = 0.5 * (double(sc.frameTimeNs(48)) + double(sc.frameTimeNs(49))) * 1e-9;
  sc.pc = sim::Trajectory({sim::Keyframe{0.0, {0, 0, 550}, {0, 0, 0}}, sim::Keyframe{jumpS - 1e-4, {0, 0, 550}, {0, 0, 0}},
                           sim::Keyframe{jumpS, {50, 0, 550}, {0, 0, 0}}, sim::Keyframe{2.0, {50, 0, 550}, {0, 0, 0}}});
  session::SessionOptions opt;
  opt.fullSearchPeriodFrames = 0;  // no scheduled full search to hide the fallback
  session::SessionResult r;
  ASSERT_TRUE(session::runSession(sc, opt, r, error)) << error;
  ASSERT_GT(r.frames.size(), 60u);
  for (int k = 40; k < 48; ++k) EXPECT_TRUE(r.frames[std::size_t(k)].tracked) << "frame " << k;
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
