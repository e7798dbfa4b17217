#pragma once
/// @file imu_recording.hpp
/// Reads a camera-IMU calibration recording (JSON lines, format in docs/imu_calibration.md; written by
/// `arreg-session --record`): the optional configuration line, the frames' measured object-in-camera rotations
/// on the frame clock and the raw IMU samples as the parser gave them. A line that cannot be read is reported as
/// "FILE:LINE: what" and skipped; the rest is kept. Host only (double, heap).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace arreg::cli {

struct RecordedFrame {
  uint64_t frameNs = 0;                             ///< capture time, frame clock
  std::string pattern;                              ///< which target ("" when the line has none)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< measured object-in-camera rotation
};

struct RecordedSample {
  uint64_t arrivalNs = 0;                                 ///< imu::ImuSample::arrivalNs
  uint32_t sampleTimeFine = 0;                            ///< imu::ImuSample::sampleTimeFine, 10 kHz ticks
  Eigen::Vector3d gyroRadPerS = Eigen::Vector3d::Zero();  ///< IMU frame
};

struct ImuRecording {
  bool haveConfig = false;   ///< the "recording" line was present
  double linkDelayUs = 0.0;  ///< the link delay the recording firmware was configured with
  Eigen::Matrix3d cameraFromImu = Eigen::Matrix3d::Identity();  ///< its configured mounting
  std::vector<RecordedFrame> frames;
  std::vector<RecordedSample> samples;
};

/// Adds line `text` to `out`; false with `what` when it is not one of the three kinds or a member is wrong.
bool addRecordingLine(const std::string& text, ImuRecording& out, std::string& what);

/// Reads `path`. False only when the file cannot be opened (`errors` then holds that message); bad lines go to
/// `errors` as "path:line: what" and are skipped.
bool readImuRecording(const std::string& path, ImuRecording& out, std::vector<std::string>& errors);

}  // namespace arreg::cli
