// The AVX-512 rows by the form of refinement_kernels.hpp: sixteen pixels a step, the form in two vectors of eight
// 64-bit lanes, the zones as mask registers, the sums in sixteen 32-bit lanes by masked adds. With 32 vector
// registers nothing spills (the AVX2 level loop keeps 25 vectors live in 16 registers). The functions carry their
// target, so the rest of the program stays baseline x86-64; refinementKernels() uses them only when the CPU and
// the OS report AVX-512 F, BW, VL and DQ. Masked loads read no byte past a row's last pixel. The same bits as the
// scalar reference (tests/property/refinement_sums_property_test.cpp, where the CPU has them).
#if defined(__x86_64__)
// GCC 12's avx512fintrin.h seeds its "undefined" vectors from themselves, which -Wmaybe-uninitialized and
// -Wuninitialized report at every inlined intrinsic (GCC bug 105593, fixed in GCC 13): not a read of anything
// uninitialised here.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <algorithm>

#include "refinement_kernels_x86.hpp"

#define ARREG_AVX512 __attribute__((target("avx2,avx512f,avx512bw,avx512vl,avx512dq")))
/// The helpers inside the loops: gcc otherwise keeps a row's lane sums in memory across a call.
#define ARREG_AVX512_INLINE inline __attribute__((always_inline, target("avx2,avx512f,avx512bw,avx512vl,avx512dq")))

namespace arreg::vision::detail {
namespace {

/// The pixels k..k+15 (k = x - lo) of a row that exist: n - k of them, at most 16.
ARREG_AVX512_INLINE __mmask16 validLanes(int k, int n) {
  return n - k >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (n - k)) - 1);
}

/// Pixels x..x+15 of a row as sixteen 32-bit lanes; lanes outside `m` read no memory and are 0.
ARREG_AVX512_INLINE __m512i loadLuma16(const uint8_t* row, int stepBytes, int x, __mmask16 m) {
  if (stepBytes == 1) return _mm512_cvtepu8_epi32(_mm_maskz_loadu_epi8(m, row + x));
  const __m256i v = _mm256_maskz_loadu_epi16(m, row + 2 * std::ptrdiff_t(x));  // Y0 U Y1 V ...
  return _mm512_cvtepu16_epi32(_mm256_and_si256(v, _mm256_set1_epi16(0xFF)));
}

/// Sixteen 32-bit lanes summed into eight (the high half onto the low).
ARREG_AVX512_INLINE __m256i fold(__m512i v) {
  return _mm256_add_epi32(_mm512_castsi512_si256(v), _mm512_extracti64x4_epi64(v, 1));
}

/// The quadratic form of sixteen pixels k..k+15 of a row, pixels 0..7 in qa and 8..15 in qb, each lane stepped by
/// its own difference over sixteen pixels: q(k + 16) - q(k) = 16 dq(k) + 120 ddq, which grows by 256 ddq. Wrapping
/// 64-bit products and adds: the true values' bits.
struct FormLanes16 {
  __m512i qa, qb, da, db, dd256;
  ARREG_AVX512_INLINE FormLanes16(int64_t q0, int64_t dq0, int64_t ddq) {
    const __m512i k = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7), half = _mm512_setr_epi64(0, 0, 1, 3, 6, 10, 15, 21);
    const __m512i dd = _mm512_set1_epi64(ddq), kd = _mm512_mullo_epi64(k, _mm512_set1_epi64(dq0));
    const __m512i kdd = _mm512_mullo_epi64(k, dd);
    qa = _mm512_add_epi64(_mm512_set1_epi64(q0), _mm512_add_epi64(kd, _mm512_mullo_epi64(half, dd)));
    // q(k + 8) = q(k) + 8 dq0 + (8 k + 28) ddq
    qb = _mm512_add_epi64(qa, _mm512_add_epi64(_mm512_set1_epi64(int64_t(8 * uint64_t(dq0) + 28 * uint64_t(ddq))),
                                               _mm512_slli_epi64(kdd, 3)));
    da = _mm512_add_epi64(_mm512_set1_epi64(int64_t(16 * uint64_t(dq0) + 120 * uint64_t(ddq))),
                          _mm512_slli_epi64(kdd, 4));
    db = _mm512_add_epi64(da, _mm512_set1_epi64(int64_t(128 * uint64_t(ddq))));
    dd256 = _mm512_set1_epi64(int64_t(256 * uint64_t(ddq)));
  }
  /// The sixteen pixels with q <= t, and with lo <= q <= hi.
  ARREG_AVX512_INLINE __mmask16 atMost(__m512i t) const {
    return _mm512_kunpackb(_mm512_cmple_epi64_mask(qb, t), _mm512_cmple_epi64_mask(qa, t));
  }
  ARREG_AVX512_INLINE __mmask16 within(__m512i lo, __m512i hi) const {
    const __mmask8 a = _mm512_mask_cmple_epi64_mask(_mm512_cmpge_epi64_mask(qa, lo), qa, hi);
    const __mmask8 b = _mm512_mask_cmple_epi64_mask(_mm512_cmpge_epi64_mask(qb, lo), qb, hi);
    return _mm512_kunpackb(b, a);
  }
  /// The sixteen pixels with lo <= q <= lo + width, as the one unsigned compare q - lo <= width (q - lo does not
  /// wrap: nestedZones).
  ARREG_AVX512_INLINE __mmask16 inWidth(__m512i lo, __m512i width) const {
    return _mm512_kunpackb(_mm512_cmple_epu64_mask(_mm512_sub_epi64(qb, lo), width),
                           _mm512_cmple_epu64_mask(_mm512_sub_epi64(qa, lo), width));
  }
  ARREG_AVX512_INLINE void step() {
    qa = _mm512_add_epi64(qa, da);
    qb = _mm512_add_epi64(qb, db);
    da = _mm512_add_epi64(da, dd256);
    db = _mm512_add_epi64(db, dd256);
  }
};

/// A zone's level sums in sixteen 32-bit lanes: a lane sees at most kMaxFrameWidth / 16 = 80 pixels of a row.
struct LevelLanes16 {
  __m512i n, su, suu, si, sui;
  ARREG_AVX512_INLINE void add(__mmask16 m, __m512i u, __m512i uu, __m512i g, __m512i ug) {
    n = _mm512_mask_add_epi32(n, m, n, _mm512_set1_epi32(1));
    su = _mm512_mask_add_epi32(su, m, su, u);
    suu = _mm512_mask_add_epi32(suu, m, suu, uu);
    si = _mm512_mask_add_epi32(si, m, si, g);
    sui = _mm512_mask_add_epi32(sui, m, sui, ug);
  }
};

/// |u| <= kMaxLaneU keeps a row's totals within int32 (u^2 1280 < 2^31), as in the AVX2 kernel.
constexpr int64_t kMaxLaneU = 1000;

ARREG_AVX512_INLINE void storeTotals(const LevelLanes16& c, const LevelLanes16& r, LevelTotals& centre,
                                     LevelTotals& ring) {
  const __m256i v[8] = {fold(c.n),   fold(c.su), fold(c.suu), fold(c.si),
                        fold(c.sui), fold(r.n),  fold(r.su),  fold(r.suu)};
  alignas(32) int32_t t[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(t), sumEach8(v));
  centre = LevelTotals{t[0], t[1], t[2], t[3], t[4]};
  ring = LevelTotals{t[5], t[6], t[7], sumLanes(fold(r.si)), sumLanes(fold(r.sui))};
}

/// The zones' thresholds as vectors, and the ranges' widths hi - lo for nested zones (nestedZones).
struct ZoneThresholds16 {
  __m512i tCore, tRingLo, tRingHi, tSurLo, tSurHi, ringWidth, surWidth;
  bool nested;
  ARREG_AVX512_INLINE explicit ZoneThresholds16(const LevelLine& l)
      : tCore(_mm512_set1_epi64(l.tCore)),
        tRingLo(_mm512_set1_epi64(l.tRingLo)),
        tRingHi(_mm512_set1_epi64(l.tRingHi)),
        tSurLo(_mm512_set1_epi64(l.tSurLo)),
        tSurHi(_mm512_set1_epi64(l.tSurHi)),
        ringWidth(_mm512_set1_epi64(int64_t(uint64_t(l.tRingHi) - uint64_t(l.tRingLo)))),
        surWidth(_mm512_set1_epi64(int64_t(uint64_t(l.tSurHi) - uint64_t(l.tSurLo)))),
        nested(nestedZones(l)) {}
  /// The valid pixels of the centre zone (cm) and of the ring zone (rm) of the form's sixteen. Nested zones take
  /// six compares where the general test takes ten: the compares into mask registers bound the loop (a step
  /// without them takes under half the time).
  template <bool kNested>
  ARREG_AVX512_INLINE void classify(const FormLanes16& f, __mmask16 valid, __mmask16& cm, __mmask16& rm) const {
    if constexpr (kNested) {
      cm = __mmask16(valid & (f.atMost(tCore) | f.inWidth(tSurLo, surWidth)));
      rm = __mmask16(valid & f.inWidth(tRingLo, ringWidth));
    } else {
      cm = __mmask16(valid & (f.atMost(tCore) | f.within(tSurLo, tSurHi)));
      rm = __mmask16(valid & ~cm & f.within(tRingLo, tRingHi));
    }
  }
};

/// Adds pixels lo..hi of a row into the zones c and r (LevelLanes16, or a batch's ZoneBatch16), with
/// levelRowScalar's classification (centre when q <= tCore or tSurLo <= q <= tSurHi, else ring when tRingLo <= q
/// <= tRingHi), sixteen a step. No branch depends on a pixel.
template <bool kNested, class Zone>
ARREG_AVX512_INLINE void levelRowLanes(const uint8_t* row, int stepBytes, int lo, int hi, int64_t u0, int64_t q0,
                                       int64_t dq0, int64_t ddq, const ZoneThresholds16& t, Zone& c, Zone& r) {
  FormLanes16 f(q0, dq0, ddq);
  const __m512i sixteen = _mm512_set1_epi32(16), c256 = _mm512_set1_epi32(256);
  __m512i u = _mm512_add_epi32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                               _mm512_set1_epi32(int32_t(u0)));
  __m512i uu = _mm512_mullo_epi32(u, u);
  const int n = hi - lo + 1;
  for (int k = 0; k < n; k += 16) {
    const __mmask16 valid = validLanes(k, n);
    __mmask16 cm, rm;
    t.classify<kNested>(f, valid, cm, rm);
    const __m512i g = loadLuma16(row, stepBytes, lo + k, valid), ug = _mm512_mullo_epi32(u, g);
    c.add(cm, u, uu, g, ug);
    r.add(rm, u, uu, g, ug);
    f.step();
    uu = _mm512_add_epi32(uu, _mm512_add_epi32(_mm512_slli_epi32(u, 5), c256));  // (u + 16)^2
    u = _mm512_add_epi32(u, sixteen);
  }
}

ARREG_AVX512_INLINE LevelLanes16 zeroLevelLanes() {
  const __m512i z = _mm512_setzero_si512();
  return LevelLanes16{z, z, z, z, z};
}

ARREG_AVX512 void levelRowAvx512(const uint8_t* row, int stepBytes, int width, int lo, int hi, int64_t u0,
                                 const LevelLine& l, LevelTotals& centre, LevelTotals& ring) {
  if (u0 < -kMaxLaneU || u0 + (hi - lo) > kMaxLaneU) {
    levelRowScalar(row, stepBytes, width, lo, hi, u0, l, centre, ring);
    return;
  }
  LevelLanes16 c = zeroLevelLanes(), r = zeroLevelLanes();
  const ZoneThresholds16 t(l);
  if (t.nested) {
    levelRowLanes<true>(row, stepBytes, lo, hi, u0, l.q0, l.dq0, l.ddq, t, c, r);
  } else {
    levelRowLanes<false>(row, stepBytes, lo, hi, u0, l.q0, l.dq0, l.ddq, t, c, r);
  }
  storeTotals(c, r, centre, ring);
}

/// The sum of sixteen signed 32-bit lanes in 64 bits.
ARREG_AVX512_INLINE int64_t sumLanes16(__m512i v) {
  const __m512i wide = _mm512_add_epi64(_mm512_cvtepi32_epi64(_mm512_castsi512_si256(v)),
                                        _mm512_cvtepi32_epi64(_mm512_extracti64x4_epi64(v, 1)));
  return _mm512_reduce_add_epi64(wide);
}

/// A batch of at most kRowBatch rows with |u|, |v| <= kMaxWindowUV keeps its sums in sixteen 32-bit lanes: a row is
/// at most 401 pixels, 26 a lane, so a lane's sum of u^2 or u grey is at most 26 * 200 * 255 * 32 < 2^26, and of
/// the weights' w u or v w 4096 * 200 * 26 * 32 < 2^30.
constexpr int64_t kMaxWindowUV = 200;

/// True when a batch fits those bounds (the row ends' u and the row's v).
template <class Span>
bool batchInLanes(const Span* rows, int count) {
  if (count > kRowBatch) return false;
  for (int i = 0; i < count; ++i) {
    const Span& r = rows[i];
    const int64_t uHi = int64_t(r.u0) + (r.hi - r.lo);
    if (r.u0 < -kMaxWindowUV || uHi > kMaxWindowUV || r.v < -kMaxWindowUV || r.v > kMaxWindowUV) return false;
  }
  return true;
}

/// A zone's plane sums over a batch: the pixel count and its v sums in scalars (a popcount a step), u^2 and u grey
/// in lanes straight from the pixels, u and grey in a row's lanes, folded in with the row's v at its end.
struct ZoneBatch16 {
  __m512i su, suv, suu, si, sui, svi;  ///< the batch's lanes
  __m512i rowSu, rowSi;                ///< the row's
  int64_t n = 0, sv = 0, svv = 0;
  int32_t rowN = 0;
  ARREG_AVX512_INLINE void add(__mmask16 m, __m512i u, __m512i uu, __m512i g, __m512i ug) {
    rowN += __builtin_popcount(uint32_t(m));
    rowSu = _mm512_mask_add_epi32(rowSu, m, rowSu, u);
    suu = _mm512_mask_add_epi32(suu, m, suu, uu);
    rowSi = _mm512_mask_add_epi32(rowSi, m, rowSi, g);
    sui = _mm512_mask_add_epi32(sui, m, sui, ug);
  }
  ARREG_AVX512_INLINE void endRow(int32_t v) {
    const __m512i vv = _mm512_set1_epi32(v);
    su = _mm512_add_epi32(su, rowSu);
    suv = _mm512_add_epi32(suv, _mm512_mullo_epi32(rowSu, vv));
    si = _mm512_add_epi32(si, rowSi);
    svi = _mm512_add_epi32(svi, _mm512_mullo_epi32(rowSi, vv));
    n += rowN;
    sv += int64_t(rowN) * v;
    svv += int64_t(rowN) * v * v;
    rowSu = rowSi = _mm512_setzero_si512();
    rowN = 0;
  }
  ARREG_AVX512_INLINE void addTo(refine::PlaneSums& p) const {
    p.n += n;
    p.su += sumLanes16(su);
    p.sv += sv;
    p.suu += sumLanes16(suu);
    p.suv += sumLanes16(suv);
    p.svv += svv;
    p.si += sumLanes16(si);
    p.sui += sumLanes16(sui);
    p.svi += sumLanes16(svi);
  }
};

ARREG_AVX512_INLINE ZoneBatch16 zeroZoneBatch() {
  const __m512i z = _mm512_setzero_si512();
  return ZoneBatch16{z, z, z, z, z, z, z, z};
}

/// The rows of a batch into the zones' batch sums.
template <bool kNested>
ARREG_AVX512_INLINE void levelBatchLanes(int stepBytes, int64_t ddq, const ZoneThresholds16& t,
                                         const LevelRowSpan* rows, int count, ZoneBatch16& c, ZoneBatch16& r) {
  for (int i = 0; i < count; ++i) {
    const LevelRowSpan& s = rows[i];
    levelRowLanes<kNested>(s.row, stepBytes, s.lo, s.hi, s.u0, s.q0, s.dq0, ddq, t, c, r);
    c.endRow(s.v);
    r.endRow(s.v);
  }
}

/// The level rows of a batch with their sums in lanes throughout: no reduction a row, and per row only the two
/// v-weighted lane sums of each zone and three scalar sums. No branch depends on a pixel.
ARREG_AVX512 void levelRowsAvx512(int stepBytes, int width, const LevelLine& zones, const LevelRowSpan* rows, int count,
                                  refine::PlaneSums& centre, refine::PlaneSums& ring) {
  if (!batchInLanes(rows, count)) {
    levelRowsEach<levelRowAvx512>(stepBytes, width, zones, rows, count, centre, ring);
    return;
  }
  const ZoneThresholds16 t(zones);
  ZoneBatch16 c = zeroZoneBatch(), r = zeroZoneBatch();
  if (t.nested) {
    levelBatchLanes<true>(stepBytes, zones.ddq, t, rows, count, c, r);
  } else {
    levelBatchLanes<false>(stepBytes, zones.ddq, t, rows, count, c, r);
  }
  c.addTo(centre);
  r.addTo(ring);
}

/// The ring-ness weights of sixteen pixels k..k+15 of a row (WeightLine) in 32-bit lanes, stepped by sixteen, as
/// the AVX2 kernel's WeightLanes (the true values mod 2^32, which fitsLanes keeps in range).
struct WeightLanes16 {
  __m512i cAt, cStep16, invA, invB, invA16, invB16;
  ARREG_AVX512_INLINE explicit WeightLanes16(const WeightLine& l) {
    const uint32_t cStep = uint32_t(uint64_t(l.cStep));
    const __m512i k = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    cAt = _mm512_add_epi32(_mm512_set1_epi32(int32_t(uint32_t(uint64_t(l.cLo)))),
                           _mm512_mullo_epi32(k, _mm512_set1_epi32(int32_t(cStep))));
    cStep16 = _mm512_set1_epi32(int32_t(cStep * 16u));
    // 1/(C - R)(k) = invLo + ((k invStep) >> 16) = (invLo + k A) + ((k B) >> 16) with invStep = 65536 A + B,
    // 0 <= B < 65536 (k B < 2^27, exact); both parts stepped by adds, invLo + k A mod 2^32 as the lanes wrap
    const uint32_t a = uint32_t(uint64_t(l.invStepQ16 >> 16)), b = uint32_t(l.invStepQ16 & 0xFFFF);
    invA = _mm512_add_epi32(_mm512_set1_epi32(int32_t(l.invLo)), _mm512_mullo_epi32(k, _mm512_set1_epi32(int32_t(a))));
    invB = _mm512_mullo_epi32(k, _mm512_set1_epi32(int32_t(b)));
    invA16 = _mm512_set1_epi32(int32_t(a * 16u));
    invB16 = _mm512_set1_epi32(int32_t(b * 16u));
  }
  /// clamp(((C >> 8) - (I << 8)) * inv >> 16, 0, 4096), the product in 64 bits per lane pair.
  ARREG_AVX512_INLINE __m512i weights(__m512i grey) const {
    const __m512i inv = _mm512_add_epi32(invA, _mm512_srli_epi32(invB, 16));
    const __m512i num = _mm512_sub_epi32(_mm512_srai_epi32(cAt, 8), _mm512_slli_epi32(grey, 8));
    const __m512i pe = _mm512_mul_epi32(num, inv);
    const __m512i po = _mm512_mul_epi32(_mm512_srli_epi64(num, 32), _mm512_srli_epi64(inv, 32));
    const __m512i p = _mm512_mask_blend_epi32(0xAAAA, _mm512_srli_epi64(pe, 16), _mm512_slli_epi64(po, 16));
    return _mm512_min_epi32(_mm512_max_epi32(p, _mm512_setzero_si512()), _mm512_set1_epi32(4096));
  }
  ARREG_AVX512_INLINE void step() {
    cAt = _mm512_add_epi32(cAt, cStep16);
    invA = _mm512_add_epi32(invA, invA16);
    invB = _mm512_add_epi32(invB, invB16);
  }
};

/// A row's weight sums in lanes, u = u0 + k: w, w u and, over the inner zone, w, w u, u and the count (popcounts).
/// The batch kernel keeps w u, the inner w u and the inner u from row to row and folds the rest in with the row's v.
struct WeightRowLanes16 {
  __m512i w, wu, inW, inWU, inU;
  int32_t inN = 0;
  ARREG_AVX512_INLINE static WeightRowLanes16 zero() {
    const __m512i z = _mm512_setzero_si512();
    return WeightRowLanes16{z, z, z, z, z};
  }
};

/// Adds the weights of pixels lo..hi of a row (its line, its form from q0 and dq0 with the batch's ddq) into s,
/// sixteen a step. No branch depends on a pixel.
ARREG_AVX512_INLINE void weightRowLanes(const uint8_t* row, int stepBytes, int lo, int hi, int32_t u0,
                                        const WeightLine& line, int64_t q0, int64_t dq0, const WeightForm& zones,
                                        WeightRowLanes16& s) {
  FormLanes16 f(q0, dq0, zones.ddq);
  WeightLanes16 wl(line);
  const __m512i tOut = _mm512_set1_epi64(zones.tOut), tIn = _mm512_set1_epi64(std::min(zones.tIn, zones.tOut));
  const __m512i sixteen = _mm512_set1_epi32(16);
  __m512i u =
      _mm512_add_epi32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15), _mm512_set1_epi32(u0));
  const int n = hi - lo + 1;
  for (int k = 0; k < n; k += 16) {
    const __mmask16 valid = validLanes(k, n);
    const __mmask16 outM = __mmask16(valid & f.atMost(tOut)), inM = __mmask16(valid & f.atMost(tIn));
    const __m512i w = _mm512_maskz_mov_epi32(outM, wl.weights(loadLuma16(row, stepBytes, lo + k, valid)));
    const __m512i wu = _mm512_mullo_epi32(w, u);
    s.w = _mm512_add_epi32(s.w, w);
    s.wu = _mm512_add_epi32(s.wu, wu);
    s.inW = _mm512_mask_add_epi32(s.inW, inM, s.inW, w);
    s.inWU = _mm512_mask_add_epi32(s.inWU, inM, s.inWU, wu);
    s.inU = _mm512_mask_add_epi32(s.inU, inM, s.inU, u);
    s.inN += __builtin_popcount(uint32_t(inM));
    f.step();
    wl.step();
    u = _mm512_add_epi32(u, sixteen);
  }
}

/// weightRowByForm sixteen pixels a step from lo, u = k (a lane sees at most 80 pixels: sum w k <= 80 * 4096 *
/// 1280 < 2^31).
ARREG_AVX512 void weightRowByFormAvx512(const uint8_t* row, int stepBytes, int width, int lo, int hi,
                                        const WeightLine& line, const WeightForm& form, WeightTotals& out) {
  out = WeightTotals{};
  if (!fitsLanes(line, 0, hi - lo)) {
    weightRowByFormScalar(row, stepBytes, width, lo, hi, line, form, out);
    return;
  }
  WeightRowLanes16 s = WeightRowLanes16::zero();
  weightRowLanes(row, stepBytes, lo, hi, 0, line, form.q0, form.dq0, form, s);
  out.w = sumLanes16(s.w);
  out.wk = sumLanes16(s.wu);
  out.inW = sumLanes16(s.inW);
  out.inWK = sumLanes16(s.inWU);
  out.inN = s.inN;
  out.inK = sumLanes16(s.inU);
}

/// True when a batch fits the lanes' bounds and every row's weights fit the lanes (fitsLanes).
bool weightBatchInLanes(const WeightRowSpan* rows, int count) {
  if (!batchInLanes(rows, count)) return false;
  for (int i = 0; i < count; ++i) {
    if (!fitsLanes(rows[i].line, 0, rows[i].hi - rows[i].lo)) return false;
  }
  return true;
}

/// The weight rows of a batch with their sums in lanes throughout: w u and the inner sums of u by pixel, the v sums
/// from each row's lanes of w and inner w, the inner count by popcounts. No reduction a row.
ARREG_AVX512 void weightRowsAvx512(int stepBytes, int width, const WeightForm& zones, const WeightRowSpan* rows,
                                   int count, refine::WeightSums& s) {
  if (!weightBatchInLanes(rows, count)) {
    weightRowsEach<weightRowByFormAvx512>(stepBytes, width, zones, rows, count, s);
    return;
  }
  const __m512i zero = _mm512_setzero_si512();
  WeightRowLanes16 a = WeightRowLanes16::zero();  // w u, inner w u and inner u for the batch; the rest a row
  __m512i ring = zero, ringV = zero, inW = zero, inWV = zero;
  int64_t inN = 0, inV = 0;
  for (int i = 0; i < count; ++i) {
    const WeightRowSpan& r = rows[i];
    weightRowLanes(r.row, stepBytes, r.lo, r.hi, r.u0, r.line, r.q0, r.dq0, zones, a);
    const __m512i v = _mm512_set1_epi32(r.v);
    ring = _mm512_add_epi32(ring, a.w);
    ringV = _mm512_add_epi32(ringV, _mm512_mullo_epi32(a.w, v));
    inW = _mm512_add_epi32(inW, a.inW);
    inWV = _mm512_add_epi32(inWV, _mm512_mullo_epi32(a.inW, v));
    inN += a.inN;
    inV += int64_t(a.inN) * r.v;
    a.w = a.inW = zero;
    a.inN = 0;
  }
  s.ring += sumLanes16(ring);
  s.ringU += sumLanes16(a.wu);
  s.ringV += sumLanes16(ringV);
  s.inN += inN;
  s.inU += sumLanes16(a.inU);
  s.inV += inV;
  s.inW += sumLanes16(inW);
  s.inWU += sumLanes16(a.inWU);
  s.inWV += sumLanes16(inWV);
}

}  // namespace

const RefinementKernels kAvx512RefinementKernels{"avx512", weightRowAvx2,   levelRowAvx512,  weightRowByFormAvx512,
                                                 true,     levelRowsAvx512, weightRowsAvx512};

}  // namespace arreg::vision::detail
#endif
