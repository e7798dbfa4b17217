#include "sim/imu_session.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/rng.hpp"

namespace arreg::sim {
namespace {

constexpr double kGravityMps2 = 9.80665;
constexpr double kDegToRad = std::numbers::pi / 180.0;

/// z-up model world from the scenario world (y down): (x, y, z) -> (x, z, -y), a proper rotation.
Eigen::Matrix3d zUpFromScenario() {
  Eigen::Matrix3d c;
  c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return c;
}

ImuTriadErrors drawErrors(Rng& rng, double biasSigma, double scaleSigma, double noiseSigma, double range) {
  ImuTriadErrors e;
  for (int i = 0; i < 3; ++i) e.bias[i] = biasSigma * rng.normal();
  for (int i = 0; i < 3; ++i) e.scaleError[i] = scaleSigma * rng.normal();
  e.noiseSigma = noiseSigma;
  e.range = range;
  return e;
}

}  // namespace

ImuMount imuMount(const ImuSpec& spec) {
  ImuMount m;
  if (!spec.cameraFromImuYprDeg.isZero(0.0)) m.cameraFromImu = rotationFromYpr(spec.cameraFromImuYprDeg);
  m.leverArmMm = spec.leverArmMm;
  return m;
}

namespace {

/// Body-frame angular acceleration of the head, rad/s^2 (central difference of the body rate).
Eigen::Vector3d angularAccelerationBody(const Trajectory& head, double tS) {
  constexpr double kStepS = 1e-3;
  return (head.angularVelocityBody(tS + kStepS) - head.angularVelocityBody(tS - kStepS)) / (2.0 * kStepS);
}

/// Acceleration of a point fixed at r (mm, body frame) relative to the body origin, in the body frame, mm/s^2.
Eigen::Vector3d leverArmAcceleration(const Trajectory& head, double tS, const Eigen::Vector3d& rMm) {
  const Eigen::Vector3d w = head.angularVelocityBody(tS);
  return angularAccelerationBody(head, tS).cross(rMm) + w.cross(w.cross(rMm));
}

}  // namespace

ImuTrajectory headImuTrajectory(const Trajectory& head, const ImuMount& mount) {
  return [&head, mount](double tS) {
    const Eigen::Matrix3d c = zUpFromScenario();
    const Eigen::Matrix3d worldFromHead = head.at(tS).R;
    ImuTruth truth;
    truth.orientationWorldFromSensor = Eigen::Quaterniond(c * worldFromHead).normalized();
    truth.angularVelocityWorldRadPerS = c * worldFromHead * head.angularVelocityBody(tS);
    truth.linearAccelerationWorldMps2 = c * head.accelerationParent(tS) * 1e-3;  // mm/s^2 -> m/s^2
    if (mount.aligned()) return truth;
    truth.orientationWorldFromSensor = Eigen::Quaterniond(c * worldFromHead * mount.cameraFromImu).normalized();
    const Eigen::Vector3d armMmps2 = leverArmAcceleration(head, tS, mount.leverArmMm);
    truth.linearAccelerationWorldMps2 = c * (head.accelerationParent(tS) + worldFromHead * armMmps2) * 1e-3;
    return truth;
  };
}

ImuModelConfig mtiConfig(const ImuSpec& spec, std::uint64_t seed) {
  ImuModelConfig cfg;
  cfg.outputRateHz = spec.rateHz > 0 ? spec.rateHz : 100.0;
  cfg.gravityMps2 = kGravityMps2;
  const double rootRate = std::sqrt(cfg.outputRateHz);
  const double gyroSigmaDps = std::max(kMtiGyroNoiseDensityDpsRtHz * rootRate, spec.gyroNoiseDps);
  const double accelSigma = std::max(kMtiAccelNoiseDensityGRtHz * rootRate * kGravityMps2, spec.accelNoiseMps2);
  Rng rng(seed ^ 0x4d5469ull);  // "MTi": the error draws are their own stream, apart from the sample noise
  cfg.gyro = drawErrors(rng, 0.1 * kDegToRad, 0.002, gyroSigmaDps * kDegToRad, kMtiGyroRangeDps * kDegToRad);
  cfg.accel = drawErrors(rng, 5e-3 * kGravityMps2, 0.002, accelSigma, kMtiAccelRangeG * kGravityMps2);
  cfg.format = xbus::RealFormat::kFp1632;
  cfg.seed = seed;
  return cfg;
}

}  // namespace arreg::sim
