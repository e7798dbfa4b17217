#pragma once
/// @file detect_pipeline_impl.hpp
/// The real DetectPipeline behind `arreg detect`: FrontEnd (threshold -> morphology -> labelling -> pairing ->
/// refinement), then app::runTargetPipeline (Recogniser + PoseEstimator), each TargetPose adapted to a TargetJson.
///
/// Lifecycle: construct once, statically (the FrontEnd workspace is ~4.5 MB); init() with the camera and target
/// models; then per frame run() and optionally debugMask() / warning(). run() never allocates and is not reentrant.
///
/// Overflow policy (a choice; see run()):
///  - run or component overflow in the front end: no CCCs exist for the frame, so run() fails with kOverflow and the
///    report says "error: pipeline-overflow";
///  - candidate or output overflow in the front end, or more targets than the output holds: the partial result is
///    still correct for what it contains (the first candidates were refined; the best targets were kept), so run()
///    reports it with status ok and warning() names what was cut, for the caller to print on stderr. Dropping a
///    frame whose targets were found would lose good poses; reporting it as an error would hide them from the
///    consumer of the JSON. The warning keeps the truncation visible (never silent).
#include <cstdint>

#include "app/target_pipeline.hpp"
#include "cli/detect_pipeline.hpp"
#include "core/static_vector.hpp"
#include "frontend/front_end.hpp"
#include "frontend/stage_observer.hpp"
#include "pose/pose_estimator.hpp"
#include "target/recogniser.hpp"

namespace arreg::cli {

class DetectPipelineImpl final : public DetectPipeline {
 public:
  /// `observer` (optional, not owned, outlives the object) is told where each front-end stage ends.
  explicit DetectPipelineImpl(frontend::StageObserver* observer = nullptr) : frontEnd_(observer) {}
  DetectPipelineImpl(const DetectPipelineImpl&) = delete;
  DetectPipelineImpl& operator=(const DetectPipelineImpl&) = delete;

  /// Copies the models. kInit: camera size not in 1..limits::kMaxFrame*, non-positive focal length, or a target
  /// model without patterns or with a ring that is not inner < outer.
  Status<PipelineError> init(const CameraIntrinsics& camera, const TargetModel& target) override;
  /// Front end, recognition and pose on `frame`. `cccs` gets every CCC found (limits::kMaxCccs <=
  /// kMaxReportedCccs, so it never overflows), `targets` the posed targets in the recogniser's order. Errors:
  /// kFrameTooLarge (above limits::kMaxFrameWidth x kMaxFrameHeight), kOverflow (run/component overflow:
  /// no CCCs), kFailed (empty frame, init() not done or refused, unusable model). Partial results: see the file comment. The
  /// frame is assumed to be the camera's size (the caller checks: a mismatch is a usage error, not a stage one).
  Status<PipelineError> run(ConstGreyView frame, IVector<vision::Ccc>& cccs, IVector<TargetJson>& targets) override;
  /// The last run's threshold / filtered mask; false before a run, after a rejected frame, or for a size mismatch.
  bool debugMask(DebugMask which, GreyView out) override;

  /// What the last successful run() cut short (static text), or nullptr when nothing was.
  const char* warning() const { return warning_; }
  const frontend::FrontEndStats& frontEndStats() const { return stats_; }
  const app::TargetPipelineReport& targetReport() const { return report_; }

 private:
  Status<PipelineError> runFrontEnd(ConstGreyView frame, IVector<vision::Ccc>& cccs);
  void adaptPoses(IVector<TargetJson>& targets);

  frontend::FrontEnd frontEnd_;
  target::Recogniser recogniser_;
  pose::PoseEstimator estimator_;
  CameraIntrinsics camera_{};
  TargetModel target_{};
  bool ready_ = false;
  bool haveMasks_ = false;
  int maskWidth_ = 0, maskHeight_ = 0;
  const char* warning_ = nullptr;
  frontend::FrontEndStats stats_{};
  app::TargetPipelineReport report_{};
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches_;
  StaticVector<pose::TargetPose, limits::kMaxTargetPoses> poses_;
};

}  // namespace arreg::cli
