// The AVX2 weight kernel of refinement_kernels.hpp: eight pixels per step in 32-bit lanes, with the 64-bit
// product of the reference as two 32x32->64 multiplies. The function carries target("avx2") so the rest of the
// program stays baseline x86-64; refinementKernels() uses it only when the CPU reports AVX2. Rows whose values do
// not fit the lanes (see fitsLanes) and the pixels past the last full vector go to the scalar reference.
#if defined(__x86_64__)
#include <immintrin.h>

#include "refinement_kernels_impl.hpp"

#define ARREG_AVX2 __attribute__((target("avx2")))

namespace arreg::vision::detail {
namespace {

ARREG_AVX2 inline __m256i loadLuma8(const uint8_t* row, int stepBytes, int x) {
  if (stepBytes == 1) return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + x)));
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 2 * x));  // Y0 U Y1 V ...
  return _mm256_cvtepu16_epi32(_mm_and_si128(v, _mm_set1_epi16(0xFF)));
}

ARREG_AVX2 inline int64_t sumLanes(__m256i v) {
  const __m256i s = _mm256_add_epi64(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(v)),
                                     _mm256_cvtepi32_epi64(_mm256_extracti128_si256(v, 1)));
  const __m128i t = _mm_add_epi64(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
  return _mm_cvtsi128_si64(t) + _mm_extract_epi64(t, 1);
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

/// The vector part of a row from x = a while eight pixels fit in the row; returns the first pixel not done.
ARREG_AVX2 int weightVectors(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                             const WeightLine& l, WeightTotals& out) {
  const int64_t ka = a - lo;
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  // 32-bit lanes: C and 1/(C - R) wrap as their true values do mod 2^32, and fitsLanes keeps those in range
  const uint32_t cStep = uint32_t(uint64_t(l.cStep));
  __m256i k = _mm256_add_epi32(_mm256_set1_epi32(int32_t(ka)), lane);
  __m256i cAt = _mm256_add_epi32(_mm256_set1_epi32(int32_t(uint32_t(uint64_t(l.cLo + ka * l.cStep)))),
                                 _mm256_mullo_epi32(lane, _mm256_set1_epi32(int32_t(cStep))));
  const __m256i cStep8 = _mm256_set1_epi32(int32_t(cStep * 8u));
  // (k invStep) >> 16 = k A + ((k B) >> 16) with invStep = 65536 A + B, 0 <= B < 65536 (k B < 2^27)
  const __m256i vA = _mm256_set1_epi32(int32_t(uint32_t(uint64_t(l.invStepQ16 >> 16))));
  const __m256i vB = _mm256_set1_epi32(int32_t(l.invStepQ16 & 0xFFFF));
  const __m256i invLo = _mm256_set1_epi32(int32_t(l.invLo));
  const __m256i kEnd = _mm256_set1_epi32(b - lo + 1);
  const bool hasIn = ia <= ib;
  const __m256i inLo = _mm256_set1_epi32(hasIn ? ia - lo - 1 : 0x7FFFFFFF), inHi = _mm256_set1_epi32(ib - lo + 1);
  Lanes s{_mm256_setzero_si256(), _mm256_setzero_si256(), _mm256_setzero_si256(), _mm256_setzero_si256()};
  int x = a;
  for (; x <= b && x + 8 <= width; x += 8) {
    const __m256i inv = _mm256_add_epi32(_mm256_add_epi32(invLo, _mm256_mullo_epi32(k, vA)),
                                         _mm256_srli_epi32(_mm256_mullo_epi32(k, vB), 16));
    const __m256i w = _mm256_and_si256(weights8(loadLuma8(row, stepBytes, x), cAt, inv), _mm256_cmpgt_epi32(kEnd, k));
    const __m256i wk = _mm256_mullo_epi32(w, k);
    const __m256i inM = _mm256_and_si256(_mm256_cmpgt_epi32(k, inLo), _mm256_cmpgt_epi32(inHi, k));
    s.w = _mm256_add_epi32(s.w, w);
    s.wk = _mm256_add_epi32(s.wk, wk);
    s.inW = _mm256_add_epi32(s.inW, _mm256_and_si256(w, inM));
    s.inWK = _mm256_add_epi32(s.inWK, _mm256_and_si256(wk, inM));
    k = _mm256_add_epi32(k, _mm256_set1_epi32(8));
    cAt = _mm256_add_epi32(cAt, cStep8);
  }
  out.w += sumLanes(s.w);
  out.wk += sumLanes(s.wk);
  out.inW += sumLanes(s.inW);
  out.inWK += sumLanes(s.inWK);
  return x;
}

ARREG_AVX2 void weightRowAvx2(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                              const WeightLine& line, WeightTotals& out) {
  out = WeightTotals{};
  int x = a;
  if (b - a >= 7 && fitsLanes(line, a - lo, b - lo)) {
    x = weightVectors(row, stepBytes, width, lo, a, b, ia, ib, line, out);
  }
  if (x <= b) weightRangeScalar(row, stepBytes, lo, x, b, ia, ib, line, out);
}

}  // namespace

const RefinementKernels kAvx2RefinementKernels{"avx2", weightRowAvx2};

}  // namespace arreg::vision::detail
#endif
