#pragma once
// A frontend::StageObserver that times the front end's stages with a hal::Clock (benchmarks and tests): the time
// of each stage summed over a run, the run's total and how often each stage ended. Reset by each run.
#include <array>
#include <cstdint>

#include "frontend/stage_observer.hpp"
#include "hal/clock.hpp"

namespace arreg::test {

class StageTimes final : public frontend::StageObserver {
 public:
  explicit StageTimes(hal::Clock& clock) : clock_(clock) {}
  void runStarted() override {
    ns_ = {};
    ends_ = {};
    start_ = last_ = clock_.nowNs();
  }
  void stageEnded(frontend::FrontEndStage stage) override {
    const uint64_t now = clock_.nowNs();
    ns_[std::size_t(stage)] += now - last_;
    ++ends_[std::size_t(stage)];
    last_ = now;
  }
  uint64_t ns(frontend::FrontEndStage stage) const { return ns_[std::size_t(stage)]; }
  uint32_t ends(frontend::FrontEndStage stage) const { return ends_[std::size_t(stage)]; }
  uint64_t totalNs() const { return last_ - start_; }

 private:
  hal::Clock& clock_;
  std::array<uint64_t, frontend::kFrontEndStageCount> ns_{};
  std::array<uint32_t, frontend::kFrontEndStageCount> ends_{};
  uint64_t start_ = 0, last_ = 0;
};

}  // namespace arreg::test
