// The AVX2 weight kernel of refinement_kernels.hpp: eight pixels per step in 32-bit lanes, with the 64-bit
// product of the reference as two 32x32->64 multiplies. The function carries target("avx2") so the rest of the
// program stays baseline x86-64; refinementKernels() uses it only when the CPU reports AVX2. Rows whose values do
// not fit the lanes (see fitsLanes) and the pixels past the last full vector go to the scalar reference.
#if defined(__x86_64__)
#include <immintrin.h>

#include <algorithm>
#include <type_traits>

#include "refinement_kernels_x86.hpp"

namespace arreg::vision::detail {
namespace {

ARREG_AVX2 inline __m256i loadLuma8(const uint8_t* row, int stepBytes, int x) {
  if (stepBytes == 1) return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + x)));
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 2 * x));  // Y0 U Y1 V ...
  return _mm256_cvtepu16_epi32(_mm_and_si128(v, _mm_set1_epi16(0xFF)));
}

/// w for eight pixels: clamp(((C >> 8) - (I << 8)) * inv >> 16, 0, 4096), the product in 64 bits per lane pair.
ARREG_AVX2 inline __m256i weights8(__m256i grey, __m256i cAt, __m256i inv) {
  const __m256i num = _mm256_sub_epi32(_mm256_srai_epi32(cAt, 8), _mm256_slli_epi32(grey, 8));
  const __m256i pe = _mm256_mul_epi32(num, inv);
  const __m256i po = _mm256_mul_epi32(_mm256_srli_epi64(num, 32), _mm256_srli_epi64(inv, 32));
  const __m256i p = _mm256_blend_epi32(_mm256_srli_epi64(pe, 16), _mm256_slli_epi64(po, 16), 0xAA);
  return _mm256_min_epi32(_mm256_max_epi32(p, _mm256_setzero_si256()), _mm256_set1_epi32(4096));
}

/// Per-lane sums: a lane sees at most kMaxFrameWidth / 8 = 160 pixels, so sum w k <= 160 * 4096 * 1280 < 2^31.
struct Lanes {
  __m256i w, wk, inW, inWK;
};

/// The ring-ness weights of eight pixels k..k+7 of a row (WeightLine), k stepped by eight: C(k) and 1/(C - R)(k) in
/// 32-bit lanes, which wrap as their true values do mod 2^32 (fitsLanes keeps those in range).
struct WeightLanes {
  __m256i k, cAt, cStep8, vA, vB, invLo;
  ARREG_AVX2 WeightLanes(const WeightLine& l, int64_t k0) {
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const uint32_t cStep = uint32_t(uint64_t(l.cStep));
    k = _mm256_add_epi32(_mm256_set1_epi32(int32_t(k0)), lane);
    cAt = _mm256_add_epi32(_mm256_set1_epi32(int32_t(uint32_t(uint64_t(l.cLo + k0 * l.cStep)))),
                           _mm256_mullo_epi32(lane, _mm256_set1_epi32(int32_t(cStep))));
    cStep8 = _mm256_set1_epi32(int32_t(cStep * 8u));
    // (k invStep) >> 16 = k A + ((k B) >> 16) with invStep = 65536 A + B, 0 <= B < 65536 (k B < 2^27)
    vA = _mm256_set1_epi32(int32_t(uint32_t(uint64_t(l.invStepQ16 >> 16))));
    vB = _mm256_set1_epi32(int32_t(l.invStepQ16 & 0xFFFF));
    invLo = _mm256_set1_epi32(int32_t(l.invLo));
  }
  ARREG_AVX2 __m256i weights(__m256i grey) const {
    const __m256i inv = _mm256_add_epi32(_mm256_add_epi32(invLo, _mm256_mullo_epi32(k, vA)),
                                         _mm256_srli_epi32(_mm256_mullo_epi32(k, vB), 16));
    return weights8(grey, cAt, inv);
  }
  ARREG_AVX2 void step() {
    k = _mm256_add_epi32(k, _mm256_set1_epi32(8));
    cAt = _mm256_add_epi32(cAt, cStep8);
  }
};

/// The vector part of a row from x = a while eight pixels fit in the row; returns the first pixel not done.
ARREG_AVX2 int weightVectors(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                             const WeightLine& l, WeightTotals& out) {
  WeightLanes wl(l, a - lo);
  const __m256i kEnd = _mm256_set1_epi32(b - lo + 1);
  const bool hasIn = ia <= ib;
  const __m256i inLo = _mm256_set1_epi32(hasIn ? ia - lo - 1 : 0x7FFFFFFF), inHi = _mm256_set1_epi32(ib - lo + 1);
  Lanes s{_mm256_setzero_si256(), _mm256_setzero_si256(), _mm256_setzero_si256(), _mm256_setzero_si256()};
  int x = a;
  for (; x <= b && x + 8 <= width; x += 8) {
    const __m256i k = wl.k;
    const __m256i w = _mm256_and_si256(wl.weights(loadLuma8(row, stepBytes, x)), _mm256_cmpgt_epi32(kEnd, k));
    const __m256i wk = _mm256_mullo_epi32(w, k);
    const __m256i inM = _mm256_and_si256(_mm256_cmpgt_epi32(k, inLo), _mm256_cmpgt_epi32(inHi, k));
    s.w = _mm256_add_epi32(s.w, w);
    s.wk = _mm256_add_epi32(s.wk, wk);
    s.inW = _mm256_add_epi32(s.inW, _mm256_and_si256(w, inM));
    s.inWK = _mm256_add_epi32(s.inWK, _mm256_and_si256(wk, inM));
    wl.step();
  }
  out.w += sumLanes(s.w);
  out.wk += sumLanes(s.wk);
  out.inW += sumLanes(s.inW);
  out.inWK += sumLanes(s.inWK);
  return x;
}

}  // namespace

ARREG_AVX2 void weightRowAvx2(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                              const WeightLine& line, WeightTotals& out) {
  out = WeightTotals{};
  int x = a;
  if (b - a >= 7 && fitsLanes(line, a - lo, b - lo)) {
    x = weightVectors(row, stepBytes, width, lo, a, b, ia, ib, line, out);
  }
  if (x <= b) weightRangeScalar(row, stepBytes, lo, x, b, ia, ib, line, out);
}

namespace {

/// Pixels x..x+7 of a row as eight 32-bit lanes; those past the row read as 0 (the caller masks them out).
ARREG_AVX2 inline __m256i loadLuma8Safe(const uint8_t* row, int stepBytes, int width, int x) {
  if (x + 8 <= width) return loadLuma8(row, stepBytes, x);
  alignas(32) int32_t g[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int j = 0; j < 8 && x + j < width; ++j) g[j] = row[std::ptrdiff_t(x + j) * stepBytes];
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(g));
}

/// The low halves of the 64-bit lanes of a (pixels 0, 1, 4, 5 of eight) and b (2, 3, 6, 7) as eight 32-bit lanes
/// in pixel order.
ARREG_AVX2 inline __m256i packLow(__m256i a, __m256i b) {
  return _mm256_castps_si256(_mm256_shuffle_ps(_mm256_castsi256_ps(a), _mm256_castsi256_ps(b), 0x88));
}

/// A zone's sums in eight 32-bit lanes: a lane sees at most kMaxFrameWidth / 8 = 160 pixels of a row, and with
/// |u| <= kMaxLaneU, u^2 160 < 2^31.
struct LevelLanes {
  __m256i n, su, suu, si, sui;
  ARREG_AVX2 void add(__m256i m, __m256i u, __m256i uu, __m256i g, __m256i ug) {
    n = _mm256_sub_epi32(n, m);  // m is 0 or all ones
    su = _mm256_add_epi32(su, _mm256_and_si256(u, m));
    suu = _mm256_add_epi32(suu, _mm256_and_si256(uu, m));
    si = _mm256_add_epi32(si, _mm256_and_si256(g, m));
    sui = _mm256_add_epi32(sui, _mm256_and_si256(ug, m));
  }
};
/// |u| <= kMaxLaneU keeps a row's totals within int32 too (u^2 1280 < 2^31), so they are summed in 32 bits.
constexpr int64_t kMaxLaneU = 1000;

/// A row's totals of both zones.
ARREG_AVX2 inline void storeTotals(const LevelLanes& c, const LevelLanes& r, LevelTotals& centre, LevelTotals& ring) {
  const __m256i v[8] = {c.n, c.su, c.suu, c.si, c.sui, r.n, r.su, r.suu};
  alignas(32) int32_t t[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(t), sumEach8(v));
  centre = LevelTotals{t[0], t[1], t[2], t[3], t[4]};
  ring = LevelTotals{t[5], t[6], t[7], sumLanes(r.si), sumLanes(r.sui)};
}

/// The quadratic form of eight pixels k..k+7 of a row in two vectors of 64-bit lanes, pixels 0, 1, 4, 5 and 2, 3,
/// 6, 7 of the eight (so that their masks pack to pixel order), each lane stepped by its own difference over eight
/// pixels: q(k + 8) - q(k) = 8 dq(k) + 28 ddq, which grows by 64 ddq. Wrapping adds: the true values' bits.
struct FormLanes {
  __m256i qa, qb, da, db, dd64;
  ARREG_AVX2 FormLanes(int64_t q0s, int64_t d0, int64_t dd0) {
    const uint64_t q0 = uint64_t(q0s), d = uint64_t(d0), dd = uint64_t(dd0);
    auto qAt = [&](uint64_t k) { return int64_t(q0 + k * d + k * (k - 1) / 2 * dd); };
    auto d8At = [&](uint64_t k) { return int64_t(8 * (d + k * dd) + 28 * dd); };
    qa = _mm256_setr_epi64x(qAt(0), qAt(1), qAt(4), qAt(5));
    qb = _mm256_setr_epi64x(qAt(2), qAt(3), qAt(6), qAt(7));
    da = _mm256_setr_epi64x(d8At(0), d8At(1), d8At(4), d8At(5));
    db = _mm256_setr_epi64x(d8At(2), d8At(3), d8At(6), d8At(7));
    dd64 = _mm256_set1_epi64x(int64_t(64 * dd));
  }
  /// Eight 32-bit masks, pixel order: q > t.
  ARREG_AVX2 __m256i above(__m256i t) const { return packLow(_mm256_cmpgt_epi64(qa, t), _mm256_cmpgt_epi64(qb, t)); }
  ARREG_AVX2 void step() {
    qa = _mm256_add_epi64(qa, da);
    qb = _mm256_add_epi64(qb, db);
    da = _mm256_add_epi64(da, dd64);
    db = _mm256_add_epi64(db, dd64);
  }
};

/// The zones of four pixels, one per 64-bit lane of q: notCentre (q > tCore and q outside [tSurLo, tSurHi]) and
/// notRing (q outside [tRingLo, tRingHi]).
struct ZoneCompare {
  __m256i tCore, tRingLo, tRingHi, tSurLo, tSurHi;
  ARREG_AVX2 void classify(__m256i q, __m256i& notCentre, __m256i& notRing) const {
    const __m256i outSur = _mm256_or_si256(_mm256_cmpgt_epi64(tSurLo, q), _mm256_cmpgt_epi64(q, tSurHi));
    notCentre = _mm256_and_si256(_mm256_cmpgt_epi64(q, tCore), outSur);
    notRing = _mm256_or_si256(_mm256_cmpgt_epi64(tRingLo, q), _mm256_cmpgt_epi64(q, tRingHi));
  }
};

/// ZoneCompare for nested zones (nestedZones): a range lo <= q <= hi is the unsigned q - lo <= hi - lo, which
/// AVX2's signed compare takes as (q - lo) ^ 2^63 <= (hi - lo) ^ 2^63, i.e. q + (2^63 - lo) against a constant:
/// an add and a compare where the general test takes two compares and an or.
struct NestedZoneCompare {
  __m256i tCore, ringOffset, ringLimit, surOffset, surLimit;
  ARREG_AVX2 explicit NestedZoneCompare(const LevelLine& l) {
    constexpr uint64_t kSign = uint64_t(1) << 63;
    tCore = _mm256_set1_epi64x(l.tCore);
    ringOffset = _mm256_set1_epi64x(int64_t(kSign - uint64_t(l.tRingLo)));
    ringLimit = _mm256_set1_epi64x(int64_t((uint64_t(l.tRingHi) - uint64_t(l.tRingLo)) ^ kSign));
    surOffset = _mm256_set1_epi64x(int64_t(kSign - uint64_t(l.tSurLo)));
    surLimit = _mm256_set1_epi64x(int64_t((uint64_t(l.tSurHi) - uint64_t(l.tSurLo)) ^ kSign));
  }
  ARREG_AVX2 void classify(__m256i q, __m256i& notCentre, __m256i& notRing) const {
    const __m256i outSur = _mm256_cmpgt_epi64(_mm256_add_epi64(q, surOffset), surLimit);
    notCentre = _mm256_and_si256(_mm256_cmpgt_epi64(q, tCore), outSur);
    notRing = _mm256_cmpgt_epi64(_mm256_add_epi64(q, ringOffset), ringLimit);
  }
};

/// The level row eight pixels a step: the form in FormLanes, the sums in 32-bit lanes. The pixels past hi in the
/// last step are masked out. No branch depends on a pixel. Nested zones (Zones = NestedZoneCompare) leave the ring
/// test alone: a pixel in the ring's range is not a centre one.
template <class Zones>
ARREG_AVX2 inline void levelRowLanes(const uint8_t* row, int stepBytes, int width, int lo, int hi, int64_t u0,
                                     const LevelLine& l, const Zones& z, LevelTotals& centre, LevelTotals& ring) {
  constexpr bool kNested = std::is_same_v<Zones, NestedZoneCompare>;
  FormLanes f(l.q0, l.dq0, l.ddq);
  const __m256i eight = _mm256_set1_epi32(8), uEnd = _mm256_set1_epi32(int32_t(u0 + (hi - lo) + 1));
  __m256i u = _mm256_add_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_epi32(int32_t(u0)));
  const __m256i zero = _mm256_setzero_si256();
  LevelLanes c{zero, zero, zero, zero, zero}, r{zero, zero, zero, zero, zero};
  for (int x = lo; x <= hi; x += 8) {
    __m256i ncA, nrA, ncB, nrB;
    z.classify(f.qa, ncA, nrA);
    z.classify(f.qb, ncB, nrB);
    const __m256i valid = _mm256_cmpgt_epi32(uEnd, u), notCentre = packLow(ncA, ncB), uu = _mm256_mullo_epi32(u, u);
    // centre: valid and not notCentre; ring: valid, notCentre (the reference's else) and not notRing
    const __m256i cm = _mm256_andnot_si256(notCentre, valid);
    const __m256i rm = _mm256_andnot_si256(packLow(nrA, nrB), kNested ? valid : _mm256_and_si256(notCentre, valid));
    const __m256i g = loadLuma8Safe(row, stepBytes, width, x), ug = _mm256_mullo_epi32(u, g);
    c.add(cm, u, uu, g, ug);
    r.add(rm, u, uu, g, ug);
    f.step();
    u = _mm256_add_epi32(u, eight);
  }
  storeTotals(c, r, centre, ring);
}

ARREG_AVX2 void levelRowAvx2(const uint8_t* row, int stepBytes, int width, int lo, int hi, int64_t u0,
                             const LevelLine& l, LevelTotals& centre, LevelTotals& ring) {
  if (u0 < -kMaxLaneU || u0 + (hi - lo) > kMaxLaneU) {
    levelRowScalar(row, stepBytes, width, lo, hi, u0, l, centre, ring);
  } else if (nestedZones(l)) {
    levelRowLanes(row, stepBytes, width, lo, hi, u0, l, NestedZoneCompare(l), centre, ring);
  } else {
    const ZoneCompare z{_mm256_set1_epi64x(l.tCore), _mm256_set1_epi64x(l.tRingLo), _mm256_set1_epi64x(l.tRingHi),
                        _mm256_set1_epi64x(l.tSurLo), _mm256_set1_epi64x(l.tSurHi)};
    levelRowLanes(row, stepBytes, width, lo, hi, u0, l, z, centre, ring);
  }
}

/// weightRowByForm eight pixels a step from lo: the ranges by the form (FormLanes), the weights as weightVectors'
/// (the pixels past hi in the last step masked out). No branch depends on a pixel.
ARREG_AVX2 void weightByFormVectors(const uint8_t* row, int stepBytes, int width, int lo, int hi, const WeightLine& l,
                                    const WeightForm& form, WeightTotals& out) {
  FormLanes f(form.q0, form.dq0, form.ddq);
  const __m256i tOut = _mm256_set1_epi64x(form.tOut), tIn = _mm256_set1_epi64x(std::min(form.tIn, form.tOut));
  WeightLanes wl(l, 0);  // fitsLanes holds for the row
  const __m256i kEnd = _mm256_set1_epi32(hi - lo + 1), zero = _mm256_setzero_si256();
  __m256i sw = zero, swk = zero, sinW = zero, sinWK = zero, sinN = zero, sinK = zero;
  for (int x = lo; x <= hi; x += 8) {
    const __m256i k = wl.k, valid = _mm256_cmpgt_epi32(kEnd, k);
    const __m256i outM = _mm256_andnot_si256(f.above(tOut), valid), inM = _mm256_andnot_si256(f.above(tIn), valid);
    const __m256i w = _mm256_and_si256(wl.weights(loadLuma8Safe(row, stepBytes, width, x)), outM);
    const __m256i wk = _mm256_mullo_epi32(w, k);
    sw = _mm256_add_epi32(sw, w);
    swk = _mm256_add_epi32(swk, wk);
    sinW = _mm256_add_epi32(sinW, _mm256_and_si256(w, inM));
    sinWK = _mm256_add_epi32(sinWK, _mm256_and_si256(wk, inM));
    sinN = _mm256_sub_epi32(sinN, inM);
    sinK = _mm256_add_epi32(sinK, _mm256_and_si256(k, inM));
    f.step();
    wl.step();
  }
  out.w = sumLanes(sw);
  out.wk = sumLanes(swk);
  out.inW = sumLanes(sinW);
  out.inWK = sumLanes(sinWK);
  out.inN = sumLanes(sinN);
  out.inK = sumLanes(sinK);
}

ARREG_AVX2 void weightRowByFormAvx2(const uint8_t* row, int stepBytes, int width, int lo, int hi,
                                    const WeightLine& line, const WeightForm& form, WeightTotals& out) {
  out = WeightTotals{};
  if (!fitsLanes(line, 0, hi - lo)) {
    weightRowByFormScalar(row, stepBytes, width, lo, hi, line, form, out);
    return;
  }
  weightByFormVectors(row, stepBytes, width, lo, hi, line, form, out);
}

}  // namespace

const RefinementKernels kAvx2RefinementKernels{"avx2",
                                               weightRowAvx2,
                                               levelRowAvx2,
                                               weightRowByFormAvx2,
                                               true,
                                               levelRowsEach<levelRowAvx2>,
                                               weightRowsEach<weightRowByFormAvx2>};

}  // namespace arreg::vision::detail
#endif
