#include "app/recording_line.hpp"

namespace arreg::app {
namespace {

constexpr int kDecimals = 9;

Status<FormatError> finish(TextWriter& w, std::size_t& length) {
  w.put('\n');
  if (w.full()) return FormatError::kBufferFull;
  length = w.size();
  return Status<FormatError>::ok();
}

}  // namespace

Status<FormatError> formatRecordingHeader(uint64_t imuLinkDelayNs,
                                          const std::array<std::array<Q32, 3>, 3>& cameraFromImu, char* buf,
                                          std::size_t capacity, std::size_t& length) {
  TextWriter w(buf, capacity);
  w.put("{\"recording\":{\"imu_link_delay_us\":");
  w.putUint(imuLinkDelayNs / 1000);
  const uint64_t ns = imuLinkDelayNs % 1000;
  w.put('.');
  w.put(char('0' + ns / 100));
  w.put(char('0' + ns / 10 % 10));
  w.put(char('0' + ns % 10));
  w.put(",\"camera_from_imu\":[");
  for (std::size_t i = 0; i < 3; ++i) {
    if (i != 0) w.put(',');
    w.putQ32Array(cameraFromImu[i].data(), 3, kDecimals, ",");
  }
  w.put("]}}");
  return finish(w, length);
}

Status<FormatError> formatRecordingSample(const imu::ImuSample& s, char* buf, std::size_t capacity,
                                          std::size_t& length) {
  TextWriter w(buf, capacity);
  w.put("{\"imu\":{\"arrival_ns\":");
  w.putUint(s.arrivalNs);
  w.put(",\"sample_time_fine\":");
  w.putUint(s.sampleTimeFine);
  w.put(",\"gyro\":");
  w.putQ32Array(s.rateRadPerS.data(), 3, kDecimals, ",");
  w.put("}}");
  return finish(w, length);
}

Status<FormatError> formatRecordingPose(uint64_t captureNs, const pose::TargetPose& p, char* buf, std::size_t capacity,
                                        std::size_t& length) {
  TextWriter w(buf, capacity);
  w.put("{\"frame_ns\":");
  w.putUint(captureNs);
  w.put(",\"pattern\":");
  w.putJsonString(p.id.data());
  w.put(",\"R\":[");
  for (std::size_t i = 0; i < 9; ++i) {
    if (i != 0) w.put(',');
    w.putQ32(p.R[i / 3][i % 3], kDecimals);
  }
  w.put("]}");
  return finish(w, length);
}

}  // namespace arreg::app
