// The AVX-512 mask comparison of pixel_kernels.hpp: a mask word is one unsigned byte compare of 64 pixels into a
// mask register, stored as the word itself. A word's thresholds are four tile bytes spread over the 64 pixels by
// one in-lane shuffle (each 128-bit lane is one 16-pixel tile), spread once a band into the scratch rows.
// The row's last partial word reads its pixels with a masked load: no scalar tail, no byte past the row read.
// The tile statistics stay AVX2's. The functions carry their target; pixelKernels() uses them only when the CPU
// and the OS report AVX-512 F, BW and VL.
#if defined(__x86_64__)
// GCC 12's avx512fintrin.h seeds its "undefined" vectors from themselves, which -Wmaybe-uninitialized and
// -Wuninitialized report at every inlined intrinsic (GCC bug 105593, fixed in GCC 13): not a read of anything
// uninitialised here.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

#include <algorithm>

#include "pixel_kernels_impl.hpp"

#define ARREG_AVX512BW __attribute__((target("avx2,avx512f,avx512bw,avx512vl")))
#define ARREG_AVX512BW_INLINE inline __attribute__((always_inline, target("avx2,avx512f,avx512bw,avx512vl")))

namespace arreg::vision::detail {
namespace {

/// The pixels of a word that exist: those below `count` (1..64).
ARREG_AVX512BW_INLINE __mmask64 firstPixels(int count) {
  return count >= 64 ? ~__mmask64(0) : (__mmask64(1) << count) - 1;
}

/// 64 luma bytes from pixel x, pixel order; pixels outside m read no memory and are 0.
template <int Step>
ARREG_AVX512BW_INLINE __m512i loadLuma64(const uint8_t* row, int x, __mmask64 m) {
  if constexpr (Step == 1) {
    return _mm512_maskz_loadu_epi8(m, row + x);
  } else {  // YUYV: 32 pixels a 64-byte half, luma the low byte of each 16-bit pair
    const uint8_t* p = row + 2 * std::ptrdiff_t(x);
    const __m512i a = _mm512_maskz_loadu_epi16(__mmask32(m), p);
    const __m512i b = _mm512_maskz_loadu_epi16(__mmask32(m >> 32), p + 64);
    return _mm512_inserti64x4(_mm512_castsi256_si512(_mm512_cvtepi16_epi8(a)), _mm512_cvtepi16_epi8(b), 1);
  }
}

/// The thresholds of word k's 64 pixels from a row's tile thresholds (`tiles` of them): tile 4k + j in 128-bit
/// lane j. Tiles past the row read no memory.
ARREG_AVX512BW_INLINE __m512i wordThresholds(const uint8_t* tileThreshold, int k, int tiles) {
  const int n = std::min(4, tiles - 4 * k);
  const __m128i four = _mm_maskz_loadu_epi8(__mmask16((1u << n) - 1), tileThreshold + 4 * k);
  const __m512i spread = _mm512_set_epi8(3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3,  //
                                         2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,  //
                                         1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,  //
                                         0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
  return _mm512_shuffle_epi8(_mm512_broadcastd_epi32(four), spread);
}

/// Every row of the band, word by word: the words' thresholds spread once into scratch (kScratchRowBytes a mask,
/// one byte a pixel), then per word one luma load and one compare a mask. Full words load unmasked.
template <int Step, int Masks>
ARREG_AVX512BW void compareAvx512(const CompareBand& band, uint8_t* scratch) {
  const int words = (band.width + 63) / 64, tiles = (band.width + 15) / 16, full = band.width / 64;
  for (int m = 0; m < Masks; ++m) {
    for (int k = 0; k < words; ++k) {
      _mm512_storeu_si512(scratch + std::size_t(m) * kScratchRowBytes + 64 * std::size_t(k),
                          wordThresholds(band.tileThreshold[m], k, tiles));
    }
  }
  const __mmask64 lastValid = firstPixels(band.width - 64 * full);
  const uint8_t* row = band.top;
  for (int y = 0; y < band.rows; ++y, row += band.strideBytes) {
    const std::ptrdiff_t out = std::ptrdiff_t(y) * band.dstStrideWords;
    for (int k = 0; k < words; ++k) {
      const __mmask64 valid = k < full ? ~__mmask64(0) : lastValid;
      const __m512i luma = loadLuma64<Step>(row, 64 * k, valid);
      for (int m = 0; m < Masks; ++m) {
        const __m512i thr = _mm512_loadu_si512(scratch + std::size_t(m) * kScratchRowBytes + 64 * std::size_t(k));
        band.dst[m][out + k] = uint64_t(_mm512_mask_cmpgt_epu8_mask(valid, luma, thr));
      }
    }
  }
}

template <int Step>
ARREG_AVX512BW void compareStep(const CompareBand& band, uint8_t* scratch) {
  switch (band.masks) {
    case 1: compareAvx512<Step, 1>(band, scratch); break;
    case 2: compareAvx512<Step, 2>(band, scratch); break;
    default: compareAvx512<Step, 3>(band, scratch); break;
  }
}

ARREG_AVX512BW void compareBandAvx512(const CompareBand& band, uint8_t* scratch) {
  if (band.stepBytes == 1) {
    compareStep<1>(band, scratch);
  } else {
    compareStep<2>(band, scratch);
  }
}

}  // namespace

const PixelKernels kAvx512Kernels{"avx512", tileStatsBandAvx2, compareBandAvx512};

}  // namespace arreg::vision::detail
#endif
