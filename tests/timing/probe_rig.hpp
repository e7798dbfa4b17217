#pragma once
/// The timing probe's two harnesses over the firmware:
/// - StageRig sequences the stage APIs itself (vision::run(...) per stage, as frontend::FrontEnd does: threshold,
///   morphology, then labelling and pairing+merge on the mid-level mask, the bias windows
///   (vision/bias_windows.hpp) and the labelling, pairing and merge of each window of a kind-biased mask,
///   refinement; then target::Recogniser and pose::PoseEstimator), one named section per stage;
/// - LoopRig runs the real app::FrameLoop::step() on a replay platform (the camera hands out a prepared frame the
///   way a V4L2 mmap buffer is handed out, the display holds two static eye buffers), counted per frame-loop stage
///   through its profiling clock (CountingClock).
/// Host test code; the objects hold several MB: heap-allocate them.
#include <memory>
#include <string>

#include "ccc_painter.hpp"
#include "core/work_model.hpp"
#include "probe_marks.hpp"
#include "replay_platform.hpp"
#include "synth_target.hpp"

namespace arreg::timing {

/// One "fact <frame> <key> <value>" line: what the stages saw (sizes, overflow counters, caps hit).
inline void fact(const std::string& frame, const char* key, long long value) {
  std::printf("fact %s %s %lld\n", frame.c_str(), key, value);
}

struct StageRig {
  vision::Params params = vision::Params::forGeometry(CccGeometry{});
  vision::ThresholdOutput threshold;
  vision::MorphologyOutput morphology;
  vision::LabellingOutput labelling;
  vision::PairingOutput pairing;
  vision::CandidateMergeOutput merge;
  vision::BiasWindowOutput biasWindows;
  vision::PackedMask windowMask, alignedMask;
  uint32_t shapeTestsLeft = 0;  ///< the frame's pairing budget, as frontend::FrontEnd keeps it
  uint32_t momentWorkLeft = 0;  ///< and its moment-walk budget
  vision::FrameRunBudget runs;  ///< the frame's run budget, as frontend::FrontEnd keeps it
  uint32_t frontEndWork = 0;    ///< the last frame's labelling and refinement bounds (work::poseAttemptsWithin)
  bool coarseTierOnly = false;  ///< every candidate by the placing pass only (calibrates the coarse tier's bound)
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs;
  TargetModel model;
  CameraIntrinsics camera = test::DCamera{}.toFixed();
  target::Recogniser recogniser;
  pose::PoseEstimator estimator;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches;
  std::array<pose::TargetPose, limits::kMaxTargetPoses> poses{};

  StageRig() { test::fillDefaultModel(model); }

  /// The front-end stages on `img`, one section each ("<frame>:threshold", "<frame>:labelling.mid", ...). The bias
  /// windows' labelling, pairing and merge are one section, "labelling.windows", with the windows' choice in
  /// "pairing.windows".
  void vision(Marks& marks, const std::string& frame, const test::TestImage& img);
  /// Thresholds, labels, pairs and merges every bias window (as frontend::FrontEnd does).
  void labelWindows(const vision::LumaView& luma, std::size_t& maxRuns, long long& overflows);
  /// Recognition on `cccs` ("<frame>:target") and the pose of every match ("<frame>:pose", all in one section).
  void targetAndPose(Marks& marks, const std::string& frame);
};

struct LoopRig {
  /// `tracking`: FrameLoopConfig::roiTracking (off: every frame is searched in full); `seeds`: roiSeeds.
  explicit LoopRig(Marks& marks, bool tracking = false, bool seeds = true);
  /// One FrameLoop::step() on `img`, counted per frame-loop stage ("<frame>:capture", "<frame>:front_end", ...).
  void step(const std::string& frame, const test::TestImage& img);

  CountingClock profiling;
  ReplayLoop replay;
};

}  // namespace arreg::timing
