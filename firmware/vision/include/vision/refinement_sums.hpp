#pragma once
/// @file refinement_sums.hpp
/// The inner sums of the grey-level refinement (refinement.hpp): the level-plane sums over the centre, ring and
/// surround zones of a candidate's window, and the ring-ness weight sums over its inner and outer zones. Two
/// implementations give identical bits: `*Reference` visits every pixel of each row's span and tests its zone with
/// the exact quadratic form (the definition), the default ones find each zone's pixels of a row as whole intervals
/// with the same exact form and sum the intervals (refinement_sums.cpp). Integer only, no allocation, allowed in
/// the frame loop. Exposed for the refinement stage and for tests/property/refinement_sums_property_test.cpp only.
#include <algorithm>
#include <cstdint>

#include "core/int128.hpp"

#include "vision/luma.hpp"

namespace arreg::vision::refine {

/// The outer ellipse of a candidate: x^T Cov^-1 x = 4 s^2 is the curve at normalised radius s.
struct Ellipse {
  int64_t mxQ8 = 0, myQ8 = 0;         ///< centre, px Q8
  int64_t cxx = 0, cxy = 0, cyy = 0;  ///< covariance, px^2 Q8
  int64_t det = 0;                    ///< cxx cyy - cxy^2, px^4 Q16
  int64_t spanQ24 = 0;                ///< det / cyy^2 (dimensionless, Q24): row half-width^2 = rem * this
};

/// Normalised radii^2 (Q16) of the zones, from rho = r1/r2 (see refinement.hpp).
struct Zones {
  int64_t core, ringLo, ringHi, surroundLo, surroundHi, inner, outer;
};

struct Window {
  Ellipse e;
  Zones z;
  int x0 = 0, y0 = 0;  ///< integer origin of the plane coordinates (u, v)
  /// Rows summed: those with (y - y0) a multiple of the stride (levelSums; weightSums), >= 1. The level planes
  /// need a bounded number of rows, not every row of a large CCC (refinement.cpp chooses the strides).
  int levelStride = 1, weightStride = 1;
};

/// The first row >= ya that a stride >= 1 anchored at y0 visits: (y - y0) a multiple of the stride.
inline int firstStrideRow(int ya, int y0, int stride) {
  const int r = (y0 - ya) % stride;
  return ya + (r < 0 ? r + stride : r);
}

/// Least-squares plane I = a + b u + c v over samples at integer offsets (u, v) from the window origin.
struct PlaneSums {
  int64_t n = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0, si = 0, sui = 0, svi = 0;
};

/// The sums over u of one row's samples of a zone (count, sum u, sum u^2, sum grey, sum u grey); v is constant
/// along the row and folded in once by addRow.
struct RowSums {
  int64_t n = 0, su = 0, suu = 0, si = 0, sui = 0;
  void add(int64_t u, int64_t i) {
    ++n;
    su += u;
    suu += u * u;
    si += i;
    sui += u * i;
  }
};

/// Adds one row's sums into a zone's plane sums.
inline void addRow(PlaneSums& p, const RowSums& r, int64_t v) {
  p.n += r.n;
  p.su += r.su;
  p.sv += r.n * v;
  p.suu += r.suu;
  p.suv += r.su * v;
  p.svv += r.n * v * v;
  p.si += r.si;
  p.sui += r.sui;
  p.svi += r.si * v;
}

struct Plane {
  int64_t a = 0, b = 0, c = 0;  ///< grey Q16 at (0, 0), grey per px Q16 along u and v
  int64_t at(int64_t u, int64_t v) const { return a + b * u + c * v; }
};

/// Sums of the ring-ness w (Q12) over the outer zone, and pixel and ring-ness sums over the inner zone.
struct WeightSums {
  int64_t ring = 0, ringU = 0, ringV = 0;        ///< outer zone: sum w, sum w u, sum w v
  int64_t inN = 0, inU = 0, inV = 0;             ///< inner zone: pixels, sum u, sum v
  int64_t inW = 0, inWU = 0, inWV = 0;           ///< inner zone: sum w, sum w u, sum w v
  int64_t centre = 0, centreU = 0, centreV = 0;  ///< centre-ness 1 - mu w over the inner zone (set by the caller)

  /// Adds one row's sums (`row`'s v sums unset), the row at v (px from the window's origin).
  void addRow(const WeightSums& row, int64_t v) {
    ring += row.ring;
    ringU += row.ringU;
    ringV += row.ring * v;
    inN += row.inN;
    inU += row.inU;
    inV += row.inN * v;
    inW += row.inW;
    inWU += row.inWU;
    inWV += row.inW * v;
  }
};

/// Threshold on the quadratic form (px^4 Q24) for normalised radius^2 s2 (Q16).
int64_t formThreshold(const Ellipse& e, int64_t s2Q16);
/// The quadratic form of row y at pixel x, q(x) = cyy dx^2 - 2 cxy dy dx + cxx dy^2 (dx = 256 x - mx, dy = 256 y -
/// my; px^4 Q24), and its step q(x+1) - q(x) (whose own step is cyy << 17), in wrapping 64-bit arithmetic: the
/// true values' bits where they fit int64, as they do for every refined window.
/// (Inline: it is a row's set-up, where a call costs about as much as the products.)
inline void rowFormAt(const Ellipse& e, int y, int x, int64_t& q, int64_t& dq) {
  const uint64_t dy = uint64_t(int64_t(y) * 256 - e.myQ8), dx = uint64_t(int64_t(x) * 256 - e.mxQ8);
  const uint64_t cyy = uint64_t(e.cyy), lin = uint64_t(-2 * e.cxy) * dy;
  q = int64_t(cyy * dx * dx + lin * dx + uint64_t(e.cxx) * dy * dy);
  dq = int64_t(cyy * (512 * dx + 65536) + 256 * lin);
}

/// Rows [y0, y1] the ellipse of normalised radius^2 s2 can reach, clipped to the frame.
bool rowRange(const Ellipse& e, int64_t s2Q16, int height, int& y0, int& y1);

/// Columns [lo, hi] of row y that may lie inside normalised radius^2 s2 (about one pixel generous: the exact form
/// decides), clipped to the frame.
bool rowSpan(const Ellipse& e, int y, int64_t s2Q16, int width, int& lo, int& hi);

/// rowSpan for successive rows (y increasing) with the same bits, cheaper: its rounded square
/// root is stepped from the previous row's (isqrtRound(v) is the unique R >= 0 with R (R - 1) < v <= R (R + 1),
/// or 0 for v = 0, and changes little from row to row), and the one division also gives the row's floor for
/// RowQuad.
struct SpanStepper {
  const Ellipse& e;
  int64_t reach;  ///< (4 s2 cyy) >> 8, px^2 Q16
  int width;
  uint64_t root = 0;

  SpanStepper(const Ellipse& el, int64_t s2Q16, int w) : e(el), reach((4 * s2Q16 * el.cyy) >> 8), width(w) {}

  /// rowSpan(e, y, s2, width, lo, hi); floorXy gets floor(cxy dy / cyy) when true.
  bool span(int y, int& lo, int& hi, int64_t& floorXy) {
    const int64_t dy = int64_t(y) * 256 - e.myQ8;
    const int64_t rem = reach - dy * dy;
    if (rem < 0) return false;
    const uint64_t v = uint64_t(int64_t((Int128(rem) * e.spanQ24) >> 24) >> 12);
    uint64_t r = root;
    while (r * (r + 1) < v) ++r;
    while (r > 0 && r * (r - 1) >= v) --r;
    root = r;
    const int64_t hw = int64_t(r + 1) << 6;
    const int64_t t = e.cxy * dy, quot = t / e.cyy;
    floorXy = quot - (t % e.cyy < 0 ? 1 : 0);  // cyy > 0
    const int64_t c = e.mxQ8 + quot;
    lo = int(std::max<int64_t>(0, ((c - hw) >> 8) - 1));
    hi = int(std::min<int64_t>(width - 1, ((c + hw) >> 8) + 1));
    return lo <= hi;
  }
};

/// 1 / (C - R) in Q20 (C - R in grey Q16), kept away from zero by `minDiff` with the sign of the contrast.
inline int64_t inverseQ20(int64_t diffQ16, int64_t minDiffQ16) {
  if (diffQ16 >= 0 && diffQ16 < minDiffQ16) diffQ16 = minDiffQ16;
  if (diffQ16 < 0 && diffQ16 > -minDiffQ16) diffQ16 = -minDiffQ16;
  return (int64_t(1) << 36) / diffQ16;
}

/// Level sums: `centre` over s <= core and surroundLo <= s <= surroundHi, `ring` over ringLo <= s <= ringHi
/// (pixels of each row's rowSpan at surroundHi, zones by the exact form; rows by w.levelStride). Added into the
/// caller's sums.
void levelSums(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring);
/// levelSums by the zones' interval ends (what it runs without kernels that test the form; the same bits).
void levelSumsByIntervals(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring);
void levelSumsReference(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring);
/// The reference's per-pixel loop with the spans of SpanStepper (the same bits; refinement_sums.cpp uses it for
/// windows too narrow for intervals).
void levelSumsPerPixel(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring);

/// 1/(C - R) along row v of a span [lo, hi] (u = x - x0): one reciprocal, inverseQ20 at the span's middle
/// um = (ulo + uhi) >> 1, and its tangent along u (the slope of C - R is constant: -(db inv^2) >> 20 per px, Q16;
/// 0 where the difference is clamped), so that inv(k) = invLo + ((k invStepQ16) >> 16) for x = lo + k and
/// inv(um - ulo) is the reciprocal itself.
struct InverseLine {
  int64_t invLo, invStepQ16;
};
inline InverseLine inverseLine(const Plane& c, const Plane& r, int64_t ulo, int64_t uhi, int64_t v,
                               int64_t minDiffQ16) {
  // 1/(C - R) varies slowly (illumination): its tangent at the span's middle, one division a row
  const int64_t um = (ulo + uhi) >> 1;
  const int64_t diff = c.at(um, v) - r.at(um, v);
  const int64_t inv = inverseQ20(diff, minDiffQ16);
  const bool clamped = diff < minDiffQ16 && diff > -minDiffQ16;
  // d(2^36 / d)/du = -(dd 2^36 / d^2) = -dd inv^2 / 2^36 per px, Q16: -(dd inv^2) >> 20 (|inv| <= 2^36 / minDiff)
  const int64_t step = clamped ? 0 : -int64_t((Int128(c.b - r.b) * inv * inv) >> 20);
  return InverseLine{inv - int64_t((Int128(um - ulo) * step) >> 16), step};
}

/// Weight sums with ring-ness w = clamp((C - I) / (C - R), 0, 1) (Q12), C and R the planes, over s <= outer
/// (ring sums) and s <= inner (inner sums), rows by w.weightStride; 1/(C - R) by inverseLine on each row's span.
/// Added into `s` (centre* untouched).
void weightSums(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                WeightSums& s);
/// weightSums by the zones' interval ends (what it runs without kernels that test the form; the same bits).
void weightSumsByIntervals(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                           WeightSums& s);
void weightSumsReference(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                         WeightSums& s);
void weightSumsPerPixel(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                        WeightSums& s);

}  // namespace arreg::vision::refine
