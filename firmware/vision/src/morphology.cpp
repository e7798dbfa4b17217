#include "vision/morphology.hpp"

#include <cstring>

namespace arreg::vision {
namespace {

/// Horizontal AND (erode) or OR (dilate) of one row with the pixel on the left (x-1) and/or right (x+1).
/// Outside the row counts as the neutral value.
void horizontal(const uint64_t* src, uint64_t* dst, int words, uint64_t lastMask, bool erode, bool useLeft,
                bool useRight) {
  const uint64_t pad = erode ? ~lastMask : 0;                // bits beyond the width: neutral
  const uint64_t edge = erode ? ~uint64_t(0) : uint64_t(0);  // beyond x = 0 and x = W-1: neutral
  uint64_t prev = edge;
  uint64_t cur = src[0] | (words == 1 ? pad : 0);
  for (int k = 0; k < words; ++k) {
    const bool last = k + 1 == words;
    const uint64_t next = last ? edge : (src[k + 1] | (k + 2 == words ? pad : 0));
    uint64_t v = cur;
    if (useLeft) {
      const uint64_t left = (cur << 1) | (prev >> 63);  // bit i = pixel x - 1
      v = erode ? (v & left) : (v | left);
    }
    if (useRight) {
      const uint64_t right = (cur >> 1) | (next << 63);  // bit i = pixel x + 1
      v = erode ? (v & right) : (v | right);
    }
    if (last) v &= lastMask;
    dst[k] = v;
    prev = cur;
    cur = next;
  }
}

/// The steps of an n x n element, see morphology.hpp.
struct Steps {
  bool has2x2 = false;
  int n3x3 = 0;
};
Steps stepsFor(int n) {
  if (n <= 1) return Steps{};
  return n % 2 == 0 ? Steps{true, (n - 2) / 2} : Steps{false, (n - 1) / 2};
}

}  // namespace

void morphologyStep(const PackedMask& src, PackedMask& dst, bool erode, Element element, uint64_t* ring) {
  const int h = src.height();
  const int words = src.wordsPerRow();
  const uint64_t lastMask = src.lastWordMask();
  (void)dst.reshape(src.width(), h);
  const bool square3 = element == Element::k3x3;
  // 3x3: both sides; 2x2: erosion looks right/down, dilation left/up (the reflected element)
  const bool useLeft = square3 || !erode, useRight = square3 || erode;
  const bool useUp = useLeft, useDown = useRight;
  // ring rows: slot (y % 3) holds the horizontal result of row y
  auto slot = [&](int y) { return ring + (y % 3) * words; };
  auto hor = [&](int y) { horizontal(src.row(y), slot(y), words, lastMask, erode, useLeft, useRight); };
  hor(0);
  if (h > 1) hor(1);
  for (int y = 0; y < h; ++y) {
    // clipped rows reuse the row itself (neutral for both operations)
    const uint64_t* a = (useUp && y > 0) ? slot(y - 1) : slot(y);
    const uint64_t* b = slot(y);
    const uint64_t* c = (useDown && y + 1 < h) ? slot(y + 1) : slot(y);
    uint64_t* d = dst.row(y);
    if (erode) {
      for (int k = 0; k < words; ++k) d[k] = a[k] & b[k] & c[k];
    } else {
      for (int k = 0; k < words; ++k) d[k] = a[k] | b[k] | c[k];
    }
    // row y - 1 is no longer needed: its slot takes row y + 2
    if (y + 2 < h) hor(y + 2);
  }
}

Status<VisionError> run(const MorphologyInput& in, MorphologyOutput& out) {
  if (in.mask == nullptr || in.params == nullptr || in.mask->width() <= 0) return VisionError::kBadInput;
  const PackedMask& src = *in.mask;
  const Steps open = stepsFor(in.params->openSize), close = stepsFor(in.params->closeSize);
  const int steps = 2 * (open.n3x3 + (open.has2x2 ? 1 : 0) + close.n3x3 + (close.has2x2 ? 1 : 0));
  if (!out.mask.reshape(src.width(), src.height()) || !out.scratch.reshape(src.width(), src.height())) {
    return VisionError::kBadInput;
  }
  if (steps == 0) {
    for (int y = 0; y < src.height(); ++y) {
      std::memcpy(out.mask.row(y), src.row(y), sizeof(uint64_t) * std::size_t(src.wordsPerRow()));
    }
    return Status<VisionError>::ok();
  }
  // ping-pong between scratch and mask so that the last step lands in out.mask
  const PackedMask* cur = &src;
  int done = 0;
  auto apply = [&](bool erode, Element e) {
    PackedMask& dst = ((steps - done) % 2 == 1) ? out.mask : out.scratch;
    morphologyStep(*cur, dst, erode, e, out.rowRing.data());
    cur = &dst;
    ++done;
  };
  auto pass = [&](const Steps& s, bool erode) {
    if (s.has2x2) apply(erode, Element::k2x2);
    for (int i = 0; i < s.n3x3; ++i) apply(erode, Element::k3x3);
  };
  pass(open, true);
  pass(open, false);
  pass(close, false);
  pass(close, true);
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
