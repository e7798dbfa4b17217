#pragma once
/// @file config_files.hpp
/// The camera file and the target file: JSON read with json_reader.hpp into the shared models of core/geometry.hpp.
///
/// Camera file: {"width": 640, "height": 480, "fx": 800, "fy": 780, "cx": 320.5, "cy": 240.5} and optionally
/// "k1", "k2", "p1", "p2", "k3" (OpenCV radial-tangential distortion; absent = 0).
/// Target file: {"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12},
///               "patterns": [{"id": "A", "points_mm": [[x, y] x 5]}, ...], "fiducials_mm": [[x, y], ...]}
/// with "fiducials_mm" optional. Unknown keys are allowed and ignored (forward compatible); everything named here
/// is checked for presence, type and range. Every error message is "<file>: byte <offset>: <key path>: <problem>",
/// e.g. "target.json: byte 140: patterns[1].points_mm: expected exactly 5 points, got 4".
/// Init-time only: reads the file with stdio into the caller's scratch (no heap).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "io/error_text.hpp"
#include "io/json_reader.hpp"

namespace arreg::io {

enum class ConfigError : uint8_t {
  kFile,          ///< cannot open or read the file, not a regular file, larger than kMaxConfigFileBytes
  kSyntax,        ///< not valid JSON (message has the byte offset of the problem)
  kMissingField,  ///< a required key is absent
  kWrongType,     ///< a key has the wrong JSON type (or a non-integer where an integer is needed)
  kInvalidValue,  ///< out of range: zero/negative focal length, inner >= outer radius, 4 points, duplicate id ...
  kCapacity,      ///< more patterns or fiducials than limits.hpp allows
};

/// A short stable name: "file", "syntax", "missing-field", "wrong-type", "invalid-value", "capacity".
const char* configErrorName(ConfigError e);

/// Working memory for reading one config file (about 100 KiB): make it static. Reused by every call.
struct ConfigScratch {
  std::array<char, limits::kMaxConfigFileBytes> text{};
  JsonDocument doc;
};

/// Reads the camera file `path` into `out`. `out` is written only on success.
[[nodiscard]] Status<ConfigError> readCameraFile(const char* path, CameraIntrinsics& out, ConfigScratch& scratch,
                                                 ErrorText& msg);
/// Reads the target file `path` into `out`. On error `out`'s contents are unspecified.
[[nodiscard]] Status<ConfigError> readTargetFile(const char* path, TargetModel& out, ConfigScratch& scratch,
                                                 ErrorText& msg);

/// The same over text already in memory; `name` is used in messages in place of the path.
[[nodiscard]] Status<ConfigError> parseCameraJson(const char* name, const char* text, std::size_t length,
                                                  CameraIntrinsics& out, ConfigScratch& scratch, ErrorText& msg);
[[nodiscard]] Status<ConfigError> parseTargetJson(const char* name, const char* text, std::size_t length,
                                                  TargetModel& out, ConfigScratch& scratch, ErrorText& msg);

}  // namespace arreg::io
