#include "vision/threshold.hpp"

#include <algorithm>
#include <cstring>

#include "vision/pixel_kernels.hpp"

namespace arreg::vision {
namespace {

constexpr int kTile = limits::kThresholdTilePx;
static_assert(kTile == 16, "the vector tile statistics reduce one tile per 16-byte lane");
constexpr uint16_t kFar = 0xFFFF;

bool validInput(const ThresholdInput& in) {
  return in.params != nullptr && !in.image.empty() && in.image.width <= limits::kMaxFrameWidth &&
         in.image.height <= limits::kMaxFrameHeight && (in.image.stepBytes == 1 || in.image.stepBytes == 2);
}

/// Min and max of the 2x2 means of one tile row's row pairs, per tile (see threshold.hpp).
void tileRowStats(const LumaView& img, int ty, ThresholdOutput& out) {
  const int y0 = ty * kTile;
  const int y1 = std::min(y0 + kTile, img.height);
  uint8_t lo[limits::kMaxTilesX], hi[limits::kMaxTilesX];
  std::fill(lo, lo + out.tilesX, uint8_t(255));
  std::fill(hi, hi + out.tilesX, uint8_t(0));
  pixelKernels().tileStatsBand(img.row(y0), img.strideBytes, y1 - y0, img.stepBytes, img.width, lo, hi);
  uint16_t* mn = out.tileMin4.data() + std::size_t(ty) * out.tilesX;
  uint16_t* mx = out.tileMax4.data() + std::size_t(ty) * out.tilesX;
  for (int tx = 0; tx < out.tilesX; ++tx) {
    mn[tx] = uint16_t(4 * lo[tx]);
    mx[tx] = uint16_t(4 * hi[tx]);
  }
}

/// Lower quartile of the single tiles' ranges (grey levels): the range noise and illumination slope give a
/// uniform tile, as long as a quarter of the frame is uniform.
uint16_t noiseFloor(ThresholdOutput& out) {
  out.rangeHistogram.fill(0);
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  for (std::size_t k = 0; k < n; ++k) ++out.rangeHistogram[std::size_t(out.tileMax4[k] - out.tileMin4[k]) / 4];
  std::size_t seen = 0;
  for (std::size_t b = 0; b < out.rangeHistogram.size(); ++b) {
    seen += out.rangeHistogram[b];
    if (4 * seen >= n) return uint16_t(b);
  }
  return 255;
}

/// Threshold of tile k whose neighbourhood [lo, hi] (4x grey) has an edge: the mid-range, except for a tile that
/// is uniform itself (own range below the edge criterion). Such a tile holds no edge, so it gets one colour: the
/// side of the mid-range its own middle lies on, with the threshold halfway between its own extreme and the
/// neighbourhood's opposite one. Otherwise noise would flip its pixels whenever the mid-range falls on its level:
/// an edge that is only a sliver at the far side of the neighbourhood, or a grey background halfway between the
/// black and white inks of nearby clutter (which turned such areas into thousands of noise runs).
int edgeThreshold(const ThresholdOutput& out, std::size_t k, int lo, int hi, int minRange4) {
  const int ownLo = out.tileMin4[k], ownHi = out.tileMax4[k];
  const int mid = (lo + hi) / 2;
  if (ownHi - ownLo < minRange4) return (ownLo + ownHi) / 2 >= mid ? (lo + ownLo) / 8 : (ownHi + hi) / 8;
  return mid / 4;
}

/// The kind-biased threshold of an edge tile: lo + percent (hi - lo) / 100 of its neighbourhood (4x grey in,
/// grey out). A tile that is uniform itself keeps its one-colour threshold `mid` (it holds no edge to bias).
int biasedThreshold(const ThresholdOutput& out, std::size_t k, int lo, int hi, int minRange4, int percent, int mid) {
  if (out.tileMax4[k] - out.tileMin4[k] < minRange4) return mid;
  return (lo * 100 + (hi - lo) * percent) / 400;
}

/// Stores tile k's three thresholds (mid-level, white-CCC biased, black-CCC biased).
void setThresholds(ThresholdOutput& out, std::size_t k, int mid, int white, int black) {
  out.tileThreshold[k] = uint8_t(mid);
  out.tileThresholdWhiteCcc[k] = uint8_t(white);
  out.tileThresholdBlackCcc[k] = uint8_t(black);
}

/// The 3x3 neighbourhood extremes in two separable passes: this one takes each tile's row neighbours (tx - 1 ..
/// tx + 1, clipped) into rowMin4 / rowMax4, the caller the column neighbours of those (the same min and max).
void neighbourhoodRows(ThresholdOutput& out) {
  const int nx = out.tilesX;
  for (int ty = 0; ty < out.tilesY; ++ty) {
    const std::size_t r = std::size_t(ty) * std::size_t(nx);
    for (int tx = 0; tx < nx; ++tx) {
      const std::size_t i0 = r + std::size_t(std::max(tx - 1, 0)), i1 = r + std::size_t(std::min(tx + 1, nx - 1));
      uint16_t lo = out.tileMin4[i0], hi = out.tileMax4[i0];
      for (std::size_t i = i0 + 1; i <= i1; ++i) {
        lo = std::min(lo, out.tileMin4[i]);
        hi = std::max(hi, out.tileMax4[i]);
      }
      out.rowMin4[r + std::size_t(tx)] = lo;
      out.rowMax4[r + std::size_t(tx)] = hi;
    }
  }
}

bool neighbourhoodThresholds(ThresholdOutput& out, const Params& p) {
  bool any = false;
  out.noiseFloor = noiseFloor(out);
  const int minRange4 = 4 * std::max<int>(p.minTileContrast, p.noiseFloorFactor * out.noiseFloor);
  const int minPercent = p.minTileContrastPercent;
  neighbourhoodRows(out);
  const std::size_t nx = std::size_t(out.tilesX);
  for (int ty = 0; ty < out.tilesY; ++ty) {
    const std::size_t j0 = std::size_t(std::max(ty - 1, 0)), j1 = std::size_t(std::min(ty + 1, out.tilesY - 1));
    for (int tx = 0; tx < out.tilesX; ++tx) {
      uint16_t lo = 0xFFFF, hi = 0;
      for (std::size_t j = j0; j <= j1; ++j) {
        lo = std::min(lo, out.rowMin4[j * nx + std::size_t(tx)]);
        hi = std::max(hi, out.rowMax4[j * nx + std::size_t(tx)]);
      }
      const std::size_t k = std::size_t(ty) * out.tilesX + tx;
      const int range = int(hi) - int(lo);
      const bool edge = range >= minRange4 && range * 100 >= int(hi) * minPercent;
      if (edge) {
        const int mid = edgeThreshold(out, k, lo, hi, minRange4);
        setThresholds(out, k, mid, biasedThreshold(out, k, lo, hi, minRange4, p.whiteCccThresholdPercent, mid),
                      biasedThreshold(out, k, lo, hi, minRange4, p.blackCccThresholdPercent, mid));
      } else {
        const int mid = (int(lo) + int(hi)) / 8;
        setThresholds(out, k, mid, mid, mid);
      }
      out.tileDistance[k] = edge ? 0 : kFar;
      any = any || edge;
    }
  }
  return any;
}

/// No-edge tiles take the threshold of the nearest (city-block) tile with contrast: one forward and one backward
/// raster pass, each looking at the two neighbours already visited.
void propagateThresholds(ThresholdOutput& out) {
  const int nx = out.tilesX, ny = out.tilesY;
  auto relax = [&](std::size_t k, std::size_t from) {
    if (out.tileDistance[from] != kFar && out.tileDistance[from] + 1 < out.tileDistance[k]) {
      out.tileDistance[k] = uint16_t(out.tileDistance[from] + 1);
      setThresholds(out, k, out.tileThreshold[from], out.tileThresholdWhiteCcc[from], out.tileThresholdBlackCcc[from]);
    }
  };
  for (int ty = 0; ty < ny; ++ty) {
    for (int tx = 0; tx < nx; ++tx) {
      const std::size_t k = std::size_t(ty) * nx + tx;
      if (tx > 0) relax(k, k - 1);
      if (ty > 0) relax(k, k - nx);
    }
  }
  for (int ty = ny - 1; ty >= 0; --ty) {
    for (int tx = nx - 1; tx >= 0; --tx) {
      const std::size_t k = std::size_t(ty) * nx + tx;
      if (tx + 1 < nx) relax(k, k + 1);
      if (ty + 1 < ny) relax(k, k + nx);
    }
  }
  out.noEdgeTiles = 0;
  for (int k = 0; k < nx * ny; ++k) out.noEdgeTiles += out.tileDistance[std::size_t(k)] != 0 ? 1u : 0u;
}

void localTileThresholds(const LumaView& img, const Params& p, ThresholdOutput& out) {
  for (int ty = 0; ty < out.tilesY; ++ty) tileRowStats(img, ty, out);
  if (neighbourhoodThresholds(out, p)) {
    propagateThresholds(out);
    return;
  }
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  const uint16_t lo = *std::min_element(out.tileMin4.begin(), out.tileMin4.begin() + std::ptrdiff_t(n));
  const uint16_t hi = *std::max_element(out.tileMax4.begin(), out.tileMax4.begin() + std::ptrdiff_t(n));
  for (std::size_t k = 0; k < n; ++k) setThresholds(out, k, (lo + hi) / 8, (lo + hi) / 8, (lo + hi) / 8);
  out.noEdgeTiles = uint32_t(n);
}

}  // namespace

namespace {

/// Per-pixel thresholds of one tile row (the tile's threshold repeated over its 16 columns), so the kernels
/// compare each pixel with its own byte.
void expandThresholds(const uint8_t* tileThresholds, int width, uint8_t* perPixel) {
  const int full = width / kTile;
  for (int t = 0; t < full; ++t) {  // two 8-byte stores per tile (a memset call per tile cost 3x more)
    const uint64_t v = 0x0101010101010101ULL * tileThresholds[t];
    std::memcpy(perPixel + t * kTile, &v, 8);
    std::memcpy(perPixel + t * kTile + 8, &v, 8);
  }
  if (full * kTile < width) std::memset(perPixel + full * kTile, tileThresholds[full], std::size_t(width - full * kTile));
}

/// The comparison pass: the mid-level mask, and the two kind-biased masks when asked for (one read of each pixel
/// for all three).
void compareRows(const LumaView& img, bool biased, ThresholdOutput& out) {
  const PixelKernels& k = pixelKernels();
  const int masks = biased ? 3 : 1;
  const uint8_t* tiles[3] = {out.tileThreshold.data(), out.tileThresholdWhiteCcc.data(),
                             out.tileThresholdBlackCcc.data()};
  const uint8_t* thr[3] = {out.pixelThreshold[0].data(), out.pixelThreshold[1].data(), out.pixelThreshold[2].data()};
  for (int y = 0; y < img.height; ++y) {
    if (y % kTile == 0) {
      const std::size_t t = std::size_t(y / kTile) * out.tilesX;
      for (int m = 0; m < masks; ++m) expandThresholds(tiles[m] + t, img.width, out.pixelThreshold[m].data());
    }
    if (!biased) {
      k.compareRow(img.row(y), img.stepBytes, img.width, thr[0], out.mask.row(y));
      continue;
    }
    uint64_t* dst[3] = {out.mask.row(y), out.whiteCccMask.row(y), out.blackCccMask.row(y)};
    k.compareRow3(img.row(y), img.stepBytes, img.width, thr, dst);
  }
}

}  // namespace

Status<VisionError> run(const ThresholdInput& in, ThresholdOutput& out) {
  if (!validInput(in) || !out.mask.reshape(in.image.width, in.image.height)) return VisionError::kBadInput;
  const LumaView& img = in.image;
  out.tilesX = (img.width + kTile - 1) / kTile;
  out.tilesY = (img.height + kTile - 1) / kTile;
  const bool local = in.params->thresholdMode == ThresholdMode::kLocalTiles;
  out.kindBiased = local && in.params->kindBiasedMasks;
  if (out.kindBiased && (!out.whiteCccMask.reshape(img.width, img.height) ||
                         !out.blackCccMask.reshape(img.width, img.height))) {
    return VisionError::kBadInput;
  }
  if (local) {
    localTileThresholds(img, *in.params, out);
  } else {
    const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
    const int g = in.params->globalThreshold;
    for (std::size_t k = 0; k < n; ++k) setThresholds(out, k, g, g, g);
    out.noEdgeTiles = 0;
  }
  compareRows(img, out.kindBiased, out);
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
