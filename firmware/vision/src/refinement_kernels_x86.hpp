#pragma once
// Internal to arreg_vision: what the AVX2 and AVX-512 refinement kernels share (x86-64 only). Functions carry
// their target so the rest of the program stays baseline x86-64.
#include <immintrin.h>

#include <cstdint>

#include "refinement_kernels_impl.hpp"

#define ARREG_AVX2 __attribute__((target("avx2")))

namespace arreg::vision::detail {

/// The sum of the eight signed 32-bit lanes of v, in 64 bits.
ARREG_AVX2 inline int64_t sumLanes(__m256i v) {
  const __m256i s = _mm256_add_epi64(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(v)),
                                     _mm256_cvtepi32_epi64(_mm256_extracti128_si256(v, 1)));
  const __m128i t = _mm_add_epi64(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
  return _mm_cvtsi128_si64(t) + _mm_extract_epi64(t, 1);
}

/// The sums of the eight 32-bit lanes of each of v[0..7], as eight 32-bit lanes (horizontal adds in a tree).
ARREG_AVX2 inline __m256i sumEach8(const __m256i v[8]) {
  const __m256i a = _mm256_hadd_epi32(v[0], v[1]), b = _mm256_hadd_epi32(v[2], v[3]);
  const __m256i c = _mm256_hadd_epi32(v[4], v[5]), d = _mm256_hadd_epi32(v[6], v[7]);
  const __m256i e = _mm256_hadd_epi32(a, b), f = _mm256_hadd_epi32(c, d);  // per 128-bit half: the four sums
  return _mm256_add_epi32(_mm256_permute2x128_si256(e, f, 0x20), _mm256_permute2x128_si256(e, f, 0x31));
}

/// weightRow in AVX2 (refinement_kernels_x86.cpp): the AVX-512 table takes it too, for the interval path that
/// neither uses.
void weightRowAvx2(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                   const WeightLine& line, WeightTotals& out);

}  // namespace arreg::vision::detail
