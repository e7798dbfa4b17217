#include "app/target_pipeline.hpp"
#include "core/work_model.hpp"

namespace arreg::app {
namespace {

struct PoseSink {
  IVector<pose::TargetPose>& poses;
  IVector<target::TargetMatch>* posed;
  TargetPipelineReport& report;
  const IVector<pose::TargetPose>* priors;
  uint32_t attemptsLeft;  ///< pose estimations the frame budget allows (failed ones too)
  uint32_t used = 0;      ///< CCCs of the accepted poses
  bool full = false;
};

/// Pose of `m`, stored when it verifies and overlaps no accepted pose (with its match, when asked for).
bool acceptPose(const target::TargetMatch& m, const TargetModel& model, const CameraIntrinsics& camera,
                pose::PoseEstimator& estimator, PoseSink& out) {
  if ((m.cccMask & out.used) != 0) return false;
  // no pose is taken that could not be stored, nor beyond the frame budget's attempts: each costs up to
  // work::kPoseAttemptWork, whether it verifies or not
  if (out.poses.full() || out.attemptsLeft == 0) {
    out.full = true;
    ++out.report.notPosed;
    return false;
  }
  --out.attemptsLeft;
  const pose::TargetPose* prior = nullptr;
  if (out.priors != nullptr)
    for (const pose::TargetPose& q : *out.priors) prior = q.patternIndex == m.patternIndex ? &q : prior;
  pose::TargetPose p;
  if (!estimator.run(m, model, camera, prior, p)) return false;
  (void)out.poses.push_back(p);  // not full: checked above
  if (out.posed != nullptr) (void)out.posed->push_back(m);
  out.used |= m.cccMask;
  return true;
}

}  // namespace

Status<TargetPipelineError> recogniseTargets(const IVector<vision::Ccc>& cccs, const TargetModel& model,
                                             target::Recogniser& recogniser, IVector<target::TargetMatch>& matches,
                                             TargetPipelineReport& report) {
  report = TargetPipelineReport{};
  const Status<target::TargetError> rec = recogniser.run(cccs, model, matches);
  report.matches = uint32_t(matches.size());
  const target::RecogniserStats& rs = recogniser.stats();
  report.recognitionCapHit = rs.cccsDropped > 0 || rs.tripleCapHit || rs.quadCapHit || rs.candidateCapHit;
  if (!rec && rec.error() == target::TargetError::kNoTarget) return TargetPipelineError::kNoTarget;
  if (!rec && rec.error() == target::TargetError::kBadModel) return TargetPipelineError::kBadModel;
  if (!rec) return TargetPipelineError::kOutputFull;  // the matches we have are still good
  return Status<TargetPipelineError>::ok();
}

Status<TargetPipelineError> poseTargets(const IVector<target::TargetMatch>& matches,
                                        const IVector<target::TargetMatch>& alternates, const TargetModel& model,
                                        const CameraIntrinsics& camera, pose::PoseEstimator& estimator,
                                        IVector<pose::TargetPose>& poses, IVector<target::TargetMatch>* posed,
                                        TargetPipelineReport& report, const IVector<pose::TargetPose>* priors,
                                        uint32_t maxAttempts) {
  poses.clear();
  if (posed != nullptr) posed->clear();
  PoseSink out{poses, posed, report, priors, maxAttempts};
  uint32_t failedMask = 0;  // CCCs of matches whose pose did not verify
  for (const target::TargetMatch& m : matches)
    if (!acceptPose(m, model, camera, estimator, out)) {
      ++report.poseFailures;
      failedMask |= m.cccMask;
    }
  // A failed match may have beaten the true target to shared CCCs: try the runners-up that overlap it.
  for (const target::TargetMatch& alt : alternates)
    if ((alt.cccMask & failedMask) != 0 && acceptPose(alt, model, camera, estimator, out)) ++report.alternatesUsed;
  if (out.full) return TargetPipelineError::kOutputFull;
  if (poses.empty()) return TargetPipelineError::kNoPose;
  return Status<TargetPipelineError>::ok();
}

Status<TargetPipelineError> runTargetPipeline(const IVector<vision::Ccc>& cccs, const TargetModel& model,
                                              const CameraIntrinsics& camera, target::Recogniser& recogniser,
                                              pose::PoseEstimator& estimator, IVector<target::TargetMatch>& matches,
                                              IVector<pose::TargetPose>& poses, TargetPipelineReport& report,
                                              uint32_t maxAttempts) {
  poses.clear();
  const Status<TargetPipelineError> rec = recogniseTargets(cccs, model, recogniser, matches, report);
  if (!rec && rec.error() != TargetPipelineError::kOutputFull) return rec;
  const Status<TargetPipelineError> posed = poseTargets(matches, recogniser.alternates(), model, camera, estimator,
                                                        poses, nullptr, report, nullptr, maxAttempts);
  if (!rec) return rec;  // kOutputFull from the recogniser
  return posed;
}

}  // namespace arreg::app
