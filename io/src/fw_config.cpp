#include "io/fw_config.hpp"

#include <cstring>

#include "config_reader.hpp"

namespace arreg::io {
namespace {

using hal::BoardSpec;
using hal::CameraFormatChoice;
using hal::CameraSpec;
using hal::DisplayLayout;
using hal::DisplaySpec;
using hal::GpioLineSpec;
using hal::ImuSpec;
using hal::kMaxCameraBuffers;
using hal::kSerialBauds;
using namespace detail;  // NOLINT: the shared reader (config_reader.hpp)

/// Reads the members of one config object; all helpers leave the default in place when an optional key is absent.
class FwReader {
 public:
  FwReader(Reader& r) : r_(r) {}

  Status<ConfigError> integer(Index obj, const KeyPath& p, const char* key, int64_t min, int64_t max, int64_t& out) {
    Q32 v = Q32::fromInt(out);
    if (auto s = r_.number(obj, p, key, false, v); !s) return s;
    const Index i = r_.doc().find(obj, key);
    if (i == kNone) return Status<ConfigError>::ok();
    if ((v.raw() & kFracMask) != 0)
      return r_.failWithValue(ConfigError::kWrongType, i, KeyPath(p, key), "expected an integer");
    if (v.floorToInt() < min || v.floorToInt() > max) {
      std::array<char, 80> msg{};
      std::snprintf(msg.data(), msg.size(), "must be between %lld and %lld", (long long)min, (long long)max);
      return r_.failWithValue(ConfigError::kInvalidValue, i, KeyPath(p, key), msg.data());
    }
    out = v.floorToInt();
    return Status<ConfigError>::ok();
  }
  template <typename T>
  Status<ConfigError> integerAs(Index obj, const KeyPath& p, const char* key, int64_t min, int64_t max, T& out) {
    int64_t v = int64_t(out);
    if (auto s = integer(obj, p, key, min, max, v); !s) return s;
    out = T(v);
    return Status<ConfigError>::ok();
  }

  /// A non-empty string that fits `out`.
  template <std::size_t N>
  Status<ConfigError> string(Index obj, const KeyPath& p, const char* key, bool required, std::array<char, N>& out) {
    Index i = kNone;
    if (auto s = r_.member(obj, p, key, JsonType::kString, required, i); !s) return s;
    if (i == kNone) return Status<ConfigError>::ok();
    if (!r_.doc().copyString(i, out.data(), out.size()) || out[0] == '\0')
      return r_.failWithValue(ConfigError::kInvalidValue, i, KeyPath(p, key), "must be a non-empty string that fits");
    return Status<ConfigError>::ok();
  }

  /// One of `names` (nullptr-terminated); `out` = its index.
  Status<ConfigError> choice(Index obj, const KeyPath& p, const char* key, const char* const* names, int& out,
                             const char* problem) {
    Index i = kNone;
    if (auto s = r_.member(obj, p, key, JsonType::kString, false, i); !s) return s;
    if (i == kNone) return Status<ConfigError>::ok();
    for (int k = 0; names[k] != nullptr; ++k)
      if (r_.doc().stringEquals(i, names[k])) {
        out = k;
        return Status<ConfigError>::ok();
      }
    return r_.failWithValue(ConfigError::kInvalidValue, i, KeyPath(p, key), problem);
  }

  /// An optional object member: `out` = kNone when absent.
  Status<ConfigError> object(Index obj, const KeyPath& p, const char* key, Index& out) {
    return r_.member(obj, p, key, JsonType::kObject, false, out);
  }

  /// [a, b, c] of numbers.
  Status<ConfigError> vec3(Index i, const KeyPath& p, std::array<Q32, 3>& out) {
    if (auto s = r_.expectType(i, JsonType::kArray, p); !s) return s;
    if (r_.doc().at(i).count != 3) return r_.failWithValue(ConfigError::kInvalidValue, i, p, "expected 3 numbers");
    for (uint32_t k = 0; k < 3; ++k) {
      const Index e = r_.doc().element(i, k);
      if (auto s = r_.expectType(e, JsonType::kNumber, KeyPath(p, k)); !s) return s;
      out[k] = r_.doc().at(e).number;
    }
    return Status<ConfigError>::ok();
  }

  /// An optional boolean.
  Status<ConfigError> boolean(Index obj, const KeyPath& p, const char* key, bool& out) {
    Index i = kNone;
    if (auto s = r_.member(obj, p, key, JsonType::kBool, false, i); !s) return s;
    if (i != kNone) out = r_.doc().at(i).boolean;
    return Status<ConfigError>::ok();
  }

  /// An optional number that must not be negative.
  Status<ConfigError> nonNegative(Index obj, const KeyPath& p, const char* key, Q32& out) {
    if (auto s = r_.number(obj, p, key, false, out); !s) return s;
    if (out.raw() < 0)
      return r_.failWithValue(ConfigError::kInvalidValue, r_.doc().find(obj, key), KeyPath(p, key),
                              "must not be negative");
    return Status<ConfigError>::ok();
  }

  /// An optional 3 x 3 matrix, rows of numbers.
  Status<ConfigError> mat3(Index obj, const KeyPath& p, const char* key, std::array<std::array<Q32, 3>, 3>& out) {
    const Index i = r_.doc().find(obj, key);
    if (i == kNone) return Status<ConfigError>::ok();
    const KeyPath mp(p, key);
    if (auto s = r_.expectType(i, JsonType::kArray, mp); !s) return s;
    if (r_.doc().at(i).count != 3) return r_.failWithValue(ConfigError::kInvalidValue, i, mp, "expected 3 rows");
    for (uint32_t k = 0; k < 3; ++k)
      if (auto s = vec3(r_.doc().element(i, k), KeyPath(mp, k), out[k]); !s) return s;
    return Status<ConfigError>::ok();
  }

  Reader& r() { return r_; }

 private:
  Reader& r_;
};

Status<ConfigError> readCameraSpec(FwReader& f, CameraSpec& c) {
  Index cam = kNone;
  const KeyPath root, p(root, "camera");
  if (auto s = f.r().member(0, root, "camera", JsonType::kObject, true, cam); !s) return s;
  if (auto s = f.string(cam, p, "device", true, c.device); !s) return s;
  if (auto s = f.integerAs(cam, p, "input", -1, 255, c.input); !s) return s;
  static constexpr const char* kFormats[] = {"auto", "grey", "yuyv", nullptr};
  int format = int(c.format);
  if (auto s = f.choice(cam, p, "format", kFormats, format, "expected \"auto\", \"grey\" or \"yuyv\""); !s) return s;
  c.format = CameraFormatChoice(format);
  if (auto s = f.integerAs(cam, p, "width", 1, limits::kMaxFrameWidth, c.width); !s) return s;
  if (auto s = f.integerAs(cam, p, "height", 1, limits::kMaxFrameHeight, c.height); !s) return s;
  if (auto s = f.integerAs(cam, p, "fps", 1, 1000, c.fps); !s) return s;
  if (auto s = f.integerAs(cam, p, "buffers", 2, kMaxCameraBuffers, c.buffers); !s) return s;
  return f.integerAs(cam, p, "open_timeout_ms", 0, 3600000, c.openTimeoutMs);
}

Status<ConfigError> readImuSpec(FwReader& f, ImuSpec& imu) {
  Index obj = kNone;
  const KeyPath root, p(root, "imu");
  if (auto s = f.object(0, root, "imu", obj); !s || obj == kNone) return s;
  imu.used = true;
  if (auto s = f.string(obj, p, "port", true, imu.port); !s) return s;
  if (auto s = f.integerAs(obj, p, "baud", 1, 4000000, imu.baud); !s) return s;
  bool supported = false;
  for (uint32_t b : kSerialBauds) supported = supported || b == imu.baud;
  if (!supported)
    return f.r().failWithValue(ConfigError::kInvalidValue, f.r().doc().find(obj, "baud"), KeyPath(p, "baud"),
                               "not a standard serial rate (9600, 19200, 38400, 57600, 115200, 230400, ... 4000000)");
  static constexpr const char* kProtocols[] = {"xbus", nullptr};
  int protocol = 0;
  return f.choice(obj, p, "protocol", kProtocols, protocol, "expected \"xbus\" (Xsens MTData2)");
}

Status<ConfigError> readLine(FwReader& f, Index gpio, const KeyPath& gp, const char* key, GpioLineSpec& line) {
  Index obj = kNone;
  if (auto s = f.object(gpio, gp, key, obj); !s || obj == kNone) return s;
  const KeyPath p(gp, key);
  line.used = true;
  const JsonDocument& d = f.r().doc();
  if (d.find(obj, "name") != kNone) {
    if (d.find(obj, "chip") != kNone || d.find(obj, "line") != kNone)
      return f.r().fail(ConfigError::kInvalidValue, obj, p, "give either \"name\" or \"chip\" and \"line\", not both");
    return f.string(obj, p, "name", true, line.name);
  }
  if (auto s = f.string(obj, p, "chip", true, line.chip); !s) return s;
  if (d.find(obj, "line") == kNone) {
    return f.r().fail(ConfigError::kMissingField, obj, p, "missing \"line\"");
  }
  return f.integerAs(obj, p, "line", 0, 65535, line.line);
}

Status<ConfigError> readGpio(FwReader& f, BoardSpec& b) {
  Index gpio = kNone;
  const KeyPath root, p(root, "gpio");
  if (auto s = f.object(0, root, "gpio", gpio); !s || gpio == kNone) return s;
  if (auto s = readLine(f, gpio, p, "status_led", b.statusLed); !s) return s;
  if (auto s = readLine(f, gpio, p, "camera_trigger", b.cameraTrigger); !s) return s;
  return readLine(f, gpio, p, "input", b.input);
}

Status<ConfigError> readDisplay(FwReader& f, DisplaySpec& d) {
  Index obj = kNone, devices = kNone;
  const KeyPath root, p(root, "display");
  if (auto s = f.object(0, root, "display", obj); !s || obj == kNone) return s;
  d.used = true;
  if (auto s = f.r().member(obj, p, "devices", JsonType::kArray, true, devices); !s) return s;
  const KeyPath dp(p, "devices");
  const uint32_t n = f.r().doc().at(devices).count;
  if (n < 1 || n > 2) return f.r().fail(ConfigError::kInvalidValue, devices, dp, "expected 1 or 2 devices");
  d.deviceCount = int(n);
  for (uint32_t k = 0; k < n; ++k) {
    const Index e = f.r().doc().element(devices, k);
    if (auto s = f.r().expectType(e, JsonType::kString, KeyPath(dp, k)); !s) return s;
    if (!f.r().doc().copyString(e, d.devices[k].data(), d.devices[k].size()) || d.devices[k][0] == '\0')
      return f.r().failWithValue(ConfigError::kInvalidValue, e, KeyPath(dp, k), "must be a non-empty path that fits");
  }
  static constexpr const char* kLayouts[] = {"side_by_side", "two_devices", nullptr};
  int layout = 0;
  if (auto s = f.choice(obj, p, "layout", kLayouts, layout, "expected \"side_by_side\" or \"two_devices\""); !s)
    return s;
  d.layout = DisplayLayout(layout);
  if ((d.layout == DisplayLayout::kTwoDevices) != (n == 2))
    return f.r().fail(ConfigError::kInvalidValue, obj, p,
                      "\"side_by_side\" takes one device, \"two_devices\" takes two");
  if (auto s = f.integerAs(obj, p, "eye_width", 1, limits::kMaxDisplayWidth, d.eyeWidth); !s) return s;
  return f.integerAs(obj, p, "eye_height", 1, limits::kMaxDisplayHeight, d.eyeHeight);
}

/// A rotation's rows must be unit vectors at right angles (within 1e-3: six printed decimals).
Status<ConfigError> checkRotation(FwReader& f, const std::array<std::array<Q32, 3>, 3>& m) {
  const Q32 tolerance = Q32::fromRatio(1, 1000);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      const Q32 dot = m[i][0] * m[j][0] + m[i][1] * m[j][1] + m[i][2] * m[j][2];
      const Q32 off = dot - (i == j ? Q32::fromInt(1) : Q32());
      if (off > tolerance || off < -tolerance)
        return f.r().failWithValue(ConfigError::kInvalidValue, f.r().doc().find(0, "camera_from_imu"),
                                   KeyPath(KeyPath(), "camera_from_imu"), "not a rotation (rows must be orthonormal)");
    }
  return Status<ConfigError>::ok();
}

Status<ConfigError> readDeadReckoning(FwReader& f, Index fusion, const KeyPath& fp, FusionSpec& fs) {
  Index obj = kNone;
  if (auto s = f.object(fusion, fp, "dead_reckoning", obj); !s || obj == kNone) return s;
  const KeyPath p(fp, "dead_reckoning");
  if (auto s = f.nonNegative(obj, p, "draw_bound_px", fs.drawBoundPx); !s) return s;
  if (auto s = f.nonNegative(obj, p, "hold_bound_px", fs.holdBoundPx); !s) return s;
  Q32 maxS = Q32(int(fs.maxDeadReckoningMs)) / Q32::fromInt(1000);
  if (auto s = f.nonNegative(obj, p, "max_s", maxS); !s) return s;
  if (maxS > Q32::fromInt(60))
    return f.r().failWithValue(ConfigError::kInvalidValue, f.r().doc().find(obj, "max_s"), KeyPath(p, "max_s"),
                               "must be between 0 and 60");
  fs.maxDeadReckoningMs = uint32_t((maxS * Q32::fromInt(1000)).floorToInt());
  if (const Index i = f.r().doc().find(obj, "pivot_mm"); i != kNone)
    if (auto s = f.vec3(i, KeyPath(p, "pivot_mm"), fs.pivotMm); !s) return s;
  if (auto s = f.nonNegative(obj, p, "pivot_error_mm", fs.pivotErrorMm); !s) return s;
  if (auto s = f.nonNegative(obj, p, "bias_dps", fs.biasDps); !s) return s;
  return f.nonNegative(obj, p, "scale", fs.scale);
}

Status<ConfigError> readFusion(FwReader& f, FusionSpec& fs) {
  const KeyPath root, p(root, "fusion");
  if (auto s = f.mat3(0, root, "camera_from_imu", fs.cameraFromImu); !s) return s;
  if (f.r().doc().find(0, "camera_from_imu") != kNone)
    if (auto s = checkRotation(f, fs.cameraFromImu); !s) return s;
  if (auto s = f.integerAs(0, root, "imu_link_delay_us", 0, 1000000, fs.imuLinkDelayUs); !s) return s;
  Index obj = kNone;
  if (auto s = f.object(0, root, "fusion", obj); !s || obj == kNone) return s;
  if (auto s = f.boolean(obj, p, "inertial_prediction", fs.inertialPrediction); !s) return s;
  if (auto s = f.boolean(obj, p, "inertial_windows", fs.inertialWindows); !s) return s;
  if (auto s = f.integerAs(obj, p, "exposure_mid_offset_us", -100000, 100000, fs.exposureMidOffsetUs); !s) return s;
  if (f.r().doc().find(obj, "display_latency_ms") != kNone) {
    if (auto s = f.nonNegative(obj, p, "display_latency_ms", fs.displayLatencyMs); !s) return s;
    if (fs.displayLatencyMs > Q32::fromInt(100))
      return f.r().failWithValue(ConfigError::kInvalidValue, f.r().doc().find(obj, "display_latency_ms"),
                                 KeyPath(p, "display_latency_ms"), "must be between 0 and 100");
    fs.haveDisplayLatency = true;
  }
  return readDeadReckoning(f, obj, p, fs);
}

Status<ConfigError> readStereo(FwReader& f, StereoSpec& st) {
  Index obj = kNone;
  const KeyPath root, p(root, "stereo");
  if (auto s = f.object(0, root, "stereo", obj); !s || obj == kNone) return s;
  Reader& r = f.r();
  if (auto s = r.number(obj, p, "ipd_mm", false, st.ipdMm); !s) return s;
  if (st.ipdMm.raw() < 0)
    return r.failWithValue(ConfigError::kInvalidValue, r.doc().find(obj, "ipd_mm"), KeyPath(p, "ipd_mm"),
                           "must not be negative");
  if (const Index i = r.doc().find(obj, "camera_offset_mm"); i != kNone)
    if (auto s = f.vec3(i, KeyPath(p, "camera_offset_mm"), st.cameraOffsetMm); !s) return s;
  if (const Index i = r.doc().find(obj, "eye_from_camera_r"); i != kNone) {
    const KeyPath rp(p, "eye_from_camera_r");
    if (auto s = r.expectType(i, JsonType::kArray, rp); !s) return s;
    if (r.doc().at(i).count != 3) return r.failWithValue(ConfigError::kInvalidValue, i, rp, "expected 3 rows");
    for (uint32_t k = 0; k < 3; ++k)
      if (auto s = f.vec3(r.doc().element(i, k), KeyPath(rp, k), st.eyeFromCameraR[k]); !s) return s;
  }
  if (r.doc().find(obj, "tan_half_fov_x") != kNone) {
    if (auto s = r.positive(obj, p, "tan_half_fov_x", st.tanHalfFovX); !s) return s;
    st.haveTanHalfFovX = true;
  }
  if (r.doc().find(obj, "near_mm") != kNone) return r.positive(obj, p, "near_mm", st.nearMm);
  return Status<ConfigError>::ok();
}

/// `rel` against the folder of `configPath` ("dir/rel"); absolute paths are kept.
Status<ConfigError> resolve(Reader& r, const char* configPath, const char* key,
                            std::array<char, limits::kMaxPathBytes>& out) {
  std::array<char, limits::kMaxPathBytes> rel{};
  const KeyPath root;
  Index i = kNone;
  if (auto s = r.member(0, root, key, JsonType::kString, true, i); !s) return s;
  if (!r.doc().copyString(i, rel.data(), rel.size()) || rel[0] == '\0')
    return r.failWithValue(ConfigError::kInvalidValue, i, KeyPath(root, key), "must be a non-empty path that fits");
  const char* slash = std::strrchr(configPath, '/');
  const int dirLength = rel[0] == '/' || slash == nullptr ? 0 : int(slash - configPath + 1);
  const int n = std::snprintf(out.data(), out.size(), "%.*s%s", dirLength, configPath, rel.data());
  if (n < 0 || std::size_t(n) >= out.size())
    return r.failWithValue(ConfigError::kInvalidValue, i, KeyPath(root, key), "path too long");
  return Status<ConfigError>::ok();
}

Status<ConfigError> readAll(Reader& r, const char* name, FwConfig& c) {
  FwReader f(r);
  const KeyPath root;
  if (auto s = r.expectType(0, JsonType::kObject, root); !s) return s;
  if (auto s = readCameraSpec(f, c.board.camera); !s) return s;
  if (auto s = resolve(r, name, "intrinsics", c.intrinsicsPath); !s) return s;
  if (auto s = resolve(r, name, "target", c.targetPath); !s) return s;
  if (auto s = readImuSpec(f, c.board.imu); !s) return s;
  if (auto s = readGpio(f, c.board); !s) return s;
  if (auto s = readDisplay(f, c.board.display); !s) return s;
  if (auto s = readStereo(f, c.stereo); !s) return s;
  Index log = kNone;
  if (auto s = f.object(0, root, "log", log); !s) return s;
  if (log != kNone)
    if (auto s = f.integerAs(log, KeyPath(root, "log"), "stats_every_frames", 0, 1000000, c.statsEveryFrames); !s)
      return s;
  static const char* const kTracking[] = {"off", "seeds", "windows", nullptr};
  int tracking = int(c.tracking);
  if (auto s = f.choice(0, root, "tracking", kTracking, tracking, "expected \"off\", \"seeds\" or \"windows\""); !s)
    return s;
  c.tracking = TrackingChoice(tracking);
  if (auto s = readFusion(f, c.fusion); !s) return s;
  return f.integerAs(0, root, "retry_period_ms", 0, 600000, c.board.retryPeriodMs);
}

}  // namespace

Status<ConfigError> parseFwConfigJson(const char* name, const char* text, std::size_t length, FwConfig& out,
                                      ConfigScratch& scratch, ErrorText& msg) {
  if (auto s = parseDocument(name, text, length, scratch, msg); !s) return s;
  Reader r(name, text, scratch.doc, msg);
  static FwConfig c;  // 9 KB of paths: static, init time only, not reentrant (like the scratch)
  c = FwConfig{};
  if (auto s = readAll(r, name, c); !s) return s;
  out = c;
  return Status<ConfigError>::ok();
}

Status<ConfigError> readFwConfig(const char* path, FwConfig& out, ConfigScratch& scratch, ErrorText& msg) {
  std::size_t length = 0;
  if (auto s = readText(path, scratch, length, msg); !s) return s;
  return parseFwConfigJson(path, scratch.text.data(), length, out, scratch, msg);
}

}  // namespace arreg::io
