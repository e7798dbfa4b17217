// SSE2 and AVX2 pixel kernels (pixel_kernels.hpp). SSE2 is part of x86-64; the AVX2 functions carry
// target("avx2") so the rest of the program stays baseline x86-64, and pixelKernels() calls them only when the CPU
// reports AVX2. A 16-pixel tile is one 128-bit lane, so the AVX2 tile statistics work on two tiles at once with
// the same in-lane shifts as SSE2. Partial tiles and words at the row end go to the scalar reference.
#if defined(__x86_64__)
#include <immintrin.h>

#include <algorithm>

#include "pixel_kernels_impl.hpp"

#define ARREG_AVX2 __attribute__((target("avx2")))

namespace arreg::vision::detail {
namespace {

constexpr int kTile = 16;

/// The row pair (y, min(y + 1, rows - 1)) of a band.
inline const uint8_t* pairRow(const uint8_t* top, std::ptrdiff_t stride, int rows, int y) {
  return top + std::ptrdiff_t(std::min(y, rows - 1)) * stride;
}

/// The tile statistics of the columns past the last full vector, every row pair, scalar.
void tileStatsTail(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int x0, int width,
                   uint8_t* lo, uint8_t* hi) {
  if (x0 >= width) return;
  for (int y = 0; y < rows; y += 2) {
    tileStatsPairScalar(pairRow(top, stride, rows, y), pairRow(top, stride, rows, y + 1), stepBytes, x0, width, lo,
                        hi);
  }
}

/// Zeroes the words of a row, so that the partial tail can be ORed in.
inline void clearWords(uint64_t* dst, int width) {
  for (int k = 0; k < (width + 63) / 64; ++k) dst[k] = 0;
}

// ---- SSE2 -------------------------------------------------------------------------------------------------------

/// 16 luma bytes from pixel x: grey as is, YUYV with the chroma bytes masked off and the pairs packed.
inline __m128i loadLuma16(const uint8_t* row, int stepBytes, int x) {
  if (stepBytes == 1) return _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
  const __m128i lowBytes = _mm_set1_epi16(0x00FF);
  const uint8_t* p = row + 2 * x;
  const __m128i a = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), lowBytes);
  const __m128i b = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)), lowBytes);
  return _mm_packus_epi16(a, b);
}

/// Min and max over the even bytes of a tile's accumulated 2x2 means, merged into lo and hi.
inline void reduceTile(__m128i mn, __m128i mx, uint8_t& lo, uint8_t& hi) {
  mn = _mm_min_epu8(mn, _mm_srli_si128(mn, 8));
  mx = _mm_max_epu8(mx, _mm_srli_si128(mx, 8));
  mn = _mm_min_epu8(mn, _mm_srli_si128(mn, 4));
  mx = _mm_max_epu8(mx, _mm_srli_si128(mx, 4));
  mn = _mm_min_epu8(mn, _mm_srli_si128(mn, 2));
  mx = _mm_max_epu8(mx, _mm_srli_si128(mx, 2));
  lo = std::min(lo, uint8_t(_mm_cvtsi128_si32(mn) & 0xFF));
  hi = std::max(hi, uint8_t(_mm_cvtsi128_si32(mx) & 0xFF));
}

/// Per tile: the 2x2 means of each row pair (even bytes; avg rounds up like mean2), odd bytes made neutral, min and
/// max accumulated over the band's row pairs, then reduced across the tile once.
void tileStatsBandSse2(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int width, uint8_t* lo,
                       uint8_t* hi) {
  const int full = width / kTile;
  const __m128i oddBytes = _mm_set1_epi16(int16_t(0xFF00));
  for (int t = 0; t < full; ++t) {
    __m128i mn = _mm_set1_epi8(char(0xFF)), mx = _mm_setzero_si128();
    for (int y = 0; y < rows; y += 2) {
      const __m128i vert = _mm_avg_epu8(loadLuma16(pairRow(top, stride, rows, y), stepBytes, t * kTile),
                                        loadLuma16(pairRow(top, stride, rows, y + 1), stepBytes, t * kTile));
      const __m128i q = _mm_avg_epu8(vert, _mm_srli_si128(vert, 1));
      mn = _mm_min_epu8(mn, _mm_or_si128(q, oddBytes));
      mx = _mm_max_epu8(mx, _mm_andnot_si128(oddBytes, q));
    }
    reduceTile(mn, mx, lo[t], hi[t]);
  }
  tileStatsTail(top, stride, rows, stepBytes, full * kTile, width, lo, hi);
}

/// 16 bits: luma > thr (grey > t  <=>  saturating grey - t != 0).
inline uint64_t greater16(__m128i v, const uint8_t* thr) {
  const __m128i d = _mm_subs_epu8(v, _mm_loadu_si128(reinterpret_cast<const __m128i*>(thr)));
  return uint64_t(~_mm_movemask_epi8(_mm_cmpeq_epi8(d, _mm_setzero_si128())) & 0xFFFF);
}

void compareRowSse2(const uint8_t* row, int stepBytes, int width, const uint8_t* thr, uint64_t* dst) {
  clearWords(dst, width);
  const int full = width / kTile;
  for (int t = 0; t < full; ++t) {
    const int x = t * kTile;
    dst[x >> 6] |= greater16(loadLuma16(row, stepBytes, x), thr + x) << (x & 63);
  }
  compareTailScalar(row, stepBytes, full * kTile, width, thr, dst);
}

void compareRow3Sse2(const uint8_t* row, int stepBytes, int width, const uint8_t* const thr[3],
                     uint64_t* const dst[3]) {
  for (int m = 0; m < 3; ++m) clearWords(dst[m], width);
  const int full = width / kTile;
  for (int t = 0; t < full; ++t) {
    const int x = t * kTile;
    const __m128i v = loadLuma16(row, stepBytes, x);
    for (int m = 0; m < 3; ++m) dst[m][x >> 6] |= greater16(v, thr[m] + x) << (x & 63);
  }
  for (int m = 0; m < 3; ++m) compareTailScalar(row, stepBytes, full * kTile, width, thr[m], dst[m]);
}

// ---- AVX2 -------------------------------------------------------------------------------------------------------

/// 32 luma bytes from pixel x (pixel order; YUYV: the in-lane pack is put back in order by a 64-bit permute).
ARREG_AVX2 inline __m256i loadLuma32(const uint8_t* row, int stepBytes, int x) {
  if (stepBytes == 1) return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + x));
  const __m256i lowBytes = _mm256_set1_epi16(0x00FF);
  const uint8_t* p = row + 2 * x;
  const __m256i a = _mm256_and_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)), lowBytes);
  const __m256i b = _mm256_and_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 32)), lowBytes);
  return _mm256_permute4x64_epi64(_mm256_packus_epi16(a, b), 0xD8);
}

/// Two tiles per vector (one per lane), as tileStatsBandSse2; an odd last full tile goes to SSE2.
ARREG_AVX2 void tileStatsBandAvx2(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int width,
                                  uint8_t* lo, uint8_t* hi) {
  const int full = width / kTile;
  const __m256i oddBytes = _mm256_set1_epi16(int16_t(0xFF00));
  int t = 0;
  for (; t + 2 <= full; t += 2) {
    __m256i mn = _mm256_set1_epi8(char(0xFF)), mx = _mm256_setzero_si256();
    for (int y = 0; y < rows; y += 2) {
      const __m256i vert = _mm256_avg_epu8(loadLuma32(pairRow(top, stride, rows, y), stepBytes, t * kTile),
                                           loadLuma32(pairRow(top, stride, rows, y + 1), stepBytes, t * kTile));
      const __m256i q = _mm256_avg_epu8(vert, _mm256_srli_si256(vert, 1));  // in-lane shift: per tile
      mn = _mm256_min_epu8(mn, _mm256_or_si256(q, oddBytes));
      mx = _mm256_max_epu8(mx, _mm256_andnot_si256(oddBytes, q));
    }
    reduceTile(_mm256_castsi256_si128(mn), _mm256_castsi256_si128(mx), lo[t], hi[t]);
    reduceTile(_mm256_extracti128_si256(mn, 1), _mm256_extracti128_si256(mx, 1), lo[t + 1], hi[t + 1]);
  }
  // the odd full tile and the partial one
  const int x0 = t * kTile;
  tileStatsBandSse2(top + std::ptrdiff_t(x0) * stepBytes, stride, rows, stepBytes, width - x0, lo + t, hi + t);
}

/// 32 bits: luma > thr.
ARREG_AVX2 inline uint64_t greater32(__m256i v, const uint8_t* thr) {
  const __m256i d = _mm256_subs_epu8(v, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(thr)));
  return uint64_t(~uint32_t(_mm256_movemask_epi8(_mm256_cmpeq_epi8(d, _mm256_setzero_si256()))));
}

/// The mask word of pixels x .. x + 63 (two vectors).
ARREG_AVX2 inline uint64_t greater64(__m256i v0, __m256i v1, const uint8_t* thr) {
  return greater32(v0, thr) | (greater32(v1, thr + 32) << 32);
}

/// Full words built in registers and stored once; the partial last word: a 32-pixel vector, then the scalar tail.
ARREG_AVX2 void compareRowAvx2(const uint8_t* row, int stepBytes, int width, const uint8_t* thr, uint64_t* dst) {
  const int words = width / 64;
  for (int k = 0; k < words; ++k) {
    const int x = 64 * k;
    dst[k] = greater64(loadLuma32(row, stepBytes, x), loadLuma32(row, stepBytes, x + 32), thr + x);
  }
  if (words * 64 == width) return;
  int x = words * 64;
  dst[words] = 0;
  if (x + 32 <= width) {
    dst[words] = greater32(loadLuma32(row, stepBytes, x), thr + x);
    x += 32;
  }
  compareTailScalar(row, stepBytes, x, width, thr, dst);
}

ARREG_AVX2 void compareRow3Avx2(const uint8_t* row, int stepBytes, int width, const uint8_t* const thr[3],
                                uint64_t* const dst[3]) {
  const int words = width / 64;
  for (int k = 0; k < words; ++k) {
    const int x = 64 * k;
    const __m256i v0 = loadLuma32(row, stepBytes, x), v1 = loadLuma32(row, stepBytes, x + 32);
    const uint64_t w0 = greater64(v0, v1, thr[0] + x), w1 = greater64(v0, v1, thr[1] + x),
                   w2 = greater64(v0, v1, thr[2] + x);
    dst[0][k] = w0;
    dst[1][k] = w1;
    dst[2][k] = w2;
  }
  if (words * 64 == width) return;
  const int x0 = words * 64;  // the partial last word, one mask at a time
  for (int m = 0; m < 3; ++m) {
    compareRowAvx2(row + std::ptrdiff_t(x0) * stepBytes, stepBytes, width - x0, thr[m] + x0, dst[m] + words);
  }
}

}  // namespace

const PixelKernels kSse2Kernels{"sse2", tileStatsBandSse2, compareRowSse2, compareRow3Sse2};
const PixelKernels kAvx2Kernels{"avx2", tileStatsBandAvx2, compareRowAvx2, compareRow3Avx2};

}  // namespace arreg::vision::detail
#endif
