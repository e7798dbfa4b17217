#include "overlay/raster_stage.hpp"

#include <algorithm>
#include <cstring>

namespace arreg::overlay {
namespace {

constexpr int64_t kOne = int64_t(1) << 16;  // 1 px in Q16
constexpr int64_t kHalf = kOne / 2;

/// A segment in (major, minor) axes, Q16 raw, with major0 <= major1.
struct AxisSegment {
  int64_t a0, b0, a1, b1;
};

int64_t divRound64(int64_t num, int64_t den) { return detail::divRound<int64_t>(num, den); }

/// One major-axis column: the cross section centred on the line, `halfWidth` either side, spread over the minor
/// axis by exact overlap with each pixel. The caller keeps `column` inside the view, this keeps the minor range
/// inside it, so the pixel at minor index r is `base[r * step]` (saturating add; adding 0 changes nothing).
void drawColumn(uint8_t* base, std::ptrdiff_t step, int64_t centre, int64_t halfWidth, int64_t columnWeight,
                uint32_t intensity, int64_t minorLimit) {
  const int64_t lo = centre - halfWidth;
  const int64_t hi = centre + halfWidth;
  const int64_t first = std::max<int64_t>((lo - kHalf) >> 16, 0);
  const int64_t last = std::min<int64_t>((hi + kHalf) >> 16, minorLimit - 1);
  // intensity (<= 2^8) * weight (<= 2^16) * overlap (<= 2^16) < 2^40: exact in 64 bits, rounded to nearest.
  const uint64_t scale = uint64_t(intensity) * uint64_t(columnWeight);
  for (int64_t r = first; r <= last; ++r) {
    const int64_t overlap = std::min(hi, r * kOne + kHalf) - std::max(lo, r * kOne - kHalf);
    if (overlap <= 0) continue;
    const auto v = uint32_t((scale * uint64_t(overlap) + (uint64_t(1) << 31)) >> 32);
    uint8_t& p = base[std::ptrdiff_t(r) * step];
    p = uint8_t(std::min<uint32_t>(255u, uint32_t(p) + v));
  }
}

/// Major-axis columns [first, last] a segment steps through inside the view (last < first: none).
void columnRange(const AxisSegment& s, int64_t majorLimit, int64_t& first, int64_t& last) {
  first = std::max<int64_t>((s.a0 - kHalf) >> 16, 0);
  last = std::min<int64_t>((s.a1 + kHalf) >> 16, majorLimit - 1);
}

AxisSegment toAxis(const Segment2& s, bool& steep) {
  const int64_t dx = int64_t(s.x1.raw()) - s.x0.raw();
  const int64_t dy = int64_t(s.y1.raw()) - s.y0.raw();
  steep = (dy < 0 ? -dy : dy) > (dx < 0 ? -dx : dx);
  AxisSegment a = steep ? AxisSegment{s.y0.raw(), s.x0.raw(), s.y1.raw(), s.x1.raw()}
                        : AxisSegment{s.x0.raw(), s.y0.raw(), s.x1.raw(), s.y1.raw()};
  if (a.a1 < a.a0) a = AxisSegment{a.a1, a.b1, a.a0, a.b0};
  return a;
}

void drawAxisSegment(GreyView eye, bool steep, const AxisSegment& s, uint32_t intensity) {
  const int64_t da = s.a1 - s.a0;
  const int64_t db = s.b1 - s.b0;
  if (da == 0) return;  // zero length: the major extent is the larger one
  // Coordinates are within a pixel of a display <= 1920 px, so |da|, |db| < 2^28 and da^2 + db^2 < 2^57.
  const auto len2 = uint64_t(da * da + db * db);
  const auto lenQ16 = int64_t(detail::isqrtRound<uint64_t>(len2));
  const int64_t halfWidth = divRound64(lenQ16 * kHalf, da);  // (length / da) / 2 px, Q16
  const int64_t majorLimit = steep ? eye.height : eye.width;
  const int64_t minorLimit = steep ? eye.width : eye.height;
  int64_t first = 0, last = -1;
  columnRange(s, majorLimit, first, last);
  // Steep: column c is row y = c, the minor axis runs along it; otherwise column c is x = c, minor steps by rows.
  const std::ptrdiff_t step = steep ? 1 : std::ptrdiff_t(eye.stride);
  for (int64_t c = first; c <= last; ++c) {
    const int64_t lo = std::max(c * kOne - kHalf, s.a0);
    const int64_t hi = std::min(c * kOne + kHalf, s.a1);
    if (hi <= lo) continue;
    // The line's minor coordinate at the middle of the covered part of the column: the column's centroid.
    const int64_t mid = (lo + hi) / 2;
    const int64_t centre = s.b0 + divRound64((mid - s.a0) * db, da);
    uint8_t* base = steep ? eye.row(int(c)) : eye.data + c;
    drawColumn(base, step, centre, halfWidth, hi - lo, intensity, minorLimit);
  }
}

bool withinViewport(const Segment2& s, int width, int height) {
  // ProjectStage clips to [-0.5, size - 0.5]; allow up to one pixel outside before calling it foreign input.
  const auto ok = [](Q16 v, int size) { return v >= Q16::fromInt(-1) && v <= Q16::fromInt(size); };
  return ok(s.x0, width) && ok(s.x1, width) && ok(s.y0, height) && ok(s.y1, height);
}

}  // namespace

void drawSegment(GreyView eye, const Segment2& s, uint8_t intensity) {
  bool steep = false;
  const AxisSegment a = toAxis(s, steep);
  drawAxisSegment(eye, steep, a, intensity);
}

uint32_t segmentColumns(const Segment2& s, int width, int height) {
  bool steep = false;
  const AxisSegment a = toAxis(s, steep);
  int64_t first = 0, last = -1;
  columnRange(a, steep ? height : width, first, last);
  return last < first ? 0u : uint32_t(last - first + 1);
}

void clearEye(GreyView eye) {
  if (eye.empty()) return;
  for (int y = 0; y < eye.height; ++y) std::memset(eye.row(y), 0, std::size_t(eye.width));
}

Status<OverlayError> RasterStage::run(const ProjectedOverlay& in, GreyView eye) {
  if (eye.empty() || eye.width != in.width || eye.height != in.height) return OverlayError::kBadView;
  bool allInside = true;
  for (const Segment2& s : in.segments) {
    if (!withinViewport(s, eye.width, eye.height)) {
      ++rejected_;
      allInside = false;
      continue;
    }
    const uint32_t columns = segmentColumns(s, eye.width, eye.height);
    if (columns > columnsLeft_) {  // the eye's column budget is spent: this and every later segment are not drawn
      ++capped_;
      columnsLeft_ = 0;
      continue;
    }
    columnsLeft_ -= columns;
    drawSegment(eye, s, params_.intensity);
  }
  return allInside ? Status<OverlayError>::ok() : Status<OverlayError>(OverlayError::kSegmentOutside);
}

}  // namespace arreg::overlay
