#pragma once
/// @file debug_panels.hpp
/// Panel (d) of the paper's Figure 2: the original frame in colour with crosshairs on the detected CCCs,
/// vertical/horizontal '+' on black CCCs and diagonal 'x' on white CCCs, sized from the CCC's radius.
/// Debug output only; no allocation (the RGB frame is a static-size buffer like GreyFrame).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/image_view.hpp"
#include "core/limits.hpp"
#include "core/static_vector.hpp"
#include "vision/ccc.hpp"

namespace arreg::cli {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

/// A view of 8-bit RGB pixels, 3 bytes each, rows `strideBytes` apart. Does not own the pixels.
struct RgbView {
  uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t strideBytes = 0;
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  void set(int x, int y, Rgb c) const {
    uint8_t* p = data + std::ptrdiff_t(y) * strideBytes + std::ptrdiff_t(x) * 3;
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
};

/// An RGB frame of up to kMaxFrameWidth x kMaxFrameHeight owning its pixels inline (make it static: 3.9 MB).
class RgbFrame {
 public:
  [[nodiscard]] bool resize(int width, int height) {
    if (width <= 0 || height <= 0 || width > limits::kMaxFrameWidth || height > limits::kMaxFrameHeight) return false;
    width_ = width;
    height_ = height;
    return true;
  }
  RgbView view() { return RgbView{pixels_.data(), width_, height_, std::ptrdiff_t(width_) * 3}; }

 private:
  std::array<uint8_t, limits::kMaxFramePixels * 3> pixels_{};
  int width_ = 0;
  int height_ = 0;
};

enum class CrosshairShape : uint8_t { kPlus, kCross };

/// Black CCCs: red '+'; white CCCs: green 'x' (the colours only make the two easy to tell apart).
inline constexpr Rgb kBlackCccColour{255, 0, 0};
inline constexpr Rgb kWhiteCccColour{0, 255, 0};

/// Copies a grey frame into `out` (same size) as grey RGB.
void greyToRgb(ConstGreyView in, RgbView out);

/// Draws a 1-px crosshair centred on pixel (cx, cy) with arms of `halfLength` px, clipped to the image.
void drawCrosshair(RgbView image, int cx, int cy, int halfLength, CrosshairShape shape, Rgb colour);

/// Arm length for a CCC of outer radius `r`: 1.5 r rounded, at least 4 px, so it reaches past the ring.
int crosshairHalfLength(Q16 outerRadiusPx);

/// Draws every CCC: '+' on black ones, 'x' on white ones, centred on the rounded centroid.
void drawDetections(RgbView image, const IVector<vision::Ccc>& cccs);

}  // namespace arreg::cli
