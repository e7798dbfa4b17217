#pragma once
/// The timing probe's two harnesses over the firmware:
/// - StageRig sequences the stage APIs itself (vision::run(...) per stage, as app::FrontEnd does: threshold,
///   morphology, then labelling and pairing+merge on the mid-level mask and on both kind-biased masks,
///   refinement; then target::Recogniser and pose::PoseEstimator), one named section per stage;
/// - LoopRig runs the real app::FrameLoop::step() on a replay platform (the camera hands out a prepared frame the
///   way a V4L2 mmap buffer is handed out, the display holds two static eye buffers), counted per frame-loop stage
///   through its profiling clock (CountingClock).
/// Host test code; the objects hold several MB: heap-allocate them.
#include <memory>
#include <string>

#include "app/frame_loop.hpp"
#include "ccc_painter.hpp"
#include "overlay/pc_models.hpp"
#include "probe_marks.hpp"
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
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs;
  TargetModel model;
  CameraIntrinsics camera = test::DCamera{}.toFixed();
  target::Recogniser recogniser;
  pose::PoseEstimator estimator;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches;
  std::array<pose::TargetPose, limits::kMaxTargetPoses> poses{};

  StageRig() { test::fillDefaultModel(model); }

  /// The front-end stages on `img`, one section each ("<frame>:threshold", "<frame>:labelling.mid", ...).
  void vision(Marks& marks, const std::string& frame, const test::TestImage& img);
  /// Recognition on `cccs` ("<frame>:target") and the pose of every match ("<frame>:pose", all in one section).
  void targetAndPose(Marks& marks, const std::string& frame);
};

class ReplayCamera : public hal::Camera {
 public:
  void set(const test::TestImage* img) { img_ = img; }
  Status<hal::CameraError> start() override { return Status<hal::CameraError>::ok(); }
  Result<hal::CameraFrame, hal::CameraError> nextFrame(uint32_t) override {
    if (img_ == nullptr) return hal::CameraError::kEndOfStream;
    hal::CameraFrame f;
    f.pixels = img_->cview();
    f.captureNs = (seq_ + 1) * 16666667ULL;
    f.sequence = seq_++;
    f.bufferIndex = 0;
    return f;
  }
  void release(const hal::CameraFrame&) override {}
  void stop() override {}
  hal::CameraStats stats() const override { return {}; }

 private:
  const test::TestImage* img_ = nullptr;
  uint32_t seq_ = 0;
};

class NullImu : public hal::ImuLink {
 public:
  Status<hal::ImuLinkError> open() override { return Status<hal::ImuLinkError>::ok(); }
  Result<std::size_t, hal::ImuLinkError> read(uint8_t*, std::size_t, uint64_t&) override { return std::size_t(0); }
  void close() override {}
  hal::ImuLinkStats stats() const override { return {}; }
};

class NullGpio : public hal::GpioOutput {
 public:
  Status<hal::GpioError> open() override { return Status<hal::GpioError>::ok(); }
  Status<hal::GpioError> set(bool) override { return Status<hal::GpioError>::ok(); }
  void close() override {}
};

class BufferDisplay : public hal::Display {
 public:
  Status<hal::DisplayError> open() override { return Status<hal::DisplayError>::ok(); }
  hal::DisplayInfo info() const override { return {640, 480}; }
  GreyView backBuffer(hal::Eye eye) override { return GreyView{eyes_[int(eye)].data(), 640, 480, 640}; }
  Status<hal::DisplayError> present() override { return Status<hal::DisplayError>::ok(); }
  void close() override {}

 private:
  std::array<std::array<uint8_t, 640 * 480>, 2> eyes_{};
};

class SteppedClock : public hal::Clock {
 public:
  uint64_t nowNs() override { return ns_ += 16666667ULL; }

 private:
  uint64_t ns_ = 0;
};

struct LoopRig {
  explicit LoopRig(Marks& marks);
  /// One FrameLoop::step() on `img`, counted per frame-loop stage ("<frame>:capture", "<frame>:front_end", ...).
  void step(Marks& marks, const std::string& frame, const test::TestImage& img);

  ReplayCamera camera;
  NullImu imu;
  NullGpio led, trigger;
  BufferDisplay display;
  SteppedClock clock;
  CountingClock profiling;
  hal::Platform platform{camera, imu, led, trigger, display, clock, profiling};
  TargetModel model;
  overlay::OverlayLibrary overlays;
  app::FrameLoop loop;
};

}  // namespace arreg::timing
