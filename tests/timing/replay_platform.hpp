#pragma once
/// A replay platform for the frame loop in tests: the camera hands out a prepared frame the way a V4L2 mmap buffer
/// is handed out (a view, no copy), the display holds two static 640x480 eye buffers and presents nothing, the
/// GPIO lines and the IMU link do nothing, the frame clock steps 1/60 s a read. ReplayLoop wires it to an
/// app::FrameLoop with the default target (patterns A/B), the PC-maintenance overlays and the default head model.
/// No sim/ and no valgrind: the board build uses it too (tests/timing/stack_test.cpp). Heap-allocate ReplayLoop.
#include <array>
#include <cstdio>
#include <cstdlib>

#include "app/frame_loop.hpp"
#include "ccc_painter.hpp"
#include "overlay/pc_models.hpp"
#include "synth_target.hpp"

namespace arreg::timing {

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

struct ReplayLoop {
  /// `profiling` (not owned) is the frame loop's stage clock.
  /// `seeds`: FrameLoopConfig::roiSeeds (the tracking tier tried first; off: the windows).
  explicit ReplayLoop(hal::Clock& profiling, bool tracking = false, bool seeds = true)
      : platform{camera, imu, led, trigger, display, clock, profiling} {
    test::fillDefaultModel(model);
    (void)overlay::buildPcMaintenanceLibrary(overlays);
    app::FrameLoopConfig c;
    c.camera = test::DCamera{}.toFixed();
    c.target = &model;
    c.overlays = &overlays;
    c.stereo = overlay::makeStereo(overlay::HeadModel{}, overlay::DisplayParams{}).value();
    // every frame searched in full: the scenarios count the full-frame stages (a repeated frame would be tracked,
    // and a fallback reads the stage clock three more times); the tracking scenario turns it on
    c.roiTracking = tracking;
    c.roiSeeds = seeds;
    if (!loop.init(platform, c)) {
      std::fprintf(stderr, "replay platform: FrameLoop::init failed\n");
      std::abort();
    }
  }
  /// One FrameLoop::step() on `img`; false if the step failed.
  bool step(const test::TestImage& img) {
    camera.set(&img);
    return loop.step().isOk();
  }

  ReplayCamera camera;
  NullImu imu;
  NullGpio led, trigger;
  BufferDisplay display;
  SteppedClock clock;
  hal::Platform platform;
  TargetModel model;
  overlay::OverlayLibrary overlays;
  app::FrameLoop loop;
};

}  // namespace arreg::timing
