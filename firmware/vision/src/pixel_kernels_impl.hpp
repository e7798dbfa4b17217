#pragma once
/// @file pixel_kernels_impl.hpp
/// Internal to arreg_vision: the per-architecture kernel tables behind pixel_kernels.hpp, and the scalar pieces
/// the vector kernels finish their partial tails with.
#include "vision/pixel_kernels.hpp"

namespace arreg::vision::detail {

extern const PixelKernels kScalarKernels;
#if defined(__x86_64__)
extern const PixelKernels kSse2Kernels;
extern const PixelKernels kAvx2Kernels;  ///< only to be called when the CPU has AVX2
/// Only to be called when the CPU has AVX-512 F, BW and VL (and so AVX2, whose tile statistics it takes).
extern const PixelKernels kAvx512Kernels;
/// The AVX2 tile statistics (pixel_kernels_avx2.cpp), for the AVX-512 table too.
void tileStatsBandAvx2(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int width, uint8_t* lo,
                       uint8_t* hi);
#endif
#if defined(__aarch64__)
extern const PixelKernels kNeonKernels;
#endif

/// Bytes of CompareBandFn scratch per mask (one per pixel of the widest row).
inline constexpr std::size_t kScratchRowBytes = kCompareScratchBytes / 3;

/// Tile statistics of one row pair (a, b) of pixels [x0, width), scalar; x0 even.
void tileStatsPairScalar(const uint8_t* a, const uint8_t* b, int stepBytes, int x0, int width, uint8_t* lo,
                         uint8_t* hi);
/// Bits [x0, width) of a compared row (pixel x against tileThreshold[x / 16]) ORed into the row's words dst (they
/// must hold zero there), scalar.
void compareTailScalar(const uint8_t* row, int stepBytes, int x0, int width, const uint8_t* tileThreshold,
                       uint64_t* dst);

}  // namespace arreg::vision::detail
