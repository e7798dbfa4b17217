#pragma once
/// @file luma.hpp
/// Read-only 8-bit luma input of the front end: plain grey (one byte per pixel) or packed YUYV 4:2:2 (luma in the
/// even bytes). The stages read luma through `LumaView`, so YUYV frames are converted on the fly, never copied.
#include <cstddef>
#include <cstdint>

#include "core/image_view.hpp"

namespace arreg::vision {

/// A YUYV 4:2:2 frame: `width` pixels per row (2 bytes each: Y0 U Y1 V ...), rows `strideBytes` apart.
struct ConstYuyvView {
  const uint8_t* data = nullptr;
  int width = 0;  ///< pixels (even)
  int height = 0;
  std::ptrdiff_t strideBytes = 0;
  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
};

/// Luma samples `stepBytes` apart within a row (1: grey, 2: YUYV), rows `strideBytes` apart. Non-owning.
struct LumaView {
  const uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t strideBytes = 0;
  int stepBytes = 1;

  const uint8_t* row(int y) const { return data + std::ptrdiff_t(y) * strideBytes; }
  uint8_t at(int x, int y) const { return row(y)[std::ptrdiff_t(x) * stepBytes]; }
  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }

  static LumaView grey(ConstGreyView v) { return LumaView{v.data, v.width, v.height, v.stride, 1}; }
  static LumaView yuyv(ConstYuyvView v) { return LumaView{v.data, v.width, v.height, v.strideBytes, 2}; }
};

}  // namespace arreg::vision
