// The calibration recording reader (cli/imu_recording.hpp).
#include "cli/imu_recording.hpp"

#include <cmath>
#include <fstream>

#include <Eigen/LU>

#include "sim/json.hpp"

namespace arreg::cli {
namespace {

using sim::JsonValue;

/// A non-negative integer below 2^53 (exact in a double).
bool readCount(const JsonValue* v, double max, uint64_t& out) {
  if (v == nullptr || !v->isNumber()) return false;
  const double d = v->number();
  if (!(d >= 0.0) || d > max || d != std::floor(d)) return false;
  out = uint64_t(d);
  return true;
}

bool readNumbers(const JsonValue* v, std::size_t n, double* out) {
  if (v == nullptr || !v->isArray() || v->array().size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!v->array()[i].isNumber() || !std::isfinite(v->array()[i].number())) return false;
    out[i] = v->array()[i].number();
  }
  return true;
}

bool isRotation(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-3 && R.determinant() > 0.0;
}

bool readConfig(const JsonValue& c, ImuRecording& out, std::string& what) {
  const JsonValue* delay = c.find("imu_link_delay_us");
  if (delay != nullptr && (!delay->isNumber() || !(delay->number() >= 0.0))) {
    what = "recording.imu_link_delay_us: expected a number >= 0";
    return false;
  }
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (const JsonValue* m = c.find("camera_from_imu"); m != nullptr) {
    const bool rows = m->isArray() && m->array().size() == 3;
    for (int i = 0; rows && i < 3; ++i) {
      double row[3];
      if (!readNumbers(&m->array()[std::size_t(i)], 3, row)) break;
      R.row(i) << row[0], row[1], row[2];
      if (i == 2 && isRotation(R)) {
        out.cameraFromImu = R;
        m = nullptr;
      }
    }
    if (m != nullptr) {
      what = "recording.camera_from_imu: expected a 3x3 rotation (three rows of three numbers)";
      return false;
    }
  }
  out.haveConfig = true;
  out.linkDelayUs = delay != nullptr ? delay->number() : 0.0;
  return true;
}

bool readSample(const JsonValue& s, ImuRecording& out, std::string& what) {
  RecordedSample r;
  uint64_t ticks = 0;
  double g[3];
  if (!readCount(s.find("arrival_ns"), 9007199254740992.0, r.arrivalNs)) what = "imu.arrival_ns: expected ns >= 0";
  else if (!readCount(s.find("sample_time_fine"), 4294967295.0, ticks))
    what = "imu.sample_time_fine: expected an integer in [0, 2^32)";
  else if (!readNumbers(s.find("gyro"), 3, g)) what = "imu.gyro: expected 3 numbers (rad/s)";
  if (!what.empty()) return false;
  r.sampleTimeFine = uint32_t(ticks);
  r.gyroRadPerS = Eigen::Vector3d(g[0], g[1], g[2]);
  out.samples.push_back(r);
  return true;
}

bool readFrame(const JsonValue& f, ImuRecording& out, std::string& what) {
  RecordedFrame r;
  double m[9];
  if (!readCount(f.find("frame_ns"), 9007199254740992.0, r.frameNs)) what = "frame_ns: expected ns >= 0";
  else if (!readNumbers(f.find("R"), 9, m)) what = "R: expected 9 numbers (row-major rotation)";
  if (!what.empty()) return false;
  r.R << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  if (!isRotation(r.R)) {
    what = "R: not a rotation matrix";
    return false;
  }
  if (const JsonValue* p = f.find("pattern"); p != nullptr && p->isString()) r.pattern = p->string();
  out.frames.push_back(r);
  return true;
}

}  // namespace

bool addRecordingLine(const std::string& text, ImuRecording& out, std::string& what) {
  what.clear();
  JsonValue v;
  std::string error;
  if (!sim::parseJson(text, v, error)) {
    what = "not JSON: " + error;
    return false;
  }
  if (!v.isObject()) {
    what = "expected an object";
    return false;
  }
  if (const JsonValue* c = v.find("recording"); c != nullptr && c->isObject()) return readConfig(*c, out, what);
  if (const JsonValue* s = v.find("imu"); s != nullptr && s->isObject()) return readSample(*s, out, what);
  if (v.find("frame_ns") != nullptr) return readFrame(v, out, what);
  what = "neither a frame (frame_ns, R), an IMU sample (imu) nor the configuration (recording)";
  return false;
}

bool readImuRecording(const std::string& path, ImuRecording& out, std::vector<std::string>& errors) {
  std::ifstream in(path);
  if (!in) {
    errors.push_back(path + ": cannot open");
    return false;
  }
  std::string text, what;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!addRecordingLine(text, out, what)) errors.push_back(path + ":" + std::to_string(line) + ": " + what);
  }
  return true;
}

}  // namespace arreg::cli
