#pragma once
/// @file recording.hpp
/// `arreg-session --record FILE`: the session as a camera-IMU calibration recording (format in
/// docs/imu_calibration.md), the input of `arreg calibrate-imu`. One JSON object a line: first the firmware's IMU
/// configuration, then per frame step the raw IMU samples the frame loop decoded (as imu::ImuSample gives them)
/// followed, when a target was posed, by the first target's measured rotation at capture time, in the lines
/// app/recording_line.hpp formats (the board's `arreg-fw --record` writes the same). Host side.
#include <array>
#include <cstdio>
#include <string>

#include "app/frame_loop.hpp"
#include "app/recording_line.hpp"
#include "app/text_writer.hpp"

namespace arreg::session {

class RecordingWriter {
 public:
  RecordingWriter() = default;
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;
  ~RecordingWriter();

  /// Creates `path` and writes the configuration line; false with a message naming the file.
  bool open(const std::string& path, const app::FrameLoopConfig& config, std::string& error);
  /// The samples and the pose of the loop's last step().
  void step(const app::FrameLoop& loop);
  /// Flushes and closes; false when anything could not be written.
  bool close(std::string& error);

 private:
  /// Writes the line a formatter made (false when it could not be made or written).
  bool write(Status<app::FormatError> formatted, const std::array<char, app::kRecordingLineBytes>& line,
             std::size_t length);
  std::FILE* file_ = nullptr;
  std::string path_;
  bool ok_ = true;
};

}  // namespace arreg::session
