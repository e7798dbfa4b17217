#pragma once
/// @file stage_observer.hpp
/// The front end reads no clock: it tells an optional observer where each of its stages ends, and whoever times
/// the frame (a benchmark, a profiling tool) reads its own clock there. Calls come in the run's order; labelling and
/// pairing repeat once per mask or window, and a window's lazily built white-CCC mask is a threshold stage.
/// Called on the frame path: an implementation must not allocate or block.
#include <cstddef>
#include <cstdint>

namespace arreg::frontend {

enum class FrontEndStage : uint8_t { kThreshold, kMorphology, kLabelling, kPairing, kRefinement };
inline constexpr std::size_t kFrontEndStageCount = 5;

class StageObserver {
 public:
  /// A run begins (the first stage's time starts here).
  virtual void runStarted() = 0;
  /// `stage` has just ended (its time runs from the previous call, or from the start of the run for the first).
  virtual void stageEnded(FrontEndStage stage) = 0;

 protected:
  ~StageObserver() = default;
};

/// Tells `observer`, when there is one, that a run started.
inline void notifyRunStarted(StageObserver* observer) {
  if (observer != nullptr) observer->runStarted();
}

/// Tells `observer`, when there is one, that `stage` ended.
inline void notifyStageEnded(StageObserver* observer, FrontEndStage stage) {
  if (observer != nullptr) observer->stageEnded(stage);
}

}  // namespace arreg::frontend
