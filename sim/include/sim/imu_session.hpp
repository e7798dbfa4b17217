#pragma once
/// @file imu_session.hpp
/// The scenario's IMU as the device: the head trajectory seen by an Xsens MTi 1-series IMU rigidly mounted with
/// the head camera (by default sensor frame S = camera frame: x right, y down, z forward, at the camera centre;
/// the scenario may rotate and displace it, ImuMount), through sim::ImuModel, so the
/// simulated serial line carries the real Xbus MTData2 bytes the firmware's parser reads. Host only (double).
///
/// Device figures (Xsens, "MTi 1-series Data Sheet", document MT0512P, section 2 "Sensor specifications"; check
/// against the revision of the part fitted):
///   gyroscope      full range +-2000 deg/s, noise density 0.007 deg/s/sqrt(Hz), in-run bias stability 10 deg/h
///   accelerometer  full range +-16 g, noise density 120 ug/sqrt(Hz)
///   output rate    MTData2 at the configured rate (the scenario's `imu.rate_hz`, 100 Hz by default for the model)
/// Per-sample noise sigma = density * sqrt(rate); the scenario's `imu.gyro_noise_dps` / `accel_noise_mps2`
/// override it when given larger. Turn-on bias and scale error are not in the data sheet's calibrated figures:
/// the model draws them once per session from the seed (bias sigma 0.1 deg/s and 5 mg, scale sigma 0.2 %), the
/// residuals a factory-calibrated unit leaves, so a consumer must not assume a perfect sensor.
#include <cstdint>

#include "sim/imu_model.hpp"
#include "sim/scenario.hpp"
#include "sim/trajectory.hpp"

namespace arreg::sim {

inline constexpr double kMtiGyroRangeDps = 2000.0;
inline constexpr double kMtiGyroNoiseDensityDpsRtHz = 0.007;
inline constexpr double kMtiAccelRangeG = 16.0;
inline constexpr double kMtiAccelNoiseDensityGRtHz = 120e-6;

/// Where the IMU sits on the head: its sensor axes and origin in the camera frame (scenario `imu` block:
/// `camera_from_imu_ypr_deg`, `lever_arm_mm`). The default is the unit aligned with the camera at its centre.
struct ImuMount {
  Eigen::Matrix3d cameraFromImu = Eigen::Matrix3d::Identity();  ///< v_camera = cameraFromImu * v_imu
  Eigen::Vector3d leverArmMm = Eigen::Vector3d::Zero();         ///< IMU origin in the camera frame, mm
  bool aligned() const { return cameraFromImu == Eigen::Matrix3d::Identity() && leverArmMm.isZero(0.0); }
};
ImuMount imuMount(const ImuSpec& spec);

/// The truth an IMU on the head sees: the scenario world (y down) expressed in the model's z-up world. The
/// sensor's orientation is the head's times cameraFromImu; its acceleration is the head's plus the rigid-body
/// terms of the lever arm r (camera frame): a = a_head + R (dw/dt x r + w x (w x r)), w the body rate.
/// `head` must outlive the returned callable.
ImuTrajectory headImuTrajectory(const Trajectory& head, const ImuMount& mount = {});

/// The MTi model configuration for a scenario's IMU spec (figures above), errors drawn from `seed`.
ImuModelConfig mtiConfig(const ImuSpec& spec, std::uint64_t seed);

}  // namespace arreg::sim
