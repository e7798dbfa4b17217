// The deepest stack of the frame path, measured: FrameLoop::init and FrameLoop::step on a target frame (every
// stage runs: front end, recognition, pose, track, both eyes' overlays) and on the worst-case frames that fill the
// run, component and candidate capacities, on a thread whose stack is painted first; the high-water mark is the
// lowest byte no longer holding the paint. It includes glibc's thread descriptor and static TLS, which
// pthread_attr_setstack puts at the top of the given stack (a few KiB): an upper bound on the firmware's own
// use. Runs on the host and on the board build (under qemu-aarch64: aarch64 frames and spills).
// Budget: memory.stack_bytes of tests/timing/budgets.json (docs/timing_budget.md), times ARREG_TIMING_BUDGET_SCALE.
#include <gtest/gtest.h>
#include <pthread.h>

#include <cstdlib>
#include <memory>

#include "hal/clock.hpp"
#include "replay_platform.hpp"
#include "worst_frames.hpp"

namespace arreg::timing {
namespace {

constexpr std::size_t kStackBytes = 1 << 20;  // far above the budget, so the mark never reaches the end
constexpr uint8_t kPaint = 0xA5;
alignas(64) uint8_t gStack[kStackBytes];

class CountClock : public hal::Clock {
 public:
  uint64_t nowNs() override { return ns_ += 1000; }

 private:
  uint64_t ns_ = 0;
};

struct Work {
  std::vector<test::TestImage> frames;
  std::unique_ptr<ReplayLoop> loop;
  CountClock clock;
  std::size_t targetsShown = 0;
};

void* frameLoopThread(void* arg) {
  Work& w = *static_cast<Work*>(arg);
  w.loop = std::make_unique<ReplayLoop>(w.clock);  // the constructor runs FrameLoop::init on this stack
  for (const test::TestImage& f : w.frames) {
    (void)w.loop->step(f);
    w.targetsShown += w.loop->loop.last().targetCount;
  }
  return nullptr;
}

std::size_t highWaterMark() {
  std::size_t untouched = 0;  // the stack grows down: count the painted bytes from the low end
  while (untouched < kStackBytes && gStack[untouched] == kPaint) ++untouched;
  return kStackBytes - untouched;
}

TEST(StackDepth, FrameLoopStaysWithinItsBudget) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's redzones grow every frame (45 KB here): the budget is for the real build";
#endif
  Work w;
  w.frames.push_back(targetFrame());
  w.frames.push_back(targetFrame());  // the second step runs the track filter on a previous pose
  w.frames.push_back(ringsFrame());
  w.frames.push_back(dotsFrame(4, 4));
  w.frames.push_back(stripesFrame(3, 1));
  std::fill(std::begin(gStack), std::end(gStack), kPaint);
  pthread_attr_t attr;
  ASSERT_EQ(pthread_attr_init(&attr), 0);
  ASSERT_EQ(pthread_attr_setstack(&attr, gStack, kStackBytes), 0);
  pthread_t thread;
  ASSERT_EQ(pthread_create(&thread, &attr, frameLoopThread, &w), 0);
  ASSERT_EQ(pthread_join(thread, nullptr), 0);
  pthread_attr_destroy(&attr);
  EXPECT_GE(w.targetsShown, 2u) << "the target frames must run pose, track and overlay";

  const char* scale = std::getenv("ARREG_TIMING_BUDGET_SCALE");
  const double budget = double(ARREG_STACK_BUDGET_BYTES) * (scale != nullptr ? std::atof(scale) : 1.0);
  const std::size_t used = highWaterMark();
  std::printf("deepest stack of FrameLoop init + step: %zu bytes (budget %.0f)\n", used, budget);
  RecordProperty("stack_bytes", int(used));
  EXPECT_LE(double(used), budget) << "stack high-water mark over memory.stack_bytes of budgets.json";
}

}  // namespace
}  // namespace arreg::timing
