#pragma once
/// Small supersampled painter of CCCs, discs and rings for unit tests (double allowed: tests only). Shapes are
/// given as albedo functions of the continuous pixel position (pixel centres at integer coordinates); a pixel's
/// value is the mean over an s x s grid of sub-samples, then illumination, exposure, noise, rounding.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "core/image_view.hpp"

namespace arreg::test {

struct TestImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;
  TestImage() = default;
  TestImage(int w, int h, uint8_t fill = 0) : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  uint8_t& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  uint8_t at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
  ConstGreyView view() const { return ConstGreyView{pixels.data(), width, height, width}; }
  GreyView view() { return GreyView{pixels.data(), width, height, width}; }
  ConstGreyView cview() const { return view(); }
};

/// Albedo in [0, 1] at a continuous point, or a negative value where the shape leaves the background visible.
using AlbedoFn = std::function<double(double x, double y)>;

/// A CCC centred at (cx, cy): centre disc r1 in the centre colour, ring r1..r2 in the other, and for a black CCC a
/// black surround r2..r3 (r3 = 2 r2 - r1, as the sim draws it). Optional affine squash: the point is rotated by
/// -angle and its y divided by `squash` (an ellipse of axis ratio squash), so the true centre stays (cx, cy).
inline AlbedoFn cccShape(double cx, double cy, double r1, double r2, bool white, double squash = 1.0,
                         double angle = 0.0, double whiteAlbedo = 0.85, double blackAlbedo = 0.08) {
  return [=](double x, double y) {
    const double dx = x - cx, dy = y - cy;
    const double u = std::cos(angle) * dx + std::sin(angle) * dy;
    const double v = (-std::sin(angle) * dx + std::cos(angle) * dy) / squash;
    const double r = std::hypot(u, v);
    const double centre = white ? whiteAlbedo : blackAlbedo, ring = white ? blackAlbedo : whiteAlbedo;
    if (r < r1) return centre;
    if (r < r2) return ring;
    if (!white && r < 2 * r2 - r1) return blackAlbedo;
    return -1.0;
  };
}

/// A disc (filled) of radius r, or an annulus [rIn, r) when rIn > 0, with its own centre.
inline AlbedoFn discShape(double cx, double cy, double r, double albedo, double rIn = 0.0) {
  return [=](double x, double y) {
    const double d = std::hypot(x - cx, y - cy);
    return (d < r && d >= rIn) ? albedo : -1.0;
  };
}

/// A ring r1..r2 with a disc of radius rd offset by (ox, oy) inside it (an eccentric ring).
inline AlbedoFn eccentricShape(double cx, double cy, double r1, double r2, double rd, double ox, double oy,
                               double ink = 0.08) {
  return [=](double x, double y) {
    if (std::hypot(x - cx - ox, y - cy - oy) < rd) return ink;
    const double d = std::hypot(x - cx, y - cy);
    return (d >= r1 && d < r2) ? ink : -1.0;
  };
}

struct PaintOptions {
  double background = 0.85;  ///< albedo where no shape is
  int supersample = 8;
  double gain = 255.0;  ///< grey = gain * albedo * illumination + offset
  double offset = 0.0;
  double gradientX = 0.0;  ///< illumination = 1 + gradientX * (x - W/2) / (W/2) + gradientY * (y - H/2) / (H/2)
  double gradientY = 0.0;
  double noiseSigma = 0.0;
  uint32_t seed = 1;
};

/// Paints `shapes` (first match wins) into a new width x height image.
inline TestImage paint(int width, int height, const std::vector<AlbedoFn>& shapes, const PaintOptions& o = {}) {
  TestImage img(width, height);
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int s = o.supersample;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double acc = 0.0;
      for (int j = 0; j < s; ++j) {
        for (int i = 0; i < s; ++i) {
          const double px = x - 0.5 + (i + 0.5) / s, py = y - 0.5 + (j + 0.5) / s;
          double a = o.background;
          for (const AlbedoFn& f : shapes) {
            const double v = f(px, py);
            if (v >= 0.0) {
              a = v;
              break;
            }
          }
          acc += a;
        }
      }
      const double illum =
          1.0 + o.gradientX * (x - width / 2.0) / (width / 2.0) + o.gradientY * (y - height / 2.0) / (height / 2.0);
      double g = o.gain * acc / (s * s) * illum + o.offset;
      if (o.noiseSigma > 0.0) g += o.noiseSigma * noise(rng);
      img.at(x, y) = uint8_t(std::clamp(std::lround(g), 0L, 255L));
    }
  }
  return img;
}

/// A plane seen through a homography: pixel (x, y) maps to plane point H^-1 (x, y, 1); `planeAlbedo` is evaluated
/// there (plane units). Used to render a CCC under real perspective, whose true centre image is H (0, 0, 1).
inline TestImage paintPlanar(int width, int height, const std::array<double, 9>& hInv,
                             const std::function<double(double, double)>& planeAlbedo, const PaintOptions& o = {}) {
  auto shape = [&](double x, double y) {
    const double w = hInv[6] * x + hInv[7] * y + hInv[8];
    return planeAlbedo((hInv[0] * x + hInv[1] * y + hInv[2]) / w, (hInv[3] * x + hInv[4] * y + hInv[5]) / w);
  };
  return paint(width, height, {shape}, o);
}

/// Random binary image: each pixel white with probability `density`, then optionally grown into blobs.
inline std::vector<uint8_t> randomBinary(int width, int height, double density, uint32_t seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution b(density);
  std::vector<uint8_t> v(std::size_t(width) * height);
  for (auto& p : v) p = b(rng) ? 1 : 0;
  return v;
}

}  // namespace arreg::test
