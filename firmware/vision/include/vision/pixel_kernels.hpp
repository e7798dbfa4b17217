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

#include "core/limits.hpp"

namespace arreg::vision {

/// Tile statistics of a band of rows (the rows of one 16-pixel tile row): for row pairs (y, min(y + 1, rows - 1)),
/// y = 0, 2, ..., and each even x, the 2x2 mean m = avg(avg(a[x], b[x]), avg(a[x1], b[x1])) with
/// avg(p, q) = (p + q + 1) >> 1 and x1 = min(x + 1, width - 1), lowers lo[x / 16] and raises hi[x / 16] (they are
/// merged into, not reset). `top` is the band's first row, rows `strideBytes` apart, 1 <= rows.
using TileStatsBandFn = void (*)(const uint8_t* top, std::ptrdiff_t strideBytes, int rows, int stepBytes, int width,
                                 uint8_t* lo, uint8_t* hi);

/// One band of rows (at most one 16-pixel tile row) to compare against per-tile thresholds, up to three masks.
struct CompareBand {
  const uint8_t* top = nullptr;          ///< the band's first row of luma
  std::ptrdiff_t strideBytes = 0;        ///< between rows
  int rows = 0;                          ///< 1 .. 16
  int stepBytes = 1;                     ///< 1 grey, 2 YUYV
  int width = 0;                         ///< pixels, 1 .. limits::kMaxFrameWidth
  int masks = 0;                         ///< 1 .. 3
  const uint8_t* tileThreshold[3] = {};  ///< per mask: the thresholds of the band's tiles, pixel x has [x / 16]
  uint64_t* dst[3] = {};                 ///< per mask: the first row's mask words, rows dstStrideWords apart
  std::ptrdiff_t dstStrideWords = 0;
};

/// Scratch bytes a CompareBandFn may use (the implementations' per-pixel threshold rows: three rows of
/// kMaxFrameWidth rounded up to a 64-pixel word).
inline constexpr std::size_t kCompareScratchBytes = 3 * std::size_t(limits::kMaskWordsPerRow) * 64;

/// The masks of a band: for m < masks, y < rows, x < width, bit x % 64 of word x / 64 of row y of dst[m] =
/// luma(x, y) > tileThreshold[m][x / 16]; the bits past `width` in a row's last word are zero, no word past it is
/// written. `scratch` holds kCompareScratchBytes (contents undefined in and out).
using CompareBandFn = void (*)(const CompareBand& band, uint8_t* scratch);

/// One implementation of all kernels.
struct PixelKernels {
  const char* name;  ///< "scalar", "sse2", "avx2", "neon"
  TileStatsBandFn tileStatsBand;
  CompareBandFn compareBand;
};

/// The implementations this build has and this CPU can run, the scalar reference first (index 0); `count` gets
/// how many. Static storage, valid for the program's life.
const PixelKernels* availablePixelKernels(int& count);

/// The implementation the threshold stage uses: the last available one (AVX2 over SSE2 on x86-64, NEON on
/// aarch64), chosen on the first call.
const PixelKernels& pixelKernels();

}  // namespace arreg::vision
