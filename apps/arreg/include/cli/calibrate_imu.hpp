#pragma once
/// @file calibrate_imu.hpp
/// Camera-IMU calibration from a recording (cli/imu_recording.hpp, docs/imu_calibration.md): the rotation taking
/// IMU-frame vectors to the camera frame and the clock offset, from the camera's rotation rate seen by vision
/// against the gyro. Host only (double, Eigen).
///
/// Method. The samples go on the frame clock with fusion::ImuClock, as in the firmware, configured with the
/// recording's link delay (or the caller's). Consecutive frames k-1, k of one world-fixed target give the camera's
/// mean rate over [t_{k-1}, t_k]: w_cam = -log(R_k R_{k-1}^T) / dt (the target turns the other way in the camera).
/// The gyro's mean over the same interval, shifted by d (a sample's true time is its clock time + d), comes from
/// its piecewise-linear rate. d: a scan of the misfit of |w_cam| against |w_gyro| (invariant to the rotation),
/// then golden-section refinements of the vector misfit. Rotation: Kabsch/Wahba by SVD on the pairs whose speed
/// is above a threshold, alternating with the gyro bias (the mean of gyro - R^T w_cam over every pair).
/// The corrected link delay is configured - d: with it ImuClock puts the samples at their true times.
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "cli/imu_recording.hpp"

namespace arreg::cli {

struct ImuCalibrationOptions {
  double linkDelayUs = -1.0;    ///< the ImuClock's link delay; < 0: the recording's (0 without one)
  double minSpeedDps = 10.0;    ///< pairs slower than this do not enter the rotation
  double maxShiftMs = 100.0;    ///< the time shift is searched in +-this
  double maxFrameGapMs = 50.0;  ///< two frames further apart do not form a pair
};

struct ImuCalibration {
  Eigen::Matrix3d cameraFromImu = Eigen::Matrix3d::Identity();  ///< v_camera = cameraFromImu * v_imu
  Eigen::Vector3d yprDeg = Eigen::Vector3d::Zero();             ///< cameraFromImu = Ry(yaw) Rx(pitch) Rz(roll)
  double shiftUs = 0.0;  ///< d: true sample time = ImuClock time (configured delay) + d
  double configuredLinkDelayUs = 0.0;
  double linkDelayUs = 0.0;    ///< configured - d: the value to configure
  double clockOffsetUs = 0.0;  ///< frame clock - device clock with that value
  Eigen::Vector3d gyroBiasDps = Eigen::Vector3d::Zero();
  double residualRmsDps = 0.0;  ///< |w_cam - R (w_gyro - bias)| over the rotation pairs
  int pairs = 0;                ///< frame pairs with gyro cover
  int rotationPairs = 0;        ///< of those, faster than minSpeedDps
};

/// Estimates the calibration; false with a message when the recording has too little motion or data.
bool calibrateImu(const ImuRecording& rec, const ImuCalibrationOptions& opt, ImuCalibration& out, std::string& error);

/// The offset, frame minus device clock, ns, that the firmware's fusion::ImuClock holds after every sample of `rec`
/// with `linkDelayNs` configured.
int64_t recordedClockOffsetNs(const ImuRecording& rec, uint64_t linkDelayNs);

/// [yaw, pitch, roll] in degrees of R = Ry(yaw) Rx(pitch) Rz(roll) (the scenario files' convention).
Eigen::Vector3d yprDegFromRotation(const Eigen::Matrix3d& R);

/// The configuration keys as one JSON object: "camera_from_imu" (rows), "imu_link_delay_us", and the figures
/// under "calibration".
std::string calibrationJson(const ImuCalibration& c);

}  // namespace arreg::cli
