// A whole (short) session in process: the frame loop must not allocate in any step (global operator new counted on
// the loop's thread while FrameLoop::step() runs), and the session must meet the acceptance figures: A identified
// while the cover is in view, then B; >= 99% registered when a target is fully in view; still-frame registration
// error p95 <= 1 display px in both eyes; the status LED follows the documented rule.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "session/registration.hpp"
#include "session/session_runner.hpp"
#include "sim/scenario.hpp"

namespace {
thread_local bool tCounting = false;
std::atomic<long> gAllocations{0};

void* countedAlloc(std::size_t n) {
  if (tCounting) gAllocations.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return countedAlloc(n); }
void* operator new[](std::size_t n) { return countedAlloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace arreg::session {
namespace {

class ShortSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::Scenario scenario;
    std::string error;
    ASSERT_TRUE(sim::loadScenario(ARREG_SHORT_SCENARIO, scenario, error)) << error;
    scenario_ = new sim::Scenario(scenario);
    SessionOptions opt;  // no outDir: nothing written
    opt.beforeStep = [] {
      tCounting = true;
      ++steps_;
    };
    opt.afterStep = [] { tCounting = false; };
    result_ = new SessionResult;
    ASSERT_TRUE(runSession(scenario, opt, *result_, error)) << error;
    sessionAllocations_ = gAllocations.load();
  }
  static void TearDownTestSuite() {
    delete result_;
    delete scenario_;
  }
  static inline sim::Scenario* scenario_ = nullptr;
  static inline SessionResult* result_ = nullptr;
  static inline int steps_ = 0;
  static inline long sessionAllocations_ = -1;
};

TEST_F(ShortSession, CounterSeesAllocations) {
  const long before = gAllocations.load();
  tCounting = true;
  int* p = new int(3);
  tCounting = false;
  delete p;
  EXPECT_EQ(gAllocations.load(), before + 1) << "the counting operator new must be the one linked";
}

TEST_F(ShortSession, FrameLoopStepsNeverAllocate) {
  ASSERT_EQ(result_->frames.size(), std::size_t(scenario_->frameCount()));
  EXPECT_EQ(steps_, scenario_->frameCount() + 1) << "one step per frame plus the end-of-stream step";
  EXPECT_EQ(sessionAllocations_, 0) << "allocations inside FrameLoop::step() over the whole session";
}

TEST_F(ShortSession, CoverThenInteriorIdentified) {
  const SessionStats& s = result_->stats;
  std::printf("A drawn on %d frames (%d..%d), B on %d (%d..%d)\n", s.framesA, s.firstA, s.lastA, s.framesB, s.firstB,
              s.lastB);
  ASSERT_GE(s.firstA, 0);
  ASSERT_GE(s.firstB, 0);
  EXPECT_LT(s.lastA, s.firstB + 30) << "A stops when the cover comes off (a few overlapping frames while it slides)";
  EXPECT_LT(s.firstA, s.firstB);
  EXPECT_EQ(s.lastB, int(result_->frames.size()) - 1) << "B until the end";
  // While the cover alone is fully in view, what is drawn is A; once only the interior is, B.
  for (const FrameOutcome& f : result_->frames) {
    if (f.inView.size() == 1 && f.status == app::TrackStatus::kRegistered) {
      EXPECT_EQ(f.pattern, f.inView[0]) << "frame " << f.frame;
    }
  }
}

TEST_F(ShortSession, RegisteredWhenFullyInView) {
  const SessionStats& s = result_->stats;
  std::printf("registered on %d of %d fully-in-view frames (%.2f %%)\n", s.registeredWhenInView, s.fullyInViewFrames,
              s.registeredPct);
  ASSERT_GT(s.fullyInViewFrames, 200);
  EXPECT_GE(s.registeredPct, 99.0);
}

TEST_F(ShortSession, InertialPredictionHoldsRegistrationWhileTheHeadTurns) {
  const SessionStats& s = result_->stats;
  const Distribution& none = s.motionPrediction[std::size_t(Prediction::kNone)];
  const Distribution& vision = s.motionPrediction[std::size_t(Prediction::kVision)];
  const Distribution& inertial = s.motionPrediction[std::size_t(Prediction::kInertial)];
  std::printf("motion p95: none %.2f, vision-only %.2f, inertial %.2f px (n %d); still p95 inertial %.3f px\n",
              none.p95, vision.p95, inertial.p95, none.n, s.stillPrediction[2].p95);
  ASSERT_GT(none.n, 100);
  EXPECT_GT(none.p95, 10.0) << "the cut turns the head fast enough for the latency to show";
  EXPECT_LE(inertial.p95, none.p95 / 10);
  EXPECT_LE(inertial.p95, vision.p95 / 2);
  EXPECT_LE(s.stillPrediction[std::size_t(Prediction::kInertial)].p95, 0.15) << "a still head gets no turn";
  int predicted = 0, drawn = 0;
  for (const FrameOutcome& f : result_->frames) {
    if (f.tS < 0.05) continue;  // the first frames come before the gyro's second sample
    drawn += f.pattern.empty() ? 0 : 1;
    predicted += f.inertialDrawn ? 1 : 0;
  }
  EXPECT_EQ(predicted, drawn) << "the gyro covered every drawn frame";
}

TEST_F(ShortSession, StillFrameRegistrationWithinOneDisplayPixel) {
  const SessionStats& s = result_->stats;
  for (int e = 0; e < 2; ++e) {
    const Distribution& d = s.stillError[std::size_t(e)];
    std::printf("%s eye still: n %d mean %.3f p95 %.3f max %.3f px; motion: n %d mean %.2f p95 %.2f px\n",
                e == 0 ? "left" : "right", d.n, d.mean, d.p95, d.max, s.motionError[std::size_t(e)].n,
                s.motionError[std::size_t(e)].mean, s.motionError[std::size_t(e)].p95);
    ASSERT_GE(d.n, 60) << "the cut has two still stretches";
    EXPECT_LE(d.p95, 1.0);
    EXPECT_GT(s.motionError[std::size_t(e)].n, 0) << "motion frames are scored too";
  }
}

TEST_F(ShortSession, StatusLedFollowsTheDocumentedRule) {
  int searching = 0, lost = 0;
  for (const FrameOutcome& f : result_->frames) {
    switch (f.status) {
      case app::TrackStatus::kRegistered:
      case app::TrackStatus::kDeadReckoning: EXPECT_TRUE(f.ledHigh) << f.frame; break;
      case app::TrackStatus::kLost:
        EXPECT_FALSE(f.ledHigh) << f.frame;
        ++lost;
        break;
      case app::TrackStatus::kSearching: {
        // Blink at 2 Hz on the frame clock: high in even 250 ms slots.
        const bool high = (uint64_t(std::llround(f.tS * 1e9)) / 250000000ull) % 2 == 0;
        EXPECT_EQ(f.ledHigh, high) << f.frame;
        ++searching;
        break;
      }
    }
  }
  EXPECT_GT(lost, 0) << "the cut turns away from the target, so the status must pass through lost";
  EXPECT_GT(result_->stats.ledChanges, 1u);
  EXPECT_EQ(result_->stats.triggerChanges, 2u * (result_->frames.size() + 1)) << "a trigger pulse per capture";
  EXPECT_GT(result_->stats.imuBytes, 0u);
}

/// The head-motion scenario: fast yaw turns, nods, a shake, the cover out of view for a second.
class FastTurns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::Scenario scenario;
    std::string error;
    ASSERT_TRUE(sim::loadScenario(ARREG_FAST_TURNS_SCENARIO, scenario, error)) << error;
    result_ = new SessionResult;
    ASSERT_TRUE(runSession(scenario, SessionOptions{}, *result_, error)) << error;
  }
  static void TearDownTestSuite() { delete result_; }
  static inline SessionResult* result_ = nullptr;
};

TEST_F(FastTurns, InertialPredictionKeepsTheOverlayOnDuringFastTurns) {
  const SessionStats& s = result_->stats;
  const Distribution& none = s.motionPrediction[std::size_t(Prediction::kNone)];
  const Distribution& vision = s.motionPrediction[std::size_t(Prediction::kVision)];
  const Distribution& inertial = s.motionPrediction[std::size_t(Prediction::kInertial)];
  std::printf(
      "motion p95: none %.2f, vision-only %.2f, inertial %.2f px; inertial up to 110 deg/s %.2f px (n %d), "
      "faster %.2f px (n %d)\n",
      none.p95, vision.p95, inertial.p95, s.inertialBySpeed[0].p95, s.inertialBySpeed[0].n, s.inertialBySpeed[1].p95,
      s.inertialBySpeed[1].n);
  ASSERT_GT(s.inertialBySpeed[0].n, 50);
  ASSERT_GT(s.inertialBySpeed[1].n, 15) << "the scenario turns faster than 110 deg/s";
  EXPECT_LE(s.inertialBySpeed[1].p95, 5.0) << "turns up to 200 deg/s";
  EXPECT_LE(s.inertialBySpeed[0].p95, 2.0) << "turns up to 100 deg/s";
  EXPECT_LE(inertial.p95, none.p95 / 10);
  EXPECT_LE(inertial.p95, vision.p95 / 3);
  EXPECT_LE(s.stillPrediction[std::size_t(Prediction::kInertial)].p95, 0.15);
}

TEST_F(FastTurns, DeadReckoningHoldsTheOverlayAndTheWindowsBringTheTargetBack) {
  const SessionStats& s = result_->stats;
  std::printf(
      "dead reckoning: %d frames, first second p95 %.2f px max %.2f (n %d); returns %d, within %d frames, %d by the "
      "gyro's windows, %d fallbacks\n",
      s.deadReckoningFrames, s.deadReckoningFirstSecond.p95, s.deadReckoningFirstSecond.max,
      s.deadReckoningFirstSecond.n, s.returns, s.reacquireMaxFrames, s.reacquiredByWindows, s.reacquireFallbacks);
  ASSERT_GT(s.deadReckoningFirstSecond.n, 20) << "overlays drawn by the gyro alone while the cover is out of view";
  EXPECT_LE(s.deadReckoningFirstSecond.p95, 10.0);
  ASSERT_GE(s.returns, 5) << "the cover leaves the view and comes back";
  EXPECT_LE(s.reacquireMaxFrames, 2);
  EXPECT_EQ(s.reacquiredByWindows, s.returns) << "every return found in the gyro-placed windows";
  EXPECT_EQ(s.reacquireFallbacks, 0);
  int drawnWhileOut = 0;
  for (const FrameOutcome& f : result_->frames) {
    if (!f.deadReckoned) continue;
    EXPECT_EQ(f.status, app::TrackStatus::kDeadReckoning) << f.frame;
    EXPECT_LE(f.deadReckoningBoundPx, 20.0) << f.frame << ": drawn past the bound";
    drawnWhileOut += f.inView.empty() ? 1 : 0;
  }
  EXPECT_GT(drawnWhileOut, 20);
}

}  // namespace
}  // namespace arreg::session
