#pragma once
/// Frames and stage inputs for the timing probe: typical rendered frames and worst-case inputs built to hit the
/// capacities of firmware/core/include/core/limits.hpp at 640x480. Host test code (double, heap allowed); each
/// builder is deterministic (fixed seeds), so the instruction counts are too.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "ccc_painter.hpp"
#include "golden_scenes.hpp"
#include "pose_reference.hpp"
#include "vision/ccc.hpp"

namespace arreg::timing {

inline constexpr int kWidth = 640;
inline constexpr int kHeight = 480;

/// The camera of tests/data/camera_default.json (the golden frames' camera), as the sim and as test::DCamera.
inline sim::CameraModel probeCamera() {
  sim::CameraModel c;
  c.fx = 800;
  c.fy = 780;
  c.cx = 320.5;
  c.cy = 240.5;
  return c;
}

/// Golden-scene frame `index` of seed 7 (target A or B, black fiducials, clutter, blur, noise): a typical frame.
inline test::TestImage typicalFrame(int index) {
  for (int i = index;; i += 97) {
    auto f = test::renderGoldenFrame(7, i, true, probeCamera());
    if (!f) continue;
    test::TestImage img(kWidth, kHeight);
    img.pixels = f->render.image.pixels;
    return img;
  }
}

/// Uniform grey noise 0..255, independent per pixel: the mask is random, about one colour change every 2 px, so
/// the runs overflow limits::kMaxRuns (640 x 480 / 2 = 154k > 131072).
inline test::TestImage noiseFrame() {
  test::TestImage img(kWidth, kHeight);
  std::mt19937 rng(20261214);
  for (auto& p : img.pixels) p = uint8_t(rng() & 0xFF);
  return img;
}

/// Vertical stripes, light `light` px then dark `period - light` px (220 / 30). Period 5 (2 + 3): 256 runs a row,
/// 122880 in all, 94 % of limits::kMaxRuns without overflowing it; period 3 (1 + 2): 427 a row, over it.
inline test::TestImage stripesFrame(int period, int light) {
  test::TestImage img(kWidth, kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) img.at(x, y) = (x % period) < light ? 220 : 30;
  return img;
}

/// White 2x2 dots on black, every `dx` px across and `dy` px down: (640 / dx) x (480 / dy) components plus the
/// background. dx 4, dy 5: 15361 components, 94 % of limits::kMaxComponents; dx 4, dy 4: 19201, over it.
inline test::TestImage dotsFrame(int dx, int dy) {
  test::TestImage img(kWidth, kHeight, 30);
  for (int y = 0; y + 1 < kHeight; y += dy)
    for (int x = 0; x + 1 < kWidth; x += dx) img.at(x, y) = img.at(x + 1, y) = img.at(x, y + 1) = img.at(x + 1, y + 1) = 220;
  return img;
}

/// A 20 x 15 grid of CCCs (300, white and black alternating by column pairs) of outer radius 9 px, inner 4.5 px, at
/// 32 px spacing: more candidates than limits::kMaxCccCandidates (128), and the white ones lie on lines, so the
/// recogniser meets more than limits::kMaxTargetCccs white CCCs and many colinear triples. Painted per grid cell
/// with 4x4 supersampling (the generic painter is too slow for 300 shapes).
inline test::TestImage ringsFrame() {
  test::TestImage img(kWidth, kHeight);
  constexpr int kCell = 32;
  constexpr double kR2 = 9.0, kR1 = 4.5, kWhite = 220, kBlack = 25, kGrey = 150;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int gx = x / kCell, gy = y / kCell;
      const bool white = (gx / 2) % 2 == 0;
      const double cx = gx * kCell + kCell / 2.0 - 0.5, cy = gy * kCell + kCell / 2.0 - 0.5;
      double acc = 0;
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
          const double r = std::hypot(x - 0.5 + (i + 0.5) / 4 - cx, y - 0.5 + (j + 0.5) / 4 - cy);
          const double centre = white ? kWhite : kBlack, ring = white ? kBlack : kWhite;
          acc += r < kR1 ? centre : r < kR2 ? ring : (!white && r < 2 * kR2 - kR1) ? kBlack : kGrey;
        }
      }
      img.at(x, y) = uint8_t(std::lround(acc / 16));
    }
  }
  return img;
}

/// Recogniser worst case 1: a 6 x 5 lattice of equal white CCCs (30 > limits::kMaxTargetCccs = 24, so the cap
/// drops some) at a spacing that makes every row, column and diagonal triple pass the side-to-ring filter:
/// far more colinear triples than limits::kMaxColinearTriples, each searched against C(21,2) corner pairs.
template <typename Vec>
void latticeCccs(Vec& out) {
  for (int gy = 0; gy < 5; ++gy)
    for (int gx = 0; gx < 6; ++gx)
      (void)out.push_back(test::makeCcc(80 + 90.0 * gx, 60 + 90.0 * gy, 13.0, 6.5, uint8_t(200 - gx - gy)));
}

/// Recogniser worst case 2: two rows of 12 white CCCs 20 mm apart seen face-on, 100 mm between the rows, so that
/// every 160 mm stretch of a row with its P4 at 60 or 100 mm is a pattern A or B: more 5-point candidates than
/// limits::kMaxTargetCandidates. Seen face-on at 1000 mm by the probe camera.
template <typename Vec>
void candidateRowsCccs(Vec& out) {
  const double s = 800.0 / 1000.0;  // px per mm at 1000 mm (fx = 800)
  for (int row = 0; row < 2; ++row)
    for (int i = 0; i < 12; ++i)
      (void)out.push_back(test::makeCcc(320.5 + s * (20.0 * i - 110), 240.5 + s * (100.0 * row - 50), 12 * s, 6 * s));
}

}  // namespace arreg::timing
