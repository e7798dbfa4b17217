#pragma once
/// Worst-case inputs built to hit the capacities of firmware/core/include/core/limits.hpp at 640x480, and one
/// painted target frame, for the timing probe and the stack test. No sim/ (the board build uses it); double and
/// heap allowed (test code). Every builder is deterministic, so instruction counts and stack depths are too.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "ccc_painter.hpp"
#include "synth_target.hpp"
#include "vision/ccc.hpp"

namespace arreg::timing {

inline constexpr int kWidth = 640;
inline constexpr int kHeight = 480;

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
    for (int x = 0; x + 1 < kWidth; x += dx)
      for (int k = 0; k < 4; ++k) img.at(x + k % 2, y + k / 2) = 220;
  return img;
}

/// An 8 x 6 grid of dark 36 x 36 px squares on white (220), one per 80 px cell: 48 blob suspects
/// (vision/bias_windows.hpp), so limits::kMaxBiasWindows windows of 40 x 40 px, 76 800 px in all
/// (limits::kMaxBiasWindowPixels). Inside, a checker of `cell` px squares at 30 and 116: both below the mid level
/// (125), so the mid-level mask has one black blob with few runs, but astride the black-CCC mask's 40 % (106), so
/// each window's labelling takes 40 / cell runs a row. cell 2: 38 k runs in the windows, past the frame's run budget
/// (19 200); cell 4: 19.2 k, up to it.
inline test::TestImage biasWindowsFrame(int cell) {
  test::TestImage img(kWidth, kHeight, 220);
  constexpr int kCell = 80, kSide = 36;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int ox = x % kCell - (kCell - kSide) / 2, oy = y % kCell - (kCell - kSide) / 2;
      if (ox < 0 || oy < 0 || ox >= kSide || oy >= kSide) continue;
      img.at(x, y) = (ox / cell + oy / cell) % 2 == 0 ? 30 : 116;
    }
  }
  return img;
}

/// A 20 x 9 grid of CCCs (180, white and black alternating by column pairs) of outer radius 9 px, inner 4.5 px, at
/// 32 px spacing, on grey: more candidates than limits::kMaxCccCandidates (128), and the white ones lie on lines,
/// so the recogniser meets more than limits::kMaxTargetCccs white CCCs and many colinear triples; under the frame's
/// run budget (19 200; the full 20 x 15 grid's 25 k runs are not). Painted per grid cell with 4x4 supersampling
/// (the generic painter is too slow for 180 shapes).
inline test::TestImage ringsFrame() {
  test::TestImage img(kWidth, kHeight);
  constexpr int kCell = 32;
  constexpr int kGridX = 20, kGridY = 9;
  constexpr double kR2 = 9.0, kR1 = 4.5, kWhite = 220, kBlack = 25, kGrey = 150;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int gx = x / kCell, gy = y / kCell;
      if (gx >= kGridX || gy >= kGridY) {
        img.at(x, y) = uint8_t(kGrey);
        continue;
      }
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

/// Pattern A seen face-on at 1000 mm by test::DCamera (fx 800, fy 780), painted with 2x2 supersampling: a frame on
/// which every stage runs (the target is found, its pose taken and its overlay drawn).
inline test::TestImage targetFrame() {
  const test::DCamera cam;
  const double pointsMm[5][2] = {{-80, -50}, {80, -50}, {80, 50}, {-80, 50}, {20, -50}};  // test::makePattern("A")
  std::vector<test::AlbedoFn> shapes;
  for (const auto& p : pointsMm) {
    const double x = cam.cx + cam.fx * p[0] / 1000.0, y = cam.cy + cam.fy * p[1] / 1000.0;
    shapes.push_back(test::cccShape(x, y, 6.0 * 0.79, 12.0 * 0.79, true));
  }
  test::PaintOptions o;
  o.supersample = 2;
  return test::paint(kWidth, kHeight, shapes, o);
}

}  // namespace arreg::timing
