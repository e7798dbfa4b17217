// Unit tests of the simulation backend (hal/sim) and the sim/ models behind it: virtual clock, camera timestamps
// and sequence (grey and YUYV), GPIO level history, display double buffering, the IMU's Xbus byte stream read by the firmware's parser, and the
// render-ahead pool's bit-identity with the plain renderer.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "hal/sim/sim_platform.hpp"
#include "imu/imu_parser.hpp"
#include "sim/imu_stream.hpp"
#include "sim/json.hpp"
#include "sim/render_pool.hpp"
#include "sim/scenario.hpp"
#include "sim/session_model.hpp"

namespace arreg::hal::sim {
namespace {

using arreg::sim::Scenario;

/// A small scenario: 96x72 camera, one plate, a hold then a turn, 0.25 s at 60 Hz (15 frames).
Scenario smallScenario() {
  const char* text = R"({
    "name": "small", "duration_s": 0.25, "frame_rate_hz": 60, "seed": 3,
    "camera": {"width": 96, "height": 72, "fov_deg": 44},
    "render": {"supersample": 2, "blur_sigma_px": 0.6, "noise_sigma": 2.0},
    "display": {"width": 64, "height": 48},
    "patterns": [{"id": "A", "points_mm": [[-80, -50], [80, -50], [80, 50], [-80, 50], [20, -50]]}],
    "pc": {"keyframes": [{"t_s": 0, "position_mm": [0, 0, 900]}]},
    "objects": [{"name": "cover", "pattern": "A"}],
    "head": {"keyframes": [{"t_s": 0, "ypr_deg": [0, 0, 0]}, {"t_s": 0.1, "ypr_deg": [0, 0, 0]},
                           {"t_s": 0.25, "ypr_deg": [10, 0, 0]}]}
  })";
  arreg::sim::JsonValue root;
  std::string error;
  EXPECT_TRUE(arreg::sim::parseJson(text, root, error)) << error;
  Scenario s;
  EXPECT_TRUE(arreg::sim::scenarioFromJson(root, s, error)) << error;
  return s;
}

struct Rig {
  explicit Rig(Scenario s, PixelFormat format = PixelFormat::kGrey8)
      : world(std::move(s)), pool(world, 2, 4), imu(world.scenario().head, world.scenario().imu, 9) {
    SimWiring w{&pool, &world.scenario(), &imu, format};
    platform = &simPlatform(w);
  }
  arreg::sim::SessionModel world;
  arreg::sim::RenderPool pool;
  arreg::sim::ImuStreamGenerator imu;
  Platform* platform = nullptr;
};

TEST(VirtualClock, OnlyMovesForward) {
  VirtualClock c;
  EXPECT_EQ(c.nowNs(), 0u);
  c.advanceTo(500);
  c.advanceTo(200);
  EXPECT_EQ(c.nowNs(), 500u);
  c.reset();
  EXPECT_EQ(c.nowNs(), 0u);
}

TEST(SimCamera, TimestampsSequenceAndEndOfStream) {
  Rig rig(smallScenario());
  Camera& cam = rig.platform->camera;
  EXPECT_FALSE(cam.nextFrame(10).isOk()) << "nextFrame before start()";
  ASSERT_TRUE(cam.start().isOk());
  for (uint32_t k = 0; k < 15; ++k) {
    auto f = cam.nextFrame(10);
    ASSERT_TRUE(f.isOk()) << k;
    EXPECT_EQ(f.value().sequence, k);
    // 60 Hz on the virtual clock: round(k * 1e9 / 60) ns, and the clock stands at the capture time.
    EXPECT_EQ(f.value().captureNs, uint64_t(std::llround(k * 1e9 / 60.0)));
    EXPECT_EQ(rig.platform->clock.nowNs(), f.value().captureNs);
    EXPECT_EQ(f.value().pixels.width, 96);
    EXPECT_EQ(f.value().format, PixelFormat::kGrey8);
    EXPECT_FALSE(cam.nextFrame(10).isOk()) << "a second frame while one is held";
    cam.release(f.value());
  }
  auto end = cam.nextFrame(10);
  ASSERT_FALSE(end.isOk());
  EXPECT_EQ(end.error(), CameraError::kEndOfStream);
  EXPECT_EQ(cam.stats().framesDelivered, 15u);
  EXPECT_EQ(cam.stats().framesDropped, 0u);
}

TEST(SimCamera, SameScenarioSameBitsAndPoolMatchesRenderer) {
  std::vector<std::vector<uint8_t>> first;
  for (int run = 0; run < 2; ++run) {
    Rig rig(smallScenario());
    ASSERT_TRUE(rig.platform->camera.start().isOk());
    for (int k = 0; k < 15; ++k) {
      auto f = rig.platform->camera.nextFrame(10);
      ASSERT_TRUE(f.isOk());
      const ConstGreyView v = f.value().pixels;
      std::vector<uint8_t> bytes(v.data, v.data + v.width * v.height);
      if (run == 0) {
        first.push_back(bytes);
        // The pool's cached path gives exactly the plain renderer's frame (holds and motion alike).
        EXPECT_EQ(bytes, rig.world.renderFrame(k).image.pixels) << "frame " << k;
      } else {
        EXPECT_EQ(bytes, first[std::size_t(k)]) << "frame " << k;
      }
      rig.platform->camera.release(f.value());
    }
  }
  EXPECT_NE(first[0], first[1]) << "noise must differ from frame to frame";
}

TEST(SimCamera, YuyvCarriesTheGreyImageAsLuma) {
  Rig grey(smallScenario());
  ASSERT_TRUE(grey.platform->camera.start().isOk());
  auto g = grey.platform->camera.nextFrame(10);
  ASSERT_TRUE(g.isOk());
  const std::vector<uint8_t> luma(g.value().pixels.data, g.value().pixels.data + 96 * 72);
  grey.platform->camera.release(g.value());

  Rig yuyv(smallScenario(), PixelFormat::kYuyv);
  ASSERT_TRUE(yuyv.platform->camera.start().isOk());
  auto y = yuyv.platform->camera.nextFrame(10);
  ASSERT_TRUE(y.isOk());
  EXPECT_EQ(y.value().format, PixelFormat::kYuyv);
  EXPECT_EQ(y.value().pixels.stride, 96 * 2);
  for (int i = 0; i < 96 * 72; ++i) {
    ASSERT_EQ(y.value().pixels.data[2 * i], luma[std::size_t(i)]) << i;
    ASSERT_EQ(y.value().pixels.data[2 * i + 1], 128) << i;
  }
  yuyv.platform->camera.release(y.value());
}

TEST(SimGpio, RecordsLevelChangesOnTheVirtualClock) {
  VirtualClock clock;
  SimGpioOutput led(clock);
  EXPECT_EQ(led.set(true).error(), GpioError::kNotOpen);
  ASSERT_TRUE(led.open().isOk());
  clock.advanceTo(100);
  ASSERT_TRUE(led.set(true).isOk());
  clock.advanceTo(200);
  ASSERT_TRUE(led.set(true).isOk());  // no change: not recorded
  clock.advanceTo(300);
  ASSERT_TRUE(led.set(false).isOk());
  clock.advanceTo(400);
  ASSERT_TRUE(led.set(true).isOk());
  ASSERT_EQ(led.historySize(), 3u);
  EXPECT_EQ(led.history(0).timestampNs, 100u);
  EXPECT_TRUE(led.history(0).high);
  EXPECT_EQ(led.history(1).timestampNs, 300u);
  EXPECT_FALSE(led.history(1).high);
  EXPECT_EQ(led.history(2).timestampNs, 400u);
  EXPECT_EQ(led.setCalls(), 4u);
  led.reset();
  EXPECT_EQ(led.historySize(), 0u);
}

TEST(SimDisplay, DoubleBuffersAndKeepsThePresentedFrame) {
  static VirtualClock clock;
  static SimDisplay d(clock);  // ~9 MB of eye buffers: static, as in the wiring file
  ASSERT_TRUE(d.configure(8, 4));
  EXPECT_FALSE(d.present().isOk()) << "present before open";
  ASSERT_TRUE(d.open().isOk());
  GreyView l = d.backBuffer(Eye::kLeft);
  GreyView r = d.backBuffer(Eye::kRight);
  ASSERT_EQ(l.width, 8);
  l.at(1, 1) = 200;
  r.at(2, 2) = 100;
  EXPECT_EQ(d.frontBuffer(Eye::kLeft).at(1, 1), 0) << "drawing must not show before present";
  clock.advanceTo(777);
  ASSERT_TRUE(d.present().isOk());
  EXPECT_EQ(d.presentCount(), 1u);
  EXPECT_EQ(d.lastPresentNs(), 777u);
  EXPECT_EQ(d.frontBuffer(Eye::kLeft).at(1, 1), 200);
  EXPECT_EQ(d.frontBuffer(Eye::kRight).at(2, 2), 100);
  // The new back buffer is the other one: drawing into it leaves the presented frame alone.
  GreyView l2 = d.backBuffer(Eye::kLeft);
  EXPECT_NE(l2.data, l.data);
  l2.at(1, 1) = 7;
  EXPECT_EQ(d.frontBuffer(Eye::kLeft).at(1, 1), 200);
  ASSERT_TRUE(d.present().isOk());
  EXPECT_EQ(d.frontBuffer(Eye::kLeft).at(1, 1), 7);
  EXPECT_FALSE(d.configure(limits::kMaxDisplayWidth + 1, 4));
}

TEST(SimImuLink, BytesArriveWithTheVirtualClockAsXbusMessages) {
  Rig rig(smallScenario());
  ImuLink& link = rig.platform->imu;
  uint8_t buf[1024];
  uint64_t arrival = 0;
  EXPECT_FALSE(link.read(buf, sizeof buf, arrival).isOk()) << "read before open";
  ASSERT_TRUE(link.open().isOk());
  auto n0 = link.read(buf, sizeof buf, arrival);
  ASSERT_TRUE(n0.isOk());
  // At t = 0 only sample 0 exists: one MTData2 message, PRE BID MID LEN ... CS.
  ASSERT_GE(n0.value(), 5u);
  EXPECT_EQ(buf[0], 0xFA);
  EXPECT_EQ(buf[1], 0xFF);
  EXPECT_EQ(buf[2], 0x36);
  EXPECT_EQ(n0.value(), std::size_t(buf[3]) + 5) << "exactly one message at t = 0";
  // Advance the clock by 100 ms: samples 1..20 at 200 Hz, delivered in pieces of 7 bytes, fed to the firmware's
  // parser as the board's frame loop does.
  simDevices().clock.advanceTo(100000000);
  arreg::imu::ImuParser parser;
  ASSERT_TRUE(parser.init(arreg::imu::XbusOutputConfig{}).isOk());
  std::vector<arreg::imu::ImuSample> samples;
  StaticVector<arreg::imu::ImuSample, limits::kMaxImuSamplesPerRead> out;
  for (;;) {
    auto n = link.read(buf, 7, arrival);
    ASSERT_TRUE(n.isOk());
    if (n.value() == 0) break;
    out.clear();
    ASSERT_TRUE(parser.feed(buf, n.value(), arrival, out).isOk());
    samples.insert(samples.end(), out.begin(), out.end());
  }
  EXPECT_EQ(arrival, 100000000u);
  EXPECT_EQ(parser.stats().messagesAccepted, 20u);
  EXPECT_EQ(parser.stats().bytesRejected, 0u);
  ASSERT_EQ(samples.size(), 20u);
  for (std::size_t m = 0; m < 20; ++m) {
    const arreg::imu::ImuSample& x = samples[m];
    EXPECT_EQ(x.packetCounter, m + 1);
    EXPECT_EQ(x.sampleTimeFine, (m + 1) * 50) << "10 kHz ticks: 5 ms per sample";
    // Head still before 0.1 s: the sensor (camera frame, y down) reads 1 g up, i.e. -9.81 m/s^2 on y, within the
    // drawn bias (5 mg) and noise; the gyro reads its bias (0.1 deg/s sigma) and noise, well under 1 deg/s.
    const double ay = double(x.specificForceMps2[1].raw()) / 4294967296.0;
    EXPECT_NEAR(ay, -9.80665, 0.3);
    const double gx = double(x.rateRadPerS[0].raw()) / 4294967296.0;
    EXPECT_NEAR(gx, 0.0, 0.02);
  }
}

}  // namespace
}  // namespace arreg::hal::sim
