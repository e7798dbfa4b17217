#pragma once
/// @file fw_config.hpp
/// The board program's config file (/etc/arreg/arreg-fw.json), read with the strict fixed-point JSON reader:
///
///   {"camera": {"device": "/dev/video0", "input": -1, "format": "auto", "width": 640, "height": 480, "fps": 60,
///               "buffers": 4, "open_timeout_ms": 10000},
///    "intrinsics": "camera.json", "target": "target.json",
///    "imu": {"port": "/dev/ttyS1", "baud": 115200, "protocol": "xbus"},
///    "gpio": {"status_led": {"chip": "gpiochip0", "line": 1}, "camera_trigger": {...}, "input": {"name": "imu-drdy"}},
///    "display": {"devices": ["/dev/fb0"], "layout": "side_by_side", "eye_width": 640, "eye_height": 480},
///    "stereo": {"ipd_mm": 64, "camera_offset_mm": [0, -60, 20], "eye_from_camera_r": [[1,0,0],[0,1,0],[0,0,1]],
///               "tan_half_fov_x": 0.2679491924, "near_mm": 50},
///    "log": {"stats_every_frames": 60}, "retry_period_ms": 1000, "tracking": "off",
///    "camera_from_imu": [[1,0,0],[0,1,0],[0,0,1]], "imu_link_delay_us": 0,
///    "fusion": {"inertial_prediction": true, "display_latency_ms": <one camera frame period>, "exposure_mid_offset_us": 0,
///               "inertial_windows": true, "dead_reckoning": {"draw_bound_px": 20, "hold_bound_px": 48, "max_s": 2,
///               "pivot_mm": [0, 0, 0], "pivot_error_mm": 10, "bias_dps": 0.1, "scale": 0.005}}}
///
/// Required: camera.device, intrinsics, target. Everything else has the default shown (imu, gpio entries and
/// display absent = that device is not used; format "auto" = GREY preferred, YUYV accepted; stereo defaults are the
/// simulation's head model with a 30-degree field of view per eye). Relative paths (intrinsics, target) are
/// relative to the config file's folder. "tracking": "off" searches every frame in full, so the pose line is what
/// `arreg poses` finds; "seeds" and "windows" are the frame loop's ROI tracking (app/frame_loop.hpp: roiTracking
/// with roiSeeds on or off), for speed on the board. camera_from_imu (rows: IMU axes to camera axes) and
/// imu_link_delay_us are what `arreg calibrate-imu` writes (docs/imu_calibration.md); "fusion" sets the inertial
/// prediction and dead reckoning (app/frame_loop.hpp, fusion/inertial_track.hpp). Unknown keys are ignored. Errors name the file, byte offset, key path and
/// problem, as config_files.hpp. Init time only.
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/limits.hpp"
#include "hal/board.hpp"
#include "io/config_files.hpp"

namespace arreg::io {

/// The camera-to-eye calibration as configured (overlay::HeadModel and DisplayParams are built from it).
struct StereoSpec {
  Q32 ipdMm = Q32::fromInt(64);
  std::array<Q32, 3> cameraOffsetMm = {Q32::fromInt(0), Q32::fromInt(-60), Q32::fromInt(20)};
  std::array<std::array<Q32, 3>, 3> eyeFromCameraR = {
      {{Q32::fromInt(1), Q32{}, Q32{}}, {Q32{}, Q32::fromInt(1), Q32{}}, {Q32{}, Q32{}, Q32::fromInt(1)}}};
  bool haveTanHalfFovX = false;  ///< false: the overlay module's exact tan(15 deg)
  Q32 tanHalfFovX;
  Q32 nearMm = Q32::fromInt(50);
};

/// The inertial fusion as configured (camera_from_imu, imu_link_delay_us, "fusion").
struct FusionSpec {
  std::array<std::array<Q32, 3>, 3> cameraFromImu = {
      {{Q32::fromInt(1), Q32{}, Q32{}}, {Q32{}, Q32::fromInt(1), Q32{}}, {Q32{}, Q32{}, Q32::fromInt(1)}}};
  uint32_t imuLinkDelayUs = 0;
  bool inertialPrediction = true;
  bool inertialWindows = true;
  bool haveDisplayLatency = false;  ///< false: one camera frame period
  int32_t exposureMidOffsetUs = 0;  ///< the camera's timestamp less this is the exposure's middle
  Q32 displayLatencyMs;
  Q32 drawBoundPx = Q32::fromInt(20);
  Q32 holdBoundPx = Q32::fromInt(48);
  uint32_t maxDeadReckoningMs = 2000;
  std::array<Q32, 3> pivotMm{};
  Q32 pivotErrorMm = Q32::fromInt(10);
  Q32 biasDps = Q32::fromRatio(1, 10);
  Q32 scale = Q32::fromRatio(1, 200);
};

/// The frame loop's ROI tracking as configured ("tracking").
enum class TrackingChoice : uint8_t { kOff, kSeeds, kWindows };

struct FwConfig {
  hal::BoardSpec board;
  std::array<char, limits::kMaxPathBytes> intrinsicsPath{};  ///< resolved against the config file's folder
  std::array<char, limits::kMaxPathBytes> targetPath{};
  StereoSpec stereo;
  uint32_t statsEveryFrames = 60;  ///< 0: only the final stats line
  TrackingChoice tracking = TrackingChoice::kOff;
  FusionSpec fusion;
};

/// Reads `path` into `out` (written only on success).
[[nodiscard]] Status<ConfigError> readFwConfig(const char* path, FwConfig& out, ConfigScratch& scratch, ErrorText& msg);
/// The same over text in memory; `name` is used in messages and relative paths resolve against its folder.
[[nodiscard]] Status<ConfigError> parseFwConfigJson(const char* name, const char* text, std::size_t length,
                                                    FwConfig& out, ConfigScratch& scratch, ErrorText& msg);

}  // namespace arreg::io
