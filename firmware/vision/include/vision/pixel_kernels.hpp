#pragma once
/// @file pixel_kernels.hpp
/// The per-pixel kernels of the threshold stage, in several implementations that give identical bits: the scalar
/// reference (the definition), SSE2 and AVX2 on x86-64 (AVX2 chosen at run time, so the host binary runs on any
/// x86-64), NEON on aarch64. Each kernel reads luma either as grey (stepBytes 1) or from packed YUYV 4:2:2
/// (stepBytes 2: luma in the even bytes, dropped chroma never read into a result), so the YUYV luma load is part of
/// every kernel. Integer only; no allocation; every kernel is allowed in the frame loop. tests/unit/
/// pixel_kernels_test.cpp runs every available implementation against the scalar one, bit for bit.
#include <cstddef>
#include <cstdint>

namespace arreg::vision {

/// Tile statistics of a band of rows (the rows of one 16-pixel tile row): for row pairs (y, min(y + 1, rows - 1)),
/// y = 0, 2, ..., and each even x, the 2x2 mean m = avg(avg(a[x], b[x]), avg(a[x1], b[x1])) with
/// avg(p, q) = (p + q + 1) >> 1 and x1 = min(x + 1, width - 1), lowers lo[x / 16] and raises hi[x / 16] (they are
/// merged into, not reset). `top` is the band's first row, rows `strideBytes` apart, 1 <= rows.
using TileStatsBandFn = void (*)(const uint8_t* top, std::ptrdiff_t strideBytes, int rows, int stepBytes, int width,
                                 uint8_t* lo, uint8_t* hi);

/// Mask of one row against per-pixel thresholds: bit x of dst (bit x % 64 of word x / 64) = luma[x] > thr[x];
/// the bits past `width` in the last word are zero. dst has (width + 63) / 64 words.
using CompareRowFn = void (*)(const uint8_t* row, int stepBytes, int width, const uint8_t* thr, uint64_t* dst);

/// Three masks of one row in one read of its pixels: dst[m] = CompareRowFn(row, ..., thr[m], dst[m]), m = 0..2.
using CompareRow3Fn = void (*)(const uint8_t* row, int stepBytes, int width, const uint8_t* const thr[3],
                               uint64_t* const dst[3]);

/// One implementation of all kernels.
struct PixelKernels {
  const char* name;  ///< "scalar", "sse2", "avx2", "neon"
  TileStatsBandFn tileStatsBand;
  CompareRowFn compareRow;
  CompareRow3Fn compareRow3;
};

/// The implementations this build has and this CPU can run, the scalar reference first (index 0); `count` gets
/// how many. Static storage, valid for the program's life.
const PixelKernels* availablePixelKernels(int& count);

/// The implementation the threshold stage uses: the last available one (AVX2 over SSE2 on x86-64, NEON on
/// aarch64), chosen on the first call.
const PixelKernels& pixelKernels();

}  // namespace arreg::vision
