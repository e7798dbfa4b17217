// The per-pixel definition of the refinement's sums (refinement_sums.hpp): every pixel of a row's span, its zone
// by the exact quadratic form stepped along the row. refinement_sums.cpp must give the same bits; the shared
// geometry helpers (thresholds, row ranges and spans, 1/(C - R)) live here too.
#include <algorithm>

#include "core/fixed.hpp"
#include "vision/refinement_sums.hpp"

namespace arreg::vision::refine {
namespace {

int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/// The quadratic form of the pixels of one row relative to the ellipse (px^4 Q24), stepped along x exactly:
/// q(x) = cyy dx^2 + lin dx + c with dx = 256 x - mx, so q(x+1) - q(x) = cyy (512 dx + 65536) + 256 lin, whose own
/// step is 2^17 cyy. Integer adds only: the same values as evaluating the form at each pixel.
struct RowForm {
  int64_t q, dq, ddq;
  RowForm(const Ellipse& e, int y, int x) : ddq(e.cyy * 131072) { rowFormAt(e, y, x, q, dq); }
  void step() {
    q += dq;
    dq += ddq;
  }
};

/// The 1/(C - R) interpolation and C along one row of weightSums.
struct WeightRow {
  RowForm f;
  int64_t cAt, cStep, invLo, invStepQ16;
};

void weightRow(const uint8_t* row, int stepBytes, int lo, int hi, int64_t u0, WeightRow r, int64_t tIn, int64_t tOut,
               WeightSums& s) {
  constexpr int64_t kOneQ12 = 4096;
  int64_t invAcc = 0;  // invStepQ16 (x - lo)
  for (int x = lo; x <= hi; ++x, r.f.step(), r.cAt += r.cStep, invAcc += r.invStepQ16) {
    const int64_t q = r.f.q;
    if (q > tOut) continue;
    const int64_t u = u0 + (x - lo);
    const int64_t inv = r.invLo + (invAcc >> 16);
    const int64_t num = (r.cAt - (int64_t(row[std::ptrdiff_t(x) * stepBytes]) << 16)) >> 8;  // Q8
    // clamped to [0, 1]: in the flat parts (w ~ 0 or 1) that halves the noise variance and shifts their mean
    // uniformly (no centroid bias); the blurred edges, where the signal is, stay inside (0, 1) and linear
    const int64_t wr = std::clamp<int64_t>((num * inv) >> 16, 0, kOneQ12);  // Q12
    s.ring += wr;
    s.ringU += wr * u;
    if (q <= tIn) {
      ++s.inN;
      s.inU += u;
      s.inW += wr;
      s.inWU += wr * u;
    }
  }
}

}  // namespace

int64_t formThreshold(const Ellipse& e, int64_t s2Q16) { return int64_t((Int128(4 * s2Q16) * e.det) >> 8); }

bool rowRange(const Ellipse& e, int64_t s2Q16, int height, int& y0, int& y1) {
  const int64_t k = (4 * s2Q16 * e.cyy) >> 8;                            // half-height^2, px^2 Q16
  const int64_t h = int64_t(detail::isqrtRound<uint64_t>(uint64_t(k)));  // px Q8
  y0 = int(std::max<int64_t>(0, floorDiv(e.myQ8 - h, 256)));
  y1 = int(std::min<int64_t>(height - 1, floorDiv(e.myQ8 + h, 256) + 1));
  return y0 <= y1;
}

bool rowSpan(const Ellipse& e, int y, int64_t s2Q16, int width, int& lo, int& hi) {
  const int64_t dy = int64_t(y) * 256 - e.myQ8;
  const int64_t rem = ((4 * s2Q16 * e.cyy) >> 8) - dy * dy;  // px^2 Q16
  if (rem < 0) return false;
  const int64_t hw2 = int64_t((Int128(rem) * e.spanQ24) >> 24);  // px^2 Q16
  // the span is one pixel generous and the per-pixel test decides, so a quarter-pixel root is enough: sqrt of
  // px^2 Q4 is px Q2 (a short loop), shifted back to Q8
  const int64_t hw = int64_t(detail::isqrtRound<uint64_t>(uint64_t(hw2 >> 12)) + 1) << 6;
  const int64_t c = e.mxQ8 + e.cxy * dy / e.cyy;
  lo = int(std::max<int64_t>(0, floorDiv(c - hw, 256) - 1));
  hi = int(std::min<int64_t>(width - 1, floorDiv(c + hw, 256) + 1));
  return lo <= hi;
}

namespace {

template <class SpanOf>
void levelSumsWith(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring, SpanOf&& spanOf) {
  const Ellipse& e = w.e;
  const int64_t tCore = formThreshold(e, w.z.core), tRingLo = formThreshold(e, w.z.ringLo),
                tRingHi = formThreshold(e, w.z.ringHi), tSurLo = formThreshold(e, w.z.surroundLo),
                tSurHi = formThreshold(e, w.z.surroundHi);
  int ya, yb;
  if (!rowRange(e, w.z.surroundHi, img.height, ya, yb)) return;
  for (int y = firstStrideRow(ya, w.y0, w.levelStride); y <= yb; y += w.levelStride) {
    int lo, hi;
    if (!spanOf(y, lo, hi)) continue;
    const uint8_t* row = img.row(y);
    RowForm f(e, y, lo);
    RowSums c, r;
    for (int x = lo; x <= hi; ++x, f.step()) {
      const int64_t q = f.q;
      const int64_t grey = row[std::ptrdiff_t(x) * img.stepBytes];
      if (q <= tCore || (q >= tSurLo && q <= tSurHi)) {
        c.add(x - w.x0, grey);
      } else if (q >= tRingLo && q <= tRingHi) {
        r.add(x - w.x0, grey);
      }
    }
    addRow(centre, c, y - w.y0);
    addRow(ring, r, y - w.y0);
  }
}

template <class SpanOf>
void weightSumsWith(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                    WeightSums& s, SpanOf&& spanOf) {
  const Ellipse& e = w.e;
  const int64_t tIn = formThreshold(e, w.z.inner), tOut = formThreshold(e, w.z.outer);
  int ya, yb;
  if (!rowRange(e, w.z.outer, img.height, ya, yb)) return;
  for (int y = firstStrideRow(ya, w.y0, w.weightStride); y <= yb; y += w.weightStride) {
    int lo, hi;
    if (!spanOf(y, lo, hi)) continue;
    const int64_t v = y - w.y0;
    const InverseLine inv = inverseLine(c, r, lo - w.x0, hi - w.x0, v, minDiffQ16);
    WeightSums row;
    weightRow(img.row(y), img.stepBytes, lo, hi, lo - w.x0,
              WeightRow{RowForm(e, y, lo), c.at(lo - w.x0, v), c.b, inv.invLo, inv.invStepQ16}, tIn, tOut, row);
    s.addRow(row, v);
  }
}

}  // namespace

void levelSumsReference(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring) {
  levelSumsWith(img, w, centre, ring,
                [&](int y, int& lo, int& hi) { return rowSpan(w.e, y, w.z.surroundHi, img.width, lo, hi); });
}

void levelSumsPerPixel(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring) {
  SpanStepper spans(w.e, w.z.surroundHi, img.width);
  int64_t floorXy;
  levelSumsWith(img, w, centre, ring, [&](int y, int& lo, int& hi) { return spans.span(y, lo, hi, floorXy); });
}

void weightSumsReference(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                         WeightSums& s) {
  weightSumsWith(img, w, c, r, minDiffQ16, s,
                 [&](int y, int& lo, int& hi) { return rowSpan(w.e, y, w.z.outer, img.width, lo, hi); });
}

void weightSumsPerPixel(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                        WeightSums& s) {
  SpanStepper spans(w.e, w.z.outer, img.width);
  int64_t floorXy;
  weightSumsWith(img, w, c, r, minDiffQ16, s, [&](int y, int& lo, int& hi) { return spans.span(y, lo, hi, floorXy); });
}

}  // namespace arreg::vision::refine
