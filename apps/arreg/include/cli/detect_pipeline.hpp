#pragma once
/// @file detect_pipeline.hpp
/// What `arreg detect` needs from the vision pipeline (front end, target recognition, pose), as one interface so the
/// program does not depend on how the stages are built. The integrator implements it over the real stages
/// (FrontEnd::run, recognition, pose, with TargetPose adapted to TargetJson): DetectPipelineImpl
/// (detect_pipeline_impl.hpp), instantiated in arreg_main.cpp, the program's one wiring file.
///
/// Lifecycle: init() once (may allocate); then per frame run(), and after a run, optionally debugMask().
/// run() and debugMask() are frame-loop calls: no allocation, caller-owned buffers only.
#include <cstdint>

#include "cli/detection_json.hpp"
#include "core/geometry.hpp"
#include "core/image_view.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "vision/ccc.hpp"

namespace arreg::cli {

enum class PipelineError : uint8_t {
  kInit,           ///< init() refused the camera or target model
  kFrameTooLarge,  ///< the frame exceeds what the pipeline's buffers hold
  kOverflow,       ///< more CCCs or targets than the output vectors hold (reported, not truncated silently)
  kFailed,         ///< any other stage failure
};

/// A short stable name for the report's status: "error: pipeline-<name>".
const char* pipelineErrorName(PipelineError e);

/// The binary images of the paper's Figure 2: (b) the thresholded frame, (c) after morphological filtering.
enum class DebugMask : uint8_t { kThreshold, kFiltered };

class DetectPipeline {
 public:
  /// Takes the models the stages need. Not a frame-loop call.
  [[nodiscard]] virtual Status<PipelineError> init(const CameraIntrinsics& camera, const TargetModel& target) = 0;
  /// Processes one frame: appends the CCCs found to `cccs` and the identified targets to `targets` (both cleared
  /// by the caller). `frame` stays valid until the next run(). Errors: kFrameTooLarge, kOverflow, kFailed.
  [[nodiscard]] virtual Status<PipelineError> run(ConstGreyView frame, IVector<vision::Ccc>& cccs,
                                                  IVector<TargetJson>& targets) = 0;
  /// Writes the last run's mask `which` into `out` (frame-sized, caller-owned): 0 black, 255 white.
  /// False when the pipeline does not keep that mask or no frame was run.
  [[nodiscard]] virtual bool debugMask(DebugMask which, GreyView out) = 0;

 protected:
  ~DetectPipeline() = default;  // not deleted through the interface: every pipeline is statically allocated
};

}  // namespace arreg::cli
