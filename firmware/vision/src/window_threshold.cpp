#include "vision/window_threshold.hpp"

#include <algorithm>

#include "vision/pixel_kernels.hpp"
#include "vision/threshold.hpp"

namespace arreg::vision {
namespace {

constexpr int kTile = limits::kThresholdTilePx;

// The tile rules of firmware/vision/src/threshold.cpp (kLocalTiles), on 4x grey levels;
// tests/golden/roi_tracking_test.cpp checks the windows' CCCs against the full frame bit for bit, which catches any
// drift between the two.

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

/// Words `n` of a mask row from bit `shift` (0 <= shift < 64) of `src` (which has a word past them), the bits
/// past the row's width cleared (`lastMask` on the last word).
inline void shiftRow(const uint64_t* src, unsigned shift, uint64_t* dst, int n, uint64_t lastMask) {
  for (int i = 0; i < n; ++i) dst[i] = (src[i] >> shift) | ((src[i + 1] << (63 - shift)) << 1);  // no shift by 64
  dst[n - 1] &= lastMask;
}

}  // namespace

void WindowThreshold::prepare(const vision::LumaView& frame, int x0, int y0, int x1, int y1,
                              const vision::Params& params) {
  prepare(frame, x0, y0, x1, y1, x0, y0, x1, y1, params);
}

void WindowThreshold::prepare(const vision::LumaView& frame, int x0, int y0, int x1, int y1, int bx0, int by0, int bx1,
                              int by1, const vision::Params& params) {
  frame_ = frame;
  x0_ = x0;
  y0_ = y0;
  w_ = x1 - x0;
  h_ = y1 - y0;
  bx0_ = bx0;
  by0_ = by0;
  bw_ = bx1 - bx0;
  bh_ = by1 - by0;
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
    vision::pixelKernels().tileStatsBand(frame_.row(ya) + off, frame_.strideBytes, yb - ya, frame_.stepBytes, sx1 - sx0,
                                         lo, hi);
    for (int tx = 0; tx < statTilesX_; ++tx) {
      min4_[std::size_t(ty) * kMaxStatTiles + tx] = uint16_t(4 * lo[tx]);
      max4_[std::size_t(ty) * kMaxStatTiles + tx] = uint16_t(4 * hi[tx]);
    }
  }
}

/// True when no pixel of window tile (tx, ty) in the masks' box lies in (min(a, b), max(a, b)]: thresholds a and
/// b give the masks the same bits there.
bool WindowThreshold::sameBits(int tx, int ty, int a, int b) const {
  if (a == b) return true;
  const int lo = std::min(a, b), hi = std::max(a, b);
  const int xa = std::max(x0_ + tx * kTile, bx0_), xb = std::min({x0_ + (tx + 1) * kTile, x0_ + w_, bx0_ + bw_});
  const int ya = std::max(y0_ + ty * kTile, by0_), yb = std::min({y0_ + (ty + 1) * kTile, y0_ + h_, by0_ + bh_});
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

/// The box's mask by thresholds `thr`: each tile row's band of the box's rows is compared over the whole tiles the
/// box reaches (so the kernel sees whole tiles from its first pixel) into `words`, then shifted to the box's first
/// column and cut at its last.
void WindowThreshold::compare(const std::array<uint8_t, kMaxTiles * kMaxTiles>& thr, vision::PackedMask& out) {
  (void)out.reshape(bw_, bh_);  // inside the window, <= kMaxRoiWindowPx: always fits
  const vision::CompareBandFn compareBand = vision::pixelKernels().compareBand;
  const int tx0 = (bx0_ - x0_) / kTile, shift = bx0_ - (x0_ + tx0 * kTile);  // shift < kTile
  constexpr int kBandWords = (limits::kMaxRoiWindowPx + kTile + 63) / 64;
  std::array<uint64_t, std::size_t(kTile) * (kBandWords + 1)> words;  // one spare word a row, read as zero
  words.fill(0);
  const int n = out.wordsPerRow();
  const uint64_t lastMask = out.lastWordMask();
  vision::CompareBand band;
  band.strideBytes = frame_.strideBytes;
  band.stepBytes = frame_.stepBytes;
  // whole tiles (the kernels' vector widths; a partial tile goes to their scalar tail), up to the window's edge
  band.width = std::min((shift + bw_ + kTile - 1) / kTile * kTile, x0_ + w_ - (bx0_ - shift));
  band.masks = 1;
  band.dstStrideWords = kBandWords + 1;
  for (int y = by0_; y < by0_ + bh_;) {
    const int ty = (y - y0_) / kTile, yEnd = std::min(y0_ + (ty + 1) * kTile, by0_ + bh_);
    band.top = frame_.row(y) + std::ptrdiff_t(bx0_ - shift) * frame_.stepBytes;
    band.rows = yEnd - y;
    band.tileThreshold[0] = thr.data() + std::size_t(ty) * kMaxTiles + tx0;
    band.dst[0] = words.data();
    compareBand(band, scratch_.data());
    for (int r = 0; r < band.rows; ++r) {
      shiftRow(words.data() + std::size_t(r) * band.dstStrideWords, unsigned(shift), out.row(y - by0_ + r), n,
               lastMask);
    }
    y = yEnd;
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

}  // namespace arreg::vision
