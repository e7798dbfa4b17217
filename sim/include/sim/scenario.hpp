#pragma once
/// @file scenario.hpp
/// A session scenario: the objects, their overlays, the camera, image noise and blur, the display, the IMU and the
/// head trajectory. Read from a user-editable JSON file; the format is documented in sim/scenarios/README.md and
/// the default is sim/scenarios/pc_maintenance.json (the paper's §5 PC-maintenance scenario). Host only.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/camera_model.hpp"
#include "sim/json.hpp"
#include "sim/render.hpp"
#include "sim/scene.hpp"
#include "sim/target_model.hpp"
#include "sim/trajectory.hpp"

namespace arreg::sim {

/// One overlay primitive in the object's model frame (mm), mirroring firmware/overlay's builders.
struct OverlayPrimitiveSpec {
  enum class Kind { kLine, kArrow, kOutline, kRectangle, kCircle, kLabel };
  Kind kind = Kind::kLine;
  std::vector<Eigen::Vector3d> pointsMm;  ///< line: a, b; arrow: tail, tip; outline: >= 2; rectangle/circle/label: 1
  double sizeMm = 0.0;                    ///< arrow: head length; rectangle: width; circle: radius; label: cap height
  double size2Mm = 0.0;                   ///< rectangle: height
  int sides = 24;                         ///< circle polygon sides
  std::string text;                       ///< label text
};

/// A rigid part of the PC carrying one 5-point pattern and optional black CCC fiducials.
struct ObjectSpec {
  std::string name;
  std::string patternId;                                           ///< "A", "B", ... (one of Scenario::patterns)
  std::vector<Eigen::Vector2d> fiducialsMm;                        ///< black CCCs on the same plate, mm
  Trajectory poseInPc;                                             ///< pc_T_object (the plate's model frame)
  double visibleFromS = 0.0;                                       ///< the plate is in the scene from this time...
  double visibleUntilS = std::numeric_limits<double>::infinity();  ///< ...until this time
  std::vector<OverlayPrimitiveSpec> overlay;                       ///< graphics registered to this object
};

struct DisplaySpec {
  int width = 640;  ///< per eye, px
  int height = 480;
  double fovDeg = 30.0;  ///< horizontal field of view per eye
  double ipdMm = 64.0;
  Eigen::Vector3d cameraOffsetMm{0.0, -60.0, 20.0};  ///< camera centre in the eye-midpoint frame, mm
  /// The camera looks this much further down than the eyes, degrees: with the camera above the eyes, its axis then
  /// crosses the line of sight at the working distance (60 mm above, 6.6 deg: ~520 mm).
  double cameraTiltDownDeg = 0.0;
  double latencyFrames = 1.0;  ///< display time = capture time + latencyFrames frame periods
};

/// What the firmware is told about the IMU's mounting and link (its configuration), which may differ from the truth.
struct ImuFirmwareSpec {
  Eigen::Vector3d cameraFromImuYprDeg = Eigen::Vector3d::Zero();  ///< FrameLoopConfig::gyro.cameraFromImu
  double linkDelayUs = 0.0;                                       ///< FrameLoopConfig::imuLinkDelayNs / 1000
};

struct ImuSpec {
  double rateHz = 200.0;
  double gyroNoiseDps = 0.05;    ///< white noise per sample, deg/s
  double accelNoiseMps2 = 0.02;  ///< white noise per sample, m/s^2
  /// The IMU's mounting: its sensor frame S in the camera frame, camera_R_imu = rotationFromYpr(this); the
  /// simulated rate and specific force are expressed in S.
  Eigen::Vector3d cameraFromImuYprDeg = Eigen::Vector3d::Zero();
  Eigen::Vector3d leverArmMm = Eigen::Vector3d::Zero();  ///< the IMU's origin in the camera frame, mm
  /// Extra transfer time of each message beyond linkDelayUs, us: |N(0, sigma)| per message (a message never
  /// arrives faster than the link allows), deterministic from the seed; the line stays first in, first out.
  double timingJitterUs = 0.0;
  double linkDelayUs = 0.0;  ///< fastest transfer from the sample instant to the driver, us
  ImuFirmwareSpec firmware;  ///< defaults to the true mounting and link delay
};

struct RenderSpec {
  RenderOptions options;  ///< supersample, illumination, blur, exposure, noise (seed set per frame)
  Albedos albedos;
  BackgroundTexture texture;
  int clutterCount = 0;  ///< image-space distractors on the background (fixed in the image)
  std::uint64_t clutterSeed = 1;
};

struct SnapshotSpec {
  double tS = 0.0;
  std::string name;  ///< file stem, e.g. "cover"
};

struct Scenario {
  std::string name;
  double durationS = 20.0;
  double frameRateHz = 60.0;
  std::uint64_t seed = 1;             ///< noise seeds derive from it and the frame index
  std::string cameraFormat = "grey";  ///< "grey" or "yuyv": what the sim camera delivers
  CameraModel camera;
  RenderSpec render;
  DisplaySpec display;
  ImuSpec imu;
  CccSpec ccc;
  std::vector<TargetPattern> patterns;
  Trajectory head;  ///< world_T_camera
  Trajectory pc;    ///< world_T_pc
  std::vector<ObjectSpec> objects;
  std::vector<SnapshotSpec> snapshots;
  int gifEvery = 4;           ///< one GIF frame per this many camera frames
  int gifScaleDown = 2;       ///< GIF pixels are this many camera pixels on a side
  double stillWindowS = 1.0;  ///< `still` = head, PC and objects motionless for this long

  int frameCount() const { return int(durationS * frameRateHz + 0.5); }
  /// Capture time of frame k on the virtual clock, ns (exact integer arithmetic from the rate).
  std::uint64_t frameTimeNs(int k) const;
  const TargetPattern* pattern(const std::string& id) const;
};

/// Fills `out` from a parsed file; false with a message naming the offending member.
bool scenarioFromJson(const JsonValue& root, Scenario& out, std::string& error);
/// Reads and parses a scenario file.
bool loadScenario(const std::string& path, Scenario& out, std::string& error);

}  // namespace arreg::sim
