#include "track/window_threshold.hpp"

#include <algorithm>

#include "vision/pixel_kernels.hpp"
#include "vision/threshold.hpp"

namespace arreg::track {
namespace {

constexpr int kTile = limits::kThresholdTilePx;

// The tile rules of vision/threshold.cpp (kLocalTiles), on 4x grey levels; tests/golden/roi_tracking_test.cpp
// checks the windows' CCCs against the full frame bit for bit, which catches any drift between the two.

/// Threshold of an edge tile with own range [ownLo, ownHi] and neighbourhood [lo, hi]: the mid-range, or for a
/// tile that is uniform itself the one-colour threshold on the far side of the neighbourhood.
int edgeThreshold(int ownLo, int ownHi, int lo, int hi, int minRange4) {
  const int mid = (lo + hi) / 2;
  if (ownHi - ownLo < minRange4) return (ownLo + ownHi) / 2 >= mid ? (lo + ownLo) / 8 : (ownHi + hi) / 8;
  return mid / 4;
}

/// The kind-biased threshold: lo + percent of the range; a tile uniform itself keeps `mid`.
int biasedThreshold(int ownLo, int ownHi, int lo, int hi, int minRange4, int percent, int mid) {
  if (ownHi - ownLo < minRange4) return mid;
  return (lo * 100 + (hi - lo) * percent) / 400;
}

}  // namespace

void WindowThreshold::prepare(const vision::LumaView& frame, int x0, int y0, int x1, int y1,
                              const vision::Params& params) {
  frame_ = frame;
  x0_ = x0;
  y0_ = y0;
  w_ = x1 - x0;
  h_ = y1 - y0;
  tilesX_ = (w_ + kTile - 1) / kTile;
  tilesY_ = (h_ + kTile - 1) / kTile;
  maskDone_ = whiteDone_ = false;
  const bool local = params.thresholdMode == vision::ThresholdMode::kLocalTiles;
  kindBiased_ = local && params.kindBiasedMasks;
  if (!local) {
    mid_.fill(params.globalThreshold);
    edge_.fill(1);
    return;
  }
  const int sx0 = std::max(x0 - kTile, 0), sy0 = std::max(y0 - kTile, 0);
  statX_ = (x0 - sx0) / kTile;
  statY_ = (y0 - sy0) / kTile;
  tileStats(sx0, sy0, std::min(x1 + kTile, frame.width), std::min(y1 + kTile, frame.height));
  tileThresholds(params);
}

/// Min and max (4x grey) of the 2x2 means of each tile of the statistics region, as the full frame computes them.
void WindowThreshold::tileStats(int sx0, int sy0, int sx1, int sy1) {
  statTilesX_ = (sx1 - sx0 + kTile - 1) / kTile;
  statTilesY_ = (sy1 - sy0 + kTile - 1) / kTile;
  const std::ptrdiff_t off = std::ptrdiff_t(sx0) * frame_.stepBytes;
  for (int ty = 0; ty < statTilesY_; ++ty) {
    const int ya = sy0 + ty * kTile, yb = std::min(ya + kTile, sy1);
    uint8_t lo[kMaxStatTiles], hi[kMaxStatTiles];
    std::fill(lo, lo + statTilesX_, uint8_t(255));
    std::fill(hi, hi + statTilesX_, uint8_t(0));
    vision::pixelKernels().tileStatsBand(frame_.row(ya) + off, frame_.strideBytes, yb - ya,
                                         frame_.stepBytes, sx1 - sx0, lo, hi);
    for (int tx = 0; tx < statTilesX_; ++tx) {
      min4_[std::size_t(ty) * kMaxStatTiles + tx] = uint16_t(4 * lo[tx]);
      max4_[std::size_t(ty) * kMaxStatTiles + tx] = uint16_t(4 * hi[tx]);
    }
  }
}

/// True when no pixel of window tile (tx, ty) lies in (min(a, b), max(a, b)]: thresholds a and b give it the
/// same bits.
bool WindowThreshold::sameBits(int tx, int ty, int a, int b) const {
  if (a == b) return true;
  const int lo = std::min(a, b), hi = std::max(a, b);
  const int xa = x0_ + tx * kTile, xb = std::min(xa + kTile, x0_ + w_);
  const int ya = y0_ + ty * kTile, yb = std::min(ya + kTile, y0_ + h_);
  for (int y = ya; y < yb; ++y) {
    const uint8_t* row = frame_.row(y);
    for (int x = xa; x < xb; ++x) {
      const int g = row[std::ptrdiff_t(x) * frame_.stepBytes];
      if (g > lo && g <= hi) return false;
    }
  }
  return true;
}

/// Mid-level and white-CCC thresholds of the window's tiles from their 3x3 neighbourhoods. The full frame's edge
/// criterion minRange4 = 4 max(minTileContrast, noiseFloorFactor x noise floor) is known only to lie in
/// [minLo4, minHi4] (noise floor <= kMaxNoiseFloor): a tile is flagged exact when it is an edge tile for every value
/// there and its pixels get the same bits under the thresholds of both ends (the own-range rule is a step in
/// minRange4, so the two ends are the only outcomes).
void WindowThreshold::tileThresholds(const vision::Params& p) {
  const int minLo4 = 4 * int(p.minTileContrast);
  const int minHi4 = 4 * std::max(int(p.minTileContrast), int(p.noiseFloorFactor) * kMaxNoiseFloor);
  rowRanges();  // the 3x3 neighbourhood separably: along the rows there, down three rows here
  for (int ty = 0; ty < tilesY_; ++ty) {
    const int sy = statY_ + ty;
    const std::size_t up = std::size_t(std::max(sy - 1, 0)) * kMaxStatTiles, at = std::size_t(sy) * kMaxStatTiles,
                      down = std::size_t(std::min(sy + 1, statTilesY_ - 1)) * kMaxStatTiles;
    for (int tx = 0; tx < tilesX_; ++tx) {
      const std::size_t i = std::size_t(statX_ + tx);
      const int ownLo = min4_[at + i], ownHi = max4_[at + i];
      const int lo = std::min({rowLo_[up + i], rowLo_[at + i], rowLo_[down + i]});
      const int hi = std::max({rowHi_[up + i], rowHi_[at + i], rowHi_[down + i]});
      const std::size_t k = std::size_t(ty) * kMaxTiles + tx;
      const bool edge = hi - lo >= minHi4 && (hi - lo) * 100 >= hi * int(p.minTileContrastPercent);
      if (!edge) {  // no edge, or not for every noise floor: the full frame's threshold may come from elsewhere
        mid_[k] = white_[k] = uint8_t((lo + hi) / 8);
        edge_[k] = 0;
        continue;
      }
      const int midA = edgeThreshold(ownLo, ownHi, lo, hi, minLo4), midB = edgeThreshold(ownLo, ownHi, lo, hi, minHi4);
      const int pw = p.whiteCccThresholdPercent;
      const int whiteA = biasedThreshold(ownLo, ownHi, lo, hi, minLo4, pw, midA);
      const int whiteB = biasedThreshold(ownLo, ownHi, lo, hi, minHi4, pw, midB);
      mid_[k] = uint8_t(midA);
      white_[k] = uint8_t(whiteA);
      edge_[k] = sameBits(tx, ty, midA, midB) && (!kindBiased_ || sameBits(tx, ty, whiteA, whiteB)) ? 1 : 0;
    }
  }
}

/// min4_ and max4_ of each statistics tile and its left and right neighbours (clipped to the grid), in the window
/// tiles' columns and the rows their 3x3 neighbourhoods reach: tileThresholds takes three rows of these.
void WindowThreshold::rowRanges() {
  for (int j = std::max(statY_ - 1, 0); j <= std::min(statY_ + tilesY_, statTilesY_ - 1); ++j) {
    const std::size_t r = std::size_t(j) * kMaxStatTiles;
    for (int i = statX_; i < statX_ + tilesX_; ++i) {
      const std::size_t l = r + std::size_t(std::max(i - 1, 0)), h = r + std::size_t(std::min(i + 1, statTilesX_ - 1));
      rowLo_[r + i] = std::min({min4_[l], min4_[r + i], min4_[h]});
      rowHi_[r + i] = std::max({max4_[l], max4_[r + i], max4_[h]});
    }
  }
}

void WindowThreshold::compare(const std::array<uint8_t, kMaxTiles * kMaxTiles>& thr, vision::PackedMask& out) {
  (void)out.reshape(w_, h_);  // w_, h_ <= kMaxRoiWindowPx: always fits
  const vision::CompareBandFn compareBand = vision::pixelKernels().compareBand;
  vision::CompareBand band;
  band.strideBytes = frame_.strideBytes;
  band.stepBytes = frame_.stepBytes;
  band.width = w_;
  band.masks = 1;
  band.dstStrideWords = out.wordsPerRow();
  for (int ty = 0; ty < tilesY_; ++ty) {
    const int y = ty * kTile;
    band.top = frame_.row(y0_ + y) + std::ptrdiff_t(x0_) * frame_.stepBytes;
    band.rows = std::min(kTile, h_ - y);
    band.tileThreshold[0] = thr.data() + std::size_t(ty) * kMaxTiles;
    band.dst[0] = out.row(y);
    compareBand(band, scratch_.data());
  }
}

const vision::PackedMask& WindowThreshold::mask() {
  if (!maskDone_) compare(mid_, mask_);
  maskDone_ = true;
  return mask_;
}

const vision::PackedMask& WindowThreshold::whiteMask() {
  if (!whiteDone_) compare(white_, whiteMask_);
  whiteDone_ = true;
  return whiteMask_;
}

}  // namespace arreg::track
