#pragma once
/// The threshold stage (vision/threshold.hpp) written out plainly, per pixel and per tile, in 4x grey levels: the
/// reference the optimised stage must match bit for bit (masks, tile thresholds, noise floor,
/// no-edge tiles). Test-only; allocates; no kernels, no vectors.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "vision/luma.hpp"
#include "vision/params.hpp"

namespace arreg::test {

struct ReferenceThreshold {
  int tilesX = 0, tilesY = 0;
  std::vector<uint8_t> mid, white, black;      ///< per tile, row-major
  std::vector<uint16_t> distance;              ///< 0 for an edge tile; empty for kGlobalFixed
  std::vector<std::vector<uint8_t>> masks[3];  ///< [mask][y][x], 0 or 1
  int noiseFloor = 0;
  uint32_t noEdgeTiles = 0;
};

namespace reference_detail {

constexpr int kTile = 16;
constexpr uint16_t kFar = 0xFFFF;

inline int meanUp(int p, int q) { return (p + q + 1) >> 1; }

/// Min and max (4x grey) of the 2x2 means of tile (tx, ty): row pairs (y, min(y + 1, y1 - 1)), columns
/// (x, min(x + 1, width - 1)), x and y even offsets within the tile.
inline void tileRange(const vision::LumaView& img, int tx, int ty, int& lo4, int& hi4) {
  const int y0 = ty * kTile, y1 = std::min(y0 + kTile, img.height);
  const int x0 = tx * kTile, x1 = std::min(x0 + kTile, img.width);
  int lo = 255, hi = 0;
  for (int y = y0; y < y1; y += 2) {
    const int yb = std::min(y + 1, y1 - 1);
    for (int x = x0; x < x1; x += 2) {
      const int xb = std::min(x + 1, img.width - 1);
      const int m = meanUp(meanUp(img.at(x, y), img.at(x, yb)), meanUp(img.at(xb, y), img.at(xb, yb)));
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
  }
  lo4 = 4 * lo;
  hi4 = 4 * hi;
}

}  // namespace reference_detail

/// The stage on `img` with `p`.
inline ReferenceThreshold referenceThreshold(const vision::LumaView& img, const vision::Params& p) {
  using namespace reference_detail;
  ReferenceThreshold r;
  const int nx = (img.width + kTile - 1) / kTile, ny = (img.height + kTile - 1) / kTile;
  const std::size_t n = std::size_t(nx) * ny;
  r.tilesX = nx;
  r.tilesY = ny;
  r.mid.assign(n, 0);
  r.white.assign(n, 0);
  r.black.assign(n, 0);
  auto set = [&](std::size_t k, int m, int w, int b) {
    r.mid[k] = uint8_t(m);
    r.white[k] = uint8_t(w);
    r.black[k] = uint8_t(b);
  };
  const bool local = p.thresholdMode == vision::ThresholdMode::kLocalTiles;
  if (!local) {
    for (std::size_t k = 0; k < n; ++k) set(k, p.globalThreshold, p.globalThreshold, p.globalThreshold);
  } else {
    r.distance.assign(n, 0);
    std::vector<int> lo4(n), hi4(n);
    for (int ty = 0; ty < ny; ++ty) {
      for (int tx = 0; tx < nx; ++tx) {
        const std::size_t k = std::size_t(ty) * nx + tx;
        tileRange(img, tx, ty, lo4[k], hi4[k]);
      }
    }
    // noise floor: the lower quartile of the single tiles' ranges (grey levels)
    std::vector<int> ranges(n);
    for (std::size_t k = 0; k < n; ++k) ranges[k] = (hi4[k] - lo4[k]) / 4;
    std::vector<std::size_t> histogram(256, 0);
    for (int v : ranges) ++histogram[std::size_t(v)];
    std::size_t seen = 0;
    r.noiseFloor = 255;
    for (int b = 0; b < 256; ++b) {
      seen += histogram[std::size_t(b)];
      if (4 * seen >= n) {
        r.noiseFloor = b;
        break;
      }
    }
    const int minRange4 = 4 * std::max<int>(p.minTileContrast, p.noiseFloorFactor * r.noiseFloor);
    bool any = false;
    for (int ty = 0; ty < ny; ++ty) {
      for (int tx = 0; tx < nx; ++tx) {
        int lo = 0xFFFF, hi = 0;
        for (int j = std::max(ty - 1, 0); j <= std::min(ty + 1, ny - 1); ++j)
          for (int i = std::max(tx - 1, 0); i <= std::min(tx + 1, nx - 1); ++i) {
            lo = std::min(lo, lo4[std::size_t(j) * nx + i]);
            hi = std::max(hi, hi4[std::size_t(j) * nx + i]);
          }
        const std::size_t k = std::size_t(ty) * nx + tx;
        const int range = hi - lo;
        const bool edge = range >= minRange4 && range * 100 >= hi * p.minTileContrastPercent;
        r.distance[k] = edge ? 0 : kFar;
        any = any || edge;
        if (!edge) {
          set(k, (lo + hi) / 8, (lo + hi) / 8, (lo + hi) / 8);
          continue;
        }
        const int ownLo = lo4[k], ownHi = hi4[k];
        const bool uniform = ownHi - ownLo < minRange4;
        const int mid = (lo + hi) / 2;
        const int m = !uniform ? mid / 4 : ((ownLo + ownHi) / 2 >= mid ? (lo + ownLo) / 8 : (ownHi + hi) / 8);
        auto biased = [&](int percent) { return uniform ? m : (lo * 100 + (hi - lo) * percent) / 400; };
        set(k, m, biased(p.whiteCccThresholdPercent), biased(p.blackCccThresholdPercent));
      }
    }
    if (any) {
      // nearest edge tile (city block): forward then backward raster pass, two neighbours each
      auto relax = [&](std::size_t k, std::size_t from) {
        if (r.distance[from] != kFar && r.distance[from] + 1 < r.distance[k]) {
          r.distance[k] = uint16_t(r.distance[from] + 1);
          set(k, r.mid[from], r.white[from], r.black[from]);
        }
      };
      for (int ty = 0; ty < ny; ++ty)
        for (int tx = 0; tx < nx; ++tx) {
          const std::size_t k = std::size_t(ty) * nx + tx;
          if (tx > 0) relax(k, k - 1);
          if (ty > 0) relax(k, k - std::size_t(nx));
        }
      for (int ty = ny - 1; ty >= 0; --ty)
        for (int tx = nx - 1; tx >= 0; --tx) {
          const std::size_t k = std::size_t(ty) * nx + tx;
          if (tx + 1 < nx) relax(k, k + 1);
          if (ty + 1 < ny) relax(k, k + std::size_t(nx));
        }
      for (uint16_t d : r.distance) r.noEdgeTiles += d != 0 ? 1u : 0u;
      // a no-edge tile is one colour: the side of its threshold its own middle is on, minRange past its own extreme
      for (std::size_t k = 0; k < n; ++k) {
        if (r.distance[k] == 0) continue;
        const int ownLo = lo4[k] / 4, ownHi = hi4[k] / 4, minRange = minRange4 / 4;
        const int t = ownLo + ownHi > 2 * r.mid[k] ? std::max(ownLo - minRange, 0) : std::min(ownHi + minRange, 255);
        set(k, t, t, t);
      }
    } else {
      const int lo = *std::min_element(lo4.begin(), lo4.end()), hi = *std::max_element(hi4.begin(), hi4.end());
      for (std::size_t k = 0; k < n; ++k) set(k, (lo + hi) / 8, (lo + hi) / 8, (lo + hi) / 8);
      r.noEdgeTiles = uint32_t(n);
    }
  }
  const std::vector<uint8_t>* thr[3] = {&r.mid, &r.white, &r.black};
  for (int m = 0; m < 3; ++m) {
    r.masks[m].assign(std::size_t(img.height), std::vector<uint8_t>(std::size_t(img.width), 0));
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        r.masks[m][std::size_t(y)][std::size_t(x)] =
            img.at(x, y) > (*thr[m])[std::size_t(y / kTile) * nx + std::size_t(x / kTile)] ? 1 : 0;
  }
  return r;
}

}  // namespace arreg::test
