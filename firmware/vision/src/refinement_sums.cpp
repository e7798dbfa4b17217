// The refinement's sums (refinement_sums.hpp), two ways that give the reference's bits.
// - By rows, where the kernels test the form themselves (refinement_kernels.hpp, rowsByForm: AVX2): each row's
//   pixels are classified by the exact integer form in vector lanes and summed, with no branch on a pixel.
// - By intervals (NEON and scalar builds): along a row the quadratic form q(x) of a window's ellipse is a convex
//   parabola, so each zone {q <= t} of the row is one interval of pixels and each annulus {t0 <= q <= t1} is one or
//   two. The interval ends are found exactly with the same integer form as the reference (stepped from the previous
//   row's ends, which move by about a pixel per row), then whole intervals are summed: the pixel count and the sums
//   of u and u^2 in closed form, the grey sums by a short loop, the ring-ness weights by the row kernel.
// The ends' short walks exit unpredictably: callgrind's branch model counts 3 008 mispredicted branches in the
// level pass of a tracked frame by intervals and ~620 by rows (timing_probe tracking), for ~9 % more instructions,
// and the rows take less time.
// Integer sums do not depend on the order of their terms, so every total is the reference's, bit for bit;
// tests/property/refinement_sums_property_test.cpp checks both ways on random windows. Windows too narrow for
// either to pay run the reference's per-pixel loop.
#include <algorithm>

#include "core/fixed.hpp"
#include "vision/refinement_kernels.hpp"
#include "vision/refinement_sums.hpp"

namespace arreg::vision::refine {
namespace {

#define ARREG_INLINE inline __attribute__((always_inline))

/// The reference's quadratic form of row y (px^4 Q24), q(x) = (cyy X + lin) X + cc with X = 256 x - mx, in
/// wrapping 64-bit arithmetic: the same bits as RowForm's stepped values (both are the true form, which fits int64
/// for the windows refined: variances <= kMaxVarianceQ8, x within a pixel or two of the ellipse). Along x,
/// q(x+1) - q(x) = 512 cyy X + dc with dc = 65536 cyy + 256 lin, so a neighbour costs two adds and a shift.
struct RowQuad {
  uint64_t cyy, lin, cc, mx, dc;
  int m;       ///< the integer x of the row's smallest q
  int64_t qm;  ///< q(m)
  /// Row y, with floorXy = floor(cxy dy / cyy).
  RowQuad(const Ellipse& e, int y, int64_t floorXy) {
    const int64_t dy = int64_t(y) * 256 - e.myQ8;
    cyy = uint64_t(e.cyy);
    lin = uint64_t(-2 * e.cxy * dy);
    cc = uint64_t(e.cxx * dy * dy);
    mx = uint64_t(e.mxQ8);
    dc = (cyy << 16) + (lin << 8);
    // the real minimum is at X = cxy dy / cyy; the integer one is the floor of its x or the next pixel
    const int xf = int((e.mxQ8 + floorXy) >> 8);  // >> 8 is the floor of / 256
    const int64_t q0 = at(xf), q1 = at(xf + 1);
    m = q1 < q0 ? xf + 1 : xf;
    qm = q1 < q0 ? q1 : q0;
  }
  int64_t at(int x) const {
    const uint64_t X = uint64_t(int64_t(x) * 256) - mx;
    return int64_t((cyy * X + lin) * X + cc);
  }
  /// The largest x >= m with q(x) <= t (q(m) <= t), stepped from the guess g >= m.
  int rightEnd(int64_t t, int g) const {
    uint64_t cX = cyy * (uint64_t(int64_t(g) * 256) - mx);  // cyy X(g)
    uint64_t q = (cX + lin) * (uint64_t(int64_t(g) * 256) - mx) + cc;
    const uint64_t step = cyy << 8;  // cyy X(g+1) - cyy X(g)
    if (int64_t(q) <= t) {
      for (uint64_t n; int64_t(n = q + (cX << 9) + dc) <= t; q = n, cX += step) ++g;
    } else {
      do {  // stops at m at the latest
        --g;
        cX -= step;
        q -= (cX << 9) + dc;
      } while (int64_t(q) > t);
    }
    return g;
  }
  /// The smallest x <= m with q(x) <= t (q(m) <= t), stepped from the guess g <= m.
  int leftEnd(int64_t t, int g) const {
    uint64_t cX = cyy * (uint64_t(int64_t(g) * 256) - mx);
    uint64_t q = (cX + lin) * (uint64_t(int64_t(g) * 256) - mx) + cc;
    const uint64_t step = cyy << 8;
    if (int64_t(q) <= t) {
      for (uint64_t n; int64_t(n = q - ((cX - step) << 9) - dc) <= t; q = n, cX -= step) --g;
    } else {
      do {
        q += (cX << 9) + dc;
        cX += step;
        ++g;
      } while (int64_t(q) > t);
    }
    return g;
  }
};

/// The interval {x : q(x) <= t} of successive rows, each row's ends stepped from the previous row's (shifted with
/// the row's minimum). q is convex with its minimum at m, so an end is exact once q(end) <= t < q(next outward).
struct ZoneTrack {
  int64_t t = 0;
  int l = 0, r = 0;  ///< the ends when `on` (not clipped to the frame)
  bool on = false;   ///< the row has a pixel with q <= t

  ARREG_INLINE void next(const RowQuad& f, int shift) {
    if (f.qm > t) {
      on = false;
      return;
    }
    l = f.leftEnd(t, on ? std::min(l + shift, f.m) : f.m);
    r = f.rightEnd(t, on ? std::max(r + shift, f.m) : f.m);
    on = true;
  }
};

/// sum_{u=a}^{b} u and u^2 for a <= b (n = b - a + 1): n (a + b) / 2 and n (2 (a^2 + a b + b^2) + b - a) / 6, both
/// exact (the numerators are 2 and 6 times integers; the second is non-negative).
int64_t spanSum1(int64_t a, int64_t b, int64_t n) { return (n * (a + b)) >> 1; }
int64_t spanSum2(int64_t a, int64_t b, int64_t n) {
  return int64_t(uint64_t(n * (2 * (a * a + a * b + b * b) + b - a)) / 6);
}

/// Adds the pixels [a, b] of a row, clipped to [lo, hi], with u = x - x0: n, sum u and sum u^2 in closed form,
/// the grey sums in 32 bits (a row of kMaxFrameWidth = 1280 pixels: sum grey <= 2^19, sum k grey <= 2^28).
ARREG_INLINE void addSpan(const uint8_t* row, int stepBytes, int a, int b, int lo, int hi, int x0, RowSums& s) {
  a = std::max(a, lo);
  b = std::min(b, hi);
  if (a > b) return;
  const int64_t ua = a - x0, ub = b - x0, n = ub - ua + 1;
  s.n += n;
  s.su += spanSum1(ua, ub, n);
  s.suu += spanSum2(ua, ub, n);
  const uint8_t* p = row + std::ptrdiff_t(a) * stepBytes;
  const uint8_t* const end = p + std::ptrdiff_t(n) * stepBytes;
  uint32_t g = 0, gk = 0;
  for (uint32_t k = 0; p != end; p += stepBytes, ++k) {
    g += *p;
    gk += k * *p;
  }
  s.si += g;
  s.sui += int64_t(gk) + ua * int64_t(g);
}

/// The annulus {tLo <= q <= tHi} of a row from its zones hi = {q <= tHi} and lo = {q <= tLo - 1}.
ARREG_INLINE void addAnnulus(const uint8_t* row, int stepBytes, const ZoneTrack& hi, const ZoneTrack& lo, int x0,
                             int spanLo, int spanHi, RowSums& s) {
  if (!hi.on) return;
  if (!lo.on) {
    addSpan(row, stepBytes, hi.l, hi.r, spanLo, spanHi, x0, s);
    return;
  }
  addSpan(row, stepBytes, hi.l, lo.l - 1, spanLo, spanHi, x0, s);
  addSpan(row, stepBytes, lo.r + 1, hi.r, spanLo, spanHi, x0, s);
}

/// Windows whose widest row of a zone is narrower than this (px; level pass, weight pass) are summed per pixel: on
/// rows of a dozen pixels, finding up to ten interval ends costs more than testing each pixel (chosen by callgrind
/// on detect_bench: 24/12 beat 16/8, 12/6 and 32/8).
constexpr int64_t kMinIntervalWidthPx = 24;
constexpr int64_t kMinIntervalWidthPxW = 12;
/// Windows narrower than this (px; level pass, weight pass) are summed per pixel rather than by the kernels' rows,
/// whose per-row set-up and sums cost more than a row of scalar pixels there. Timed on 3000 distinct windows, each
/// summed once (a frame's CCCs are each seen once): rows took 0.71-0.83x the per-pixel loop's time from r2 = 4 px
/// (level zone 11 px wide) and 0.82-0.93x from r2 = 4 (weight zone 10 px); at r2 = 3 they tie.
constexpr int64_t kMinRowWidthPx = 10;
constexpr int64_t kMinRowWidthPxW = 8;

/// True when the widest row of the ellipse at normalised radius^2 s2 (2 sqrt(4 s2 cxx), px) is below `px`.
bool narrow(const Ellipse& e, int64_t s2Q16, int64_t px) {
  const int64_t halfQ8 = int64_t(detail::isqrtRound<uint64_t>(uint64_t((4 * s2Q16 * e.cxx) >> 8)));
  return 2 * halfQ8 < px * 256;
}

/// The level zones, outermost first: surround {q <= tSurHi}, {q < tSurLo}, ring {q <= tRingHi}, {q < tRingLo}, core.
enum { kSurHi, kSurLo, kRingHi, kRingLo, kCore, kLevelZones };

}  // namespace

/// Calls fn(y, lo, hi, f, dm) for every row of the stride (anchored at y0) that the zone of normalised radius^2 s2
/// reaches: its span [lo, hi], its quadratic form f, and dm = f.m minus the previous such row's (what the zone
/// trackers step by).
template <class Fn>
void forEachSpanRow(const Ellipse& e, int64_t s2, const LumaView& img, int y0, int stride, Fn&& fn) {
  int ya, yb;
  if (!rowRange(e, s2, img.height, ya, yb)) return;
  int prevM = 0;
  SpanStepper spans(e, s2, img.width);
  for (int y = firstStrideRow(ya, y0, stride); y <= yb; y += stride) {
    int lo, hi;
    int64_t floorXy;
    if (!spans.span(y, lo, hi, floorXy)) continue;
    const RowQuad f(e, y, floorXy);
    fn(y, lo, hi, f, f.m - prevM);
    prevM = f.m;
  }
}

namespace {

/// Calls fn(y, lo, hi) for every row of the stride (anchored at y0) that the zone of normalised radius^2 s2 reaches,
/// with its span [lo, hi].
template <class Fn>
void forEachSpan(const Ellipse& e, int64_t s2, const LumaView& img, int y0, int stride, Fn&& fn) {
  int ya, yb;
  if (!rowRange(e, s2, img.height, ya, yb)) return;
  SpanStepper spans(e, s2, img.width);
  for (int y = firstStrideRow(ya, y0, stride); y <= yb; y += stride) {
    int lo, hi;
    int64_t floorXy;
    if (spans.span(y, lo, hi, floorXy)) fn(y, lo, hi);
  }
}

/// forEachSpan in batches for a kernel: fill(y, lo, hi, span) sets each row's span, flush(spans, count) takes every
/// kRowBatch of them and the rest.
template <class Span, class Fill, class Flush>
void forEachSpanBatch(const Ellipse& e, int64_t s2, const LumaView& img, int y0, int stride, Fill&& fill,
                      Flush&& flush) {
  Span batch[kRowBatch];
  int count = 0;
  forEachSpan(e, s2, img, y0, stride, [&](int y, int lo, int hi) {
    fill(y, lo, hi, batch[count++]);
    if (count == kRowBatch) {
      flush(batch, count);
      count = 0;
    }
  });
  if (count > 0) flush(batch, count);
}

/// The level sums a whole row at a time, by the kernel's per-pixel classification (a vector kernel: no branch on
/// a pixel, where the interval ends' short walks mispredict). The rows go to the kernel in batches, so that it can
/// keep their sums in vector lanes from row to row.
void levelSumsByRows(const LumaView& img, const Window& w, const RefinementKernels& kernels, PlaneSums& centre,
                     PlaneSums& ring) {
  const Ellipse& e = w.e;
  const LevelLine zones{0,
                        0,
                        int64_t(uint64_t(e.cyy) << 17),
                        formThreshold(e, w.z.core),
                        formThreshold(e, w.z.ringLo),
                        formThreshold(e, w.z.ringHi),
                        formThreshold(e, w.z.surroundLo),
                        formThreshold(e, w.z.surroundHi)};
  forEachSpanBatch<LevelRowSpan>(
      e, w.z.surroundHi, img, w.y0, w.levelStride,
      [&](int y, int lo, int hi, LevelRowSpan& r) {
        r = LevelRowSpan{img.row(y), 0, 0, lo, hi, lo - w.x0, y - w.y0};
        rowFormAt(e, y, lo, r.q0, r.dq0);
      },
      [&](const LevelRowSpan* rows, int count) {
        kernels.levelRows(img.stepBytes, img.width, zones, rows, count, centre, ring);
      });
}

}  // namespace

void levelSums(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring) {
  const RefinementKernels& kernels = refinementKernels();
  if (!kernels.rowsByForm) {
    levelSumsByIntervals(img, w, centre, ring);
  } else if (narrow(w.e, w.z.surroundHi, kMinRowWidthPx)) {
    levelSumsPerPixel(img, w, centre, ring);
  } else {
    levelSumsByRows(img, w, kernels, centre, ring);
  }
}

void levelSumsByIntervals(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring) {
  const Ellipse& e = w.e;
  const int64_t t[kLevelZones] = {formThreshold(e, w.z.surroundHi), formThreshold(e, w.z.surroundLo) - 1,
                                  formThreshold(e, w.z.ringHi), formThreshold(e, w.z.ringLo) - 1,
                                  formThreshold(e, w.z.core)};
  // the intervals are nested and the zones disjoint only for ordered thresholds (any radius ratio in (0, 1))
  if (!(t[kSurHi] > t[kSurLo] && t[kSurLo] >= t[kRingHi] && t[kRingHi] > t[kRingLo] && t[kRingLo] >= t[kCore]) ||
      narrow(e, w.z.surroundHi, kMinIntervalWidthPx)) {
    levelSumsPerPixel(img, w, centre, ring);
    return;
  }
  ZoneTrack z[kLevelZones];
  for (int k = 0; k < kLevelZones; ++k) z[k].t = t[k];
  forEachSpanRow(e, w.z.surroundHi, img, w.y0, w.levelStride, [&](int y, int lo, int hi, const RowQuad& f, int dm) {
    for (int k = 0; k < kLevelZones; ++k) z[k].next(f, dm);  // an outer zone off turns the inner ones off
    const uint8_t* row = img.row(y);
    RowSums c, r;
    addAnnulus(row, img.stepBytes, z[kSurHi], z[kSurLo], w.x0, lo, hi, c);
    if (z[kCore].on) addSpan(row, img.stepBytes, z[kCore].l, z[kCore].r, lo, hi, w.x0, c);
    addAnnulus(row, img.stepBytes, z[kRingHi], z[kRingLo], w.x0, lo, hi, r);
    addRow(centre, c, y - w.y0);
    addRow(ring, r, y - w.y0);
  });
}

namespace {

/// The weight sums a whole row at a time, the zones by the kernel's per-pixel test of the form, the rows in
/// batches (as levelSumsByRows).
void weightSumsByRows(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                      const RefinementKernels& kernels, WeightSums& s) {
  const Ellipse& e = w.e;
  const WeightForm zones{0, 0, int64_t(uint64_t(e.cyy) << 17), formThreshold(e, w.z.inner),
                         formThreshold(e, w.z.outer)};
  forEachSpanBatch<WeightRowSpan>(
      e, w.z.outer, img, w.y0, w.weightStride,
      [&](int y, int lo, int hi, WeightRowSpan& row) {
        const int64_t v = y - w.y0, u0 = lo - w.x0;
        const InverseLine inv = inverseLine(c, r, u0, hi - w.x0, v, minDiffQ16);
        row = WeightRowSpan{
            img.row(y), WeightLine{c.at(u0, v), c.b, inv.invLo, inv.invStepQ16}, 0, 0, lo, hi, int32_t(u0), int32_t(v)};
        rowFormAt(e, y, lo, row.q0, row.dq0);
      },
      [&](const WeightRowSpan* rows, int count) {
        kernels.weightRows(img.stepBytes, img.width, zones, rows, count, s);
      });
}

}  // namespace

void weightSums(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                WeightSums& s) {
  const RefinementKernels& kernels = refinementKernels();
  if (!kernels.rowsByForm) {
    weightSumsByIntervals(img, w, c, r, minDiffQ16, s);
  } else if (narrow(w.e, w.z.outer, kMinRowWidthPxW)) {
    weightSumsPerPixel(img, w, c, r, minDiffQ16, s);
  } else {
    weightSumsByRows(img, w, c, r, minDiffQ16, kernels, s);
  }
}

void weightSumsByIntervals(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                           WeightSums& s) {
  const Ellipse& e = w.e;
  const int64_t tIn = formThreshold(e, w.z.inner), tOut = formThreshold(e, w.z.outer);
  if (narrow(e, w.z.outer, kMinIntervalWidthPxW)) {
    weightSumsPerPixel(img, w, c, r, minDiffQ16, s);
    return;
  }
  const RefinementKernels& kernels = refinementKernels();
  ZoneTrack out, in;
  out.t = tOut;
  in.t = std::min(tIn, tOut);  // the reference counts an inner pixel only inside the outer zone
  forEachSpanRow(e, w.z.outer, img, w.y0, w.weightStride, [&](int y, int lo, int hi, const RowQuad& f, int dm) {
    out.next(f, dm);
    in.next(f, dm);
    if (!out.on || std::max(out.l, lo) > std::min(out.r, hi)) return;
    const int64_t v = y - w.y0;
    const InverseLine inv = inverseLine(c, r, lo - w.x0, hi - w.x0, v, minDiffQ16);
    const WeightLine line{c.at(lo - w.x0, v), c.b, inv.invLo, inv.invStepQ16};
    const int a = std::max(out.l, lo), b = std::min(out.r, hi);
    const int ia = in.on ? std::max(in.l, lo) : 1, ib = in.on ? std::min(in.r, hi) : 0;
    WeightTotals t;
    kernels.weightRow(img.row(y), img.stepBytes, img.width, lo, a, b, ia, ib, line, t);
    const int64_t u0 = lo - w.x0;  // u = u0 + (x - lo)
    WeightSums row;
    row.ring = t.w;
    row.ringU = t.wk + u0 * t.w;
    if (ia <= ib) {
      const int64_t ua = ia - w.x0, ub = ib - w.x0;
      row.inN = ub - ua + 1;
      row.inU = spanSum1(ua, ub, ub - ua + 1);
      row.inW = t.inW;
      row.inWU = t.inWK + u0 * t.inW;
    }
    s.addRow(row, v);
  });
}

}  // namespace arreg::vision::refine
