// The calibration recording writer (session/recording.hpp; format in docs/imu_calibration.md).
#include "session/recording.hpp"

#include <cinttypes>

namespace arreg::session {
namespace {

double toReal(Q32 q) { return double(q.raw()) / 4294967296.0; }

void writeSample(std::FILE* f, const imu::ImuSample& s) {
  std::fprintf(f,
               "{\"imu\":{\"arrival_ns\":%" PRIu64 ",\"sample_time_fine\":%" PRIu32 ",\"gyro\":[%.10g,%.10g,%.10g]}}\n",
               s.arrivalNs, s.sampleTimeFine, toReal(s.rateRadPerS[0]), toReal(s.rateRadPerS[1]),
               toReal(s.rateRadPerS[2]));
}

void writePose(std::FILE* f, uint64_t captureNs, const pose::TargetPose& p) {
  std::fprintf(f, "{\"frame_ns\":%" PRIu64 ",\"pattern\":\"%s\",\"R\":[", captureNs, p.id.data());
  for (std::size_t i = 0; i < 9; ++i) std::fprintf(f, i == 0 ? "%.10g" : ",%.10g", toReal(p.R[i / 3][i % 3]));
  std::fputs("]}\n", f);
}

}  // namespace

RecordingWriter::~RecordingWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

bool RecordingWriter::open(const std::string& path, const app::FrameLoopConfig& config, std::string& error) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    error = path + ": cannot create the recording";
    return false;
  }
  std::fprintf(file_, "{\"recording\":{\"imu_link_delay_us\":%.3f,\"camera_from_imu\":[",
               double(config.imuLinkDelayNs) * 1e-3);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& row = config.gyro.cameraFromImu[i];
    std::fprintf(file_, "%s[%.10g,%.10g,%.10g]", i == 0 ? "" : ",", toReal(row[0]), toReal(row[1]), toReal(row[2]));
  }
  std::fputs("]}}\n", file_);
  return true;
}

void RecordingWriter::step(const app::FrameLoop& loop) {
  if (file_ == nullptr) return;
  for (const imu::ImuSample& s : loop.imuSamples()) writeSample(file_, s);
  const app::FrameRecord& r = loop.last();
  if (r.targetCount > 0) writePose(file_, r.captureNs, r.targets[0].measured);
}

bool RecordingWriter::close(std::string& error) {
  if (file_ == nullptr) return true;
  const bool ok = std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (ok && closed) return true;
  error = path_ + ": error writing the recording";
  return false;
}

}  // namespace arreg::session
