#include "vision/pairing.hpp"

#include <algorithm>

namespace arreg::vision {
namespace {

enum class Verdict : uint8_t { kNoRing, kAreaRatio, kCentroid, kShape, kColour, kCandidate };

Moments sum(const Moments& p, const Moments& q) {
  return Moments{p.area + q.area,   p.sumX + q.sumX,   p.sumY + q.sumY,
                 p.sumXX + q.sumXX, p.sumXY + q.sumXY, p.sumYY + q.sumYY};
}

/// Central second moment (n*s_uv - s_u*s_v) / n^2 in px^2 Q8, rounded to nearest.
int64_t centralQ8(int64_t n, int64_t suv, int64_t su, int64_t sv) {
  // below 2^16 pixels (r2 < 144 px) every term fits int64: |su|, |sv| <= n 2^11 and |suv| <= n 2^22 (coordinates
  // below 2^11), so n suv and su sv stay below 2^54 and their difference times 256 below 2^63; same result
  if (n < 65536) {
    const int64_t num = (n * suv - su * sv) * 256, den = n * n;
    return num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
  }
  const Int128 num = (Int128(n) * suv - Int128(su) * sv) * 256;
  const Int128 den = Int128(n) * n;
  return int64_t(num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den));
}

struct Shape {
  Q16 x, y;                           ///< centroid, px
  int64_t cxx = 0, cxy = 0, cyy = 0;  ///< covariance, px^2 Q8
};

/// The centroid only (the ring's: the centroid test needs no more).
Shape centroidOf(const Moments& m) {
  Shape s;
  s.x = Q16::fromRaw(int32_t((m.sumX * 65536 + m.area / 2) / m.area));
  s.y = Q16::fromRaw(int32_t((m.sumY * 65536 + m.area / 2) / m.area));
  return s;
}

Shape shapeOf(const Moments& m) {
  Shape s = centroidOf(m);
  s.cxx = centralQ8(m.area, m.sumXX, m.sumX, m.sumX);
  s.cxy = centralQ8(m.area, m.sumXY, m.sumX, m.sumY);
  s.cyy = centralQ8(m.area, m.sumYY, m.sumY, m.sumY);
  return s;
}

/// Radius of a disc of `area` px, Q16: sqrt(area / pi) with pi ~ 355/113.
Q16 discRadius(int64_t area) {
  const uint64_t v = (uint64_t(area) << 32) / 355 * 113;
  return Q16::fromRaw(int32_t(detail::isqrtRound<uint64_t>(v)));
}

constexpr uint32_t kManyHoles = 0xFFFFFFFFu;  ///< PairingOutput::holeOf: two or more significant holes

/// Component ci can be a centre: hole-free, not at the border, large enough, of an accepted kind, inside a ring of
/// the other colour with exactly one significant hole (ci itself when minCentreAreaPx >= minHoleAreaPx).
bool hasRing(const PairingInput& in, const PairingOutput& out, uint32_t ci) {
  const IVector<Component>& comps = in.labelling->components;
  const Params& p = *in.params;
  const Component& c = comps[ci];
  if (c.touchesBorder || c.area < p.minCentreAreaPx || c.enclosing >= comps.size()) return false;
  if (!(c.white ? in.acceptWhite : in.acceptBlack)) return false;
  if (out.holeOf[ci] != 0) return false;  // the centre disc is hole-free
  const uint32_t eh = out.holeOf[c.enclosing];
  const Component& e = comps[c.enclosing];
  return !e.touchesBorder && e.white != c.white && eh != 0 && eh != kManyHoles;
}

bool areaRatioOk(const Params& p, int64_t centre, int64_t filled, Q16 r2) {
  const Q16 tol = p.radiusRatioTolerance + (r2.raw() > 0 ? p.radiusRatioTolPx / r2 : Q16());
  const Q16 lo = p.radiusRatio - tol, hi = p.radiusRatio + tol;
  const int64_t loSq = lo.raw() > 0 ? int64_t((lo * lo).raw()) : 0, hiSq = int64_t((hi * hi).raw());
  // centre / filled in [lo^2, hi^2], compared in Q16 without division
  const int64_t lhs = centre * 65536;
  return lhs >= loSq * filled && lhs <= hiSq * filled;
}

bool centroidsOk(const Params& p, const Shape& c, const Shape& e, Q16 r2) {
  const int64_t dx = int64_t(c.x.raw()) - e.x.raw(), dy = int64_t(c.y.raw()) - e.y.raw();
  const int64_t tol = int64_t((p.centreTolPx + p.centreTolRel * r2).raw());
  return dx * dx + dy * dy <= tol * tol;
}

/// (cxx - cyy) / (2 trace) and cxy / trace in Q16.
void normalisedShape(const Shape& s, int64_t& diff, int64_t& cross) {
  const int64_t t = s.cxx + s.cyy;
  diff = t > 0 ? (s.cxx - s.cyy) * 32768 / t : 0;
  cross = t > 0 ? s.cxy * 65536 / t : 0;
}

/// `r1` is the centre disc's radius: pixelisation of the centre sets the tolerance.
bool shapeOk(const Params& p, const Shape& c, const Shape& f, Q16 r1) {
  int64_t dc, xc, df, xf;
  normalisedShape(c, dc, xc);
  normalisedShape(f, df, xf);
  const int64_t tol = int64_t(p.shapeTol.raw()) + (r1.raw() > 0 ? (int64_t(p.shapeTolPx.raw()) << 16) / r1.raw() : 0);
  if ((dc > df ? dc - df : df - dc) > tol || (xc > xf ? xc - xf : xf - xc) > tol) return false;
  // axis ratio of the filled ellipse: lambdaMin / lambdaMax >= minAxisRatio^2
  const int64_t t = f.cxx + f.cyy;
  const int64_t d = f.cxx - f.cyy;
  const int64_t disc = int64_t(detail::isqrtRound<uint64_t>(uint64_t(d * d + 4 * f.cxy * f.cxy)));
  const Int128 lmax = t + disc, lmin = t - disc;
  const Int128 r = p.minAxisRatio.raw();
  return lmin * 65536 * 65536 >= r * r * lmax;
}

/// area / (4 pi sqrt(det Cov)) within 1 +- ellipseFillTol (pi ~ 355/113), in 128-bit integers.
bool ellipseFillOk(const Params& p, int64_t area, const Shape& f) {
  const int64_t det = f.cxx * f.cyy - f.cxy * f.cxy;  // px^4 Q16
  if (det <= 0) return false;
  const int64_t sqrtDet = int64_t(detail::isqrtRound<uint64_t>(uint64_t(det)));  // px^2 Q8
  const Int128 lhs = Int128(area) * 256 * 113 * 65536;  // area * 113 in px^2 Q8, scaled by 2^16
  const Int128 ell = Int128(sqrtDet) * 4 * 355;         // ellipse area * 113, px^2 Q8
  const Int128 tol = p.ellipseFillTol.raw();
  return lhs >= ell * (65536 - tol) && lhs <= ell * (65536 + tol);
}

bool colourOk(const PackedMask& mask, const Component& c, const Shape& s) {
  const int64_t x = s.x.roundToInt(), y = s.y.roundToInt();
  if (x < 0 || y < 0 || x >= mask.width() || y >= mask.height()) return false;
  return mask.get(int(x), int(y)) == (c.white != 0);
}

/// The one pass over all components (the per-component cost of the stage, ~10 instructions): each component's
/// significant holes in holeOf (0 none, i + 1 the one hole i, kManyHoles several), and the components that have
/// any in `rings` (to visit, and to reset holeOf after the run), in the order of their first significant hole: a
/// ring with exactly one comes in the raster order of its centre.
void findHoles(const IVector<Component>& comps, const Params& p, PairingOutput& out) {
  const uint32_t n = uint32_t(std::min(comps.size(), out.holeOf.size()));  // equal capacities: all of them
  const int64_t minHole = p.minHoleAreaPx;
  const Component* c = comps.data();
  uint32_t* holeOf = out.holeOf.data();
  uint16_t* rings = out.rings.data();
  uint32_t k = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t e = c[i].enclosing;  // kNoComponent is >= n
    if (e >= n) continue;
    const uint32_t v = holeOf[e];
    // a busy frame's specks mostly lie in one background region, whose hole count is settled after two of them
    if (v == kManyHoles || c[i].area < minHole) continue;
    if (v == 0) {
      rings[k++] = uint16_t(e);
      holeOf[e] = i + 1;
    } else {
      holeOf[e] = kManyHoles;
    }
  }
  out.ringCount = k;
}

/// Components of an accepted kind among the first `end` (the noRing counter's base).
uint32_t acceptedBefore(const PairingInput& in, uint32_t end) {
  if (in.acceptWhite && in.acceptBlack) return end;
  uint32_t n = 0;
  for (uint32_t i = 0; i < end; ++i)
    n += ((in.labelling->components)[i].white ? in.acceptWhite : in.acceptBlack) ? 1 : 0;
  return n;
}

/// The tests of centre component ci (which hasRing) and the ring around it, cheapest first; the candidate when all
/// pass.
/// `out.shapeTests` counts the pairs that got as far as the moment tests (the costly part), `out.momentWork` the
/// rows and runs their moment walks read.
Verdict judge(const PairingInput& in, PairingOutput& out, uint32_t ci, CccCandidate& cand) {
  const IVector<Component>& comps = in.labelling->components;
  const Params& p = *in.params;
  const Component& c = comps[ci];
  const int64_t filled = int64_t(c.area) + comps[c.enclosing].area;
  const Q16 r2 = discRadius(filled);
  if (!areaRatioOk(p, c.area, filled, r2)) return Verdict::kAreaRatio;
  ++out.shapeTests;
  Moments mc, me;  // labelling leaves the moments to the few components that get here
  out.momentWork += componentMoments(*in.labelling, ci, c.enclosing, mc, me);
  const Moments mf = sum(mc, me);
  const Shape sc = shapeOf(mc), se = centroidOf(me), sf = shapeOf(mf);
  if (!centroidsOk(p, sc, se, r2)) return Verdict::kCentroid;
  if (!shapeOk(p, sc, sf, discRadius(mc.area)) || !ellipseFillOk(p, mf.area, sf)) return Verdict::kShape;
  if (!colourOk(*in.mask, c, sc)) return Verdict::kColour;
  cand.centre = ci;
  cand.ring = c.enclosing;
  cand.kind = c.white ? CccKind::kWhite : CccKind::kBlack;
  cand.x = sf.x;
  cand.y = sf.y;
  cand.covXXQ8 = sf.cxx;
  cand.covXYQ8 = sf.cxy;
  cand.covYYQ8 = sf.cyy;
  cand.centreArea = mc.area;
  cand.ringArea = me.area;
  return Verdict::kCandidate;
}

void count(PairingRejects& r, Verdict v) {
  switch (v) {
    case Verdict::kNoRing: ++r.noRing; break;
    case Verdict::kAreaRatio: ++r.areaRatio; break;
    case Verdict::kCentroid: ++r.centroid; break;
    case Verdict::kShape: ++r.shape; break;
    case Verdict::kColour: ++r.colour; break;
    case Verdict::kCandidate: break;
  }
}

/// The search's work bounds: pairs through the moment tests, rows and runs their moment walks may read.
struct Budgets {
  uint32_t shapeTests, momentWork;
};

/// One centre candidate through the moment tests, as the raster-order search does; true when the search ends
/// there (a full candidate list, or the moment-test or moment-walk budget spent before the last component; the last
/// walk may overshoot the walk budget by one ring's rows and runs).
bool judgeCentre(const PairingInput& in, PairingOutput& out, uint32_t ci, const Budgets& b) {
  CccCandidate cand;
  const Verdict v = judge(in, out, ci, cand);
  count(out.rejects, v);
  const bool full = v == Verdict::kCandidate && !out.candidates.push_back(cand);
  const bool spent = out.shapeTests == b.shapeTests || out.momentWork >= b.momentWork;
  if (!full && spent && ci + 1 < in.labelling->components.size()) out.shapeTestCapHit = true;
  return full || out.shapeTestCapHit;
}

}  // namespace

CccCandidate movedBy(const CccCandidate& c, int dx, int dy) {
  CccCandidate m = c;
  m.x = Q16::fromRaw(c.x.raw() + (int32_t(dx) << 16));
  m.y = Q16::fromRaw(c.y.raw() + (int32_t(dy) << 16));
  return m;
}

void moveBy(IVector<CccCandidate>& candidates, int dx, int dy) {
  if (dx == 0 && dy == 0) return;
  for (CccCandidate& c : candidates) c = movedBy(c, dx, dy);
}

Status<VisionError> run(const PairingInput& in, PairingOutput& out) {
  if (in.labelling == nullptr || in.mask == nullptr || in.params == nullptr) return VisionError::kBadInput;
  const IVector<Component>& comps = in.labelling->components;
  out.candidates.clear();
  out.candidates.resetOverflow();
  out.rejects = PairingRejects{};
  out.shapeTests = 0;
  out.momentWork = 0;
  out.shapeTestCapHit = false;
  out.ringCount = 0;
  const Budgets budgets{std::min<uint32_t>(in.maxShapeTests, limits::kMaxPairingShapeTests),
                        std::min<uint32_t>(in.maxMomentWork, limits::kMaxPairingMomentWork)};
  if (budgets.shapeTests == 0 || budgets.momentWork == 0) return VisionError::kCandidateOverflow;
  findHoles(comps, *in.params, out);
  // The centres in raster order: through the rings' one holes when every centre is a significant hole
  // (minCentreAreaPx >= minHoleAreaPx, the defaults), else over all components. `end`: the components the
  // raster-order search reached (the rest are not counted as rejected).
  uint32_t end = uint32_t(comps.size()), judged = 0;
  if (in.params->minCentreAreaPx >= in.params->minHoleAreaPx) {
    for (uint32_t r = 0; r < out.ringCount; ++r) {
      const uint32_t h = out.holeOf[out.rings[r]];
      if (h == kManyHoles || !hasRing(in, out, h - 1)) continue;
      ++judged;
      if (judgeCentre(in, out, h - 1, budgets)) {
        end = h;
        break;
      }
    }
  } else {
    for (uint32_t ci = 0; ci < comps.size(); ++ci) {
      if (!hasRing(in, out, ci)) continue;
      ++judged;
      if (judgeCentre(in, out, ci, budgets)) {
        end = ci + 1;
        break;
      }
    }
  }
  out.rejects.noRing = acceptedBefore(in, end) - judged;
  for (uint32_t r = 0; r < out.ringCount; ++r) out.holeOf[out.rings[r]] = 0;  // holeOf is all zero between runs
  if (out.candidates.overflowCount() != 0 || out.shapeTestCapHit) return VisionError::kCandidateOverflow;
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
