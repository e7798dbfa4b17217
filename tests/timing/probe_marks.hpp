#pragma once
/// Section marks for the timing probe. Under valgrind's callgrind (run with --instr-atstart=no) a section zeroes
/// the counters on entry and dumps them on exit with its name ("<frame>:<stage>"), so each callgrind.out.N file
/// holds exactly one section's instruction count (Ir); budget_test.cpp parses them. Run natively, a section is
/// timed instead (steady_clock), `repeats` times, and its median is kept for the benchmark table.
#include <valgrind/callgrind.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "hal/clock.hpp"

namespace arreg::timing {

class Marks {
 public:
  explicit Marks(int repeats) : repeats_(repeats) {}
  bool underValgrind() const { return RUNNING_ON_VALGRIND != 0; }

  /// Instrumentation on for everything after this (the scene set-up before it runs uninstrumented, fast).
  void startCounting() const { CALLGRIND_START_INSTRUMENTATION; }

  /// Runs `body` as the section `name`: one counted run under valgrind, else `repeats` timed runs. The body must
  /// be repeatable (the same input gives the same output).
  template <typename F>
  void section(const std::string& name, F&& body) {
    if (underValgrind()) {
      CALLGRIND_ZERO_STATS;
      body();
      CALLGRIND_DUMP_STATS_AT(name.c_str());
      return;
    }
    std::vector<double> us;
    for (int i = 0; i < repeats_; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      body();
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
    addTime(name, median(us));
  }

  /// Records a time measured elsewhere (the frame loop's own stage clock), summed per name within one repeat.
  void addTime(const std::string& name, double us) { times_[name].push_back(us); }

  /// Prints "time <name> <median us>" lines (native runs only).
  void printTimes() const {
    for (const auto& [name, v] : times_) std::printf("time %s %.2f\n", name.c_str(), median(v));
  }

  static double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }

 private:
  int repeats_;
  std::map<std::string, std::vector<double>> times_;
};

/// The frame loop's profiling clock: it reads the time at the start of a step and after each stage (FrameLoop::
/// mark), so under callgrind every read after the first dumps the stage that just ended, named from the Stage
/// order; natively it is CLOCK_MONOTONIC through steady_clock.
class CountingClock : public hal::Clock {
 public:
  /// `stageNames[i]` names the i-th interval of a step (after the step's first read).
  CountingClock(Marks& marks, std::vector<std::string> stageNames) : marks_(marks), names_(std::move(stageNames)) {}
  /// The next step's dumps are named "<frame>:<stage>".
  void beginStep(const std::string& frame) {
    full_.clear();
    for (const std::string& n : names_) full_.push_back(frame + ":" + n);
    reads_ = 0;
  }
  /// Reads since beginStep: one at the start of a step and one after each stage.
  std::size_t reads() const { return reads_; }
  uint64_t nowNs() override {
    const bool counting = marks_.underValgrind();
    if (counting && reads_ > 0 && reads_ <= full_.size()) CALLGRIND_DUMP_STATS_AT(full_[reads_ - 1].c_str());
    if (counting) CALLGRIND_ZERO_STATS;
    const uint64_t now = uint64_t(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
            .count());
    if (!counting && reads_ > 0 && reads_ <= full_.size()) {
      marks_.addTime(full_[reads_ - 1], double(now - last_) / 1e3);
    }
    last_ = now;
    ++reads_;
    return now;
  }

 private:
  Marks& marks_;
  std::vector<std::string> names_;
  std::vector<std::string> full_;
  std::size_t reads_ = 0;
  uint64_t last_ = 0;
};

}  // namespace arreg::timing
