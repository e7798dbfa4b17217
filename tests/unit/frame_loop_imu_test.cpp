// The frame loop drains the IMU link into the Xbus parser every frame: samples decoded and counted, garbage
// rejected, and a link overrun (lost bytes) reported to the parser so the message it broke is counted truncated
// instead of being glued to the next one; the frame time taken at the exposure's middle.
#include "core/fixed_eigen.hpp"  // before any Eigen header (it defines eigen_assert)

#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "app/frame_loop.hpp"
#include "loop_test_devices.hpp"
#include "overlay/pc_models.hpp"
#include "synth_target.hpp"
#include "xbus_test_frames.hpp"

namespace arreg {
namespace {

/// A blank 640x480 frame per call.
struct BlankCamera final : hal::Camera {
  std::vector<uint8_t> px = std::vector<uint8_t>(640 * 480, 40);
  uint32_t seq = 0;
  Status<hal::CameraError> start() override { return Status<hal::CameraError>::ok(); }
  Result<hal::CameraFrame, hal::CameraError> nextFrame(uint32_t) override {
    hal::CameraFrame f;
    f.pixels = ImageView<const uint8_t>{px.data(), 640, 480, 640};
    f.sequence = seq;
    f.captureNs = uint64_t(seq++) * 16666667u;
    f.bufferIndex = 0;
    return f;
  }
  void release(const hal::CameraFrame&) override {}
  void stop() override {}
  hal::CameraStats stats() const override { return {}; }
};

/// Hands out queued chunks, one per read() call (an empty chunk ends a frame's drain); `overrunsAfter[i]` is the
/// overrun count reported once chunk i has been read.
struct ScriptedImu final : hal::ImuLink {
  std::deque<std::vector<uint8_t>> chunks;
  std::deque<uint32_t> overrunsAfter;
  hal::ImuLinkStats st;
  Status<hal::ImuLinkError> open() override { return Status<hal::ImuLinkError>::ok(); }
  Result<std::size_t, hal::ImuLinkError> read(uint8_t* dst, std::size_t cap, uint64_t& at) override {
    at = 1000;
    if (chunks.empty()) return std::size_t(0);
    std::vector<uint8_t> c = chunks.front();
    chunks.pop_front();
    st.overruns = overrunsAfter.front();
    overrunsAfter.pop_front();
    EXPECT_LE(c.size(), cap);
    std::copy(c.begin(), c.end(), dst);
    return c.size();
  }
  void close() override {}
  hal::ImuLinkStats stats() const override { return st; }
};
using test::BufferDisplay;
using test::NullOutput;
using test::StepClock;

app::FrameLoop gLoop;

/// The loop's devices, model and overlays, and a configuration that uses them.
struct LoopRig {
  BlankCamera camera;
  ScriptedImu imu;
  NullOutput led, trigger;
  BufferDisplay display;
  StepClock clock, prof;
  hal::Platform platform{camera, imu, led, trigger, display, clock, prof};
  TargetModel model;
  overlay::OverlayLibrary overlays;
  app::FrameLoopConfig cfg;
  LoopRig() {
    test::fillDefaultModel(model);
    EXPECT_TRUE(overlay::buildPcMaintenanceLibrary(overlays).isOk());
    cfg.camera = test::DCamera{}.toFixed();
    cfg.target = &model;
    cfg.overlays = &overlays;
    cfg.stereo = overlay::makeStereo(overlay::HeadModel{}, overlay::DisplayParams{}).value();
  }
};

TEST(FrameLoopImu, BytesAreParsedAndAnOverrunTruncatesTheBrokenMessage) {
  static LoopRig rig;  // static: the overlay library is large
  ScriptedImu& imu = rig.imu;
  hal::Platform& platform = rig.platform;
  app::FrameLoopConfig cfg = rig.cfg;
  // The documented example message: counter, SampleTimeFine, Float32 acceleration and rate, status word.
  cfg.imu = imu::XbusOutputConfig{imu::xbus::Precision::kFloat32, imu::xbus::Precision::kFloat32, true, true, true};
  ASSERT_TRUE(gLoop.init(platform, cfg).isOk());
  const std::vector<uint8_t>& msg = test::kDocExampleMtData2;
  // Frame 1: garbage, then two messages in one chunk.
  std::vector<uint8_t> first = {0x00, 0x13, 0xFA, 0x01};
  first.insert(first.end(), msg.begin(), msg.end());
  first.insert(first.end(), msg.begin(), msg.end());
  imu.chunks = {first};
  imu.overrunsAfter = {0};
  ASSERT_TRUE(gLoop.step().isOk());
  EXPECT_EQ(gLoop.last().imuBytes, first.size());
  EXPECT_EQ(gLoop.last().imuSamples, 2u);
  ASSERT_EQ(gLoop.imuSamples().size(), 2u);
  EXPECT_EQ(gLoop.imuSamples()[0].packetCounter, 0xDFC5);
  EXPECT_EQ(gLoop.imuStats().samples, 2u);
  // Frame 2: half a message, after which the link reports lost bytes, then a whole message.
  imu.chunks = {std::vector<uint8_t>(msg.begin(), msg.begin() + 20), msg};
  imu.overrunsAfter = {7, 7};
  ASSERT_TRUE(gLoop.step().isOk());
  EXPECT_EQ(gLoop.last().imuSamples, 1u);
  EXPECT_EQ(gLoop.imuStats().samples, 3u);
  EXPECT_EQ(gLoop.imuStats().rejectedFor(imu::ImuReject::kTruncated), 1u);
  gLoop.shutdown();
}

TEST(FrameLoopImu, TheFrameTimeIsTheExposureMiddle) {
  static LoopRig rig;  // static: the overlay library is large
  hal::Platform& platform = rig.platform;
  app::FrameLoopConfig cfg = rig.cfg;
  cfg.exposureMidOffsetNs = 4000000;  // a driver stamping the frame's end, 8 ms of exposure
  ASSERT_TRUE(gLoop.init(platform, cfg).isOk());
  ASSERT_TRUE(gLoop.step().isOk());  // stamped 0: clamped, not wrapped
  EXPECT_EQ(gLoop.last().captureNs, 0u);
  ASSERT_TRUE(gLoop.step().isOk());  // stamped 16666667
  EXPECT_EQ(gLoop.last().captureNs, 16666667u - 4000000u);
  EXPECT_EQ(gLoop.last().displayNs, 16666667u - 4000000u + cfg.displayLatencyNs);
  gLoop.shutdown();
}

}  // namespace
}  // namespace arreg
