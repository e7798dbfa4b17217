#pragma once
/// @file target_pipeline.hpp
/// The app layer's sequencing of target recognition and pose for one frame (the stages do not call each other).
/// Allowed in the frame loop: no allocation, all buffers caller-owned.
#include <cstdint>

#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "core/work_model.hpp"
#include "pose/pose_estimator.hpp"
#include "target/recogniser.hpp"
#include "vision/ccc.hpp"

namespace arreg::app {

enum class TargetPipelineError : uint8_t {
  kNoTarget,    ///< recognition found no target (not an alarm: nothing in view)
  kBadModel,    ///< the target model is unusable
  kOutputFull,  ///< more targets than `poses` holds (the best were kept)
  kNoPose       ///< targets were recognised but every pose failed (see `poseFailures`)
};

/// What one run did besides its output.
struct TargetPipelineReport {
  uint32_t matches = 0;            ///< targets recognised
  uint32_t poseFailures = 0;       ///< of those, poses rejected (degenerate, behind, reprojection)
  uint32_t alternatesUsed = 0;     ///< recogniser runners-up whose pose verified in place of a failed match
  bool recognitionCapHit = false;  ///< the recogniser's CCC or triple cap was hit this frame
  uint32_t notPosed = 0;           ///< matches not posed because the pose output was full (kOutputFull)
};

/// The first half: recognition into `matches` (cleared); `report` is reset. kOutputFull: the recogniser's output
/// filled up (the best matches are kept; the second half may still run).
Status<TargetPipelineError> recogniseTargets(const IVector<vision::Ccc>& cccs, const TargetModel& model,
                                             target::Recogniser& recogniser, IVector<target::TargetMatch>& matches,
                                             TargetPipelineReport& report);

/// The second half: the pose of each match in order, then of the runners-up (`alternates`, the recogniser's) that
/// share CCCs with a match whose pose failed; a pose that shares a CCC with an accepted one is not taken. `poses`
/// (cleared) gets the accepted poses and `posed` (optional, cleared) their matches, in the same order. Adds to
/// `report`'s pose counters. `priors` (optional; tracking mode: the previous frame's poses, not aliasing `poses`):
/// a match whose pattern has one is warm-started from it (PoseParams::warmStart). At most `maxAttempts` poses are
/// estimated, failed ones included (the frame budget's work::poseAttemptsWithin); the matches beyond are not
/// posed, counted in `report.notPosed`, and the result is kOutputFull.
Status<TargetPipelineError> poseTargets(const IVector<target::TargetMatch>& matches,
                                        const IVector<target::TargetMatch>& alternates, const TargetModel& model,
                                        const CameraIntrinsics& camera, pose::PoseEstimator& estimator,
                                        IVector<pose::TargetPose>& poses, IVector<target::TargetMatch>* posed,
                                        TargetPipelineReport& report, const IVector<pose::TargetPose>* priors = nullptr,
                                        uint32_t maxAttempts = uint32_t(limits::kMaxTargetPoses));

/// Both halves: recognises the targets among `cccs`, then estimates each one's pose; `matches` is scratch (cleared), `poses`
/// the output (cleared), in the recogniser's order, then any alternates used. A match whose pose fails
/// (reprojection: an impostor) is left out and counted in `report`; the recogniser's runners-up that share CCCs
/// with it are then tried, best score first, so the true target is not lost to an impostor. No two poses share
/// a CCC. `maxAttempts`: as poseTargets'.
Status<TargetPipelineError> runTargetPipeline(const IVector<vision::Ccc>& cccs, const TargetModel& model,
                                              const CameraIntrinsics& camera, target::Recogniser& recogniser,
                                              pose::PoseEstimator& estimator, IVector<target::TargetMatch>& matches,
                                              IVector<pose::TargetPose>& poses, TargetPipelineReport& report,
                                              uint32_t maxAttempts = uint32_t(limits::kMaxTargetPoses));

}  // namespace arreg::app
