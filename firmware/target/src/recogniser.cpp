#include "target/recogniser.hpp"

#include <algorithm>
#include <limits>

namespace arreg::target {
namespace {

using I128 = Int128;
constexpr int kMaxCoordinatePx = 4096;
/// Widening of each pattern's u window for the estimate of sideUMayLieIn (1/256 px inputs): over 350 k random
/// convex quadrilaterals (recogniser_property_test) the estimate and the Q32 u differ by < 0.0125 but for one
/// near-degenerate shape (< 0.025). The margin is an empirical bound, not a proof: that test guards it.
const Q32 kUPrefilterMargin = Q32::fromRatio(5, 100);

// Exact integer geometry on the Q16 raw centres (|raw| <= 2^28 for centres within kMaxCoordinatePx, so
// differences fit 2^29, products 2^58 and squares of products 2^116: int64_t for first-order terms, __int128 for
// their squares).
struct IPoint {
  int64_t x, y;
};
IPoint ipt(const vision::Ccc& c) { return {c.x.raw(), c.y.raw()}; }
int64_t cross(IPoint o, IPoint a, IPoint b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
int64_t dot(IPoint o, IPoint a, IPoint b) { return (a.x - o.x) * (b.x - o.x) + (a.y - o.y) * (b.y - o.y); }
int64_t dist2(IPoint a, IPoint b) { return dot(a, b, b); }
int signOf(int64_t v) { return (v > 0) - (v < 0); }
/// v * r for a Q32 ratio r in [0, 1], rounded down: thresholds on integer squares.
I128 scaled(I128 v, Q32 r) { return (v * I128(r.raw())) >> 32; }

/// Total order used to rank CCCs: contrast, then ring size, then position. Makes the search order-independent.
bool ranksBefore(const vision::Ccc& a, const vision::Ccc& b) {
  if (a.contrast != b.contrast) return a.contrast > b.contrast;
  if (a.outerRadiusPx != b.outerRadiusPx) return a.outerRadiusPx > b.outerRadiusPx;
  if (a.y != b.y) return a.y < b.y;
  if (a.x != b.x) return a.x < b.x;
  return a.innerRadiusPx < b.innerRadiusPx;
}

Point2 toPoint(const vision::Ccc& c) { return {c.x.convert<32, int64_t>(), c.y.convert<32, int64_t>()}; }

/// Corners in local units: relative to `origin` (Q16 raw), divided by 64, in Q32 (see projective.hpp ranges).
Point2 localUnits(const vision::Ccc& c, IPoint origin) {
  return {Q32::fromRaw((c.x.raw() - origin.x) * 1024), Q32::fromRaw((c.y.raw() - origin.y) * 1024)};
}

/// A corner's ring within `ratioMax` of the side's mean radius `rMean` (Q16 raw units); true when unknown.
bool pairRadiiFit(const vision::Ccc& c, Q32 rMean, Q32 ratioMax) {
  const Q32 r = Q32::fromInt(c.outerRadiusPx.raw());
  if (r.raw() <= 0 || rMean.raw() <= 0) return true;
  return r <= rMean * ratioMax && r * ratioMax >= rMean;
}

}  // namespace

bool Recogniser::preparePatterns(const TargetModel& model) {
  patterns_.clear();
  sense_ = 0;
  if (model.patterns.empty()) return false;
  const Q32 inv64 = Q32::fromRatio(1, 64);
  for (const PatternModel& p : model.patterns) {
    std::array<Point2, 4> q;
    for (int i = 0; i < 4; ++i) q[i] = Point2{p.pointsMm[i].x * inv64, p.pointsMm[i].y * inv64};
    const Q32 turn = (q[1].x - q[0].x) * (q[2].y - q[1].y) - (q[1].y - q[0].y) * (q[2].x - q[1].x);
    const int sense = turn.raw() > 0 ? 1 : (turn.raw() < 0 ? -1 : 0);
    SquareHomography hom;
    Point2 uv;
    const Point2 p4{p.pointsMm[4].x * inv64, p.pointsMm[4].y * inv64};
    if (sense == 0 || (sense_ != 0 && sense != sense_) || !squareToQuad(q, hom) || !quadToSquare(hom, p4, uv))
      return false;
    // Parallelogram area |(Q1 - Q0) x (Q3 - Q0)| in mm^2 (units of 64 mm squared, times 4096).
    const Q32 area = abs((q[1].x - q[0].x) * (q[3].y - q[0].y) - (q[1].y - q[0].y) * (q[3].x - q[0].x)).mulInt(4096);
    const Q32 ring = model.ccc.outerRadiusMm;
    PatternFrame frame{uv.x, uv.y, sense, (ring * ring) / area};
    // (side / ring)^2 bounds: side |P0 P1| in units of 64 mm, so times 4096 for mm^2.
    const Q32 side2 = ((q[1].x - q[0].x) * (q[1].x - q[0].x) + (q[1].y - q[0].y) * (q[1].y - q[0].y)).mulInt(4096);
    const Q32 tol2 = params_.sideToRingTol * params_.sideToRingTol;
    const Q32 nominal2 = side2 / (ring * ring);
    const Q32 lo = nominal2 / tol2, hi = nominal2 * tol2;
    if (patterns_.empty() || lo < sideToRing2Lo_) sideToRing2Lo_ = lo;
    if (patterns_.empty() || hi > sideToRing2Hi_) sideToRing2Hi_ = hi;
    sense_ = sense;
    uLo_[patterns_.size() % uLo_.size()] = uv.x - params_.sideTolU - kUPrefilterMargin;
    uHi_[patterns_.size() % uHi_.size()] = uv.x + params_.sideTolU + kUPrefilterMargin;
    if (!patterns_.push_back(frame)) return false;
  }
  return true;
}

void Recogniser::collectCccs(const IVector<vision::Ccc>& in, const TargetModel& model) {
  cccs_.clear();
  const Q32 ringRatio = model.ccc.innerRadiusMm / model.ccc.outerRadiusMm;
  const Q32 ringTol = ringRatio * params_.ringRatioTol;
  for (const vision::Ccc& c : in) {
    if (c.kind != vision::CccKind::kWhite) continue;
    ++stats_.whiteCccs;
    // The integer geometry assumes centres within +-4096 px (2^28 Q16 raw): a front end bug otherwise.
    const Q16 bound = Q16::fromInt(kMaxCoordinatePx);
    if (abs(c.x) > bound || abs(c.y) > bound || c.outerRadiusPx < Q16() || c.innerRadiusPx < Q16()) {
      ++stats_.outOfRange;
      continue;
    }
    if (c.outerRadiusPx.raw() > 0 && c.innerRadiusPx.raw() > 0) {
      const Q32 ratio = c.innerRadiusPx.convert<32, int64_t>() / c.outerRadiusPx.convert<32, int64_t>();
      if (abs(ratio - ringRatio) > ringTol) {
        ++stats_.ringRejected;
        continue;
      }
    }
    // Bounded insertion into the ranked list: keeps the kMaxTargetCccs best, whatever the input order.
    std::size_t pos = cccs_.size();
    while (pos > 0 && ranksBefore(c, cccs_[pos - 1])) --pos;
    if (pos == cccs_.capacity()) {
      ++stats_.cccsDropped;
      continue;
    }
    if (cccs_.full()) {
      cccs_.pop_back();
      ++stats_.cccsDropped;
    }
    (void)cccs_.push_back(c);
    for (std::size_t i = cccs_.size() - 1; i > pos; --i) cccs_[i] = cccs_[i - 1];
    cccs_[pos] = c;
  }
}

// P4 = `mid` within max(colinearTolPx, len * colinearTolRel) of the chord e0-e1 and between its ends. A cheap
// int64 test with the Manhattan length L1 >= len first rejects most triples; survivors get the exact test in
// 128 bits: |cross| = distance * len.
bool Recogniser::colinear(int e0, int mid, int e1, int64_t len2) const {
  const IPoint pe0 = ipt(cccs_[e0]), pm = ipt(cccs_[mid]), pe1 = ipt(cccs_[e1]);
  const int64_t cr = cross(pe0, pe1, pm);
  const int64_t absCr = cr < 0 ? -cr : cr;
  const int64_t relDen = colinearRelDen_;
  const int64_t absTol = params_.colinearTolPx.raw();
  const int64_t dx = pe1.x - pe0.x, dy = pe1.y - pe0.y;
  const int64_t l1 = (dx < 0 ? -dx : dx) + (dy < 0 ? -dy : dy);
  if (absCr > absTol * l1 && absCr > l1 * l1 / relDen) return false;
  // Past the bound above |cr| <= max(absTol l1, l1^2 / relDen), so cr^2 relDen^2 <= 2^120: no overflow.
  const I128 cr2 = I128(cr) * cr, l2 = len2;
  if (cr2 > I128(absTol) * absTol * l2 && cr2 * relDen * relDen > l2 * l2) return false;
  const int64_t along = dot(pe0, pe1, pm);
  const int64_t margin = int64_t(scaled(len2, params_.middleMarginRel));
  return along >= margin && along <= len2 - margin;
}

/// Outer radii r0, r1 (Q16 raw) within radiusRatioMax of each other (true when either is unknown). Three radii are
/// alike (max/min within the ratio) exactly when each pair of them is. Q32::fromInt(lo) * ratio is lo * ratio.raw()
/// exactly (the low 32 bits of lo << 32 are zero), wrapped to 64 bits as that product would be.
bool Recogniser::radiiAlike(int64_t r0, int64_t r1) const {
  const int64_t lo = std::min(r0, r1), hi = std::max(r0, r1);
  return lo <= 0 || hi * (int64_t(1) << 32) <= int64_t(uint64_t(lo) * uint64_t(params_.radiusRatioMax.raw()));
}

/// Pairwise tables of one run, O(n^2) once instead of per triple: squared distances and the radii-alike bits.
void Recogniser::preparePairTables() {
  const int n = int(cccs_.size());
  std::array<IPoint, limits::kMaxTargetCccs> pt;
  std::array<int64_t, limits::kMaxTargetCccs> radius;
  const Q32 inv64 = Q32::fromRatio(1, 64);
  for (int i = 0; i < n; ++i) {
    pt[i] = ipt(cccs_[i]), radius[i] = cccs_[i].outerRadiusPx.raw(), alike_[i] = 0;
    const Q32 rl = cccs_[i].outerRadiusPx.convert<32, int64_t>() * inv64;  // radius in 64 px units
    measured2_[i] = rl * rl;
  }
  for (int i = 0; i < n; ++i) {
    dist2_[i][i] = 0;
    for (int j = i + 1; j < n; ++j) {  // both tables are symmetric
      dist2_[i][j] = dist2_[j][i] = dist2(pt[i], pt[j]);
      if (radiiAlike(radius[i], radius[j])) {
        alike_[i] |= 1u << j;
        alike_[j] |= 1u << i;
      }
    }
  }
}

void Recogniser::searchTriples() {
  const int n = int(cccs_.size());
  stats_.triplesTested = uint32_t(n * (n - 1) * (n - 2) / 6);
  preparePairTables();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (((alike_[i] >> j) & 1u) == 0) {  // every triple (i, j, k) has unlike radii
        stats_.tripleRadiiRejected += uint32_t(n - 1 - j);
        continue;
      }
      const uint32_t both = alike_[i] & alike_[j];
      for (int k = j + 1; k < n; ++k) {
        if (((both >> k) & 1u) == 0) {
          ++stats_.tripleRadiiRejected;
          continue;
        }
        if (!searchTriple(i, j, k)) return;
      }
    }
  }
}

/// One triple of alike radii: colinear with a side's scale, then its corner pairs. False when a cap ends the search.
bool Recogniser::searchTriple(int i, int j, int k) {
  const int64_t dab = dist2_[i][j], dac = dist2_[i][k], dbc = dist2_[j][k];
  // The two farthest apart are the side's ends; the third is the candidate P4.
  int e0 = i, mid = k, e1 = j;
  int64_t len2 = dab;
  if (dac >= len2 && dac >= dbc) e0 = i, mid = j, e1 = k, len2 = dac;
  else if (dbc > len2) e0 = j, mid = i, e1 = k, len2 = dbc;
  if (!colinear(e0, mid, e1, len2)) return true;
  if (!sideToRingFits(e0, mid, e1, len2)) {
    ++stats_.tripleRadiiRejected;
    return true;
  }
  ++stats_.colinearTriples;
  if (stats_.colinearTriples > limits::kMaxColinearTriples) {
    stats_.tripleCapHit = true;
    return false;
  }
  searchPairs(e0, mid, e1);
  return !stats_.quadCapHit && !stats_.candidateCapHit;
}

// The side's length to the scale of its rings. Squares of Q16 raw values are the Q32 raw values of the
// squares.
bool Recogniser::sideToRingFits(int e0, int mid, int e1, int64_t len2) const {
  const int64_t rSum = int64_t(cccs_[e0].outerRadiusPx.raw()) + cccs_[mid].outerRadiusPx.raw() +
                       cccs_[e1].outerRadiusPx.raw();  // 3 x mean radius, Q16 raw
  if (cccs_[e0].outerRadiusPx.raw() <= 0 || cccs_[mid].outerRadiusPx.raw() <= 0 || cccs_[e1].outerRadiusPx.raw() <= 0)
    return true;  // radii unknown: nothing to check
  // (len / mean r)^2 = 9 len2 / rSum^2 against Q32 bounds, cross-multiplied in 128 bits (len2 < 2^60, rSum^2 <
  // 2^66, bounds < 2^40 raw): exact, no division.
  const I128 num = (I128(len2) * 9) << 32;
  const I128 den = I128(rSum) * rSum;
  return num >= I128(sideToRing2Lo_.raw()) * den && num <= I128(sideToRing2Hi_.raw()) * den;
}

/// The corners a side can have: every other CCC of a fitting ring size whose offset from the line (|cross| =
/// distance x chord length) is in [minOffset, maxOffset], with that signed offset. O(n) per side, so the pair loop
/// below only meets plausible corners.
std::size_t Recogniser::sideCorners(int e0, int mid, int e1, std::array<Corner, limits::kMaxTargetCccs>& out) {
  const int n = int(cccs_.size());
  const IPoint p0 = ipt(cccs_[e0]), p1 = ipt(cccs_[e1]);
  const I128 minOffset = scaled(dist2_[e0][e1], params_.cornerOffsetRel);
  const I128 maxOffset = I128(dist2_[e0][e1]) * params_.cornerOffsetMaxRel.roundToInt();
  const int64_t ratioMax = std::max<int64_t>(params_.cornerOffsetRatioMax.roundToInt(), 1);
  const Q32 rMean = Q32::fromInt(int64_t(cccs_[e0].outerRadiusPx.raw()) + cccs_[mid].outerRadiusPx.raw() +
                                 cccs_[e1].outerRadiusPx.raw())
                        .divInt(3);  // Q16 raw units
  std::size_t count = 0;
  for (int a = 0; a < n; ++a) {
    if (a == e0 || a == mid || a == e1) continue;
    if (!pairRadiiFit(cccs_[a], rMean, params_.radiusRatioMax)) {
      ++stats_.pairRadiiRejected;
      continue;
    }
    const int64_t s = cross(p0, p1, ipt(cccs_[a]));
    const I128 d = s < 0 ? -I128(s) : I128(s);
    if (s == 0 || d < minOffset || d > maxOffset) {
      ++stats_.sideRejected;
      continue;
    }
    const int64_t absS = s < 0 ? -s : s;
    constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
    const int64_t timesRatio = absS > kMax / ratioMax ? kMax : absS * ratioMax;
    out[count++] = Corner{a, s, absS, signOf(s), timesRatio, cccs_[a].x.raw(), cccs_[a].y.raw(), {}};
  }
  // P4's u estimate in the frame of each corner's quadrilaterals: P0 is the chord end the model's turning sense
  // puts on the corner's side (searchPairs); once per corner, not per pair
  const IPoint pm = ipt(cccs_[mid]);
  for (std::size_t k = 0; k < count; ++k) {
    const bool forward = signOf(out[k].s) == sense_;
    const IPoint o = forward ? p0 : p1, q1 = forward ? p1 : p0;
    out[k].u = uCornerTerms({out[k].x - o.x, out[k].y - o.y}, {q1.x - o.x, q1.y - o.y}, {pm.x - o.x, pm.y - o.y});
  }
  return count;
}

void Recogniser::searchPairs(int e0, int mid, int e1) {
  std::array<Corner, limits::kMaxTargetCccs> corners;
  const std::size_t m = sideCorners(e0, mid, e1, corners);
  const IPoint pe0 = ipt(cccs_[e0]), pe1 = ipt(cccs_[e1]);
  for (std::size_t x = 0; x < m; ++x) {
    const Corner& ca = corners[x];
    // The other corners lie on the side the model's turning sense puts them: that end of the chord is P0 (a pair
    // is on one side, so ca's side is the pair's).
    const bool forward = ca.sign == sense_;
    const int i0 = forward ? e0 : e1, i1 = forward ? e1 : e0, a = ca.index;
    const IPoint p0 = forward ? pe0 : pe1, p1 = forward ? pe1 : pe0, pa{ca.x, ca.y};
    for (std::size_t y = x + 1; y < m; ++y) {
      const Corner& cb = corners[y];
      ++stats_.pairsTested;
      // on one side of the chord, their offsets within cornerOffsetRatioMax of each other
      if (ca.sign != cb.sign || ca.absS > cb.absSTimesRatio || cb.absS > ca.absSTimesRatio) {
        ++stats_.sideRejected;
        continue;
      }
      const int b = cb.index;
      const IPoint pb{cb.x, cb.y};
      // Convex with the model's sense, as i0 i1 a b or i0 i1 b a. The turns at i0 and i1 have that sense already
      // (both corners on the sense side of the chord, checked above); the two others are the signed areas of
      // (i1, a, b) and (a, b, i0), and swapping a and b negates both exactly: two crosses decide both orders.
      const int t1 = signOf(cross(p1, pa, pb));
      const int t2 = signOf(cross(pa, pb, p0));
      std::array<int, 5> quad{};
      const UCornerTerms* u2 = &ca.u;
      const UCornerTerms* u3 = &cb.u;
      if (t1 == sense_ && t2 == sense_) {
        quad = {i0, i1, a, b, mid};
      } else if (t1 == -sense_ && t2 == -sense_) {
        quad = {i0, i1, b, a, mid};
        std::swap(u2, u3);
      } else {
        ++stats_.convexRejected;
        continue;
      }
      if (++stats_.quadsTested > limits::kMaxQuadTests) {
        stats_.quadCapHit = true;
        return;
      }
      tryQuad(quad, *u2, *u3);
      if (stats_.candidateCapHit) return;
    }
  }
}

/// P4's u within sideTolU of some pattern's.
bool Recogniser::uFitsAnyPattern(Q32 u) const {
  for (const PatternFrame& p : patterns_)
    if (abs(u - p.u) <= params_.sideTolU) return true;
  return false;
}

/// `u2`, `u3`: the terms of P4's u estimate of corners idx[2], idx[3] (sideCorners), so that the division-free
/// estimate (sideUMayLieIn, P4's u in a pattern's widened window) costs a few products here.
void Recogniser::tryQuad(const std::array<int, 5>& idx, const UCornerTerms& u2, const UCornerTerms& u3) {
  const IPoint origin = ipt(cccs_[idx[0]]);
  if (!sideUMayLieIn(u2, u3, uLo_.data(), uHi_.data(), int(patterns_.size()))) {
    ++stats_.patternRejected;
    return;
  }
  std::array<Point2, 4> quad;
  for (int i = 0; i < 4; ++i) quad[i] = localUnits(cccs_[idx[i]], origin);
  SquareHomography hom;
  SquarePoint h;
  if (!homographyAtScale(idx[0], quad, hom)) return;
  if (!projectToSquare(hom, localUnits(cccs_[idx[4]], origin), h)) {
    ++stats_.patternRejected;
    return;
  }
  // u first: most quads miss every pattern's u window, and then v's division is not needed.
  const Q32 u = h.u / h.w;
  if (!uFitsAnyPattern(u)) {
    ++stats_.patternRejected;
    return;
  }
  const Point2 uv{u, h.v / h.w};
  Q32 bestScore = Q32::max();
  const int best = bestPattern(uv, bestScore);
  if (best < 0) {
    ++stats_.patternRejected;
    return;
  }
  std::array<Point2, 5> local;
  for (int i = 0; i < 4; ++i) local[i] = quad[i];
  local[4] = localUnits(cccs_[idx[4]], origin);
  if (!radiiFit(idx, local, hom, uv, patterns_[best])) return;
  Candidate cand;
  cand.match.patternIndex = uint8_t(best);
  for (int i = 0; i < 5; ++i) {
    cand.match.pointsPx[i] = toPoint(cccs_[idx[i]]);
    cand.match.outerRadiusPx[i] = cccs_[idx[i]].outerRadiusPx;
    cand.ccc[i] = uint8_t(idx[i]);
    cand.match.cccMask |= 1u << idx[i];
  }
  cand.match.sideU = uv.x;
  cand.match.sideV = uv.y;
  cand.match.score = bestScore;
  if (!candidates_.push_back(cand)) {  // full: the search ends here (its cost bounded by the capacity)
    ++stats_.candidatesDropped;
    stats_.candidateCapHit = true;
  }
}

/// The square-to-quad homography, and P0's ring (CCC `i0`) against its scale there, before P4's place is worked out
/// (most clutter and lattice quadrilaterals are at the wrong scale): radiiFit would reject those with the same bits,
/// whichever pattern fits. Only P0: the other corners' tests need a division each, dearer than the u test they
/// would save. False (counted) when either fails.
bool Recogniser::homographyAtScale(int i0, const std::array<Point2, 4>& quad, SquareHomography& hom) {
  if (!squareToQuad(quad, hom)) {
    ++stats_.patternRejected;
    return false;
  }
  if (!p0ScaleFitsSomePattern(i0, hom)) {
    ++stats_.scaleRejected;
    return false;
  }
  return true;
}

/// The pattern whose P4 place (u, v) is nearest `uv` (L1) within sideTolU, sideTolV, and that distance; -1: none.
int Recogniser::bestPattern(const Point2& uv, Q32& bestScore) const {
  int best = -1;
  for (std::size_t p = 0; p < patterns_.size(); ++p) {
    const Q32 du = abs(uv.x - patterns_[p].u), dv = abs(uv.y - patterns_[p].v);
    if (du <= params_.sideTolU && dv <= params_.sideTolV && du + dv < bestScore) best = int(p), bestScore = du + dv;
  }
  return best;
}

/// P0's outer radius (CCC `i0`) within ringScaleTol of what pattern p's ring would measure there, for some p (true
/// when it is unknown): radiiFit's first test (at P0 w = 1 and the local coordinates are 0, so J = [[a, b], [d, e]])
/// with each pattern's ring-area ratio. False: radiiFit rejects the quadrilateral whichever pattern P4 picks.
bool Recogniser::p0ScaleFitsSomePattern(int i0, const SquareHomography& hom) const {
  if (cccs_[i0].outerRadiusPx.raw() <= 0) return true;
  const Q32 tol2 = params_.ringScaleTol * params_.ringScaleTol;
  const Q32 det = abs(hom.a * hom.e - hom.b * hom.d), measured2 = measured2_[i0];
  for (const PatternFrame& p : patterns_) {
    const Q32 expected2 = det * p.ringAreaRatio;
    if (measured2 <= expected2 * tol2 && measured2 * tol2 >= expected2) return true;
  }
  return false;
}

bool Recogniser::radiiFit(const std::array<int, 5>& idx, const std::array<Point2, 5>& local,
                          const SquareHomography& hom, const Point2& uv, const PatternFrame& pattern) {
  // w = g u + h v + 1 at the square's corners (0,0), (1,0), (1,1), (0,1): products by 0 and 1 are exact, so these
  // are the bits depthFactor gives.
  const std::array<Q32, 5> depth = {Q32(1), hom.g + Q32(1), (hom.g + hom.h) + Q32(1), hom.h + Q32(1),
                                    depthFactor(hom, uv)};
  const Q32 tol2 = params_.ringScaleTol * params_.ringScaleTol;
  Q32 kMin = Q32::max(), kMax = Q32::min();
  for (int i = 0; i < 5; ++i) {
    const Q16 r = cccs_[idx[i]].outerRadiusPx;
    if (r.raw() <= 0) return true;  // radii unknown: nothing to check
    const Q32 w = depth[i];
    // Local area scale of the homography at (u, v): |det J| with J = [[a - g x, b - h x], [d - g y, e - h y]] / w.
    const Q32 x = local[i].x, y = local[i].y;
    const Q32 det = (hom.a - hom.g * x) * (hom.e - hom.h * y) - (hom.b - hom.h * x) * (hom.d - hom.g * y);
    // at P0 w is exactly 1, and a division by 1 is exact: the bits without the division
    const Q32 expected2 = (i == 0 ? abs(det) : abs(det) / (w * w)) * pattern.ringAreaRatio;  // (64 px)^2
    const Q32 measured2 = measured2_[idx[i]];                                                // (r / 64)^2, once per run
    if (measured2 > expected2 * tol2 || measured2 * tol2 < expected2) {
      ++stats_.scaleRejected;
      return false;
    }
    const Q32 k = r.convert<32, int64_t>() * w;
    kMin = min(kMin, k);
    kMax = max(kMax, k);
  }
  if (kMin.raw() <= 0 || kMax > kMin * params_.radiusSpread) {
    ++stats_.radiusRejected;
    return false;
  }
  return true;
}

void Recogniser::resolve(IVector<TargetMatch>& out) {
  // Best score first (stable: equal scores keep their deterministic search order).
  for (std::size_t i = 1; i < candidates_.size(); ++i)
    for (std::size_t j = i; j > 0 && candidates_[j].match.score < candidates_[j - 1].match.score; --j) {
      const Candidate t = candidates_[j];
      candidates_[j] = candidates_[j - 1];
      candidates_[j - 1] = t;
    }
  uint32_t used = 0;  // bit per CCC index (kMaxTargetCccs <= 32)
  static_assert(limits::kMaxTargetCccs <= 32);
  for (const Candidate& c : candidates_) {
    if ((c.match.cccMask & used) != 0) {
      ++stats_.overlapsRejected;
      (void)alternates_.push_back(c.match);  // capacity = candidates': cannot overflow
      continue;
    }
    if (out.push_back(c.match)) used |= c.match.cccMask;
  }
  // Report order: pattern, then P0 top to bottom, left to right.
  auto before = [](const TargetMatch& a, const TargetMatch& b) {
    if (a.patternIndex != b.patternIndex) return a.patternIndex < b.patternIndex;
    if (a.pointsPx[0].y != b.pointsPx[0].y) return a.pointsPx[0].y < b.pointsPx[0].y;
    return a.pointsPx[0].x < b.pointsPx[0].x;
  };
  for (std::size_t i = 1; i < out.size(); ++i)
    for (std::size_t j = i; j > 0 && before(out[j], out[j - 1]); --j) {
      const TargetMatch t = out[j];
      out[j] = out[j - 1];
      out[j - 1] = t;
    }
}

Status<TargetError> Recogniser::run(const IVector<vision::Ccc>& cccs, const TargetModel& model,
                                    IVector<TargetMatch>& out) {
  stats_ = RecogniserStats{};
  out.clear();
  candidates_.clear();
  alternates_.clear();
  if (!preparePatterns(model)) return TargetError::kBadModel;
  colinearRelDen_ = (Q32(1) / params_.colinearTolRel).roundToInt();
  collectCccs(cccs, model);
  searchTriples();
  const uint32_t overflowBefore = out.overflowCount();
  resolve(out);
  if (out.overflowCount() != overflowBefore) return TargetError::kOutputFull;
  if (out.empty()) return TargetError::kNoTarget;
  return Status<TargetError>::ok();
}

}  // namespace arreg::target
