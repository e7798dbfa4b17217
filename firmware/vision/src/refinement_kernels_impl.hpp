#pragma once
// The implementations behind refinement_kernels.hpp (refinement_kernels*.cpp), internal to arreg_vision.
#include "vision/refinement_kernels.hpp"

namespace arreg::vision::detail {

/// The weight of pixel k of a row (the definition of WeightSpanFn; unsigned products wrap as the signed ones of
/// the reference refinement would, without undefined behaviour).
inline int64_t weightAt(const WeightLine& l, int64_t k, int64_t grey) {
  const int64_t cAt = int64_t(uint64_t(l.cLo) + uint64_t(k) * uint64_t(l.cStep));
  const int64_t inv = l.invLo + (int64_t(uint64_t(k) * uint64_t(l.invStepQ16)) >> 16);
  const int64_t num = (cAt - (grey << 16)) >> 8;
  const int64_t p = int64_t(uint64_t(num) * uint64_t(inv)) >> 16;
  return p < 0 ? 0 : (p > 4096 ? 4096 : p);
}

/// True when, for every pixel k in [ka, kb] of the row, C(k) fits int32 (|C| < 2^31, so C >> 8 and the numerator
/// (C >> 8) - (I << 8) stay below 2^24 in magnitude) and |1/(C - R)(k)| < 2^22: then the product is below 2^46
/// and its bits 16..47 are exactly product >> 16. Both are monotone in k, so their ends bound them. A CCC window
/// has |C| <= 2^24 (grey Q16) and |1/(C - R)| <= 2^36 / (minContrast 2^15) <= 2^21 for minContrast >= 1.
inline bool fitsLanes(const WeightLine& l, int64_t ka, int64_t kb) {
  constexpr int64_t kC = int64_t(1) << 31, kInv = int64_t(1) << 22, kInputs = int64_t(1) << 40;
  auto in = [](int64_t v, int64_t lim) { return v > -lim && v < lim; };
  if (!in(l.cLo, kC) || !in(l.cStep, kC) || !in(l.invLo, kInv) || !in(l.invStepQ16, kInputs)) return false;
  auto cAt = [&](int64_t k) { return l.cLo + k * l.cStep; };  // below 2^42: k < kMaxFrameWidth
  auto inv = [&](int64_t k) { return l.invLo + ((k * l.invStepQ16) >> 16); };
  return in(cAt(ka), kC) && in(cAt(kb), kC) && in(inv(ka), kInv) && in(inv(kb), kInv);
}

/// True when the level zones are nested and disjoint, tCore < tRingLo <= tRingHi < tSurLo <= tSurHi (every refined
/// window's are: formThreshold grows with the normalised radius), and every threshold is within +-2^62. Then a
/// pixel in the ring's range is never a centre pixel, so the kernels test the ring's range alone; and with |q| <=
/// 2^62 (LevelLine) q - t cannot wrap, so a range lo <= q <= hi is the one unsigned compare q - lo <= hi - lo.
inline bool nestedZones(const LevelLine& l) {
  constexpr int64_t kLimit = int64_t(1) << 62;
  const bool inLimits = l.tCore >= -kLimit && l.tSurHi <= kLimit;
  return inLimits && l.tCore < l.tRingLo && l.tRingLo <= l.tRingHi && l.tRingHi < l.tSurLo && l.tSurLo <= l.tSurHi;
}

/// Adds the weights of pixels a..b (none when a > b) to w and wk (the scalar loop; the vector kernels' tails).
void weightSpanScalar(const uint8_t* row, int stepBytes, int lo, int a, int b, const WeightLine& line, int64_t& w,
                      int64_t& wk);
/// Adds the weights of pixels from..to (none when from > to) to out: w and wk, and inW and inWK for those in
/// [ia, ib] (empty when ia > ib).
void weightRangeScalar(const uint8_t* row, int stepBytes, int lo, int from, int to, int ia, int ib,
                       const WeightLine& line, WeightTotals& out);
void weightRowScalar(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                     const WeightLine& line, WeightTotals& out);

void levelRowScalar(const uint8_t* row, int stepBytes, int width, int lo, int hi, int64_t u0, const LevelLine& line,
                    LevelTotals& centre, LevelTotals& ring);

void weightRowByFormScalar(const uint8_t* row, int stepBytes, int width, int lo, int hi, const WeightLine& line,
                           const WeightForm& form, WeightTotals& out);

/// LevelRowsFn a row at a time with a LevelRowFn (the definition the vector forms are tested against).
template <LevelRowFn Row>
void levelRowsEach(int stepBytes, int width, const LevelLine& zones, const LevelRowSpan* rows, int count,
                   refine::PlaneSums& centre, refine::PlaneSums& ring) {
  LevelLine line = zones;
  for (int i = 0; i < count; ++i) {
    const LevelRowSpan& r = rows[i];
    line.q0 = r.q0;
    line.dq0 = r.dq0;
    LevelTotals c, g;
    Row(r.row, stepBytes, width, r.lo, r.hi, r.u0, line, c, g);
    refine::addRow(centre, c, r.v);
    refine::addRow(ring, g, r.v);
  }
}

/// Adds one row's weight totals (k = x - lo) into a window's weight sums (u = u0 + k, v).
inline void addWeightRow(refine::WeightSums& s, const WeightTotals& t, int64_t u0, int64_t v) {
  s.ring += t.w;
  s.ringU += t.wk + u0 * t.w;
  s.ringV += t.w * v;
  s.inN += t.inN;
  s.inU += t.inK + u0 * t.inN;
  s.inV += t.inN * v;
  s.inW += t.inW;
  s.inWU += t.inWK + u0 * t.inW;
  s.inWV += t.inW * v;
}

/// WeightRowsFn a row at a time with a WeightRowByFormFn (the definition the vector forms are tested against).
template <WeightRowByFormFn Row>
void weightRowsEach(int stepBytes, int width, const WeightForm& zones, const WeightRowSpan* rows, int count,
                    refine::WeightSums& s) {
  WeightForm form = zones;
  for (int i = 0; i < count; ++i) {
    const WeightRowSpan& r = rows[i];
    form.q0 = r.q0;
    form.dq0 = r.dq0;
    WeightTotals t;
    Row(r.row, stepBytes, width, r.lo, r.hi, r.line, form, t);
    addWeightRow(s, t, r.u0, r.v);
  }
}

extern const RefinementKernels kScalarRefinementKernels;
#if defined(__x86_64__)
extern const RefinementKernels kAvx2RefinementKernels;
extern const RefinementKernels kAvx512RefinementKernels;
#endif
#if defined(__aarch64__)
extern const RefinementKernels kNeonRefinementKernels;
#endif

}  // namespace arreg::vision::detail
