// The board program's config file: every key read into the BoardSpec, defaults for what is absent, relative paths
// resolved against the config's folder, and errors that name the file, byte offset, key path and problem.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "io/fw_config.hpp"
#include "temp_dir.hpp"

namespace arreg::io {
namespace {

using hal::BoardSpec;
using hal::CameraFormatChoice;
using hal::DisplayLayout;

class FwConfigTest : public ::testing::Test {
 protected:
  /// Parses `text` as "/etc/arreg/fw.json"; on failure msg holds the message.
  Status<ConfigError> parse(const std::string& text) {
    return parseFwConfigJson("/etc/arreg/fw.json", text.data(), text.size(), cfg, scratch, msg);
  }
  /// The error message for `text` (which must fail with `expected`).
  std::string error(const std::string& text, ConfigError expected) {
    const auto s = parse(text);
    EXPECT_FALSE(s.isOk()) << text;
    if (!s.isOk()) {
      EXPECT_EQ(s.error(), expected) << msg.c_str();
    }
    return msg.c_str();
  }
  static constexpr const char* kMinimal =
      R"({"camera": {"device": "/dev/video0"}, "intrinsics": "camera.json", "target": "/usr/share/arreg/target.json")";
  static std::string with(const std::string& extra) { return std::string(kMinimal) + ", " + extra + "}"; }

  FwConfig cfg;
  ConfigScratch scratch;
  ErrorText msg;
};

TEST_F(FwConfigTest, MinimalConfigGetsTheDocumentedDefaults) {
  ASSERT_TRUE(parse(std::string(kMinimal) + "}").isOk()) << msg.c_str();
  const BoardSpec& b = cfg.board;
  EXPECT_STREQ(b.camera.device.data(), "/dev/video0");
  EXPECT_EQ(b.camera.input, -1);
  EXPECT_EQ(b.camera.format, CameraFormatChoice::kAuto);
  EXPECT_EQ(b.camera.width, 640);
  EXPECT_EQ(b.camera.height, 480);
  EXPECT_EQ(b.camera.fps, 60);
  EXPECT_EQ(b.camera.buffers, 4);
  EXPECT_EQ(b.camera.openTimeoutMs, 10000u);
  EXPECT_FALSE(b.imu.used);
  EXPECT_FALSE(b.statusLed.used);
  EXPECT_FALSE(b.cameraTrigger.used);
  EXPECT_FALSE(b.input.used);
  EXPECT_FALSE(b.display.used);
  EXPECT_EQ(b.retryPeriodMs, 1000u);
  EXPECT_EQ(cfg.statsEveryFrames, 60u);
  EXPECT_EQ(cfg.tracking, TrackingChoice::kOff);
  EXPECT_STREQ(cfg.intrinsicsPath.data(), "/etc/arreg/camera.json");    // relative: the config's folder
  EXPECT_STREQ(cfg.targetPath.data(), "/usr/share/arreg/target.json");  // absolute: kept
  EXPECT_FALSE(cfg.stereo.haveTanHalfFovX);
  EXPECT_EQ(cfg.stereo.ipdMm, Q32::fromInt(64));
}

TEST_F(FwConfigTest, EveryKeyOfTheContractIsRead) {
  const std::string text = R"({
    "camera": {"device": "/dev/video2", "input": 3, "format": "yuyv", "width": 320, "height": 240, "fps": 25,
               "buffers": 6, "open_timeout_ms": 500},
    "intrinsics": "cam.json", "target": "t.json",
    "imu": {"port": "/dev/hvc0", "baud": 921600, "protocol": "xbus"},
    "gpio": {"status_led": {"chip": "gpiochip1", "line": 1}, "camera_trigger": {"chip": "0", "line": 2},
             "input": {"name": "imu-drdy"}},
    "display": {"devices": ["/dev/fb0", "/dev/fb1"], "layout": "two_devices", "eye_width": 800, "eye_height": 600},
    "stereo": {"ipd_mm": 61.5, "camera_offset_mm": [1, -50, 10], "tan_half_fov_x": 0.5, "near_mm": 30,
               "eye_from_camera_r": [[1, 0, 0], [0, 0.5, 0], [0, 0, 1]]},
    "log": {"stats_every_frames": 0}, "retry_period_ms": 250, "tracking": "seeds", "future_key": {"ignored": true}})";
  ASSERT_TRUE(parse(text).isOk()) << msg.c_str();
  const BoardSpec& b = cfg.board;
  EXPECT_STREQ(b.camera.device.data(), "/dev/video2");
  EXPECT_EQ(b.camera.input, 3);
  EXPECT_EQ(b.camera.format, CameraFormatChoice::kYuyv);
  EXPECT_EQ(b.camera.width, 320);
  EXPECT_EQ(b.camera.height, 240);
  EXPECT_EQ(b.camera.fps, 25);
  EXPECT_EQ(b.camera.buffers, 6);
  EXPECT_EQ(b.camera.openTimeoutMs, 500u);
  EXPECT_TRUE(b.imu.used);
  EXPECT_STREQ(b.imu.port.data(), "/dev/hvc0");
  EXPECT_EQ(b.imu.baud, 921600u);
  EXPECT_TRUE(b.statusLed.used);
  EXPECT_STREQ(b.statusLed.chip.data(), "gpiochip1");
  EXPECT_EQ(b.statusLed.line, 1);
  EXPECT_STREQ(b.cameraTrigger.chip.data(), "0");
  EXPECT_EQ(b.cameraTrigger.line, 2);
  EXPECT_TRUE(b.input.used);
  EXPECT_STREQ(b.input.name.data(), "imu-drdy");
  EXPECT_EQ(b.input.chip[0], '\0');
  EXPECT_TRUE(b.display.used);
  EXPECT_EQ(b.display.deviceCount, 2);
  EXPECT_STREQ(b.display.devices[1].data(), "/dev/fb1");
  EXPECT_EQ(b.display.layout, DisplayLayout::kTwoDevices);
  EXPECT_EQ(b.display.eyeWidth, 800);
  EXPECT_EQ(b.display.eyeHeight, 600);
  EXPECT_EQ(cfg.stereo.ipdMm, Q32::fromRatio(123, 2));
  EXPECT_EQ(cfg.stereo.cameraOffsetMm[1], Q32::fromInt(-50));
  EXPECT_TRUE(cfg.stereo.haveTanHalfFovX);
  EXPECT_EQ(cfg.stereo.tanHalfFovX, Q32::fromRatio(1, 2));
  EXPECT_EQ(cfg.stereo.nearMm, Q32::fromInt(30));
  EXPECT_EQ(cfg.stereo.eyeFromCameraR[1][1], Q32::fromRatio(1, 2));
  EXPECT_EQ(cfg.statsEveryFrames, 0u);
  EXPECT_EQ(cfg.tracking, TrackingChoice::kSeeds);
  EXPECT_EQ(b.retryPeriodMs, 250u);
  EXPECT_STREQ(cfg.intrinsicsPath.data(), "/etc/arreg/cam.json");
}

TEST_F(FwConfigTest, ErrorsNameTheFileOffsetKeyAndProblem) {
  EXPECT_EQ(error(R"({"intrinsics": "c.json", "target": "t.json"})", ConfigError::kMissingField),
            "/etc/arreg/fw.json: byte 0: (top level): missing \"camera\"");
  EXPECT_EQ(error(R"({"camera": {"device": 7}, "intrinsics": "c", "target": "t"})", ConfigError::kWrongType),
            "/etc/arreg/fw.json: byte 22: camera.device: expected a string, got a number");
  EXPECT_EQ(error(R"({"camera": {"device": "/dev/video0", "format": "mjpeg"}, "intrinsics": "c", "target": "t"})",
                  ConfigError::kInvalidValue),
            "/etc/arreg/fw.json: byte 47: camera.format: expected \"auto\", \"grey\" or \"yuyv\", got \"mjpeg\"");
  EXPECT_EQ(error(R"({"camera": {"device": "/dev/video0", "buffers": 1}, "intrinsics": "c", "target": "t"})",
                  ConfigError::kInvalidValue),
            "/etc/arreg/fw.json: byte 48: camera.buffers: must be between 2 and 8, got 1");
  EXPECT_NE(error(with(R"("imu": {"port": "/dev/ttyS1", "baud": 12345})"), ConfigError::kInvalidValue)
                .find("imu.baud: not a standard serial rate"),
            std::string::npos);
  EXPECT_NE(error(with(R"("imu": {"port": "/dev/ttyS1", "protocol": "nmea"})"), ConfigError::kInvalidValue)
                .find("imu.protocol: expected \"xbus\""),
            std::string::npos);
  EXPECT_NE(error(with(R"("tracking": "roi")"), ConfigError::kInvalidValue)
                .find("tracking: expected \"off\", \"seeds\" or \"windows\", got \"roi\""),
            std::string::npos);
  EXPECT_NE(error(with(R"("gpio": {"input": {"name": "x", "chip": "gpiochip0", "line": 3}})"),
                  ConfigError::kInvalidValue)
                .find("gpio.input: give either \"name\" or \"chip\" and \"line\", not both"),
            std::string::npos);
  EXPECT_NE(error(with(R"("gpio": {"status_led": {"chip": "gpiochip0"}})"), ConfigError::kMissingField)
                .find("gpio.status_led: missing \"line\""),
            std::string::npos);
  EXPECT_NE(error(with(R"("display": {"devices": ["/dev/fb0"], "layout": "two_devices"})"), ConfigError::kInvalidValue)
                .find("display: \"side_by_side\" takes one device, \"two_devices\" takes two"),
            std::string::npos);
  EXPECT_NE(
      error(with(R"("display": {"devices": []})"), ConfigError::kInvalidValue).find("display.devices: expected 1 or 2"),
      std::string::npos);
  EXPECT_NE(error(with(R"("stereo": {"camera_offset_mm": [1, 2]})"), ConfigError::kInvalidValue)
                .find("stereo.camera_offset_mm: expected 3 numbers"),
            std::string::npos);
  EXPECT_EQ(
      error(R"({"camera": {"device": "/dev/video0"}, )", ConfigError::kSyntax).rfind("/etc/arreg/fw.json: byte ", 0),
      0u);
}

TEST_F(FwConfigTest, FusionKeysAreReadWithTheirDefaults) {
  ASSERT_TRUE(parse(std::string(kMinimal) + "}").isOk()) << msg.c_str();
  EXPECT_EQ(cfg.fusion.cameraFromImu[0][0], Q32::fromInt(1));
  EXPECT_EQ(cfg.fusion.cameraFromImu[0][1], Q32());
  EXPECT_EQ(cfg.fusion.imuLinkDelayUs, 0u);
  EXPECT_TRUE(cfg.fusion.inertialPrediction);
  EXPECT_TRUE(cfg.fusion.inertialWindows);
  EXPECT_FALSE(cfg.fusion.haveDisplayLatency);
  EXPECT_EQ(cfg.fusion.exposureMidOffsetUs, 0);
  EXPECT_EQ(cfg.fusion.drawBoundPx, Q32::fromInt(20));
  EXPECT_EQ(cfg.fusion.maxDeadReckoningMs, 2000u);
  // what `arreg calibrate-imu` writes, at the top level, and the "fusion" object
  const std::string text = with(R"("camera_from_imu": [[0, -1, 0], [1, 0, 0], [0, 0, 1]], "imu_link_delay_us": 3399,
      "fusion": {"inertial_prediction": false, "inertial_windows": false, "display_latency_ms": 12.5,
                 "exposure_mid_offset_us": -4000,
                 "dead_reckoning": {"draw_bound_px": 8, "hold_bound_px": 30, "max_s": 1.5, "pivot_mm": [0, 90, -80],
                                    "pivot_error_mm": 5, "bias_dps": 0.25, "scale": 0.01}})");
  ASSERT_TRUE(parse(text).isOk()) << msg.c_str();
  const FusionSpec& f = cfg.fusion;
  EXPECT_EQ(f.cameraFromImu[0][1], Q32::fromInt(-1));
  EXPECT_EQ(f.cameraFromImu[1][0], Q32::fromInt(1));
  EXPECT_EQ(f.imuLinkDelayUs, 3399u);
  EXPECT_FALSE(f.inertialPrediction);
  EXPECT_FALSE(f.inertialWindows);
  EXPECT_TRUE(f.haveDisplayLatency);
  EXPECT_EQ(f.displayLatencyMs, Q32::fromRatio(25, 2));
  EXPECT_EQ(f.exposureMidOffsetUs, -4000);
  EXPECT_EQ(f.drawBoundPx, Q32::fromInt(8));
  EXPECT_EQ(f.holdBoundPx, Q32::fromInt(30));
  EXPECT_EQ(f.maxDeadReckoningMs, 1500u);
  EXPECT_EQ(f.pivotMm[1], Q32::fromInt(90));
  EXPECT_EQ(f.pivotMm[2], Q32::fromInt(-80));
  EXPECT_EQ(f.pivotErrorMm, Q32::fromInt(5));
  EXPECT_EQ(f.biasDps, Q32::fromRatio(1, 4));
  EXPECT_EQ(f.scale, Q32::fromRatio(1, 100));
}

TEST_F(FwConfigTest, FusionErrorsNameTheKey) {
  EXPECT_NE(error(with(R"("camera_from_imu": [[1, 0, 0], [0, 2, 0], [0, 0, 1]])"), ConfigError::kInvalidValue)
                .find("camera_from_imu: not a rotation"),
            std::string::npos);
  EXPECT_NE(error(with(R"("camera_from_imu": [[1, 0, 0], [0, 1, 0]])"), ConfigError::kInvalidValue)
                .find("camera_from_imu: expected 3 rows"),
            std::string::npos);
  EXPECT_NE(error(with(R"("fusion": {"inertial_prediction": "yes"})"), ConfigError::kWrongType)
                .find("fusion.inertial_prediction: expected a boolean"),
            std::string::npos);
  EXPECT_NE(error(with(R"("fusion": {"display_latency_ms": 250})"), ConfigError::kInvalidValue)
                .find("fusion.display_latency_ms: must be between 0 and 100"),
            std::string::npos);
  EXPECT_NE(error(with(R"("fusion": {"dead_reckoning": {"draw_bound_px": -1}})"), ConfigError::kInvalidValue)
                .find("fusion.dead_reckoning.draw_bound_px: must not be negative"),
            std::string::npos);
  EXPECT_NE(error(with(R"("imu_link_delay_us": 2.5)"), ConfigError::kWrongType)
                .find("imu_link_delay_us: expected an integer"),
            std::string::npos);
}

TEST_F(FwConfigTest, MissingFileIsNamed) {
  test::TempDir dir;
  const std::string path = dir.file("none.json");
  const auto s = readFwConfig(path.c_str(), cfg, scratch, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ConfigError::kFile);
  EXPECT_NE(std::string(msg.c_str()).find(path), std::string::npos) << msg.c_str();
}

}  // namespace
}  // namespace arreg::io
