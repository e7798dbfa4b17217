#include "threshold_tiles.hpp"

#include <algorithm>
#include <cstring>

namespace arreg::vision::detail {
namespace {

using U8x16 = uint8_t __attribute__((vector_size(16)));
using U8x8 = uint8_t __attribute__((vector_size(8)));
using U16x8 = uint16_t __attribute__((vector_size(16)));

template <class V>
inline V load(const void* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class V>
inline void store(void* p, V v) {
  std::memcpy(p, &v, sizeof v);
}

template <bool IsMax, class T>
inline T pick(T a, T b) {
  if constexpr (IsMax) {
    return a > b ? a : b;
  } else {
    return a < b ? a : b;
  }
}

/// One grid's row pass: o[k] = pick over a[k - 1 .. k + 1] within k's tile row; o is the grid's first row in
/// rowMin / rowMax, with the first and last rows repeated before and after it.
template <bool IsMax>
void rowPass(const uint8_t* a, int nx, int ny, uint8_t* o) {
  const std::size_t n = std::size_t(nx) * std::size_t(ny);
  // the flat grid in 16-tile vectors (reads up to a[n + 15], writes up to o[n + 14]: the slack), then each row's
  // two ends clipped to the row
  for (std::size_t k = 1; k + 1 < n; k += 16) {
    store(o + k, pick<IsMax>(pick<IsMax>(load<U8x16>(a + k - 1), load<U8x16>(a + k)), load<U8x16>(a + k + 1)));
  }
  for (std::size_t r = 0; r < n; r += std::size_t(nx)) {
    if (nx == 1) {
      o[r] = a[r];
      continue;
    }
    o[r] = pick<IsMax>(a[r], a[r + 1]);
    o[r + nx - 1] = pick<IsMax>(a[r + nx - 2], a[r + nx - 1]);
  }
  std::memcpy(o - nx, o, std::size_t(nx));
  std::memcpy(o + n, o + n - nx, std::size_t(nx));
}

inline U16x8 widen(U8x8 v) { return __builtin_convertvector(v, U16x8); }

inline void narrowStore(uint8_t* p, U16x8 v) { store(p, __builtin_convertvector(v, U8x8)); }

/// The vertical half of one propagation pass over the tile row from tile k0: each tile takes the nearest edge tile
/// of its neighbour neighbourOffset (+-tilesX: the row below or above) when that is strictly closer;
/// verticalTook[tx] records which did (0xFFFF). 8 tiles a vector; lanes past the row keep their values.
void verticalStep(ThresholdOutput& out, std::size_t k0, std::ptrdiff_t neighbourOffset, int nx,
                  uint16_t* verticalTook) {
  for (int tx = 0; tx < nx; tx += 8) {
    uint16_t* dist = out.tileDistance.data() + k0 + std::size_t(tx);
    uint16_t* src = out.tileSource.data() + k0 + std::size_t(tx);
    const U16x8 d = load<U16x8>(dist), s = load<U16x8>(src);
    const U16x8 dn = load<U16x8>(dist + neighbourOffset), sn = load<U16x8>(src + neighbourOffset);
    const U16x8 lane = U16x8{0, 1, 2, 3, 4, 5, 6, 7} + uint16_t(tx);
    const auto take = (dn != kFarTile) & (dn + uint16_t(1) < d) & (lane < uint16_t(nx));
    store(dist, take ? dn + uint16_t(1) : d);
    store(src, take ? sn : s);
    store(verticalTook + tx, U16x8(take));
  }
}

/// The horizontal half, serial along the row (Forward: left to right): a tile takes the nearest edge tile of the
/// one before it when that is closer, or as close and what it holds came from the vertical half, so that the
/// neighbour the two-neighbour pass looks at first wins a tie: the horizontal one in both passes (forward a
/// no-edge tile holds nothing of its own yet, so a tie is always taken; backward its forward result beats both).
/// Branch-free: which tiles change depends on the image.
template <bool Forward>
void horizontalStep(ThresholdOutput& out, std::size_t k0, int nx, const uint16_t* verticalTook) {
  uint16_t* dist = out.tileDistance.data() + k0;
  uint16_t* src = out.tileSource.data() + k0;
  const int first = Forward ? 0 : nx - 1, step = Forward ? 1 : -1;
  int dPrev = dist[first], sPrev = src[first];
  for (int tx = first + step; Forward ? tx < nx : tx >= 0; tx += step) {
    const int d = dist[tx], c = dPrev + 1;
    const bool take = c < d + (Forward ? 1 : int(verticalTook[tx] & 1));
    dPrev = take ? c : d;
    sPrev = take ? sPrev : src[tx];
    dist[tx] = uint16_t(dPrev);
    src[tx] = uint16_t(sPrev);
  }
}

/// A no-edge tile's threshold in all three masks, from its own range [ownLo, ownHi] and the mid-level threshold
/// `borrowed` of its nearest edge tile: one colour, the side of `borrowed` its own middle lies on, minRange past its
/// own extreme. It holds nothing above the edge criterion, so its pixels have no structure to keep; compared
/// against `borrowed` where that falls within their levels (a smooth background a little darker or brighter than
/// the mid-level of a target tiles away) they would be dither, up to 40 k runs a frame.
inline uint8_t oneColour(int ownLo, int ownHi, int borrowed, int minRange) {
  const bool white = ownLo + ownHi > 2 * borrowed;
  return uint8_t(white ? std::max(ownLo - minRange, 0) : std::min(ownHi + minRange, 255));
}

}  // namespace

void rowExtremes(ThresholdOutput& out) {
  rowPass<false>(out.tileMin.data(), out.tilesX, out.tilesY, out.rowMin.data() + out.tilesX);
  rowPass<true>(out.tileMax.data(), out.tilesX, out.tilesY, out.rowMax.data() + out.tilesX);
}

/// Eight tiles at a time, over the flat grid (the last vector's lanes past the grid compute garbage into the
/// arrays' slack and are not counted). The rules, per tile with neighbourhood [lo, hi] and own range
/// [ownLo, ownHi]: an edge tile has hi - lo >= minRange and (hi - lo) x 100 >= hi x minPercent. Its thresholds are
/// the mid-range (lo + hi) / 2 and lo + percent % of the range for the biased masks; except that a tile that is
/// uniform itself (own range below minRange) holds no edge, so it gets one colour in all three masks: the side of
/// the mid-range its own middle lies on, with the threshold halfway between its own extreme and the
/// neighbourhood's opposite one. Otherwise noise would flip its pixels whenever the mid-range falls on its level:
/// an edge that is only a sliver at the far side of the neighbourhood, or a grey background halfway between the
/// black and white inks of nearby clutter (which turned such areas into thousands of noise runs). Every product
/// stays below 2^16 (255 x 255).
uint32_t tileThresholds(ThresholdOutput& out, const TileRule& rule) {
  const std::size_t nx = std::size_t(out.tilesX), n = nx * std::size_t(out.tilesY);
  static_assert(ThresholdOutput::kTiles % 8 == 0, "the last vector's stores stay inside the tile arrays");
  const U16x8 minRange = U16x8{} + uint16_t(rule.minRange), lane = {0, 1, 2, 3, 4, 5, 6, 7};
  const uint16_t minPercent = uint16_t(rule.minPercent), white = uint16_t(rule.whitePercent),
                 black = uint16_t(rule.blackPercent);
  U16x8 noEdge = {};
  for (std::size_t k = 0; k < n; k += 8) {
    const uint8_t* mn = out.rowMin.data() + k;  // rows above, of and below tile k's: mn, mn + nx, mn + 2 nx
    const uint8_t* mx = out.rowMax.data() + k;
    const U16x8 lo = widen(pick<false>(pick<false>(load<U8x8>(mn), load<U8x8>(mn + nx)), load<U8x8>(mn + 2 * nx)));
    const U16x8 hi = widen(pick<true>(pick<true>(load<U8x8>(mx), load<U8x8>(mx + nx)), load<U8x8>(mx + 2 * nx)));
    const U16x8 ownLo = widen(load<U8x8>(out.tileMin.data() + k)), ownHi = widen(load<U8x8>(out.tileMax.data() + k));
    const U16x8 range = hi - lo;
    const auto edge = (range >= minRange) & (range * uint16_t(100) >= hi * minPercent);
    const auto uniform = ownHi - ownLo < minRange;
    const U16x8 one = ownLo + ownHi >= lo + hi ? (lo + ownLo) >> 1 : (ownHi + hi) >> 1;
    narrowStore(out.tileThreshold.data() + k, uniform ? one : (lo + hi) >> 1);
    narrowStore(out.tileThresholdWhiteCcc.data() + k, uniform ? one : lo + range * white / uint16_t(100));
    narrowStore(out.tileThresholdBlackCcc.data() + k, uniform ? one : lo + range * black / uint16_t(100));
    store(out.tileDistance.data() + k, U16x8(~edge));  // 0 or 0xFFFF = kFarTile
    const U16x8 index = lane + uint16_t(k);
    store(out.tileSource.data() + k, index);
    noEdge += U16x8(~edge & (index < uint16_t(n))) & uint16_t(1);
  }
  uint32_t count = 0;
  for (int i = 0; i < 8; ++i) count += noEdge[i];
  return count;
}

/// The two-pass city-block distance transform: a forward raster pass that looks at each tile's left then upper
/// neighbour, a backward one that looks at the right then the lower one, a neighbour's edge tile taken only when
/// strictly closer; with one edge tile in the grid the two passes reach every tile. Each pass does the vertical
/// neighbour of a whole row first (vectors), then the horizontal one (serial), with the tie rule kept (see
/// horizontalStep). The nearest edge tile is tracked by index; edge tiles never change, so a no-edge tile's
/// threshold is set once at the end from its edge tile's (oneColour).
void propagateThresholds(ThresholdOutput& out, int minRange) {
  const int nx = out.tilesX, ny = out.tilesY;
  uint16_t verticalTook[limits::kMaxTilesX + 8];
  for (int ty = 0; ty < ny; ++ty) {
    const std::size_t k0 = std::size_t(ty) * std::size_t(nx);
    if (ty > 0) verticalStep(out, k0, -std::ptrdiff_t(nx), nx, verticalTook);
    horizontalStep<true>(out, k0, nx, verticalTook);
  }
  for (int ty = ny - 1; ty >= 0; --ty) {
    const std::size_t k0 = std::size_t(ty) * std::size_t(nx);
    if (ty + 1 < ny) {
      verticalStep(out, k0, std::ptrdiff_t(nx), nx, verticalTook);
    } else {
      std::fill_n(verticalTook, nx, uint16_t(0));
    }
    horizontalStep<false>(out, k0, nx, verticalTook);
  }
  for (std::size_t k = 0; k < std::size_t(nx) * ny; ++k) {
    if (out.tileDistance[k] == 0) continue;  // an edge tile keeps its own
    const uint8_t t = oneColour(out.tileMin[k], out.tileMax[k], out.tileThreshold[out.tileSource[k]], minRange);
    out.tileThreshold[k] = out.tileThresholdWhiteCcc[k] = out.tileThresholdBlackCcc[k] = t;
  }
}

}  // namespace arreg::vision::detail
