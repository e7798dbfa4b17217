#pragma once

#include <cstdint>
#include <vector>

namespace arreg::sim {

/// 8-bit grey image, row-major, stride = width. Owns its pixels.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height grey levels

  /// Grey level at column x, row y (no bounds check beyond the vector's).
  std::uint8_t at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

}  // namespace arreg::sim
