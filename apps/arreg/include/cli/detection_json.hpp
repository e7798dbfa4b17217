#pragma once
/// @file detection_json.hpp
/// One frame's detections as one line of JSON, written into a caller-owned char buffer (no heap), for `arreg detect`:
///   {"frame": "<path>", "width": W, "height": H, "status": "ok", "cccs": [{"x": .., "y": .., "kind": "white",
///    "r_px": ..}, ...], "targets": [...], "time_us": T}
/// A failed frame has "status": "error: <reason>" and an extra "error": "<message>" member.
/// Numbers are printed from their fixed-point raw value by integer arithmetic, rounded to nearest (ties away from
/// zero), never "-0": pixels with 4 decimals, rotation entries with 6, millimetres with 3. Host and board print
/// identical bytes. Allowed in the frame loop.
#include <array>
#include <cstddef>
#include <cstdint>

#include "app/text_writer.hpp"
#include "core/fixed.hpp"
#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "vision/ccc.hpp"

namespace arreg::cli {

using app::FormatError;
using app::formatFixed;
using app::kMillimetreDecimals;
using app::kPixelDecimals;
using app::kRatioDecimals;
using app::kRotationDecimals;
using app::TextWriter;

/// Bytes of one report line: kMaxReportedCccs x 96 (one CCC prints at most ~80) + kMaxReportedTargets x 1024 (a
/// target prints at most ~700) + the path escaped, 6 bytes per byte at worst + the error message (1 KiB, escaped)
/// + 256 for the fixed members.
inline constexpr std::size_t kFrameLineBytes =
    limits::kMaxReportedCccs * 96 + limits::kMaxReportedTargets * 1024 + limits::kMaxPathBytes * 6 + 1024 * 6 + 256;

/// One identified target with its pose, as the report prints it. The pose stage's result is adapted to this.
struct TargetJson {
  std::array<char, limits::kPatternIdChars> pattern{};  ///< pattern id, NUL-terminated ("A")
  std::array<Point2, 5> pointsPx{};                     ///< image points P0..P4, px
  std::array<std::array<Q32, 3>, 3> rotation{};         ///< R, row-major: x_camera = R x_target + t
  std::array<Q32, 3> translationMm{};                   ///< t, mm
  Q32 reprojRmsPx;                                      ///< RMS reprojection error of the 5 points, px
  Q32 ambiguity;                                        ///< pose ambiguity figure (dimensionless ratio)
};

/// Everything one report line says. Pointers are borrowed for the call only.
struct FrameReport {
  const char* framePath = "";  ///< as given on the command line (escaped on output)
  int width = 0;               ///< frame size, px (0 when the frame could not be read)
  int height = 0;
  const char* status = "ok";                   ///< "ok" or "error: <reason>"
  const char* error = nullptr;                 ///< message of a failed frame, else nullptr
  const IVector<vision::Ccc>* cccs = nullptr;  ///< printed in order: call sortCccsForOutput first
  const IVector<TargetJson>* targets = nullptr;
  uint64_t timeUs = 0;  ///< the frame's processing time, microseconds
};

/// Sorts CCCs for the report: by y, then x, then kind, then outer radius (a total order on what is printed).
void sortCccsForOutput(IVector<vision::Ccc>& cccs);

/// The "cccs" array: [{"x": .., "y": .., "kind": "white"|"black", "r_px": ..}, ...]; r_px is the outer radius.
void formatCccs(TextWriter& w, const IVector<vision::Ccc>& cccs);

/// The "targets" array: [{"pattern": "A", "points": [[x, y] x 5], "R": [[..], [..], [..]], "t": [x, y, z],
/// "reproj_rms_px": .., "ambiguity": ..}, ...].
void formatTargets(TextWriter& w, const IVector<TargetJson>& targets);

/// The whole line (no newline) into buf[0..capacity). Error: kBufferFull (buf then holds a truncated prefix).
[[nodiscard]] Status<FormatError> formatFrameLine(const FrameReport& report, char* buf, std::size_t capacity,
                                                  std::size_t& length);

}  // namespace arreg::cli
