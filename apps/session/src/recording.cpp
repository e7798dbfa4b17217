// The calibration recording writer (session/recording.hpp; the lines are app/recording_line.hpp's).
#include "session/recording.hpp"

#include <array>

#include "app/recording_line.hpp"

namespace arreg::session {

RecordingWriter::~RecordingWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

bool RecordingWriter::write(Status<app::FormatError> formatted, const std::array<char, app::kRecordingLineBytes>& line,
                            std::size_t length) {
  return formatted && std::fwrite(line.data(), 1, length, file_) == length;
}

bool RecordingWriter::open(const std::string& path, const app::FrameLoopConfig& config, std::string& error) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    error = path + ": cannot create the recording";
    return false;
  }
  std::array<char, app::kRecordingLineBytes> line{};
  std::size_t n = 0;
  const auto header =
      app::formatRecordingHeader(config.imuLinkDelayNs, config.gyro.cameraFromImu, line.data(), line.size(), n);
  ok_ = write(header, line, n);
  return true;
}

void RecordingWriter::step(const app::FrameLoop& loop) {
  if (file_ == nullptr) return;
  std::array<char, app::kRecordingLineBytes> line{};
  std::size_t n = 0;
  for (const imu::ImuSample& s : loop.imuSamples()) {
    const auto formatted = app::formatRecordingSample(s, line.data(), line.size(), n);
    ok_ = write(formatted, line, n) && ok_;
  }
  const app::FrameRecord& r = loop.last();
  if (r.targetCount == 0) return;
  const auto formatted = app::formatRecordingPose(r.captureNs, r.targets[0].measured, line.data(), line.size(), n);
  ok_ = write(formatted, line, n) && ok_;
}

bool RecordingWriter::close(std::string& error) {
  if (file_ == nullptr) return true;
  const bool ok = ok_ && std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (ok && closed) return true;
  error = path_ + ": error writing the recording";
  return false;
}

}  // namespace arreg::session
