#include "cli/detect_pipeline_impl.hpp"

#include "core/limits.hpp"
#include "core/work_model.hpp"

namespace arreg::cli {

const char* pipelineErrorName(PipelineError e) {
  switch (e) {
    case PipelineError::kInit: return "pipeline-init";
    case PipelineError::kFrameTooLarge: return "pipeline-frame-too-large";
    case PipelineError::kOverflow: return "pipeline-overflow";
    case PipelineError::kFailed: return "pipeline-failed";
  }
  return "pipeline";
}

Status<PipelineError> DetectPipelineImpl::init(const CameraIntrinsics& camera, const TargetModel& target) {
  ready_ = false;
  haveMasks_ = false;
  const bool cameraOk = camera.width > 0 && camera.height > 0 && camera.width <= limits::kMaxFrameWidth &&
                        camera.height <= limits::kMaxFrameHeight && camera.fx.raw() > 0 && camera.fy.raw() > 0;
  const bool targetOk = !target.patterns.empty() && target.ccc.innerRadiusMm.raw() > 0 &&
                        target.ccc.innerRadiusMm < target.ccc.outerRadiusMm;
  if (!cameraOk || !targetOk) return PipelineError::kInit;
  camera_ = camera;
  // Copied element by element (StaticVector does not copy-assign); the capacities are the same, so nothing drops.
  target_.ccc = target.ccc;
  target_.patterns.clear();
  for (const PatternModel& p : target.patterns) (void)target_.patterns.push_back(p);
  target_.fiducialsMm.clear();
  for (const Point2& f : target.fiducialsMm) (void)target_.fiducialsMm.push_back(f);
  ready_ = true;
  return Status<PipelineError>::ok();
}

Status<PipelineError> DetectPipelineImpl::runFrontEnd(ConstGreyView frame, IVector<vision::Ccc>& cccs) {
  const auto fe = frontEnd_.run(frame, target_.ccc, cccs, stats_);
  haveMasks_ = fe.isOk() || fe.error() != frontend::FrontEndError::kBadInput;
  maskWidth_ = frame.width;
  maskHeight_ = frame.height;
  if (fe.isOk()) return Status<PipelineError>::ok();
  switch (fe.error()) {
    case frontend::FrontEndError::kBadInput: return PipelineError::kFrameTooLarge;
    // No CCCs at all this frame: nothing partial to report.
    case frontend::FrontEndError::kRunOverflow:
    case frontend::FrontEndError::kComponentOverflow: return PipelineError::kOverflow;
    // The CCCs found are right, only not all of them: report them (file comment).
    case frontend::FrontEndError::kCandidateOverflow:
      warning_ = "front end: more CCC candidates than it holds; only the first were refined";
      return Status<PipelineError>::ok();
    case frontend::FrontEndError::kOutputOverflow:
      warning_ = "front end: more CCCs than the output holds; only the first are reported";
      return Status<PipelineError>::ok();
  }
  return PipelineError::kFailed;
}

void DetectPipelineImpl::adaptPoses(IVector<TargetJson>& targets) {
  for (const pose::TargetPose& p : poses_) {
    TargetJson t;
    t.pattern = p.id;
    t.pointsPx = p.pointsPx;
    t.rotation = p.R;
    t.translationMm = p.tMm;
    t.reprojRmsPx = p.reprojRmsPx;
    t.ambiguity = p.ambiguity;
    if (!targets.push_back(t)) {
      // limits::kMaxTargetPoses <= kMaxReportedTargets, so only a smaller caller vector gets here.
      warning_ = "more targets than the report holds; the first are reported";
      return;
    }
  }
}

Status<PipelineError> DetectPipelineImpl::run(ConstGreyView frame, IVector<vision::Ccc>& cccs,
                                              IVector<TargetJson>& targets) {
  warning_ = nullptr;
  cccs.clear();
  targets.clear();
  if (!ready_) return PipelineError::kFailed;
  if (frame.empty() || frame.width > limits::kMaxFrameWidth || frame.height > limits::kMaxFrameHeight) {
    haveMasks_ = false;
    return frame.empty() ? PipelineError::kFailed : PipelineError::kFrameTooLarge;
  }
  if (const auto s = runFrontEnd(frame, cccs); !s) return s;
  const auto tp = app::runTargetPipeline(cccs, target_, camera_, recogniser_, estimator_, matches_, poses_, report_,
                                         work::poseAttemptsWithin(stats_.labellingWork + stats_.refinementWork));
  if (!tp) {
    switch (tp.error()) {
      case app::TargetPipelineError::kNoTarget:  // nothing in view, or only impostors that failed the pose check
      case app::TargetPipelineError::kNoPose: return Status<PipelineError>::ok();
      case app::TargetPipelineError::kBadModel: return PipelineError::kFailed;
      case app::TargetPipelineError::kOutputFull:
        warning_ = "more targets recognised than the pose output holds; the best are reported";
        break;
    }
  }
  adaptPoses(targets);
  return Status<PipelineError>::ok();
}

bool DetectPipelineImpl::debugMask(DebugMask which, GreyView out) {
  if (!haveMasks_ || out.width != maskWidth_ || out.height != maskHeight_) return false;
  frontEnd_.unpackMask(
      which == DebugMask::kThreshold ? frontend::MaskStage::kThresholded : frontend::MaskStage::kFiltered, out);
  return true;
}

}  // namespace arreg::cli
