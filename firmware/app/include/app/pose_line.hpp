#pragma once
/// @file pose_line.hpp
/// The pose line: what `arreg-fw` prints on stdout for every captured frame, and `arreg poses` for every frame
/// file, byte for byte the same for the same pixels (the arreg-fw contract):
///   {"frame_hash":"<16 hex>","cccs":<n>,"targets":[{"pattern":"A","R":[[r00,r01,r02],[..],[..]],"t":[tx,ty,tz]}]}
/// frame_hash is FNV-1a 64 over the frame's luma bytes, row by row, width bytes per row (YUYV: the Y bytes).
/// Numbers as text_writer.hpp prints them (R with 6 decimals, t in mm with 3), targets sorted by pattern id.
/// No timing, no sequence numbers, no tracking state. Allowed in the frame loop: no allocation.
#include <array>
#include <cstddef>
#include <cstdint>

#include "app/text_writer.hpp"
#include "core/fixed.hpp"
#include "core/image_view.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"

namespace arreg::app {

/// One posed target as the pose line prints it.
struct PoseLineTarget {
  std::array<char, limits::kPatternIdChars> pattern{};  ///< NUL-terminated id
  std::array<std::array<Q32, 3>, 3> R{};                ///< row-major, x_camera = R x_target + t
  std::array<Q32, 3> tMm{};                             ///< mm
};

/// Bytes of one pose line: the fixed part (~60) + per target at most 9 x 18 + 3 x 22 + 40 < 300.
inline constexpr std::size_t kPoseLineBytes = 128 + limits::kMaxReportedTargets * 320;

inline constexpr uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ull;
inline constexpr uint64_t kFnvPrime = 0x100000001b3ull;

/// FNV-1a 64 over the luma of `pixels`: `bytesPerPixel` 1 (grey) or 2 (YUYV: Y at even bytes); width = pixels.
uint64_t lumaHash(ImageView<const uint8_t> pixels, int bytesPerPixel);

/// The line (no newline) into buf[0..capacity); `targets` is sorted by pattern id in place.
[[nodiscard]] Status<FormatError> formatPoseLine(uint64_t frameHash, uint32_t cccs, IVector<PoseLineTarget>& targets,
                                                 char* buf, std::size_t capacity, std::size_t& length);

}  // namespace arreg::app
