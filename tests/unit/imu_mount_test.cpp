// The simulated IMU's mounting and link (sim/imu_session.hpp, sim/imu_stream.hpp, the scenario's `imu` block) and
// the firmware configuration built from it (session/firmware_setup.hpp), against analytic ground truth: a yaw
// turn's smoothstep profile gives the head's rate and angular acceleration in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "session/firmware_setup.hpp"
#include "sim/imu_model.hpp"
#include "sim/imu_session.hpp"
#include "sim/imu_stream.hpp"
#include "sim/json.hpp"
#include "sim/scenario.hpp"

namespace arreg::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTurnDeg = 40.0, kTurnS = 0.6;  // one yaw turn from t = 0 to t = kTurnS

Trajectory yawTurn() {
  return Trajectory({Keyframe{0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                     Keyframe{kTurnS, Eigen::Vector3d::Zero(), Eigen::Vector3d(kTurnDeg, 0.0, 0.0)}});
}

/// The turn's body rate and angular acceleration at u = t / kTurnS: angle = kTurnDeg * (3u^2 - 2u^3), about +y.
Eigen::Vector3d turnRate(double u) { return Eigen::Vector3d(0.0, kTurnDeg * kDeg * (6 * u - 6 * u * u) / kTurnS, 0.0); }
Eigen::Vector3d turnAcceleration(double u) {
  return Eigen::Vector3d(0.0, kTurnDeg * kDeg * (6 - 12 * u) / (kTurnS * kTurnS), 0.0);
}

ImuMount mount(const Eigen::Vector3d& yprDeg, const Eigen::Vector3d& armMm) {
  ImuMount m;
  m.cameraFromImu = rotationFromYpr(yprDeg);
  m.leverArmMm = armMm;
  return m;
}

TEST(ImuMount, RotatedGyroIsTheCameraRateInTheImuAxes) {
  const Trajectory head = yawTurn();
  const ImuMount m = mount({180.0, 10.0, -20.0}, Eigen::Vector3d::Zero());
  const ImuTrajectory imu = headImuTrajectory(head, m);
  for (double u : {0.2, 0.5, 0.8}) {
    const Eigen::Vector3d gyro = ImuModel::sensorRate(imu(u * kTurnS));
    EXPECT_LT((m.cameraFromImu * gyro - turnRate(u)).norm(), 1e-6) << "u " << u;
    EXPECT_NEAR(gyro.norm(), turnRate(u).norm(), 1e-6);
  }
  EXPECT_NEAR(turnRate(0.5).norm() / kDeg, 100.0, 1e-9) << "the README's 40 deg in 0.6 s peaks at 100 deg/s";
}

TEST(ImuMount, LeverArmAddsTheCentripetalAccelerationInAConstantRateInstant) {
  // At mid-turn the angular acceleration is zero: the arm adds w x (w x r) only, here 120 mm * w^2 along +z.
  const Trajectory head = yawTurn();
  const Eigen::Vector3d arm(0.0, 20.0, -120.0);
  const ImuMount rotated = mount({180.0, 10.0, 0.0}, arm), centred = mount({180.0, 10.0, 0.0}, Eigen::Vector3d::Zero());
  const double t = 0.5 * kTurnS;
  const Eigen::Vector3d withArm = ImuModel::sensorSpecificForce(headImuTrajectory(head, rotated)(t), 9.80665);
  const Eigen::Vector3d atCentre = ImuModel::sensorSpecificForce(headImuTrajectory(head, centred)(t), 9.80665);
  const double w = turnRate(0.5).y();
  const Eigen::Vector3d centripetalCamera(0.0, 0.0, 120.0 * w * w * 1e-3);  // m/s^2: towards the axis
  EXPECT_LT((rotated.cameraFromImu * (withArm - atCentre) - centripetalCamera).norm(), 1e-4);
  EXPECT_NEAR(centripetalCamera.z(), 0.3655, 1e-3) << "0.12 m x (1.745 rad/s)^2";
}

TEST(ImuMount, LeverArmAddsTheTangentialAccelerationWhileTheRateChanges) {
  const Trajectory head = yawTurn();
  const Eigen::Vector3d arm(30.0, 20.0, -120.0);
  const double u = 0.25, t = u * kTurnS;
  const Eigen::Vector3d withArm =
      ImuModel::sensorSpecificForce(headImuTrajectory(head, mount(Eigen::Vector3d::Zero(), arm))(t), 9.80665);
  const Eigen::Vector3d atCentre = ImuModel::sensorSpecificForce(headImuTrajectory(head, {})(t), 9.80665);
  const Eigen::Vector3d w = turnRate(u), dw = turnAcceleration(u);
  const Eigen::Vector3d expected = (dw.cross(arm) + w.cross(w.cross(arm))) * 1e-3;
  EXPECT_LT((withArm - atCentre - expected).norm(), 2e-4) << (withArm - atCentre).transpose();
  EXPECT_GT(dw.cross(arm).norm() * 1e-3, 0.7) << "a tangential term of 0.72 m/s^2 at a quarter of the turn";
}

TEST(ImuMount, AlignedMountKeepsTheUnmountedTruth) {
  const Trajectory head = yawTurn();
  const ImuTruth a = headImuTrajectory(head)(0.3), b = headImuTrajectory(head, imuMount(ImuSpec{}))(0.3);
  EXPECT_EQ(a.angularVelocityWorldRadPerS, b.angularVelocityWorldRadPerS);
  EXPECT_EQ(a.linearAccelerationWorldMps2, b.linearAccelerationWorldMps2);
  EXPECT_EQ(a.orientationWorldFromSensor.coeffs(), b.orientationWorldFromSensor.coeffs());
}

TEST(ImuLink, TheLinkDelayShowsInTheArrivalTimes) {
  const Trajectory head = yawTurn();
  ImuSpec spec;
  spec.linkDelayUs = 2500.0;
  ImuStreamGenerator gen(head, spec, 7, 1.0);
  const std::vector<std::uint64_t>& arrival = gen.arrivalTimesNs();
  ASSERT_EQ(arrival.size(), 200u);
  for (std::size_t k = 0; k < arrival.size(); ++k) ASSERT_EQ(arrival[k], k * 5000000 + 2500000) << k;
  std::array<std::uint8_t, 4096> buf{};
  EXPECT_EQ(gen.generate(2499999, buf.data(), buf.size()), 0u) << "the first sample is on the line until 2.5 ms";
  EXPECT_GT(gen.generate(2500000, buf.data(), buf.size()), 0u);
  EXPECT_EQ(gen.samplesEmitted(), 1u);
  EXPECT_EQ(gen.generate(7499999, buf.data(), buf.size()), 0u) << "sample 1 (5 ms) arrives at 7.5 ms";
  EXPECT_GT(gen.generate(7500000, buf.data(), buf.size()), 0u);
  EXPECT_EQ(gen.samplesEmitted(), 2u);
}

TEST(ImuLink, JitterIsAHalfGaussianExtraDelayInOrderAndReproducible) {
  const Trajectory head = yawTurn();
  ImuSpec spec;
  spec.linkDelayUs = 1000.0;
  spec.timingJitterUs = 200.0;
  ImuStreamGenerator gen(head, spec, 11, 20.0), again(head, spec, 11, 20.0), other(head, spec, 12, 20.0);
  const std::vector<std::uint64_t>& arrival = gen.arrivalTimesNs();
  double sum = 0.0, sumSq = 0.0;
  for (std::size_t k = 0; k < arrival.size(); ++k) {
    const double extraUs = (double(arrival[k]) - double(k) * 5e6) * 1e-3 - spec.linkDelayUs;
    ASSERT_GE(extraUs, -0.001) << "never faster than the link";
    if (k > 0) {
      ASSERT_GE(arrival[k], arrival[k - 1]);
    }
    sum += extraUs;
    sumSq += extraUs * extraUs;
  }
  const double n = double(arrival.size());
  ASSERT_EQ(n, 4000.0);
  // |N(0, s)|: mean s sqrt(2 / pi) = 159.6 us, RMS s = 200 us; 4000 draws give about 1.5 % either way.
  EXPECT_NEAR(sum / n, 200.0 * std::sqrt(2.0 / std::numbers::pi), 6.0);
  EXPECT_NEAR(std::sqrt(sumSq / n), 200.0, 6.0);
  EXPECT_EQ(arrival, again.arrivalTimesNs());
  EXPECT_NE(arrival, other.arrivalTimesNs());
}

Scenario parse(const std::string& imuBlock) {
  const std::string text =
      R"({"patterns": [], "head": {"keyframes": [{"t_s": 0}]}, "objects": [], "imu": )" + imuBlock + "}";
  JsonValue root;
  std::string error;
  EXPECT_TRUE(parseJson(text, root, error)) << error;
  Scenario s;
  EXPECT_TRUE(scenarioFromJson(root, s, error)) << error;
  return s;
}

TEST(ImuScenario, FirmwareValuesDefaultToTheTrueOnesAndMayDiffer) {
  const Scenario s = parse(R"({"camera_from_imu_ypr_deg": [180, 10, 0], "lever_arm_mm": [0, 20, -120],
                               "timing_jitter_us": 150, "link_delay_us": 3000})");
  EXPECT_EQ(s.imu.cameraFromImuYprDeg, Eigen::Vector3d(180, 10, 0));
  EXPECT_EQ(s.imu.leverArmMm, Eigen::Vector3d(0, 20, -120));
  EXPECT_EQ(s.imu.timingJitterUs, 150.0);
  EXPECT_EQ(s.imu.firmware.cameraFromImuYprDeg, s.imu.cameraFromImuYprDeg);
  EXPECT_EQ(s.imu.firmware.linkDelayUs, 3000.0);
  const Scenario wrong = parse(R"({"camera_from_imu_ypr_deg": [180, 10, 0], "link_delay_us": 3000,
                                   "firmware": {"camera_from_imu_ypr_deg": [0, 0, 0], "link_delay_us": 500}})");
  EXPECT_EQ(wrong.imu.firmware.cameraFromImuYprDeg, Eigen::Vector3d::Zero());
  EXPECT_EQ(wrong.imu.firmware.linkDelayUs, 500.0);
  const Scenario plain = parse("{}");
  EXPECT_TRUE(imuMount(plain.imu).aligned());
  EXPECT_EQ(plain.imu.linkDelayUs, 0.0);
}

TEST(ImuScenario, TheFirmwareIsConfiguredWithTheScenariosFirmwareValues) {
  Scenario s = parse(R"({"camera_from_imu_ypr_deg": [0, 0, 0], "link_delay_us": 3000,
                         "firmware": {"camera_from_imu_ypr_deg": [170, 12, -25], "link_delay_us": 1234.5}})");
  auto setup = std::make_unique<session::FirmwareSetup>();
  std::string error;
  ASSERT_TRUE(session::buildFirmwareSetup(s, *setup, error)) << error;
  EXPECT_EQ(setup->loop.imuLinkDelayNs, 1234500u);
  const Eigen::Matrix3d R = rotationFromYpr({170, 12, -25});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(session::toDouble(setup->loop.gyro.cameraFromImu[std::size_t(i)][std::size_t(j)]), R(i, j), 1e-9);
  const Scenario plain = parse("{}");
  ASSERT_TRUE(session::buildFirmwareSetup(plain, *setup, error)) << error;
  EXPECT_EQ(setup->loop.imuLinkDelayNs, 0u);
  EXPECT_EQ(setup->loop.gyro.cameraFromImu, fusion::identity3<Q32>());
}

}  // namespace
}  // namespace arreg::sim
