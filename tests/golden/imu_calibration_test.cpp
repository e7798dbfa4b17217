// `arreg calibrate-imu` on a simulated session (sim/scenarios/imu_calibration.json): the IMU is mounted behind
// and tilted (camera_from_imu_ypr_deg [170, 12, -25]) with a 3 ms link delay and arrival jitter, while the
// firmware believes it aligned with no delay. The session is run with --record's writer; the estimator must give
// the true rotation within 0.2 deg and, configured into fusion::ImuClock, a clock offset within 1 ms of the truth
// (zero: the simulated device clock is the frame clock). Rendered frames and the firmware's pose, about 10 s.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "cli/calibrate_imu.hpp"
#include "cli/imu_recording.hpp"
#include "fusion/imu_clock.hpp"
#include "session/session_runner.hpp"
#include "sim/scenario.hpp"

namespace arreg {
namespace {

/// Frame minus device clock, us, as the firmware's ImuClock puts it with `linkDelayUs`.
double clockOffsetUs(const cli::ImuRecording& rec, double linkDelayUs) {
  return double(cli::recordedClockOffsetNs(rec, uint64_t(std::llround(linkDelayUs * 1e3)))) * 1e-3;
}

TEST(ImuCalibrationSession, RecoversTheMountingAndTheClockOffsetFromASimulatedRecording) {
  sim::Scenario scenario;
  std::string error;
  ASSERT_TRUE(sim::loadScenario(ARREG_IMU_CALIBRATION_SCENARIO, scenario, error)) << error;
  const Eigen::Matrix3d trueR = sim::rotationFromYpr(scenario.imu.cameraFromImuYprDeg);
  ASSERT_GT(Eigen::AngleAxisd(trueR).angle(), 1.0) << "the scenario's mounting is not the identity";
  ASSERT_NE(scenario.imu.linkDelayUs, scenario.imu.firmware.linkDelayUs);
  session::SessionOptions options;
  options.writeImages = options.writeGif = options.writeReport = false;
  options.recordPath = ::testing::TempDir() + "imu_calibration_recording.jsonl";
  session::SessionResult result;
  ASSERT_TRUE(session::runSession(scenario, options, result, error)) << error;

  cli::ImuRecording rec;
  std::vector<std::string> errors;
  ASSERT_TRUE(cli::readImuRecording(options.recordPath, rec, errors));
  EXPECT_TRUE(errors.empty()) << errors.front();
  ASSERT_TRUE(rec.haveConfig);
  EXPECT_EQ(rec.linkDelayUs, scenario.imu.firmware.linkDelayUs);
  EXPECT_GT(rec.frames.size(), 400u);
  EXPECT_GT(std::abs(clockOffsetUs(rec, rec.linkDelayUs)), 2000.0) << "the firmware's clock is off";

  cli::ImuCalibration c;
  ASSERT_TRUE(cli::calibrateImu(rec, {}, c, error)) << error;
  const double angleDeg = Eigen::AngleAxisd(Eigen::Matrix3d(c.cameraFromImu.transpose() * trueR)).angle() * 180 / M_PI;
  const double offsetUs = clockOffsetUs(rec, c.linkDelayUs);
  std::printf(
      "estimated ypr [%.3f, %.3f, %.3f] deg, true [%.1f, %.1f, %.1f]: %.3f deg off; imu_link_delay_us %.1f "
      "(true link %.0f): clock offset %.1f us; residual %.2f deg/s, %d pairs\n",
      c.yprDeg.x(), c.yprDeg.y(), c.yprDeg.z(), scenario.imu.cameraFromImuYprDeg.x(),
      scenario.imu.cameraFromImuYprDeg.y(), scenario.imu.cameraFromImuYprDeg.z(), angleDeg, c.linkDelayUs,
      scenario.imu.linkDelayUs, offsetUs, c.residualRmsDps, c.rotationPairs);
  EXPECT_LT(angleDeg, 0.2);
  EXPECT_LT(std::abs(offsetUs), 1000.0);
  EXPECT_NEAR(c.clockOffsetUs, offsetUs, 1.0) << "the tool's own figure agrees with the ImuClock";
}

}  // namespace
}  // namespace arreg
