#include "io/config_files.hpp"

#include <cstdio>
#include <cstring>

#include "config_reader.hpp"
#include "io/file_util.hpp"

namespace arreg::io {

namespace {

using namespace detail;  // NOLINT: the shared reader (config_reader.hpp)

// ---- Target -------------------------------------------------------------------------------------------------------

Status<ConfigError> readCcc(Reader& r, const KeyPath& root, CccGeometry& out) {
  Index ccc = kNone;
  if (auto s = r.member(0, root, "ccc", JsonType::kObject, true, ccc); !s) return s;
  const KeyPath path(root, "ccc");
  if (auto s = r.positive(ccc, path, "inner_radius_mm", out.innerRadiusMm); !s) return s;
  if (auto s = r.positive(ccc, path, "outer_radius_mm", out.outerRadiusMm); !s) return s;
  if (out.innerRadiusMm >= out.outerRadiusMm)
    return r.fail(ConfigError::kInvalidValue, ccc, path, "inner_radius_mm must be smaller than outer_radius_mm");
  return Status<ConfigError>::ok();
}

Status<ConfigError> readPattern(Reader& r, Index p, const KeyPath& path, const TargetModel& sofar, PatternModel& out) {
  if (auto s = r.expectType(p, JsonType::kObject, path); !s) return s;
  Index id = kNone, pts = kNone;
  if (auto s = r.member(p, path, "id", JsonType::kString, true, id); !s) return s;
  if (!r.doc().copyString(id, out.id.data(), out.id.size()) || out.id[0] == '\0') {
    std::array<char, 64> problem{};
    std::snprintf(problem.data(), problem.size(), "id must have 1 to %zu characters", out.id.size() - 1);
    return r.fail(ConfigError::kInvalidValue, id, KeyPath(path, "id"), problem.data());
  }
  for (const PatternModel& other : sofar.patterns)
    if (std::strcmp(other.id.data(), out.id.data()) == 0)
      return r.failWithValue(ConfigError::kInvalidValue, id, KeyPath(path, "id"), "duplicate pattern id");
  if (auto s = r.member(p, path, "points_mm", JsonType::kArray, true, pts); !s) return s;
  const KeyPath ptsPath(path, "points_mm");
  const uint32_t n = r.doc().at(pts).count;
  if (n != out.pointsMm.size()) {
    std::array<char, 64> problem{};
    std::snprintf(problem.data(), problem.size(), "expected exactly 5 points, got %u", unsigned(n));
    return r.fail(ConfigError::kInvalidValue, pts, ptsPath, problem.data());
  }
  for (uint32_t k = 0; k < n; ++k)
    if (auto s = r.point(r.doc().element(pts, k), KeyPath(ptsPath, k), out.pointsMm[k]); !s) return s;
  return Status<ConfigError>::ok();
}

Status<ConfigError> checkCount(Reader& r, Index arr, const KeyPath& path, std::size_t max, const char* what) {
  const uint32_t n = r.doc().at(arr).count;
  if (n <= max) return Status<ConfigError>::ok();
  std::array<char, 80> problem{};
  std::snprintf(problem.data(), problem.size(), "%u %s, at most %zu allowed", unsigned(n), what, max);
  return r.fail(ConfigError::kCapacity, arr, path, problem.data());
}

Status<ConfigError> readTarget(Reader& r, TargetModel& out) {
  const KeyPath root;
  out.patterns.clear();
  out.fiducialsMm.clear();
  if (auto s = r.expectType(0, JsonType::kObject, root); !s) return s;
  if (auto s = readCcc(r, root, out.ccc); !s) return s;
  Index patterns = kNone, fiducials = kNone;
  if (auto s = r.member(0, root, "patterns", JsonType::kArray, true, patterns); !s) return s;
  const KeyPath pPath(root, "patterns");
  if (r.doc().at(patterns).count == 0)
    return r.fail(ConfigError::kInvalidValue, patterns, pPath, "at least one pattern is needed");
  if (auto s = checkCount(r, patterns, pPath, out.patterns.capacity(), "patterns"); !s) return s;
  for (uint32_t k = 0; k < r.doc().at(patterns).count; ++k) {
    PatternModel pattern;
    if (auto s = readPattern(r, r.doc().element(patterns, k), KeyPath(pPath, k), out, pattern); !s) return s;
    if (!out.patterns.push_back(pattern)) return ConfigError::kCapacity;  // checked above
  }
  if (auto s = r.member(0, root, "fiducials_mm", JsonType::kArray, false, fiducials); !s) return s;
  if (fiducials == kNone) return Status<ConfigError>::ok();
  const KeyPath fPath(root, "fiducials_mm");
  if (auto s = checkCount(r, fiducials, fPath, out.fiducialsMm.capacity(), "fiducials"); !s) return s;
  for (uint32_t k = 0; k < r.doc().at(fiducials).count; ++k) {
    Point2 p;
    if (auto s = r.point(r.doc().element(fiducials, k), KeyPath(fPath, k), p); !s) return s;
    if (!out.fiducialsMm.push_back(p)) return ConfigError::kCapacity;  // checked above
  }
  return Status<ConfigError>::ok();
}

// ---- Camera -------------------------------------------------------------------------------------------------------

Status<ConfigError> readCamera(Reader& r, CameraIntrinsics& c) {
  const KeyPath root;
  if (auto s = r.expectType(0, JsonType::kObject, root); !s) return s;
  if (auto s = r.size(0, root, "width", limits::kMaxFrameWidth, c.width); !s) return s;
  if (auto s = r.size(0, root, "height", limits::kMaxFrameHeight, c.height); !s) return s;
  if (auto s = r.positive(0, root, "fx", c.fx); !s) return s;
  if (auto s = r.positive(0, root, "fy", c.fy); !s) return s;
  if (auto s = r.number(0, root, "cx", true, c.cx); !s) return s;
  if (auto s = r.number(0, root, "cy", true, c.cy); !s) return s;
  // The principal point must lie on the sensor (pixel centres 0..width-1; allow the outer pixel edges).
  if (c.cx < Q32::fromRatio(-1, 2) || c.cx > Q32::fromInt(c.width) - Q32::fromRatio(1, 2))
    return r.failWithValue(ConfigError::kInvalidValue, r.doc().find(0, "cx"), KeyPath(root, "cx"),
                           "must lie inside the image");
  if (c.cy < Q32::fromRatio(-1, 2) || c.cy > Q32::fromInt(c.height) - Q32::fromRatio(1, 2))
    return r.failWithValue(ConfigError::kInvalidValue, r.doc().find(0, "cy"), KeyPath(root, "cy"),
                           "must lie inside the image");
  Q32* distortion[] = {&c.k1, &c.k2, &c.p1, &c.p2, &c.k3};
  const char* names[] = {"k1", "k2", "p1", "p2", "k3"};
  for (int k = 0; k < 5; ++k)
    if (auto s = r.number(0, root, names[k], false, *distortion[k]); !s) return s;
  return Status<ConfigError>::ok();
}

}  // namespace

const char* configErrorName(ConfigError e) {
  switch (e) {
    case ConfigError::kFile: return "file";
    case ConfigError::kSyntax: return "syntax";
    case ConfigError::kMissingField: return "missing-field";
    case ConfigError::kWrongType: return "wrong-type";
    case ConfigError::kInvalidValue: return "invalid-value";
    case ConfigError::kCapacity: return "capacity";
  }
  return "unknown";
}

Status<ConfigError> parseCameraJson(const char* name, const char* text, std::size_t length, CameraIntrinsics& out,
                                    ConfigScratch& scratch, ErrorText& msg) {
  if (auto s = parseDocument(name, text, length, scratch, msg); !s) return s;
  Reader r(name, text, scratch.doc, msg);
  CameraIntrinsics c;
  if (auto s = readCamera(r, c); !s) return s;
  out = c;
  return Status<ConfigError>::ok();
}

Status<ConfigError> parseTargetJson(const char* name, const char* text, std::size_t length, TargetModel& out,
                                    ConfigScratch& scratch, ErrorText& msg) {
  if (auto s = parseDocument(name, text, length, scratch, msg); !s) return s;
  Reader r(name, text, scratch.doc, msg);
  return readTarget(r, out);
}

Status<ConfigError> readCameraFile(const char* path, CameraIntrinsics& out, ConfigScratch& scratch, ErrorText& msg) {
  std::size_t length = 0;
  if (auto s = readText(path, scratch, length, msg); !s) return s;
  return parseCameraJson(path, scratch.text.data(), length, out, scratch, msg);
}

Status<ConfigError> readTargetFile(const char* path, TargetModel& out, ConfigScratch& scratch, ErrorText& msg) {
  std::size_t length = 0;
  if (auto s = readText(path, scratch, length, msg); !s) return s;
  return parseTargetJson(path, scratch.text.data(), length, out, scratch, msg);
}

}  // namespace arreg::io
