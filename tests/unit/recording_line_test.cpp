// The calibration recording's lines (app/recording_line.hpp), as arreg-fw and arreg-session write them: their
// exact text, the buffer-full error, and the round trip through `arreg calibrate-imu`'s reader.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string>

#include "app/recording_line.hpp"
#include "cli/imu_recording.hpp"

namespace arreg::app {
namespace {

/// The formatted line (`n` by reference: it is read after the formatter that sets it has run).
std::string text(Status<FormatError> s, const std::array<char, kRecordingLineBytes>& buf, const std::size_t& n) {
  EXPECT_TRUE(s);
  return std::string(buf.data(), n);
}

TEST(RecordingLine, EachKindPrintsItsDocumentedText) {
  std::array<char, kRecordingLineBytes> buf{};
  std::size_t n = 0;
  const std::array<std::array<Q32, 3>, 3> mount = {
      {{Q32(), Q32::fromInt(-1), Q32()}, {Q32::fromInt(1), Q32(), Q32()}, {Q32(), Q32(), Q32::fromInt(1)}}};
  EXPECT_EQ(text(formatRecordingHeader(3399500, mount, buf.data(), buf.size(), n), buf, n),
            "{\"recording\":{\"imu_link_delay_us\":3399.500,\"camera_from_imu\":[[0.000000000,-1.000000000,"
            "0.000000000],[1.000000000,0.000000000,0.000000000],[0.000000000,0.000000000,1.000000000]]}}\n");
  imu::ImuSample s;
  s.arrivalNs = 1234567890123;
  s.sampleTimeFine = 4000000000u;
  s.rateRadPerS = {Q32::fromRatio(1, 4), Q32::fromRatio(-3, 8), Q32()};
  EXPECT_EQ(text(formatRecordingSample(s, buf.data(), buf.size(), n), buf, n),
            "{\"imu\":{\"arrival_ns\":1234567890123,\"sample_time_fine\":4000000000,\"gyro\":[0.250000000,"
            "-0.375000000,0.000000000]}}\n");
  pose::TargetPose p;
  std::strcpy(p.id.data(), "B");
  p.R = mount;
  EXPECT_EQ(text(formatRecordingPose(16666667, p, buf.data(), buf.size(), n), buf, n),
            "{\"frame_ns\":16666667,\"pattern\":\"B\",\"R\":[0.000000000,-1.000000000,0.000000000,1.000000000,"
            "0.000000000,0.000000000,0.000000000,0.000000000,1.000000000]}\n");
  std::array<char, 40> small{};
  const auto full = formatRecordingPose(16666667, p, small.data(), small.size(), n);
  ASSERT_FALSE(full);
  EXPECT_EQ(full.error(), FormatError::kBufferFull);
}

TEST(RecordingLine, TheCalibrationToolReadsWhatTheFirmwareWrites) {
  std::array<char, kRecordingLineBytes> buf{};
  std::size_t n = 0;
  cli::ImuRecording rec;
  std::string what;
  const std::array<std::array<Q32, 3>, 3> mount = {
      {{Q32(), Q32::fromInt(-1), Q32()}, {Q32::fromInt(1), Q32(), Q32()}, {Q32(), Q32(), Q32::fromInt(1)}}};
  ASSERT_TRUE(formatRecordingHeader(2500000, mount, buf.data(), buf.size(), n));
  ASSERT_TRUE(cli::addRecordingLine(std::string(buf.data(), n - 1), rec, what)) << what;
  EXPECT_TRUE(rec.haveConfig);
  EXPECT_DOUBLE_EQ(rec.linkDelayUs, 2500.0);
  EXPECT_DOUBLE_EQ(rec.cameraFromImu(0, 1), -1.0);
  imu::ImuSample s;
  s.arrivalNs = 5000000;
  s.sampleTimeFine = 50;
  s.rateRadPerS = {Q32::fromRatio(1, 4), Q32(), Q32::fromRatio(-1, 2)};
  ASSERT_TRUE(formatRecordingSample(s, buf.data(), buf.size(), n));
  ASSERT_TRUE(cli::addRecordingLine(std::string(buf.data(), n - 1), rec, what)) << what;
  ASSERT_EQ(rec.samples.size(), 1u);
  EXPECT_EQ(rec.samples[0].arrivalNs, 5000000u);
  EXPECT_EQ(rec.samples[0].sampleTimeFine, 50u);
  EXPECT_DOUBLE_EQ(rec.samples[0].gyroRadPerS.z(), -0.5);
  pose::TargetPose p;
  std::strcpy(p.id.data(), "A");
  p.R = mount;
  ASSERT_TRUE(formatRecordingPose(16666667, p, buf.data(), buf.size(), n));
  ASSERT_TRUE(cli::addRecordingLine(std::string(buf.data(), n - 1), rec, what)) << what;
  ASSERT_EQ(rec.frames.size(), 1u);
  EXPECT_EQ(rec.frames[0].frameNs, 16666667u);
  EXPECT_EQ(rec.frames[0].pattern, "A");
  EXPECT_DOUBLE_EQ(rec.frames[0].R(1, 0), 1.0);
}

}  // namespace
}  // namespace arreg::app
