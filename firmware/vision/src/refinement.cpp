#include "vision/refinement.hpp"

#include <algorithm>

#include "vision/refinement_budget.hpp"
#include "vision/refinement_sums.hpp"

namespace arreg::vision {
namespace {

using refine::Ellipse;
using refine::Plane;
using refine::PlaneSums;
using refine::WeightSums;
using refine::Window;
using refine::Zones;

constexpr int64_t kOneQ12 = 4096;
/// Largest filled-region variance refined, px^2 Q8: r2 <= kMaxRefinedRadiusPx = 128 px (variance r2^2 / 4) keeps
/// every product below within int64 and bounds a candidate's work (refinement_budget.hpp).
constexpr int64_t kMaxVarianceQ8 = kMaxRefinedRadiusPx * kMaxRefinedRadiusPx / 4 * 256;

/// Sets det and spanQ24 from the covariance; false when degenerate.
bool finishEllipse(Ellipse& e) {
  e.det = e.cxx * e.cyy - e.cxy * e.cxy;
  if (e.det <= 0 || e.cyy <= 0) return false;
  e.spanQ24 = int64_t((Int128(e.det) << 24) / (Int128(e.cyy) * e.cyy));
  return true;
}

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

Zones zonesFor(Q16 rho) {
  const Q16 one = Q16::one();
  const Q16 w = one - rho;  // ring width / r2
  auto sq = [](Q16 s) { return int64_t((s * s).raw()); };
  return Zones{sq(rho.divInt(2)),
               sq(rho + w.divInt(4)),
               sq(rho + (w * Q16::fromRatio(3, 4))),
               sq(one + w.divInt(4)),
               sq(one + w * Q16::fromRatio(3, 4)),
               sq((one + rho).divInt(2)),
               sq(one + w.divInt(2))};
}

/// sqrt(areaQ12 / pi) in px Q16 for an area in px Q12.
Q16 radiusFromAreaQ12(int64_t areaQ12) {
  if (areaQ12 <= 0) return Q16();
  const uint64_t v = (uint64_t(areaQ12) << 20) / 355 * 113;  // area px * 2^32 / pi
  return Q16::fromRaw(int32_t(detail::isqrtRound<uint64_t>(v)));
}

/// Row strides (refinement_budget.hpp: rows kept across each zone). The first pass only places and scales the
/// second pass's window, so its level planes and weights take a bounded number of rows at any size. The second
/// pass sets the precision: its level planes' slopes, taken over fewer rows, move the centre (20 rows: RMS 0.030 ->
/// 0.036 px on CCCs of r2 > 20 px, ccc_miss_report FOCAL=550), 64 rows do not (0.0297 -> 0.0299 px); its weights
/// keep every row up to r2 ~ 51 px (128 rows), past the largest CCC the board sees, so a candidate's work is bounded.
/// The height of the zone of normalised radius^2 s2 is 2 sqrt(4 s2 cyy) px.
int strideFor(const Ellipse& e, int64_t s2Q16, int64_t rows) {
  const int64_t heightQ8 = 2 * int64_t(detail::isqrtRound<uint64_t>(uint64_t((4 * s2Q16 * e.cyy) >> 8)));
  return rowStride(heightQ8 >> 8, rows);
}

void setStrides(Window& w, bool firstPass) {
  w.levelStride = strideFor(w.e, w.z.surroundHi, firstPass ? kLevelRowsFirst : kLevelRowsSecond);
  w.weightStride = strideFor(w.e, w.z.outer, firstPass ? kWeightRowsFirst : kWeightRowsSecond);
}

/// Scales weight sums over every `stride`-th row to the whole window (each sampled row stands for `stride`).
void scaleRows(WeightSums& s, int stride) {
  if (stride == 1) return;
  for (int64_t* v : {&s.ring, &s.ringU, &s.ringV, &s.inN, &s.inU, &s.inV, &s.inW, &s.inWU, &s.inWV}) *v *= stride;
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
  setStrides(w, true);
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
  int64_t slopeQ16 = 0;    ///< the steeper level plane's |slope along u| + |slope along v|, grey Q16 per px
};

/// One refinement pass over window w: levels, weights, perspective-corrected centre.
bool refinePass(const LumaView& img, const Window& w, CccKind kind, const Params& p, PassResult& r) {
  PlaneSums cs, rs;
  refine::levelSums(img, w, cs, rs);
  Plane c, rp;
  if (!solvePlane(cs, c) || !solvePlane(rs, rp)) return false;
  r.diff0 = c.a - rp.a;
  r.slopeQ16 = std::max(std::abs(c.b) + std::abs(c.c), std::abs(rp.b) + std::abs(rp.c));
  const int64_t minDiff = int64_t(p.minContrast) << 16;
  if ((kind == CccKind::kWhite) ? r.diff0 < minDiff : r.diff0 > -minDiff) return false;
  refine::weightSums(img, w, c, rp, minDiff / 2, r.s);
  scaleRows(r.s, w.weightStride);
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

/// The pass after `first`: its window re-centred and rescaled to first's result, every row.
bool nextPass(const LumaView& img, Window& w, const PassResult& first, CccKind kind, const Params& p, PassResult& r) {
  rescaleWindow(w, first);
  if (w.e.det <= 0 || w.e.cxx > kMaxVarianceQ8 || w.e.cyy > kMaxVarianceQ8) return false;
  setStrides(w, false);
  return refinePass(img, w, kind, p, r);
}

bool finishCcc(const CccCandidate& cand, const PassResult& r, const Params& p, Ccc& out);

/// The placing pass and, when `precise`, the precise pass in the window it placed and scaled.
bool refineOne(const LumaView& img, const CccCandidate& cand, const Params& p, bool precise, Ccc& out) {
  Window w;
  if (!makeWindow(cand, p, w)) return false;
  PassResult first, r;
  if (!refinePass(img, w, cand.kind, p, first)) return false;
  if (!precise) return finishCcc(cand, first, p, out);
  if (!nextPass(img, w, first, cand.kind, p, r)) return false;
  return finishCcc(cand, r, p, out);
}

/// How far (px Q16) the precise pass may move a seed's centre and stand: a quarter pixel or r2 / 24, whichever is
/// larger. A window that far off moves a painted CCC's centre by under 0.008 px (refinement_test: r2 = 6, 12, 24 px
/// seeded 0.25, 0.5, 1 px off: 0.0078, 0.0069, 0.0044 px; twice as far off: 0.024-0.083 px at r2 6-12).
int64_t seedToleranceQ16(int64_t r2Q16) { return std::max<int64_t>(65536 / 4, r2Q16 / 24); }

/// A seed has no mask whose topology says that its ring is whole and nothing covers it. Something that does cover
/// part of it tilts the level planes: across r2 they may change by at most a quarter of the centre-ring contrast.
/// (refinement_test: a painted CCC under an occluder darker than the background, over any part of it, tilts them
/// by 0.24-1.15 of the contrast, and its centre is off by up to 0.87 px; the session's and the golden scenes' seeds,
/// with illumination gradients and vignetting, by 0.018 median, 0.067 at the 99th percentile, 0.23 at most.)
bool levelsFlat(int64_t r2Q16, const PassResult& r) {
  const int64_t change = (r.slopeQ16 * r2Q16) >> 16, contrast = r.diff0 < 0 ? -r.diff0 : r.diff0;
  return 4 * change <= contrast;
}

/// A seed (frontend/roi_seeds.hpp) has the grey area of the last frame and a predicted centre: the precise pass at
/// once, and once more around its result when it moved the centre more than seedToleranceQ16.
bool refineSeed(const LumaView& img, const CccCandidate& seed, const Params& p, Ccc& out, uint32_t& recentred) {
  Window w;
  if (!makeWindow(seed, p, w)) return false;
  setStrides(w, false);
  PassResult a, b;
  if (!refinePass(img, w, seed.kind, p, a)) return false;
  const int64_t r2 = radiusFromAreaQ12((seed.centreArea + seed.ringArea) * kOneQ12).raw();  // the predicted r2
  const int64_t dx = a.px - seed.x.raw(), dy = a.py - seed.y.raw(), tol = seedToleranceQ16(r2);
  if (dx * dx + dy * dy <= tol * tol) return levelsFlat(r2, a) && finishCcc(seed, a, p, out);
  ++recentred;
  if (!nextPass(img, w, a, seed.kind, p, b)) return false;
  return levelsFlat(r2, b) && finishCcc(seed, b, p, out);
}

/// The refined CCC of candidate `cand` from its last pass `r`; false when the centre moved too far.
bool finishCcc(const CccCandidate& cand, const PassResult& r, const Params& p, Ccc& out) {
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
  out.recentred = 0;
  out.coarse = 0;
  for (std::size_t i = 0; i < in.candidates->size(); ++i) {
    const CccCandidate& cand = (*in.candidates)[i];
    const bool precise = i < in.precise;
    out.coarse += precise ? 0 : 1;
    Ccc ccc;
    const bool refined = in.seeds ? refineSeed(in.image, cand, *in.params, ccc, out.recentred)
                                  : refineOne(in.image, cand, *in.params, precise, ccc);
    if (!refined) {
      ++out.rejected;
      continue;
    }
    (void)out.cccs->push_back(ccc);  // a full vector refuses and counts; reported below
  }
  if (out.cccs->overflowCount() != 0) return VisionError::kOutputOverflow;
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
