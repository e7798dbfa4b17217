// `arreg calibrate-imu` (cli/calibrate_imu.hpp, cli/imu_recording.hpp, cli/calibrate_imu_command.hpp) on recordings
// made here from a known head motion: exact object-in-camera rotations at 60 Hz and the gyro of an IMU with a
// known mounting at 200 Hz, read by a driver that polls once per frame after a known link delay. The device clock
// is the frame clock, so the true clock offset is zero and the true effective link delay is the smallest lag
// from a sample to the poll that read it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cli/calibrate_imu.hpp"
#include "cli/calibrate_imu_command.hpp"
#include "cli/imu_recording.hpp"
#include "fusion/imu_clock.hpp"
#include "sim/json.hpp"
#include "sim/trajectory.hpp"

namespace arreg::cli {
namespace {

constexpr double kFrameHz = 60.0, kImuHz = 200.0;
const Eigen::Vector3d kMountYprDeg(170.0, 12.0, -25.0);
constexpr double kLinkDelayUs = 2300.0;

sim::Trajectory turns() {
  std::vector<sim::Keyframe> k;
  const double ypr[][3] = {{0, 0, 0},  {0, 0, 0},   {12, 0, 0}, {-12, 0, 0},   {0, 10, 0}, {0, -10, 0},
                           {0, 0, 25}, {0, 0, -25}, {8, 6, 15}, {-8, -6, -15}, {0, 0, 0}};
  for (std::size_t i = 0; i < std::size(ypr); ++i)
    k.push_back({0.4 * double(i), Eigen::Vector3d::Zero(), Eigen::Vector3d(ypr[i][0], ypr[i][1], ypr[i][2])});
  return sim::Trajectory(k);
}

uint64_t frameNs(int k) { return uint64_t(std::llround(double(k) * 1e9 / kFrameHz)); }

/// The recording a session would write for `head` (object at the world origin, fixed).
ImuRecording record(const sim::Trajectory& head, double durationS) {
  ImuRecording rec;
  const Eigen::Matrix3d cameraFromImu = sim::rotationFromYpr(kMountYprDeg);
  const Eigen::Vector3d bias(0.002, -0.001, 0.0015);  // rad/s
  for (int k = 0; double(k) / kFrameHz < durationS; ++k)
    rec.frames.push_back({frameNs(k), "A", head.at(double(frameNs(k)) * 1e-9).R.transpose()});
  for (int j = 0; double(j) / kImuHz < durationS - 0.1; ++j) {
    const double tS = double(j) / kImuHz;
    const uint64_t readyNs = uint64_t(std::llround((tS + kLinkDelayUs * 1e-6) * 1e9));
    int k = int(std::ceil(double(readyNs) * 1e-9 * kFrameHz - 1e-9));
    while (frameNs(k) < readyNs) ++k;
    RecordedSample s;
    s.arrivalNs = frameNs(k);
    s.sampleTimeFine = uint32_t(std::llround(tS * 1e4));
    s.gyroRadPerS = cameraFromImu.transpose() * head.angularVelocityBody(tS) + bias;
    rec.samples.push_back(s);
  }
  return rec;
}

double angleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(a.transpose() * b)).angle() * 180.0 / M_PI;
}

/// Frame minus device clock, us, as the firmware's ImuClock puts it with `linkDelayUs`.
double clockOffsetUs(const ImuRecording& rec, double linkDelayUs) {
  return double(recordedClockOffsetNs(rec, uint64_t(std::llround(linkDelayUs * 1e3)))) * 1e-3;
}

TEST(CalibrateImu, RecoversTheMountingAndTheClockOffset) {
  const sim::Trajectory head = turns();
  const ImuRecording rec = record(head, 4.4);
  ASSERT_GT(std::abs(clockOffsetUs(rec, 0.0)), 2000.0) << "the recording's clock is off before the calibration";
  ImuCalibration c;
  std::string error;
  ASSERT_TRUE(calibrateImu(rec, {}, c, error)) << error;
  EXPECT_LT(angleDeg(c.cameraFromImu, sim::rotationFromYpr(kMountYprDeg)), 0.02);
  EXPECT_LT((c.yprDeg - kMountYprDeg).norm(), 0.03) << c.yprDeg.transpose();
  EXPECT_NEAR(clockOffsetUs(rec, c.linkDelayUs), 0.0, 100.0) << "imu_link_delay_us " << c.linkDelayUs;
  EXPECT_NEAR(c.clockOffsetUs, 0.0, 100.0);
  EXPECT_LT((c.gyroBiasDps - Eigen::Vector3d(0.002, -0.001, 0.0015) * 180.0 / M_PI).norm(), 0.02);
  EXPECT_GT(c.rotationPairs, 100);
}

TEST(CalibrateImu, YprOfARotationRoundTrips) {
  for (const Eigen::Vector3d& ypr :
       {Eigen::Vector3d(170, 12, -25), Eigen::Vector3d(-30, 45, 80), Eigen::Vector3d(0, 0, 0)})
    EXPECT_LT((yprDegFromRotation(sim::rotationFromYpr(ypr)) - ypr).norm(), 1e-9) << ypr.transpose();
}

TEST(CalibrateImu, StillRecordingIsRefused) {
  const ImuRecording rec = record(sim::Trajectory({sim::Keyframe{}}), 2.0);
  ImuCalibration c;
  std::string error;
  EXPECT_FALSE(calibrateImu(rec, {}, c, error));
  EXPECT_NE(error.find("too little motion"), std::string::npos) << error;
}

void writeRecording(const ImuRecording& rec, const std::string& path, const std::vector<std::string>& badLines) {
  std::ofstream out(path);
  out << "{\"recording\":{\"imu_link_delay_us\":0,\"camera_from_imu\":[[1,0,0],[0,1,0],[0,0,1]]}}\n";
  for (const std::string& b : badLines) out << b << "\n";  // lines 2, 3, ...
  std::size_t j = 0;
  char line[512];
  for (const RecordedFrame& f : rec.frames) {
    for (; j < rec.samples.size() && rec.samples[j].arrivalNs <= f.frameNs; ++j) {
      const RecordedSample& s = rec.samples[j];
      std::snprintf(line, sizeof line,
                    "{\"imu\":{\"arrival_ns\":%llu,\"sample_time_fine\":%u,\"gyro\":[%.10g,%.10g,%.10g]}}",
                    (unsigned long long)s.arrivalNs, s.sampleTimeFine, s.gyroRadPerS.x(), s.gyroRadPerS.y(),
                    s.gyroRadPerS.z());
      out << line << "\n";
    }
    out << "{\"frame_ns\":" << f.frameNs << ",\"pattern\":\"A\",\"R\":[";
    for (int i = 0; i < 9; ++i) {
      std::snprintf(line, sizeof line, "%s%.12g", i == 0 ? "" : ",", f.R(i / 3, i % 3));
      out << line;
    }
    out << "]}\n";
  }
}

TEST(CalibrateImuCommand, ReportsBadLinesByNumberAndCalibratesWithTheRest) {
  const std::string path = ::testing::TempDir() + "calibrate_imu_bad.jsonl";
  const std::string outPath = ::testing::TempDir() + "calibrate_imu_bad.json";
  const std::vector<std::string> bad = {"{\"frame_ns\": 5, \"R\": [1, 0, 0]}", "not json",
                                        "{\"imu\": {\"arrival_ns\": -3, \"sample_time_fine\": 0, \"gyro\": [0, 0, 0]}}",
                                        "{\"frame_ns\": 7, \"R\": [2, 0, 0, 0, 1, 0, 0, 0, 1]}", "{\"other\": 1}"};
  writeRecording(record(turns(), 4.4), path, bad);
  ImuRecording rec;
  std::vector<std::string> errors;
  ASSERT_TRUE(readImuRecording(path, rec, errors));
  ASSERT_EQ(errors.size(), bad.size());
  const char* what[] = {"R: expected 9 numbers", "not JSON", "imu.arrival_ns", "not a rotation", "neither"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(errors[i].rfind(path + ":" + std::to_string(i + 2) + ": ", 0), 0u) << errors[i];
    EXPECT_NE(errors[i].find(what[i]), std::string::npos) << errors[i];
  }
  std::string a0 = "--out", a1 = outPath, a2 = path;
  char* argv[] = {a0.data(), a1.data(), a2.data()};
  EXPECT_EQ(calibrateImuCommand(3, argv), 1) << "bad lines: exit 1, the calibration still written";
  std::ifstream in(outPath);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  sim::JsonValue json;
  std::string error;
  ASSERT_TRUE(sim::parseJson(text, json, error)) << error << "\n" << text;
  const sim::JsonValue* R = json.find("camera_from_imu");
  ASSERT_TRUE(R != nullptr && R->isArray() && R->array().size() == 3);
  const Eigen::Matrix3d truth = sim::rotationFromYpr(kMountYprDeg);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(R->array()[std::size_t(i)].array()[std::size_t(j)].number(), truth(i, j), 1e-3);
  const sim::JsonValue* delay = json.find("imu_link_delay_us");
  ASSERT_TRUE(delay != nullptr && delay->isNumber());
  EXPECT_NEAR(clockOffsetUs(rec, delay->number()), 0.0, 100.0);
}

TEST(CalibrateImuCommand, UsageErrorsExitTwo) {
  std::string a0 = "--min-speed-dps", a1 = "fast", missing = "/nonexistent/recording.jsonl";
  char* bad[] = {a0.data(), a1.data()};
  EXPECT_EQ(calibrateImuCommand(2, bad), 2);
  char* none[] = {missing.data()};
  EXPECT_EQ(calibrateImuCommand(1, none), 2);
}

}  // namespace
}  // namespace arreg::cli
