#include "vision/refinement.hpp"

#include <algorithm>

namespace arreg::vision {
namespace {

constexpr int64_t kOneQ12 = 4096;
/// Largest filled-region variance refined, px^2 Q8: r2 <= 256 px (variance r2^2 / 4) keeps every product below
/// within int64. Larger CCCs do not occur up to 1280x1024 at the 300 mm minimum distance (r2 ~ 50 px).
constexpr int64_t kMaxVarianceQ8 = int64_t(256) * 256 / 4 * 256;

int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/// The outer ellipse of a candidate: x^T Cov^-1 x = 4 s^2 is the curve at normalised radius s.
struct Ellipse {
  int64_t mxQ8 = 0, myQ8 = 0;          ///< centre, px Q8
  int64_t cxx = 0, cxy = 0, cyy = 0;   ///< covariance, px^2 Q8
  int64_t det = 0;                     ///< cxx cyy - cxy^2, px^4 Q16
  int64_t spanQ24 = 0;                 ///< det / cyy^2 (dimensionless, Q24): row half-width^2 = rem * this
};

/// Sets det and spanQ24 from the covariance; false when degenerate.
bool finishEllipse(Ellipse& e) {
  e.det = e.cxx * e.cyy - e.cxy * e.cxy;
  if (e.det <= 0 || e.cyy <= 0) return false;
  e.spanQ24 = int64_t((Int128(e.det) << 24) / (Int128(e.cyy) * e.cyy));
  return true;
}

/// Threshold on the quadratic form (px^4 Q24) for normalised radius^2 s2 (Q16).
int64_t formThreshold(const Ellipse& e, int64_t s2Q16) { return int64_t((Int128(4 * s2Q16) * e.det) >> 8); }

/// Rows [y0, y1] the ellipse of normalised radius^2 s2 can reach, clipped to the frame.
bool rowRange(const Ellipse& e, int64_t s2Q16, int height, int& y0, int& y1) {
  const int64_t k = (4 * s2Q16 * e.cyy) >> 8;  // half-height^2, px^2 Q16
  const int64_t h = int64_t(detail::isqrtRound<uint64_t>(uint64_t(k)));  // px Q8
  y0 = int(std::max<int64_t>(0, floorDiv(e.myQ8 - h, 256)));
  y1 = int(std::min<int64_t>(height - 1, floorDiv(e.myQ8 + h, 256) + 1));
  return y0 <= y1;
}

/// Columns [lo, hi] of row y that may lie inside normalised radius^2 s2 (one pixel generous: the per-pixel test
/// decides), clipped to the frame.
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

/// Least-squares plane I = a + b u + c v over samples at integer offsets (u, v) from the window origin.
struct PlaneSums {
  int64_t n = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0, si = 0, sui = 0, svi = 0;
  void add(int64_t u, int64_t v, int64_t i) {
    ++n;
    su += u;
    sv += v;
    suu += u * u;
    suv += u * v;
    svv += v * v;
    si += i;
    sui += u * i;
    svi += v * i;
  }
};

struct Plane {
  int64_t a = 0, b = 0, c = 0;  ///< grey Q16 at (0, 0), grey per px Q16 along u and v
  int64_t at(int64_t u, int64_t v) const { return a + b * u + c * v; }
};

/// Solves the 3x3 normal equations by Cramer's rule in 128 bits; a constant (the mean) when they are degenerate
/// or the samples are too few for a slope to mean anything.
bool solvePlane(const PlaneSums& s, Plane& p) {
  if (s.n == 0) return false;
  using W = Int128;
  const W m00 = s.n, m01 = s.su, m02 = s.sv, m11 = s.suu, m12 = s.suv, m22 = s.svv;
  const W r0 = s.si, r1 = s.sui, r2 = s.svi;
  const W c00 = m11 * m22 - m12 * m12, c01 = m01 * m22 - m12 * m02, c02 = m01 * m12 - m11 * m02;
  const W det = m00 * c00 - m01 * c01 + m02 * c02;
  constexpr int64_t kMinSamplesForSlope = 12;
  if (s.n < kMinSamplesForSlope || det <= 0) {
    p = Plane{(s.si * 65536 + s.n / 2) / s.n, 0, 0};
    return true;
  }
  const W detA = r0 * c00 - m01 * (r1 * m22 - m12 * r2) + m02 * (r1 * m12 - m11 * r2);
  const W detB = m00 * (r1 * m22 - m12 * r2) - r0 * c01 + m02 * (m01 * r2 - r1 * m02);
  const W detC = m00 * (m11 * r2 - r1 * m12) - m01 * (m01 * r2 - r1 * m02) + r0 * c02;
  p.a = int64_t(detA * 65536 / det);
  p.b = int64_t(detB * 65536 / det);
  p.c = int64_t(detC * 65536 / det);
  return true;
}

/// Normalised radii^2 (Q16) of the zones, from rho = r1/r2 (see refinement.hpp).
struct Zones {
  int64_t core, ringLo, ringHi, surroundLo, surroundHi, inner, outer;
};

Zones zonesFor(Q16 rho) {
  const Q16 one = Q16::one();
  const Q16 w = one - rho;  // ring width / r2
  auto sq = [](Q16 s) { return int64_t((s * s).raw()); };
  return Zones{sq(rho.divInt(2)),          sq(rho + w.divInt(4)),          sq(rho + (w * Q16::fromRatio(3, 4))),
               sq(one + w.divInt(4)),      sq(one + w * Q16::fromRatio(3, 4)), sq((one + rho).divInt(2)),
               sq(one + w.divInt(2))};
}

struct Window {
  Ellipse e;
  Zones z;
  int x0 = 0, y0 = 0;  ///< integer origin of the plane coordinates (u, v)
};

/// The quadratic form of the pixels of one row relative to the ellipse (px^4 Q24), stepped along x exactly:
/// q(x) = cyy dx^2 + lin dx + c with dx = 256 x - mx, so q(x+1) - q(x) = cyy (512 dx + 65536) + 256 lin, whose own
/// step is 2^17 cyy. Integer adds only: the same values as evaluating the form at each pixel.
struct RowForm {
  int64_t q, dq, ddq;
  RowForm(const Ellipse& e, int y, int x) {
    const int64_t dy = int64_t(y) * 256 - e.myQ8;
    const int64_t lin = -2 * e.cxy * dy, dx = int64_t(x) * 256 - e.mxQ8;
    q = e.cyy * dx * dx + lin * dx + e.cxx * dy * dy;
    dq = e.cyy * (512 * dx + 65536) + 256 * lin;
    ddq = e.cyy * 131072;
  }
  void step() {
    q += dq;
    dq += ddq;
  }
};

/// The sums over u of one row's samples; v is constant along the row and folded in once by addRow (the same
/// integer totals as PlaneSums::add per sample).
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

void addRow(PlaneSums& p, const RowSums& r, int64_t v) {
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

void levelSums(const LumaView& img, const Window& w, PlaneSums& centre, PlaneSums& ring) {
  const Ellipse& e = w.e;
  const int64_t tCore = formThreshold(e, w.z.core), tRingLo = formThreshold(e, w.z.ringLo),
                tRingHi = formThreshold(e, w.z.ringHi), tSurLo = formThreshold(e, w.z.surroundLo),
                tSurHi = formThreshold(e, w.z.surroundHi);
  int ya, yb;
  if (!rowRange(e, w.z.surroundHi, img.height, ya, yb)) return;
  for (int y = ya; y <= yb; ++y) {
    int lo, hi;
    if (!rowSpan(e, y, w.z.surroundHi, img.width, lo, hi)) continue;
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

/// Sums of the ring-ness w (Q12) over the outer zone, and pixel and ring-ness sums over the inner zone.
struct WeightSums {
  int64_t ring = 0, ringU = 0, ringV = 0;        ///< outer zone: sum w, sum w u, sum w v
  int64_t inN = 0, inU = 0, inV = 0;             ///< inner zone: pixels, sum u, sum v
  int64_t inW = 0, inWU = 0, inWV = 0;           ///< inner zone: sum w, sum w u, sum w v
  int64_t centre = 0, centreU = 0, centreV = 0;  ///< centre-ness 1 - mu w over the inner zone (set by the caller)
};

/// 1 / (C - R) in Q20 (C - R in grey Q16), kept away from zero by `minDiff` with the sign of the contrast.
int64_t inverseQ20(int64_t diffQ16, int64_t minDiffQ16) {
  if (diffQ16 >= 0 && diffQ16 < minDiffQ16) diffQ16 = minDiffQ16;
  if (diffQ16 < 0 && diffQ16 > -minDiffQ16) diffQ16 = -minDiffQ16;
  return (int64_t(1) << 36) / diffQ16;
}

/// One row of weightSums over [lo, hi]: the sums over u (v is folded in by the caller). cAt is C at (lo, v) in
/// grey Q16, stepped by the plane's slope; the 1/(C - R) interpolation is stepped by invStepQ16 per pixel.
struct WeightRow {
  RowForm f;
  int64_t cAt, cStep, invLo, invStepQ16;
};

void weightRow(const uint8_t* row, int stepBytes, int lo, int hi, int64_t u0, WeightRow r, int64_t tIn, int64_t tOut,
               WeightSums& s) {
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

void weightSums(const LumaView& img, const Window& w, const Plane& c, const Plane& r, int64_t minDiffQ16,
                WeightSums& s) {
  const Ellipse& e = w.e;
  const int64_t tIn = formThreshold(e, w.z.inner), tOut = formThreshold(e, w.z.outer);
  int ya, yb;
  if (!rowRange(e, w.z.outer, img.height, ya, yb)) return;
  for (int y = ya; y <= yb; ++y) {
    int lo, hi;
    if (!rowSpan(e, y, w.z.outer, img.width, lo, hi)) continue;
    const int64_t v = y - w.y0;
    // 1/(C - R) varies slowly (illumination): interpolate it linearly along the row between the span ends
    const int64_t invLo = inverseQ20(c.at(lo - w.x0, v) - r.at(lo - w.x0, v), minDiffQ16);
    const int64_t invHi = inverseQ20(c.at(hi - w.x0, v) - r.at(hi - w.x0, v), minDiffQ16);
    const int64_t invStepQ16 = hi > lo ? ((invHi - invLo) * 65536) / (hi - lo) : 0;
    WeightSums row;
    weightRow(img.row(y), img.stepBytes, lo, hi, lo - w.x0,
              WeightRow{RowForm(e, y, lo), c.at(lo - w.x0, v), c.b, invLo, invStepQ16}, tIn, tOut, row);
    s.ring += row.ring;
    s.ringU += row.ringU;
    s.ringV += row.ring * v;
    s.inN += row.inN;
    s.inU += row.inU;
    s.inV += row.inN * v;
    s.inW += row.inW;
    s.inWU += row.inWU;
    s.inWV += row.inW * v;
  }
}

/// sqrt(areaQ12 / pi) in px Q16 for an area in px Q12.
Q16 radiusFromAreaQ12(int64_t areaQ12) {
  if (areaQ12 <= 0) return Q16();
  const uint64_t v = (uint64_t(areaQ12) << 20) / 355 * 113;  // area px * 2^32 / pi
  return Q16::fromRaw(int32_t(detail::isqrtRound<uint64_t>(v)));
}

bool makeWindow(const CccCandidate& cand, const Params& p, Window& w) {
  if (cand.covXXQ8 <= 0 || cand.covYYQ8 <= 0 || cand.covXXQ8 > kMaxVarianceQ8 || cand.covYYQ8 > kMaxVarianceQ8) {
    return false;
  }
  w.e.mxQ8 = (int64_t(cand.x.raw()) + 128) >> 8;
  w.e.myQ8 = (int64_t(cand.y.raw()) + 128) >> 8;
  w.e.cxx = cand.covXXQ8;
  w.e.cxy = cand.covXYQ8;
  w.e.cyy = cand.covYYQ8;
  if (!finishEllipse(w.e)) return false;
  w.z = zonesFor(p.radiusRatio);
  w.x0 = int(cand.x.roundToInt());
  w.y0 = int(cand.y.roundToInt());
  return true;
}

/// Centroid offset sum/weight in px Q16.
int64_t centroidQ16(int64_t origin, int64_t weightedSum, int64_t weight) {
  return origin * 65536 + (weightedSum * 65536) / weight;
}

/// The ring level R is measured in the middle of the ring, which a small blurred ring never darkens fully, so w is
/// too large by an unknown factor 1/mu (the ring centroid does not care; the centre-ness 1 - w does). The known
/// geometry fixes mu: with true weights the centre's share of the filled area is (r1/r2)^2 = q, i.e.
/// (1-q) (N_in - mu W_in) = q mu W_ring, so mu = (1-q) N_in / ((1-q) W_in + q W_ring). A CCC gives mu in
/// [contrastScaleMin, contrastScaleMax]; an 'O' glyph or a ring of another ratio does not.
bool calibrateContrast(const Params& p, WeightSums& s, int64_t& muQ16) {
  const int64_t q = p.areaRatio.raw(), oneMinusQ = 65536 - q;
  const Int128 den = Int128(oneMinusQ) * s.inW + Int128(q) * s.ring;
  if (s.ring <= 0 || s.inN <= 0 || den <= 0) return false;
  muQ16 = int64_t(Int128(oneMinusQ) * s.inN * kOneQ12 * 65536 / den);
  if (muQ16 < p.contrastScaleMin.raw() || muQ16 > p.contrastScaleMax.raw()) return false;
  s.centre = s.inN * kOneQ12 - ((muQ16 * s.inW) >> 16);
  s.centreU = s.inU * kOneQ12 - int64_t((Int128(muQ16) * s.inWU) >> 16);
  s.centreV = s.inV * kOneQ12 - int64_t((Int128(muQ16) * s.inWV) >> 16);
  s.ringU = int64_t((Int128(muQ16) * s.ringU) >> 16);  // the ring sums with the true contrast
  s.ringV = int64_t((Int128(muQ16) * s.ringV) >> 16);
  s.ring = (muQ16 * s.ring) >> 16;
  return s.centre > 0 && s.ring > 0;
}

struct PassResult {
  WeightSums s;
  int64_t muQ16 = 0;
  int64_t px = 0, py = 0;  ///< centre, px Q16
  int64_t diff0 = 0;       ///< centre minus ring level at the window origin, grey Q16
};

/// One refinement pass over window w: levels, weights, perspective-corrected centre.
bool refinePass(const LumaView& img, const Window& w, CccKind kind, const Params& p, PassResult& r) {
  PlaneSums cs, rs;
  levelSums(img, w, cs, rs);
  Plane c, rp;
  if (!solvePlane(cs, c) || !solvePlane(rs, rp)) return false;
  r.diff0 = c.a - rp.a;
  const int64_t minDiff = int64_t(p.minContrast) << 16;
  if ((kind == CccKind::kWhite) ? r.diff0 < minDiff : r.diff0 > -minDiff) return false;
  weightSums(img, w, c, rp, minDiff / 2, r.s);
  if (!calibrateContrast(p, r.s, r.muQ16)) return false;
  const int64_t e1x = centroidQ16(w.x0, r.s.centreU, r.s.centre), e1y = centroidQ16(w.y0, r.s.centreV, r.s.centre);
  const int64_t erx = centroidQ16(w.x0, r.s.ringU, r.s.ring), ery = centroidQ16(w.y0, r.s.ringV, r.s.ring);
  // concentricity of the two grey centroids (radius from the effective filled area)
  const Q16 r2 = radiusFromAreaQ12(r.s.centre + r.s.ring);
  const int64_t tol = int64_t((p.concentricTolPx + p.concentricTolRel * r2).raw());
  if ((e1x - erx) * (e1x - erx) + (e1y - ery) * (e1y - ery) > tol * tol) return false;
  const int64_t q = p.correctPerspective ? p.areaRatio.raw() : 0;
  r.px = e1x + (((e1x - erx) * q) >> 16);
  r.py = e1y + (((e1y - ery) * q) >> 16);
  return true;
}

/// The window of the second pass: centred on the first pass's centre, and the mask ellipse scaled so that its
/// area equals the grey effective filled area (blur moves the mask's edges of small rings by up to ~0.7 px, the
/// linear weights' sums do not move), so the zones sit where the rings really are.
void rescaleWindow(Window& w, const PassResult& r) {
  w.e.mxQ8 = (r.px + 128) >> 8;
  w.e.myQ8 = (r.py + 128) >> 8;
  const int64_t sqrtDetQ8 = int64_t(detail::isqrtRound<uint64_t>(uint64_t(w.e.det)));
  // ellipse area = 4 pi sqrt(det) px^2; grey area = (centre + ring) / 4096 px^2; pi ~ 355/113
  const Int128 num = Int128(r.s.centre + r.s.ring) * 256 * 113;
  Int128 den = Int128(sqrtDetQ8) * 4096 * 4 * 355;
  if (den <= 0) return;
  // keep the scale within [1/2, 2]: anything further off is not a ring the mask saw correctly
  if (num > 2 * den) den = num / 2;
  if (2 * num < den) den = 2 * num;
  w.e.cxx = int64_t(Int128(w.e.cxx) * num / den);
  w.e.cxy = int64_t(Int128(w.e.cxy) * num / den);
  w.e.cyy = int64_t(Int128(w.e.cyy) * num / den);
  if (!finishEllipse(w.e)) w.e.det = 0;
}

bool refineOne(const LumaView& img, const CccCandidate& cand, const Params& p, Ccc& out) {
  Window w;
  if (!makeWindow(cand, p, w)) return false;
  PassResult first, r;
  if (!refinePass(img, w, cand.kind, p, first)) return false;
  rescaleWindow(w, first);
  if (w.e.det <= 0 || w.e.cxx > kMaxVarianceQ8 || w.e.cyy > kMaxVarianceQ8) return false;
  if (!refinePass(img, w, cand.kind, p, r)) return false;
  // sanity: the refined centre stays near the mask centroid
  const Q16 r2 = radiusFromAreaQ12((cand.centreArea + cand.ringArea) * kOneQ12);
  const int64_t maxShift = int64_t((p.maxRefineShiftRel * r2).raw());
  const int64_t dx = r.px - cand.x.raw(), dy = r.py - cand.y.raw();
  if (dx * dx + dy * dy > maxShift * maxShift) return false;
  out.x = Q16::fromRaw(int32_t(r.px));
  out.y = Q16::fromRaw(int32_t(r.py));
  out.innerRadiusPx = radiusFromAreaQ12(r.s.centre);
  out.outerRadiusPx = radiusFromAreaQ12(r.s.centre + r.s.ring);
  out.kind = cand.kind;
  const int64_t contrast = (r.diff0 < 0 ? -r.diff0 : r.diff0) >> 16;
  out.contrast = uint8_t(std::min<int64_t>(contrast, 255));
  return true;
}

}  // namespace

Status<VisionError> run(const RefinementInput& in, RefinementOutput& out) {
  if (in.candidates == nullptr || in.params == nullptr || out.cccs == nullptr || in.image.empty()) {
    return VisionError::kBadInput;
  }
  out.cccs->clear();
  out.cccs->resetOverflow();
  out.rejected = 0;
  for (const CccCandidate& cand : *in.candidates) {
    Ccc ccc;
    if (!refineOne(in.image, cand, *in.params, ccc)) {
      ++out.rejected;
      continue;
    }
    (void)out.cccs->push_back(ccc);  // a full vector refuses and counts; reported below
  }
  if (out.cccs->overflowCount() != 0) return VisionError::kOutputOverflow;
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
