#include "app/target_pipeline.hpp"

namespace arreg::app {
namespace {

/// Pose of `m`, stored in `poses` when it verifies and overlaps no accepted pose; `used` collects CCC masks.
bool acceptPose(const target::TargetMatch& m, const TargetModel& model, const CameraIntrinsics& camera,
                pose::PoseEstimator& estimator, IVector<pose::TargetPose>& poses, uint32_t& used, bool& full) {
  if ((m.cccMask & used) != 0) return false;
  if (poses.full()) {  // no pose is taken that could not be stored: the stage's cost is bounded by the capacity
    full = true;
    return false;
  }
  pose::TargetPose p;
  if (!estimator.run(m, model, camera, p)) return false;
  if (!poses.push_back(p)) {
    full = true;
    return false;
  }
  used |= m.cccMask;
  return true;
}

}  // namespace

Status<TargetPipelineError> runTargetPipeline(const IVector<vision::Ccc>& cccs, const TargetModel& model,
                                              const CameraIntrinsics& camera, target::Recogniser& recogniser,
                                              pose::PoseEstimator& estimator, IVector<target::TargetMatch>& matches,
                                              IVector<pose::TargetPose>& poses, TargetPipelineReport& report) {
  report = TargetPipelineReport{};
  poses.clear();
  const Status<target::TargetError> rec = recogniser.run(cccs, model, matches);
  report.matches = uint32_t(matches.size());
  const target::RecogniserStats& rs = recogniser.stats();
  report.recognitionCapHit = rs.cccsDropped > 0 || rs.tripleCapHit || rs.quadCapHit || rs.candidateCapHit;
  if (!rec && rec.error() == target::TargetError::kNoTarget) return TargetPipelineError::kNoTarget;
  if (!rec && rec.error() == target::TargetError::kBadModel) return TargetPipelineError::kBadModel;
  bool full = !rec;  // kOutputFull: the matches we have are still good
  uint32_t used = 0;
  uint32_t failedMask = 0;  // CCCs of matches whose pose did not verify
  for (const target::TargetMatch& m : matches)
    if (!acceptPose(m, model, camera, estimator, poses, used, full)) {
      ++report.poseFailures;
      failedMask |= m.cccMask;
    }
  // A failed match may have beaten the true target to shared CCCs: try the runners-up that overlap it.
  for (const target::TargetMatch& alt : recogniser.alternates())
    if ((alt.cccMask & failedMask) != 0 && acceptPose(alt, model, camera, estimator, poses, used, full))
      ++report.alternatesUsed;
  if (full) return TargetPipelineError::kOutputFull;
  if (poses.empty()) return TargetPipelineError::kNoPose;
  return Status<TargetPipelineError>::ok();
}

}  // namespace arreg::app
