#include "sim/scenario.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace arreg::sim {

std::uint64_t Scenario::frameTimeNs(int k) const {
  // Rates like 60 Hz do not divide 1e9: round k * 1e9 / rate per frame instead of accumulating a rounded period.
  return std::uint64_t(std::llround(double(k) * 1e9 / frameRateHz));
}

const TargetPattern* Scenario::pattern(const std::string& id) const {
  for (const auto& p : patterns)
    if (p.id == id) return &p;
  return nullptr;
}

namespace {

/// Reads members of one object, remembering the path for error messages.
class Reader {
 public:
  Reader(const JsonValue* v, std::string path, std::string& error) : v_(v), path_(std::move(path)), error_(error) {}

  bool ok() const { return error_.empty(); }
  bool has(const char* key) const { return v_ != nullptr && v_->find(key) != nullptr; }
  const JsonValue* get(const char* key) const { return v_ == nullptr ? nullptr : v_->find(key); }
  std::string path(const char* key) const { return path_ + "." + key; }

  void fail(const std::string& where, const std::string& what) {
    if (error_.empty()) error_ = where + ": " + what;
  }
  double num(const char* key, double fallback) {
    const JsonValue* m = get(key);
    if (m == nullptr) return fallback;
    if (!m->isNumber()) fail(path(key), "expected a number");
    return m->number();
  }
  std::string str(const char* key, const std::string& fallback) {
    const JsonValue* m = get(key);
    if (m == nullptr) return fallback;
    if (!m->isString()) fail(path(key), "expected a string");
    return m->string();
  }
  /// A fixed-length number array (2 or 3 entries).
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const JsonValue* m, const std::string& where) {
    Eigen::Matrix<double, N, 1> out = Eigen::Matrix<double, N, 1>::Zero();
    if (m == nullptr || !m->isArray() || int(m->array().size()) != N) {
      fail(where, "expected an array of " + std::to_string(N) + " numbers");
      return out;
    }
    for (int i = 0; i < N; ++i) {
      if (!m->array()[std::size_t(i)].isNumber()) fail(where, "expected numbers");
      out[i] = m->array()[std::size_t(i)].number();
    }
    return out;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const char* key, const Eigen::Matrix<double, N, 1>& fallback) {
    return has(key) ? vec<N>(get(key), path(key)) : fallback;
  }
  template <int N>
  std::vector<Eigen::Matrix<double, N, 1>> vecList(const char* key) {
    std::vector<Eigen::Matrix<double, N, 1>> out;
    const JsonValue* m = get(key);
    if (m == nullptr) return out;
    if (!m->isArray()) {
      fail(path(key), "expected an array");
      return out;
    }
    for (std::size_t i = 0; i < m->array().size(); ++i)
      out.push_back(vec<N>(&m->array()[i], path(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  Reader child(const char* key) { return Reader(get(key), path(key), error_); }
  Reader element(const JsonValue* v, const std::string& where) { return Reader(v, where, error_); }
  /// Calls f(Reader) for each element of the array member `key` (absent = none).
  template <typename F>
  void each(const char* key, F&& f) {
    const JsonValue* m = get(key);
    if (m == nullptr) return;
    if (!m->isArray()) {
      fail(path(key), "expected an array");
      return;
    }
    for (std::size_t i = 0; i < m->array().size(); ++i)
      f(element(&m->array()[i], path(key) + "[" + std::to_string(i) + "]"));
  }
  const JsonValue* value() const { return v_; }

 private:
  const JsonValue* v_;
  std::string path_;
  std::string& error_;
};

Trajectory readTrajectory(Reader r) {
  std::vector<Keyframe> keys;
  r.each("keyframes", [&](Reader k) {
    Keyframe key;
    key.tS = k.num("t_s", 0.0);
    key.positionMm = k.vec<3>("position_mm", Eigen::Vector3d::Zero());
    key.yprDeg = k.vec<3>("ypr_deg", Eigen::Vector3d::Zero());
    if (!keys.empty() && key.tS < keys.back().tS) k.fail(k.path("t_s"), "keyframe times must not decrease");
    keys.push_back(key);
  });
  if (keys.empty()) r.fail(r.path("keyframes"), "expected at least one keyframe");
  return Trajectory(std::move(keys));
}

OverlayPrimitiveSpec readPrimitive(Reader r) {
  using K = OverlayPrimitiveSpec::Kind;
  OverlayPrimitiveSpec p;
  const std::string kind = r.str("kind", "");
  if (kind == "line") p.kind = K::kLine;
  else if (kind == "arrow") p.kind = K::kArrow;
  else if (kind == "outline") p.kind = K::kOutline;
  else if (kind == "rectangle") p.kind = K::kRectangle;
  else if (kind == "circle") p.kind = K::kCircle;
  else if (kind == "label") p.kind = K::kLabel;
  else r.fail(r.path("kind"), "expected line, arrow, outline, rectangle, circle or label");
  p.pointsMm = r.vecList<3>("points_mm");
  p.sizeMm = r.num("size_mm", 0.0);
  p.size2Mm = r.num("size2_mm", 0.0);
  p.sides = int(r.num("sides", 24));
  p.text = r.str("text", "");
  const std::size_t need = p.kind == K::kLine || p.kind == K::kArrow ? 2 : p.kind == K::kOutline ? 2 : 1;
  if (p.pointsMm.size() < need) r.fail(r.path("points_mm"), "too few points for a " + kind);
  return p;
}

ObjectSpec readObject(Reader r) {
  ObjectSpec o;
  o.name = r.str("name", "");
  o.patternId = r.str("pattern", "");
  o.fiducialsMm = r.vecList<2>("fiducials_mm");
  o.poseInPc = r.has("pose_in_pc") ? readTrajectory(r.child("pose_in_pc")) : Trajectory({Keyframe{}});
  o.visibleFromS = r.num("visible_from_s", 0.0);
  o.visibleUntilS = r.num("visible_until_s", std::numeric_limits<double>::infinity());
  r.each("overlay", [&](Reader p) { o.overlay.push_back(readPrimitive(p)); });
  return o;
}

void readCamera(Reader r, CameraModel& c) {
  c.width = int(r.num("width", c.width));
  c.height = int(r.num("height", c.height));
  if (r.has("fov_deg")) {
    c.fx = c.fy = (c.width / 2.0) / std::tan(r.num("fov_deg", 44.0) * std::numbers::pi / 360.0);
  }
  c.fx = r.num("fx", c.fx);
  c.fy = r.num("fy", c.fy);
  c.cx = r.num("cx", (c.width - 1) / 2.0);
  c.cy = r.num("cy", (c.height - 1) / 2.0);
  c.k1 = r.num("k1", 0.0);
  c.k2 = r.num("k2", 0.0);
  c.p1 = r.num("p1", 0.0);
  c.p2 = r.num("p2", 0.0);
  c.k3 = r.num("k3", 0.0);
}

void readRender(Reader r, RenderSpec& s) {
  RenderOptions& o = s.options;
  o.supersample = int(r.num("supersample", 2));
  o.blurSigmaPx = r.num("blur_sigma_px", 0.0);
  o.noiseSigma = r.num("noise_sigma", 0.0);
  o.exposure.gain = r.num("gain", 1.0);
  o.exposure.offset = r.num("offset", 0.0);
  o.illumination.gradient = r.num("illumination_gradient", 0.0);
  o.illumination.directionDeg = r.num("illumination_direction_deg", 0.0);
  o.illumination.vignette = r.num("vignette", 0.0);
  s.albedos.white = r.num("albedo_white", s.albedos.white);
  s.albedos.black = r.num("albedo_black", s.albedos.black);
  s.albedos.background = r.num("albedo_background", s.albedos.background);
  s.texture.amplitude = r.num("texture_amplitude", 0.0);
  s.texture.seed = std::uint64_t(r.num("texture_seed", 7));
  s.clutterCount = int(r.num("clutter_count", 0));
  s.clutterSeed = std::uint64_t(r.num("clutter_seed", 1));
}

void readDisplay(Reader r, DisplaySpec& d) {
  d.width = int(r.num("width", d.width));
  d.height = int(r.num("height", d.height));
  d.fovDeg = r.num("fov_deg", d.fovDeg);
  d.ipdMm = r.num("ipd_mm", d.ipdMm);
  d.cameraOffsetMm = r.vec<3>("camera_offset_mm", d.cameraOffsetMm);
  d.latencyFrames = r.num("latency_frames", d.latencyFrames);
  d.cameraTiltDownDeg = r.num("camera_tilt_down_deg", d.cameraTiltDownDeg);
}

void readImu(Reader r, ImuSpec& imu) {
  imu.rateHz = r.num("rate_hz", imu.rateHz);
  imu.gyroNoiseDps = r.num("gyro_noise_dps", imu.gyroNoiseDps);
  imu.accelNoiseMps2 = r.num("accel_noise_mps2", imu.accelNoiseMps2);
  imu.cameraFromImuYprDeg = r.vec<3>("camera_from_imu_ypr_deg", imu.cameraFromImuYprDeg);
  imu.leverArmMm = r.vec<3>("lever_arm_mm", imu.leverArmMm);
  imu.timingJitterUs = r.num("timing_jitter_us", imu.timingJitterUs);
  imu.linkDelayUs = r.num("link_delay_us", imu.linkDelayUs);
  if (imu.timingJitterUs < 0.0 || imu.linkDelayUs < 0.0)
    r.fail(r.path("link_delay_us"), "link_delay_us and timing_jitter_us must be >= 0");
  Reader fw = r.child("firmware");
  imu.firmware.cameraFromImuYprDeg = fw.vec<3>("camera_from_imu_ypr_deg", imu.cameraFromImuYprDeg);
  imu.firmware.linkDelayUs = fw.num("link_delay_us", imu.linkDelayUs);
  if (imu.firmware.linkDelayUs < 0.0) fw.fail(fw.path("link_delay_us"), "must be >= 0");
}

void readPatterns(Reader r, Scenario& s) {
  r.each("patterns", [&](Reader p) {
    TargetPattern tp;
    tp.id = p.str("id", "");
    const auto pts = p.vecList<2>("points_mm");
    if (pts.size() != 5) p.fail(p.path("points_mm"), "expected 5 points P0..P4");
    for (std::size_t i = 0; i < 5 && i < pts.size(); ++i) tp.pointsMm[i] = pts[i];
    s.patterns.push_back(tp);
  });
}

}  // namespace

bool scenarioFromJson(const JsonValue& root, Scenario& s, std::string& error) {
  error.clear();
  if (!root.isObject()) {
    error = "scenario: expected an object";
    return false;
  }
  Reader r(&root, "scenario", error);
  s.name = r.str("name", "unnamed");
  s.durationS = r.num("duration_s", s.durationS);
  s.frameRateHz = r.num("frame_rate_hz", s.frameRateHz);
  s.seed = std::uint64_t(r.num("seed", 1));
  s.cameraFormat = r.str("camera_format", "grey");
  if (s.cameraFormat != "grey" && s.cameraFormat != "yuyv") r.fail(r.path("camera_format"), "grey or yuyv");
  readCamera(r.child("camera"), s.camera);
  readRender(r.child("render"), s.render);
  readDisplay(r.child("display"), s.display);
  readImu(r.child("imu"), s.imu);
  Reader ccc = r.child("ccc");
  s.ccc.innerRadiusMm = ccc.num("inner_radius_mm", s.ccc.innerRadiusMm);
  s.ccc.outerRadiusMm = ccc.num("outer_radius_mm", s.ccc.outerRadiusMm);
  readPatterns(r, s);
  s.head = readTrajectory(r.child("head"));
  s.pc = r.has("pc") ? readTrajectory(r.child("pc")) : Trajectory({Keyframe{}});
  r.each("objects", [&](Reader o) { s.objects.push_back(readObject(o)); });
  r.each("snapshots", [&](Reader o) { s.snapshots.push_back({o.num("t_s", 0.0), o.str("name", "snapshot")}); });
  Reader out = r.child("outputs");
  s.gifEvery = int(out.num("gif_every", s.gifEvery));
  s.gifScaleDown = int(out.num("gif_scale_down", s.gifScaleDown));
  s.stillWindowS = r.num("still_window_s", s.stillWindowS);
  for (const auto& o : s.objects)
    if (s.pattern(o.patternId) == nullptr) r.fail("scenario.objects", "object " + o.name + ": unknown pattern");
  if (s.frameRateHz <= 0.0 || s.durationS <= 0.0) r.fail("scenario", "duration_s and frame_rate_hz must be > 0");
  if (s.gifEvery < 1 || s.gifScaleDown < 1) r.fail("scenario.outputs", "gif_every and gif_scale_down must be >= 1");
  return error.empty();
}

bool loadScenario(const std::string& path, Scenario& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  JsonValue root;
  if (!parseJson(text.str(), root, error)) {
    error = path + ": " + error;
    return false;
  }
  if (!scenarioFromJson(root, out, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

}  // namespace arreg::sim
