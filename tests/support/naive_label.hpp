#pragma once
/// Naive flood-fill labelling with the 6-connectivity of vision/labelling.hpp, for tests.
#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

namespace arreg::test {

struct NaiveComponent {
  int white = 0;
  int64_t area = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  /// Not in key(): the inclusive box, the component of the pixel left of the first pixel in raster order (-1 at
  /// x = 0), and whether a pixel lies in the first/last row or column.
  int minX = 0, minY = 0, maxX = 0, maxY = 0, enclosing = -1;
  bool touchesBorder = false;
  auto key() const { return std::make_tuple(white, area, sx, sy, sxx, sxy, syy); }
  friend bool operator<(const NaiveComponent& a, const NaiveComponent& b) { return a.key() < b.key(); }
  friend bool operator==(const NaiveComponent& a, const NaiveComponent& b) { return a.key() == b.key(); }
};

/// Labels every pixel; `labels` gets the component index per pixel (raster order of first pixel).
inline std::vector<NaiveComponent> naiveLabel(const std::vector<uint8_t>& bin, int w, int h,
                                              std::vector<int>* labelsOut = nullptr) {
  std::vector<int> label(bin.size(), -1);
  std::vector<NaiveComponent> comps;
  std::vector<int> stack;
  static const int kNb[6][2] = {{-1, 0}, {1, 0}, {0, -1}, {1, -1}, {-1, 1}, {0, 1}};
  for (int y0 = 0; y0 < h; ++y0) {
    for (int x0 = 0; x0 < w; ++x0) {
      if (label[std::size_t(y0) * w + x0] >= 0) continue;
      const int id = int(comps.size());
      NaiveComponent c;
      c.white = bin[std::size_t(y0) * w + x0];
      c.minX = c.maxX = x0;
      c.minY = c.maxY = y0;
      c.enclosing = x0 > 0 ? label[std::size_t(y0) * w + x0 - 1] : -1;
      stack.assign(1, y0 * w + x0);
      label[std::size_t(y0) * w + x0] = id;
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        const int64_t x = p % w, y = p / w;
        ++c.area;
        c.sx += x;
        c.sy += y;
        c.sxx += x * x;
        c.sxy += x * y;
        c.syy += y * y;
        c.minX = std::min(c.minX, int(x));
        c.maxX = std::max(c.maxX, int(x));
        c.minY = std::min(c.minY, int(y));
        c.maxY = std::max(c.maxY, int(y));
        c.touchesBorder = c.touchesBorder || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        for (const auto& d : kNb) {
          const int xx = int(x) + d[0], yy = int(y) + d[1];
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const std::size_t q = std::size_t(yy) * w + xx;
          if (label[q] >= 0 || bin[q] != c.white) continue;
          label[q] = id;
          stack.push_back(yy * w + xx);
        }
      }
      comps.push_back(c);
    }
  }
  if (labelsOut) *labelsOut = label;
  return comps;
}

}  // namespace arreg::test
