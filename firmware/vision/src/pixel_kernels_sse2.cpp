// SSE2 pixel kernels (pixel_kernels.hpp): SSE2 is part of x86-64, so this is the baseline host implementation.
// A 16-pixel tile is one 128-bit vector. Partial tiles at the row end go to the scalar reference.
#if defined(__x86_64__)
#include "pixel_kernels_x86.hpp"

namespace arreg::vision::detail {
namespace {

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
template <int Step>
void tileStatsSse2(const uint8_t* top, std::ptrdiff_t stride, int rows, int width, uint8_t* lo, uint8_t* hi) {
  const int full = width / kTilePx;
  const __m128i oddBytes = _mm_set1_epi16(int16_t(0xFF00));
  for (int t = 0; t < full; ++t) {
    __m128i mn = _mm_set1_epi8(char(0xFF)), mx = _mm_setzero_si128();
    for (int y = 0; y < rows; y += 2) {
      const __m128i vert = _mm_avg_epu8(loadLuma16<Step>(bandRow(top, stride, rows, y), t * kTilePx),
                                        loadLuma16<Step>(bandRow(top, stride, rows, y + 1), t * kTilePx));
      const __m128i q = _mm_avg_epu8(vert, _mm_srli_si128(vert, 1));
      mn = _mm_min_epu8(mn, _mm_or_si128(q, oddBytes));
      mx = _mm_max_epu8(mx, _mm_andnot_si128(oddBytes, q));
    }
    reduceTile(mn, mx, lo[t], hi[t]);
  }
  tileStatsTail(top, stride, rows, Step, full * kTilePx, width, lo, hi);
}

void tileStatsBandSse2(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int width, uint8_t* lo,
                       uint8_t* hi) {
  if (stepBytes == 1) {
    tileStatsSse2<1>(top, stride, rows, width, lo, hi);
  } else {
    tileStatsSse2<2>(top, stride, rows, width, lo, hi);
  }
}

/// The thresholds of the band's first tileCount tiles for each mask, one byte per pixel and offset by 128
/// (t ^ 0x80), so that the unsigned '>' is one signed compare of luma ^ 0x80.
void expandThresholds(const CompareBand& band, int tileCount, uint8_t* scratch) {
  for (int m = 0; m < band.masks; ++m) {
    uint8_t* row = scratch + std::size_t(m) * kScratchRowBytes;
    for (int t = 0; t < tileCount; ++t) {
      const __m128i thr = _mm_set1_epi8(char(band.tileThreshold[m][t] ^ 0x80));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(row + kTilePx * t), thr);
    }
  }
}

template <int Step>
void compareSse2(const CompareBand& band, uint8_t* scratch) {
  const int fullTiles = band.width / kTilePx;
  expandThresholds(band, (band.width + kTilePx - 1) / kTilePx, scratch);  // the partial tile too (below)
  const __m128i bias = _mm_set1_epi8(char(0x80));
  for (int y = 0; y < band.rows; ++y) {
    const uint8_t* row = band.top + std::ptrdiff_t(y) * band.strideBytes;
    uint64_t* dst[3];
    for (int m = 0; m < band.masks; ++m) dst[m] = band.dst[m] + std::ptrdiff_t(y) * band.dstStrideWords;
    for (int t = 0; t < fullTiles; ++t) {
      const int x = kTilePx * t;
      const __m128i v = _mm_xor_si128(loadLuma16<Step>(row, x), bias);
      for (int m = 0; m < band.masks; ++m) {
        const uint8_t* t = scratch + std::size_t(m) * kScratchRowBytes + std::size_t(x);
        const __m128i thr = _mm_loadu_si128(reinterpret_cast<const __m128i*>(t));
        storeBits<2>(dst[m], x, uint32_t(_mm_movemask_epi8(_mm_cmpgt_epi8(v, thr))));
      }
    }
    const int x0 = fullTiles * kTilePx;
    if (x0 == (band.width + 63) / 64 * 64) continue;  // no partial word
    for (int m = 0; m < band.masks; ++m) clearFrom(dst[m], x0, band.width);
    if (x0 < band.width && band.width >= kTilePx) {  // one 16-pixel vector ending at the row's end
      const int last = band.width - kTilePx;
      const __m128i v = _mm_xor_si128(loadLuma16<Step>(row, last), bias);
      for (int m = 0; m < band.masks; ++m) {
        const uint8_t* t = scratch + std::size_t(m) * kScratchRowBytes + std::size_t(last);
        const __m128i thr = _mm_loadu_si128(reinterpret_cast<const __m128i*>(t));
        orBits16(dst[m], last, uint32_t(_mm_movemask_epi8(_mm_cmpgt_epi8(v, thr))));
      }
      continue;
    }
    for (int m = 0; m < band.masks; ++m) compareTailScalar(row, Step, x0, band.width, band.tileThreshold[m], dst[m]);
  }
}

void compareBandSse2(const CompareBand& band, uint8_t* scratch) {
  if (band.stepBytes == 1) {
    compareSse2<1>(band, scratch);
  } else {
    compareSse2<2>(band, scratch);
  }
}

}  // namespace

const PixelKernels kSse2Kernels{"sse2", tileStatsBandSse2, compareBandSse2};

}  // namespace arreg::vision::detail
#endif
