#pragma once
/// @file work_model.hpp
/// The frame budget's instruction model: how much work the vision stages of one frame may do, and upper bounds of
/// the labelling's and the refinement's work from counts the stages know before they run (docs/timing_budget.md).
/// The front end and the pose stage charge their work against it, so the host and the board make the same choices
/// from the same frame. constexpr only; no state.
#include <cstddef>
#include <cstdint>

#include "core/limits.hpp"

namespace arreg::work {

// The budget is in x86-64 instructions of one 640x480 frame (tests/timing/budgets.json, which the timing tests
// check against these numbers): capture to pose may take a quarter of a 60 Hz frame of a 1.2 GHz Cortex-A53 at 1.5
// cycles an instruction, 3 333 333. The stages whose work the capacities bound on their own keep fixed shares;
// the labelling and the refinement share what is left with the pose of all but the first targets, so the frame
// does not pay every stage's worst case at once: the refinement gets what the labelling's bound leaves of the
// pool, and the targets after kPoseReserveTargets are posed only while the frame's work bound has room.
inline constexpr uint32_t kVisionFrameWork = 3333333;
/// Capture hand-off, threshold, morphology, pairing and target recognition (budgets.json).
inline constexpr uint32_t kFixedStagesWork = 10000 + 270000 + 20000 + 200000 + 200000;
/// A pose attempt (one match: undistortion, Hung-Yeh-Harwood, two refinements), failed or not: 91-154 k measured
/// on the pose scene's targets, 172.6 k on an impostor whose refinements run to kMaxPoseIterations.
inline constexpr uint32_t kPoseAttemptWork = 180000;
/// Pose attempts the frame always has (the paper's scenario shows two patterns at once).
inline constexpr uint32_t kPoseReserveTargets = 2;
/// Labelling and refinement together: the frame budget less the fixed stages and the reserved pose attempts.
inline constexpr uint32_t kLabellingRefinementPool =
    kVisionFrameWork - kFixedStagesWork - kPoseReserveTargets * kPoseAttemptWork;
/// Upper bound of the labelling stage's instructions (the mid-level mask and the bias windows: their masks,
/// labelling, pairing and merge) for `runs` runs in `masks` masks of `rows` rows together, `windowPixels` of them
/// in bias windows. Fitted as an upper bound by callgrind on the 420 golden frames and every worst-case frame
/// (tests/timing: TimingBudget checks it on each frame it counts): per run 44, per row 160, per mask 4.7 k, per
/// window pixel 2.1, and 76 k a frame.
constexpr uint32_t labellingWorkBound(uint32_t runs, uint32_t rows, uint32_t masks, uint32_t windowPixels) {
  const uint64_t w = 76000 + 44 * uint64_t(runs) + 160 * uint64_t(rows) + 4700 * uint64_t(masks) +
                     (21 * uint64_t(windowPixels) + 9) / 10;
  return w < UINT32_MAX ? uint32_t(w) : UINT32_MAX;
}
/// Upper bound of the refinement stage's instructions for work of `pixels` pixel equivalents
/// (vision/refinement_budget.hpp) over `candidates` candidates (none: nothing to do): 3.6 a pixel equivalent, 6 k a
/// candidate and 4 k, fitted as labellingWorkBound.
constexpr uint32_t refinementWorkBound(uint32_t pixels, uint32_t candidates) {
  if (candidates == 0) return 0;
  const uint64_t w = 4000 + (36 * uint64_t(pixels) + 9) / 10 + 6000 * uint64_t(candidates);
  return w < UINT32_MAX ? uint32_t(w) : UINT32_MAX;
}

/// Pose attempts a frame may make after its labelling and refinement bounds spent `frontEndWork` of the pool:
/// kPoseReserveTargets, plus one for each kPoseAttemptWork the pool has left, at most kMaxTargetPoses.
constexpr uint32_t poseAttemptsWithin(uint32_t frontEndWork) {
  const uint32_t left = frontEndWork < kLabellingRefinementPool ? kLabellingRefinementPool - frontEndWork : 0;
  const uint32_t n = kPoseReserveTargets + left / kPoseAttemptWork;
  return n < uint32_t(limits::kMaxTargetPoses) ? n : uint32_t(limits::kMaxTargetPoses);
}

}  // namespace arreg::work
