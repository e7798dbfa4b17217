// AVX2 pixel kernels (pixel_kernels.hpp). The functions carry target("avx2") so the rest of the program stays
// baseline x86-64; pixelKernels() calls them only when the CPU reports AVX2 (which implies the SSSE3 byte shuffle
// and the SSE4.1 phminposuw used here). A 16-pixel tile is one 128-bit lane, so in-lane operations work per tile.
// Partial tiles and words at the row end go to 128-bit vectors, then to the scalar reference.
#if defined(__x86_64__)
#include "pixel_kernels_x86.hpp"

#define ARREG_AVX2 __attribute__((target("avx2")))

namespace arreg::vision::detail {
namespace {

/// 32 luma bytes from pixel x (pixel order; YUYV: the in-lane pack is put back in order by a 64-bit permute).
template <int Step>
ARREG_AVX2 inline __m256i loadLuma32(const uint8_t* row, int x) {
  if constexpr (Step == 1) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + x));
  } else {
    const __m256i lowBytes = _mm256_set1_epi16(0x00FF);
    const uint8_t* p = row + 2 * x;
    const __m256i a = _mm256_and_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)), lowBytes);
    const __m256i b = _mm256_and_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 32)), lowBytes);
    return _mm256_permute4x64_epi64(_mm256_packus_epi16(a, b), 0xD8);
  }
}

// ---- tile statistics --------------------------------------------------------------------------------------------

/// Byte shuffle that swaps the two bytes of every 16-bit lane.
ARREG_AVX2 inline __m256i pairSwap() {
  return _mm256_setr_epi8(1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10,
                          13, 12, 15, 14);
}

/// The 2x2 means of 32 pixels of the row pair (a, b), each in both bytes of its pixel pair: the vertical average
/// averaged with its pair-swapped self (pavgb rounds up like the reference's mean2, and is symmetric), so every
/// byte is a mean and none needs masking for min or max.
template <int Step>
ARREG_AVX2 inline __m256i pairMeans32(const uint8_t* a, const uint8_t* b, int x, __m256i swap) {
  const __m256i vert = _mm256_avg_epu8(loadLuma32<Step>(a, x), loadLuma32<Step>(b, x));
  return _mm256_avg_epu8(vert, _mm256_shuffle_epi8(vert, swap));
}

/// Min and max of one tile's accumulated means, merged into lo and hi. Both bytes of each 16-bit lane are the same
/// mean, so the least 16-bit lane holds the least mean: one phminposuw (of ~mx for the max).
ARREG_AVX2 inline void reduceTile(__m128i mn, __m128i mx, uint8_t& lo, uint8_t& hi) {
  const uint8_t l = uint8_t(_mm_cvtsi128_si32(_mm_minpos_epu16(mn)));
  const uint8_t h = uint8_t(~_mm_cvtsi128_si32(_mm_minpos_epu16(_mm_xor_si128(mx, _mm_set1_epi8(char(0xFF))))));
  lo = std::min(lo, l);
  hi = std::max(hi, h);
}

/// Two tiles from pixel x: min and max of their means over the band's row pairs. FullBand: 16 rows, unrolled.
template <int Step, bool FullBand>
ARREG_AVX2 inline void tilePair(const uint8_t* top, std::ptrdiff_t stride, int rows, int x, uint8_t* lo, uint8_t* hi) {
  const __m256i swap = pairSwap();
  __m256i mn = _mm256_set1_epi8(char(0xFF)), mx = _mm256_setzero_si256();
  if constexpr (FullBand) {
#pragma GCC unroll 8
    for (int y = 0; y < 16; y += 2) {
      const __m256i q = pairMeans32<Step>(top + y * stride, top + (y + 1) * stride, x, swap);
      mn = _mm256_min_epu8(mn, q);
      mx = _mm256_max_epu8(mx, q);
    }
  } else {
    for (int y = 0; y < rows; y += 2) {
      const __m256i q = pairMeans32<Step>(bandRow(top, stride, rows, y), bandRow(top, stride, rows, y + 1), x, swap);
      mn = _mm256_min_epu8(mn, q);
      mx = _mm256_max_epu8(mx, q);
    }
  }
  reduceTile(_mm256_castsi256_si128(mn), _mm256_castsi256_si128(mx), lo[0], hi[0]);
  reduceTile(_mm256_extracti128_si256(mn, 1), _mm256_extracti128_si256(mx, 1), lo[1], hi[1]);
}

/// One tile from pixel x (the odd last full tile), as tilePair on 128 bits.
template <int Step>
ARREG_AVX2 void singleTile(const uint8_t* top, std::ptrdiff_t stride, int rows, int x, uint8_t& lo, uint8_t& hi) {
  const __m128i swap = _mm256_castsi256_si128(pairSwap());
  __m128i mn = _mm_set1_epi8(char(0xFF)), mx = _mm_setzero_si128();
  for (int y = 0; y < rows; y += 2) {
    const __m128i vert = _mm_avg_epu8(loadLuma16<Step>(bandRow(top, stride, rows, y), x),
                                      loadLuma16<Step>(bandRow(top, stride, rows, y + 1), x));
    const __m128i q = _mm_avg_epu8(vert, _mm_shuffle_epi8(vert, swap));
    mn = _mm_min_epu8(mn, q);
    mx = _mm_max_epu8(mx, q);
  }
  reduceTile(mn, mx, lo, hi);
}

template <int Step>
ARREG_AVX2 void tileStatsAvx2(const uint8_t* top, std::ptrdiff_t stride, int rows, int width, uint8_t* lo,
                              uint8_t* hi) {
  const int full = width / kTilePx;
  int t = 0;
  for (; t + 2 <= full; t += 2) {
    if (rows == 16) {
      tilePair<Step, true>(top, stride, rows, t * kTilePx, lo + t, hi + t);
    } else {
      tilePair<Step, false>(top, stride, rows, t * kTilePx, lo + t, hi + t);
    }
  }
  if (t < full) {
    singleTile<Step>(top, stride, rows, kTilePx * t, lo[t], hi[t]);
    ++t;
  }
  tileStatsTail(top, stride, rows, Step, t * kTilePx, width, lo, hi);
}

}  // namespace

ARREG_AVX2 void tileStatsBandAvx2(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int width,
                                  uint8_t* lo, uint8_t* hi) {
  if (stepBytes == 1) {
    tileStatsAvx2<1>(top, stride, rows, width, lo, hi);
  } else {
    tileStatsAvx2<2>(top, stride, rows, width, lo, hi);
  }
}

namespace {

// ---- masks ------------------------------------------------------------------------------------------------------

/// Spreads the tiles in both lanes of src (each lane holds the same 2 x Pairs tiles) over 32 pixels per pair,
/// offset by 128: the in-lane shuffle of pair j picks tile 2j in the low lane, 2j + 1 in the high one.
template <int Pairs>
ARREG_AVX2 inline void spreadTiles(__m256i src, uint8_t* row) {
  __m256i pick = _mm256_setr_m128i(_mm_setzero_si128(), _mm_set1_epi8(1));
#pragma GCC unroll 8
  for (int j = 0; j < Pairs; ++j) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(row + 32 * j), _mm256_shuffle_epi8(src, pick));
    pick = _mm256_add_epi8(pick, _mm256_set1_epi8(2));
  }
}

/// The thresholds of the band's first tileCount tiles for each mask, one byte per pixel and offset by 128
/// (t ^ 0x80), so that the unsigned '>' is one signed compare of luma ^ 0x80 (shared by the masks). 16 tiles per
/// load, then 8, then one.
ARREG_AVX2 void expandThresholds(const CompareBand& band, int tileCount, uint8_t* scratch) {
  const __m128i bias = _mm_set1_epi8(char(0x80));
  for (int m = 0; m < band.masks; ++m) {
    const uint8_t* tiles = band.tileThreshold[m];
    uint8_t* row = scratch + std::size_t(m) * kScratchRowBytes;
    int t = 0;
    for (; t + 16 <= tileCount; t += 16) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(tiles + t));
      spreadTiles<8>(_mm256_broadcastsi128_si256(_mm_xor_si128(v, bias)), row + kTilePx * t);
    }
    if (t + 8 <= tileCount) {
      const __m128i v = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(tiles + t));
      spreadTiles<4>(_mm256_broadcastsi128_si256(_mm_xor_si128(v, bias)), row + kTilePx * t);
      t += 8;
    }
    for (; t < tileCount; ++t) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(row + kTilePx * t), _mm_set1_epi8(char(tiles[t] ^ 0x80)));
    }
  }
}

/// 32 mask bits: (luma ^ 0x80) > offset threshold, signed.
ARREG_AVX2 inline uint32_t greater32(__m256i biasedLuma, const uint8_t* biasedThr) {
  return uint32_t(_mm256_movemask_epi8(
      _mm256_cmpgt_epi8(biasedLuma, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(biasedThr)))));
}

/// The row's last partial word from pixel x0: a 32-pixel vector, a 16-pixel one, then the last pixels by one more
/// 16-pixel vector ending at the row's end (its first pixels are compared again, to the same bits), or, in a row
/// under 16 pixels, by the scalar reference. The thresholds cover the partial tile (compareAvx2).
template <int Step, int Masks>
ARREG_AVX2 void compareRowTail(const CompareBand& band, const uint8_t* row, uint64_t* const dst[], int x0,
                               const uint8_t* scratch) {
  for (int m = 0; m < Masks; ++m) clearFrom(dst[m], x0, band.width);
  int x = x0;
  if (x + 32 <= band.width) {
    const __m256i v = _mm256_xor_si256(loadLuma32<Step>(row, x), _mm256_set1_epi8(char(0x80)));
    for (int m = 0; m < Masks; ++m) storeBits<4>(dst[m], x, greater32(v, scratch + m * kScratchRowBytes + x));
    x += 32;
  }
  if (x + 16 <= band.width) {
    const __m128i v = _mm_xor_si128(loadLuma16<Step>(row, x), _mm_set1_epi8(char(0x80)));
    for (int m = 0; m < Masks; ++m) {
      const __m128i thr = _mm_loadu_si128(reinterpret_cast<const __m128i*>(scratch + m * kScratchRowBytes + x));
      storeBits<2>(dst[m], x, uint32_t(_mm_movemask_epi8(_mm_cmpgt_epi8(v, thr))));
    }
    x += 16;
  }
  if (x < band.width && band.width >= 16) {
    const int last = band.width - 16;
    const __m128i v = _mm_xor_si128(loadLuma16<Step>(row, last), _mm_set1_epi8(char(0x80)));
    for (int m = 0; m < Masks; ++m) {
      const __m128i thr = _mm_loadu_si128(reinterpret_cast<const __m128i*>(scratch + m * kScratchRowBytes + last));
      orBits16(dst[m], last, uint32_t(_mm_movemask_epi8(_mm_cmpgt_epi8(v, thr))));
    }
    return;
  }
  for (int m = 0; m < Masks; ++m) compareTailScalar(row, Step, x, band.width, band.tileThreshold[m], dst[m]);
}

/// Mask word k of one row in `Compared` of the masks (the rest, when Compared < Masks, get mask 0's word: their
/// thresholds agree there): two 32-pixel vectors, luma loaded and offset once, each 32-bit movemask stored
/// straight into its half of the word.
template <int Step, int Masks, int Compared>
ARREG_AVX2 inline void maskWord(const uint8_t* row, std::size_t k, const uint8_t* scratch, uint8_t* const bytes[]) {
  const __m256i bias = _mm256_set1_epi8(char(0x80));
  const __m256i v0 = _mm256_xor_si256(loadLuma32<Step>(row + 64 * Step * k, 0), bias);
  const __m256i v1 = _mm256_xor_si256(loadLuma32<Step>(row + 64 * Step * k, 32), bias);
  uint32_t lo = 0, hi = 0;
#pragma GCC unroll 3
  for (int m = 0; m < Masks; ++m) {
    if (m < Compared) {
      lo = greater32(v0, scratch + std::size_t(m) * kScratchRowBytes + 64 * k);
      hi = greater32(v1, scratch + std::size_t(m) * kScratchRowBytes + 64 * k + 32);
    }
    std::memcpy(bytes[m] + 8 * k, &lo, 4);
    std::memcpy(bytes[m] + 8 * k + 4, &hi, 4);
  }
}

/// Sorts the band's full words into those where every mask's thresholds agree (`same`: one compare serves all
/// masks; no-edge and uniform tiles have one threshold) and the rest (`differ`), each in ascending order.
/// Branch-free; returns the number of `same` words.
template <int Masks>
ARREG_AVX2 int splitWords(const uint8_t* scratch, int words, uint8_t* same, uint8_t* differ) {
  int n = 0;
  for (int k = 0; k < words; ++k) {
    __m256i eq = _mm256_set1_epi8(char(0xFF));
    for (int m = 1; m < Masks; ++m) {
      for (int half = 0; half < 64; half += 32) {
        const uint8_t* t = scratch + 64 * k + half;
        eq = _mm256_and_si256(eq, _mm256_cmpeq_epi8(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(t)),
                                                    _mm256_loadu_si256(reinterpret_cast<const __m256i*>(
                                                        t + std::size_t(m) * kScratchRowBytes))));
      }
    }
    const int agree = _mm256_movemask_epi8(eq) == -1 ? 1 : 0;
    same[n] = uint8_t(k);
    differ[k - n] = uint8_t(k);
    n += agree;
  }
  return n;
}

/// Each row's full words, those where the masks' thresholds agree with one compare for all masks, then the rest;
/// the order of the words only changes which is written first. The cost is bounded by every word differing.
template <int Step, int Masks>
ARREG_AVX2 void compareAvx2(const CompareBand& band, uint8_t* scratch) {
  expandThresholds(band, (band.width + kTilePx - 1) / kTilePx, scratch);  // the partial tile too (compareRowTail)
  const int words = band.width / 64;
  uint8_t same[limits::kMaskWordsPerRow], differ[limits::kMaskWordsPerRow];
  const int nSame = splitWords<Masks>(scratch, words, same, differ);
  uint64_t* dst[Masks];
  for (int m = 0; m < Masks; ++m) dst[m] = band.dst[m];
  const uint8_t* row = band.top;
  for (int y = 0; y < band.rows; ++y, row += band.strideBytes) {
    uint8_t* bytes[Masks];
    for (int m = 0; m < Masks; ++m) bytes[m] = reinterpret_cast<uint8_t*>(dst[m]);
    for (int i = 0; i < nSame; ++i) maskWord<Step, Masks, 1>(row, same[i], scratch, bytes);
    for (int i = 0; i < words - nSame; ++i) maskWord<Step, Masks, Masks>(row, differ[i], scratch, bytes);
    if (64 * words < band.width) compareRowTail<Step, Masks>(band, row, dst, 64 * words, scratch);
    for (int m = 0; m < Masks; ++m) dst[m] += band.dstStrideWords;
  }
}

template <int Step>
ARREG_AVX2 void compareStep(const CompareBand& band, uint8_t* scratch) {
  switch (band.masks) {
    case 1: compareAvx2<Step, 1>(band, scratch); break;
    case 2: compareAvx2<Step, 2>(band, scratch); break;
    default: compareAvx2<Step, 3>(band, scratch); break;
  }
}

ARREG_AVX2 void compareBandAvx2(const CompareBand& band, uint8_t* scratch) {
  if (band.stepBytes == 1) {
    compareStep<1>(band, scratch);
  } else {
    compareStep<2>(band, scratch);
  }
}

}  // namespace

const PixelKernels kAvx2Kernels{"avx2", tileStatsBandAvx2, compareBandAvx2};

}  // namespace arreg::vision::detail
#endif
