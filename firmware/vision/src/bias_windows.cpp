#include "vision/bias_windows.hpp"

#include <algorithm>
#include <array>

#include "vision/pixel_kernels.hpp"

namespace arreg::vision {
namespace {

/// The suspect's window for the mask of `white` CCCs: its box grown by `grow` px, clipped to the frame.
BiasWindow windowOf(const Component& c, int grow, bool white, int width, int height) {
  BiasWindow w;
  w.x0 = int16_t(std::max(c.minX - grow, 0));
  w.y0 = int16_t(std::max(c.minY - grow, 0));
  w.x1 = int16_t(std::min(c.maxX + 1 + grow, width));
  w.y1 = int16_t(std::min(c.maxY + 1 + grow, height));
  w.white = white ? 1 : 0;
  return w;
}

bool overlap(const BiasWindow& a, const BiasWindow& b) {
  return a.white == b.white && a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

BiasWindow unite(const BiasWindow& a, const BiasWindow& b) {
  BiasWindow u = a;
  u.x0 = std::min(a.x0, b.x0);
  u.y0 = std::min(a.y0, b.y0);
  u.x1 = std::max(a.x1, b.x1);
  u.y1 = std::max(a.y1, b.y1);
  return u;
}

/// Adds w, merged with every window of its mask it overlaps (repeatedly: a union can reach further ones). False
/// when it does not fit the capacities (nothing is changed then).
bool addWindow(BiasWindow w, BiasWindowOutput& out) {
  uint32_t pixels = out.pixels;
  IVector<BiasWindow>& ws = out.windows;
  std::size_t n = ws.size();
  bool merged = true;
  std::size_t taken = 0;  // windows of ws merged into w so far are moved to the end, past n
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!overlap(ws[i], w)) continue;
      w = unite(w, ws[i]);
      pixels -= ws[i].pixels();
      std::swap(ws[i], ws[n - 1]);
      --n;
      ++taken;
      merged = true;
      break;
    }
  }
  pixels += w.pixels();
  if (pixels > limits::kMaxBiasWindowPixels || (taken == 0 && ws.full())) {
    return false;  // the merged-away windows are still in ws past n, unchanged apart from their order
  }
  ws.truncate(n);
  (void)ws.push_back(w);
  out.pixels = pixels;
  return true;
}

/// Orders the windows white-CCC mask first, each mask's in the order they were made (the whole masks' order:
/// white-CCC, then black-CCC).
void whiteFirst(IVector<BiasWindow>& ws) {
  std::array<BiasWindow, limits::kMaxBiasWindows> sorted;
  std::size_t n = 0;
  for (const uint8_t white : {1, 0})
    for (const BiasWindow& w : ws)
      if (w.white == white) sorted[n++] = w;
  std::copy(sorted.begin(), sorted.begin() + std::ptrdiff_t(n), ws.begin());
}

/// Flags (value 1) or unflags (0) the rings and centres of the mid-level candidates: their CCCs are found already.
void markFound(const BiasWindowInput& in, BiasWindowOutput& out, uint8_t value) {
  if (in.found == nullptr) return;
  const std::size_t n = std::min(in.components->size(), out.found.size());
  for (const CccCandidate& c : *in.found) {
    if (c.ring < n) out.found[c.ring] = value;
    if (c.centre < n) out.found[c.centre] = value;
  }
}

}  // namespace

void run(const BiasWindowInput& in, BiasWindowOutput& out) {
  out.windows.clear();
  out.suspects = out.pixels = out.dropped = 0;
  if (in.pairingSpent || in.components == nullptr || in.params == nullptr || in.width <= 0 || in.height <= 0) return;
  markFound(in, out, 1);
  const Params& p = *in.params;
  const IVector<Component>& comps = *in.components;
  const std::size_t n = std::min(comps.size(), out.found.size());  // equal capacities: all of them
  for (std::size_t i = 0; i < n; ++i) {
    const Component& c = comps[i];
    // cheapest first: most components of a busy frame are specks below minSuspectAreaPx
    if (c.area < p.minSuspectAreaPx || c.touchesBorder || out.found[i] != 0) continue;
    const int side = std::max(c.maxX - c.minX, c.maxY - c.minY) + 1;
    const bool arc = side <= p.maxArcSidePx, blob = side >= p.minBlobSidePx && side <= p.maxBlobSidePx;
    if (!arc && !blob) continue;
    if (++out.suspects > limits::kMaxBiasSuspects) {
      ++out.dropped;
      continue;
    }
    // a ring or an arc of one, of the other kind's CCC: the ring holds the arc, which spans half of it or more
    if (arc && !addWindow(windowOf(c, side / 2 + 2, c.white == 0, in.width, in.height), out)) ++out.dropped;
    // a region of its own kind that swallowed a CCC's ring (the ring's level fell on its side of the mid level)
    if (blob && !addWindow(windowOf(c, 2, c.white != 0, in.width, in.height), out)) ++out.dropped;
  }
  markFound(in, out, 0);  // found is all zero between runs
  whiteFirst(out.windows);
}

bool biasWindowMask(const LumaView& image, ThresholdOutput& thr, const BiasWindow& w, PackedMask& aligned,
                    PackedMask& dst) {
  constexpr int kTile = limits::kThresholdTilePx;
  if (!thr.kindBiased || w.x0 < 0 || w.y0 < 0 || w.x1 > image.width || w.y1 > image.height || w.width() <= 0 ||
      w.height() <= 0) {
    return false;
  }
  const int ax0 = w.x0 / kTile * kTile;  // the kernel reads tile thresholds from a tile boundary on
  if (!aligned.reshape(w.x1 - ax0, w.height())) return false;
  const uint8_t* tiles = w.white ? thr.tileThresholdWhiteCcc.data() : thr.tileThresholdBlackCcc.data();
  CompareBand band;
  band.strideBytes = image.strideBytes;
  band.stepBytes = image.stepBytes;
  band.width = w.x1 - ax0;
  band.masks = 1;
  band.dstStrideWords = aligned.wordsPerRow();
  const CompareBandFn compare = pixelKernels().compareBand;
  for (int y = w.y0; y < w.y1;) {  // one band per tile row the window crosses
    const int ty = y / kTile, end = std::min<int>(w.y1, (ty + 1) * kTile);
    band.top = image.row(y) + std::ptrdiff_t(ax0) * image.stepBytes;
    band.rows = end - y;
    band.tileThreshold[0] = tiles + std::size_t(ty) * std::size_t(thr.tilesX) + std::size_t(ax0 / kTile);
    band.dst[0] = aligned.row(y - w.y0);
    compare(band, thr.compareScratch.data());
    y = end;
  }
  BiasWindow inAligned = w;
  inAligned.x0 = int16_t(w.x0 - ax0);
  inAligned.x1 = int16_t(w.x1 - ax0);
  inAligned.y0 = 0;
  inAligned.y1 = int16_t(w.height());
  return extractWindow(aligned, inAligned, dst);
}

bool extractWindow(const PackedMask& src, const BiasWindow& w, PackedMask& dst) {
  if (w.x0 < 0 || w.y0 < 0 || w.x1 > src.width() || w.y1 > src.height() || !dst.reshape(w.width(), w.height())) {
    return false;
  }
  const int words = dst.wordsPerRow();
  const int shift = w.x0 % 64;
  const uint64_t last = dst.lastWordMask();
  for (int y = 0; y < w.height(); ++y) {
    const uint64_t* s = src.row(w.y0 + y) + w.x0 / 64;
    const int srcWords = src.wordsPerRow() - w.x0 / 64;
    uint64_t* d = dst.row(y);
    for (int k = 0; k < words; ++k) {
      uint64_t v = s[k] >> shift;
      if (shift != 0 && k + 1 < srcWords) v |= s[k + 1] << (64 - shift);
      d[k] = v;
    }
    d[words - 1] &= last;
  }
  return true;
}

}  // namespace arreg::vision
