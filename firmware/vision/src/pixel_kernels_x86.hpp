#pragma once
/// @file pixel_kernels_x86.hpp
/// Internal to arreg_vision: the pieces the SSE2 and AVX2 kernels share (x86-64 only).
#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "pixel_kernels_impl.hpp"

namespace arreg::vision::detail {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the kernels store a mask word's bits in byte pieces");

inline constexpr int kTilePx = 16;

/// Row y of a band clamped to its last row: the second row of the last pair of an odd band is its first.
inline const uint8_t* bandRow(const uint8_t* top, std::ptrdiff_t stride, int rows, int y) {
  return top + std::ptrdiff_t(std::min(y, rows - 1)) * stride;
}

/// 16 luma bytes from pixel x: grey as is, YUYV with the chroma bytes masked off and the pairs packed.
template <int Step>
inline __m128i loadLuma16(const uint8_t* row, int x) {
  if constexpr (Step == 1) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
  } else {
    const __m128i lowBytes = _mm_set1_epi16(0x00FF);
    const uint8_t* p = row + 2 * x;
    const __m128i a = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), lowBytes);
    const __m128i b = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)), lowBytes);
    return _mm_packus_epi16(a, b);
  }
}

/// Writes the `Bytes` low bytes of `bits` as mask bits starting at pixel x (a multiple of 8 * Bytes) of a row.
template <int Bytes>
inline void storeBits(uint64_t* row, int x, uint32_t bits) {
  std::memcpy(reinterpret_cast<uint8_t*>(row) + x / 8, &bits, Bytes);
}

/// ORs 16 mask bits in at pixel x (any x: they may straddle two words).
inline void orBits16(uint64_t* row, int x, uint32_t bits) {
  const int word = x >> 6, offset = x & 63;
  row[word] |= uint64_t(bits) << offset;
  if (offset > 48) row[word + 1] |= uint64_t(bits) >> (64 - offset);
}

/// Zeroes a row's mask bytes from pixel x0 (a multiple of 8) to the end of its last word, so the scalar tail can
/// OR its bits in.
inline void clearFrom(uint64_t* row, int x0, int width) {
  const int end = (width + 63) / 64 * 8;
  std::memset(reinterpret_cast<uint8_t*>(row) + x0 / 8, 0, std::size_t(end - x0 / 8));
}

/// The tile statistics of the columns from x0 (even) to the end, every row pair, scalar.
inline void tileStatsTail(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int x0, int width,
                          uint8_t* lo, uint8_t* hi) {
  if (x0 >= width) return;
  for (int y = 0; y < rows; y += 2) {
    tileStatsPairScalar(bandRow(top, stride, rows, y), bandRow(top, stride, rows, y + 1), stepBytes, x0, width, lo, hi);
  }
}

}  // namespace arreg::vision::detail
