#include "vision/threshold.hpp"

#include <algorithm>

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

using TileGrid = std::array<uint8_t, std::size_t(limits::kMaxTilesX) * limits::kMaxTilesY>;

/// Min and max of the 2x2 means of every tile (see threshold.hpp), one kernel call per tile row.
void tileStats(const LumaView& img, ThresholdOutput& out) {
  const TileStatsBandFn stats = pixelKernels().tileStatsBand;
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  std::fill_n(out.tileMin.begin(), n, uint8_t(255));
  std::fill_n(out.tileMax.begin(), n, uint8_t(0));
  for (int ty = 0; ty < out.tilesY; ++ty) {
    const int y0 = ty * kTile;
    const std::size_t r = std::size_t(ty) * std::size_t(out.tilesX);
    stats(img.row(y0), img.strideBytes, std::min(kTile, img.height - y0), img.stepBytes, img.width,
          out.tileMin.data() + r, out.tileMax.data() + r);
  }
}

/// Lower quartile of the single tiles' ranges (grey levels): the range noise and illumination slope give a
/// uniform tile, as long as a quarter of the frame is uniform.
uint16_t noiseFloor(ThresholdOutput& out) {
  out.rangeHistogram.fill(0);
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  for (std::size_t k = 0; k < n; ++k) ++out.rangeHistogram[out.tileMax[k] - out.tileMin[k]];
  std::size_t seen = 0;
  for (std::size_t b = 0; b < out.rangeHistogram.size(); ++b) {
    seen += out.rangeHistogram[b];
    if (4 * seen >= n) return uint16_t(b);
  }
  return 255;
}

/// Stores tile k's three thresholds (mid-level, white-CCC biased, black-CCC biased).
void setThresholds(ThresholdOutput& out, std::size_t k, int mid, int white, int black) {
  out.tileThreshold[k] = uint8_t(mid);
  out.tileThresholdWhiteCcc[k] = uint8_t(white);
  out.tileThresholdBlackCcc[k] = uint8_t(black);
}

/// Each tile's min (max) with its row neighbours tx - 1 .. tx + 1, clipped: the first, separable pass of the 3x3
/// neighbourhood extremes.
void rowExtremes(const TileGrid& in, int nx, int ny, bool isMax, TileGrid& out) {
  auto pick = [isMax](uint8_t a, uint8_t b) { return isMax ? std::max(a, b) : std::min(a, b); };
  for (int ty = 0; ty < ny; ++ty) {
    const uint8_t* a = in.data() + std::size_t(ty) * std::size_t(nx);
    uint8_t* o = out.data() + std::size_t(ty) * std::size_t(nx);
    if (nx == 1) {
      o[0] = a[0];
      continue;
    }
    o[0] = pick(a[0], a[1]);
    for (int tx = 1; tx + 1 < nx; ++tx) o[tx] = pick(pick(a[tx - 1], a[tx]), a[tx + 1]);
    o[nx - 1] = pick(a[nx - 2], a[nx - 1]);
  }
}

/// The edge criterion and the biases of one frame, grey levels.
struct TileRule {
  int minRange;  ///< max(minTileContrast, noiseFloorFactor x noise floor)
  int minPercent, whitePercent, blackPercent;
};

/// Thresholds of edge tile k whose neighbourhood is [lo, hi]: the mid-range, and lo + percent % of the range for
/// the biased masks. A tile that is uniform itself (own range below the edge criterion) holds no edge, so it gets
/// one colour in all three masks: the side of the mid-range its own middle lies on, with the threshold halfway
/// between its own extreme and the neighbourhood's opposite one. Otherwise noise would flip its pixels whenever
/// the mid-range falls on its level: an edge that is only a sliver at the far side of the neighbourhood, or a grey
/// background halfway between the black and white inks of nearby clutter (which turned such areas into thousands
/// of noise runs).
void edgeThresholds(ThresholdOutput& out, std::size_t k, int lo, int hi, const TileRule& rule) {
  const int ownLo = out.tileMin[k], ownHi = out.tileMax[k];
  if (ownHi - ownLo < rule.minRange) {
    const int one = ownLo + ownHi >= lo + hi ? (lo + ownLo) / 2 : (ownHi + hi) / 2;
    setThresholds(out, k, one, one, one);
    return;
  }
  const int range = hi - lo;
  setThresholds(out, k, (lo + hi) / 2, lo + range * rule.whitePercent / 100, lo + range * rule.blackPercent / 100);
}

/// Every edge tile's thresholds from its 3x3 neighbourhood (the column pass over rowMin / rowMax); a no-edge tile
/// gets distance kFar and its thresholds later (propagateThresholds reaches every tile when one has an edge).
/// Returns the number of no-edge tiles.
uint32_t neighbourhoodThresholds(ThresholdOutput& out, const TileRule& rule) {
  const int nx = out.tilesX, ny = out.tilesY;
  uint32_t noEdge = 0;
  for (int ty = 0; ty < ny; ++ty) {
    const std::size_t r = std::size_t(ty) * std::size_t(nx);
    const std::size_t up = std::size_t(std::max(ty - 1, 0)) * std::size_t(nx);
    const std::size_t down = std::size_t(std::min(ty + 1, ny - 1)) * std::size_t(nx);
    for (int tx = 0; tx < nx; ++tx) {
      const std::size_t k = r + std::size_t(tx);
      const int lo = std::min({out.rowMin[up + std::size_t(tx)], out.rowMin[k], out.rowMin[down + std::size_t(tx)]});
      const int hi = std::max({out.rowMax[up + std::size_t(tx)], out.rowMax[k], out.rowMax[down + std::size_t(tx)]});
      const int range = hi - lo;
      const bool edge = range >= rule.minRange && range * 100 >= hi * rule.minPercent;
      out.tileDistance[k] = edge ? 0 : kFar;
      out.tileSource[k] = uint16_t(k);
      if (edge) edgeThresholds(out, k, lo, hi, rule);
      noEdge += edge ? 0 : 1;
    }
  }
  return noEdge;
}

/// Tile k takes `from`'s nearest edge tile when that is closer (strictly: the first neighbour looked at wins a tie).
inline void relax(ThresholdOutput& out, std::size_t k, std::size_t from, uint16_t& d) {
  if (out.tileDistance[from] + 1 < d) {  // kFar + 1 never is
    d = uint16_t(out.tileDistance[from] + 1);
    out.tileSource[k] = out.tileSource[from];
  }
}

/// No-edge tiles take the thresholds of the nearest (city-block) edge tile: one forward and one backward raster
/// pass, each looking at the two neighbours already visited, tracking the edge tile's index (edge tiles never
/// change, so its thresholds are copied once at the end).
void propagateThresholds(ThresholdOutput& out) {
  const int nx = out.tilesX, ny = out.tilesY;
  for (int ty = 0; ty < ny; ++ty) {
    for (int tx = 0; tx < nx; ++tx) {
      const std::size_t k = std::size_t(ty) * nx + tx;
      uint16_t d = out.tileDistance[k];
      if (d == 0) continue;
      if (tx > 0) relax(out, k, k - 1, d);
      if (ty > 0) relax(out, k, k - nx, d);
      out.tileDistance[k] = d;
    }
  }
  for (int ty = ny - 1; ty >= 0; --ty) {
    for (int tx = nx - 1; tx >= 0; --tx) {
      const std::size_t k = std::size_t(ty) * nx + tx;
      uint16_t d = out.tileDistance[k];
      if (d == 0) continue;
      if (tx + 1 < nx) relax(out, k, k + 1, d);
      if (ty + 1 < ny) relax(out, k, k + nx, d);
      out.tileDistance[k] = d;
    }
  }
  for (std::size_t k = 0; k < std::size_t(nx) * ny; ++k) {
    const std::size_t s = out.tileSource[k];
    if (s != k) setThresholds(out, k, out.tileThreshold[s], out.tileThresholdWhiteCcc[s], out.tileThresholdBlackCcc[s]);
  }
}

void localTileThresholds(const LumaView& img, const Params& p, ThresholdOutput& out) {
  tileStats(img, out);
  out.noiseFloor = noiseFloor(out);
  const TileRule rule{std::max<int>(p.minTileContrast, p.noiseFloorFactor * out.noiseFloor), p.minTileContrastPercent,
                      p.whiteCccThresholdPercent, p.blackCccThresholdPercent};
  rowExtremes(out.tileMin, out.tilesX, out.tilesY, false, out.rowMin);
  rowExtremes(out.tileMax, out.tilesX, out.tilesY, true, out.rowMax);
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  out.noEdgeTiles = neighbourhoodThresholds(out, rule);
  if (out.noEdgeTiles == 0) return;
  if (out.noEdgeTiles < n) {
    propagateThresholds(out);
    return;
  }
  // no tile has contrast: the mid-range of the frame's extremes
  const int lo = *std::min_element(out.tileMin.begin(), out.tileMin.begin() + std::ptrdiff_t(n));
  const int hi = *std::max_element(out.tileMax.begin(), out.tileMax.begin() + std::ptrdiff_t(n));
  for (std::size_t k = 0; k < n; ++k) setThresholds(out, k, (lo + hi) / 2, (lo + hi) / 2, (lo + hi) / 2);
}

/// The comparison pass, one kernel call per tile row: the mid-level mask, and the two kind-biased masks when asked
/// for (one read of each pixel for all three).
void compareRows(const LumaView& img, bool biased, ThresholdOutput& out) {
  const CompareBandFn compare = pixelKernels().compareBand;
  CompareBand band;
  band.strideBytes = img.strideBytes;
  band.stepBytes = img.stepBytes;
  band.width = img.width;
  band.masks = biased ? 3 : 1;
  band.dstStrideWords = out.mask.wordsPerRow();
  for (int ty = 0; ty < out.tilesY; ++ty) {
    const int y0 = ty * kTile;
    const std::size_t t = std::size_t(ty) * std::size_t(out.tilesX);
    band.top = img.row(y0);
    band.rows = std::min(kTile, img.height - y0);
    band.tileThreshold[0] = out.tileThreshold.data() + t;
    band.tileThreshold[1] = out.tileThresholdWhiteCcc.data() + t;
    band.tileThreshold[2] = out.tileThresholdBlackCcc.data() + t;
    band.dst[0] = out.mask.row(y0);
    band.dst[1] = biased ? out.whiteCccMask.row(y0) : nullptr;
    band.dst[2] = biased ? out.blackCccMask.row(y0) : nullptr;
    compare(band, out.compareScratch.data());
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
    std::fill_n(out.tileThreshold.begin(), n, uint8_t(g));
    std::fill_n(out.tileThresholdWhiteCcc.begin(), n, uint8_t(g));
    std::fill_n(out.tileThresholdBlackCcc.begin(), n, uint8_t(g));
    out.noEdgeTiles = 0;
  }
  compareRows(img, out.kindBiased, out);
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
