#include "vision/pixel_kernels.hpp"

#include <algorithm>

#include "pixel_kernels_impl.hpp"

namespace arreg::vision {
namespace detail {
namespace {

constexpr int kTile = 16;

inline uint8_t mean2(int a, int b) { return uint8_t((a + b + 1) >> 1); }

void tileStatsBandScalar(const uint8_t* top, std::ptrdiff_t strideBytes, int rows, int stepBytes, int width,
                         uint8_t* lo, uint8_t* hi) {
  for (int y = 0; y < rows; y += 2) {
    const uint8_t* a = top + std::ptrdiff_t(y) * strideBytes;
    const uint8_t* b = top + std::ptrdiff_t(std::min(y + 1, rows - 1)) * strideBytes;
    tileStatsPairScalar(a, b, stepBytes, 0, width, lo, hi);
  }
}

/// The definition, one mask and one row at a time.
void compareBandScalar(const CompareBand& band, uint8_t* /*scratch*/) {
  const int words = (band.width + 63) / 64;
  for (int m = 0; m < band.masks; ++m) {
    for (int y = 0; y < band.rows; ++y) {
      uint64_t* dst = band.dst[m] + std::ptrdiff_t(y) * band.dstStrideWords;
      for (int k = 0; k < words; ++k) dst[k] = 0;
      compareTailScalar(band.top + std::ptrdiff_t(y) * band.strideBytes, band.stepBytes, 0, band.width,
                        band.tileThreshold[m], dst);
    }
  }
}

}  // namespace

void tileStatsPairScalar(const uint8_t* a, const uint8_t* b, int stepBytes, int x0, int width, uint8_t* lo,
                         uint8_t* hi) {
  for (int x = x0; x < width; x += 2) {
    const int x1 = std::min(x + 1, width - 1);  // an odd last column pairs with itself
    const uint8_t m = mean2(mean2(a[std::ptrdiff_t(x) * stepBytes], b[std::ptrdiff_t(x) * stepBytes]),
                            mean2(a[std::ptrdiff_t(x1) * stepBytes], b[std::ptrdiff_t(x1) * stepBytes]));
    uint8_t& l = lo[x / kTile];
    uint8_t& h = hi[x / kTile];
    l = std::min(l, m);
    h = std::max(h, m);
  }
}

void compareTailScalar(const uint8_t* row, int stepBytes, int x0, int width, const uint8_t* tileThreshold,
                       uint64_t* dst) {
  for (int x = x0; x < width; ++x) {
    if (row[std::ptrdiff_t(x) * stepBytes] > tileThreshold[x / kTile]) dst[x >> 6] |= uint64_t(1) << (x & 63);
  }
}

const PixelKernels kScalarKernels{"scalar", tileStatsBandScalar, compareBandScalar};

}  // namespace detail

namespace {

struct KernelTable {
  PixelKernels all[5];
  int count = 0;
  KernelTable()
      : all{detail::kScalarKernels, detail::kScalarKernels, detail::kScalarKernels, detail::kScalarKernels,
            detail::kScalarKernels} {
    all[count++] = detail::kScalarKernels;
#if defined(__x86_64__)
    all[count++] = detail::kSse2Kernels;  // SSE2 is part of x86-64
    const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) all[count++] = detail::kAvx2Kernels;
    // libgcc's feature bits include the OS's support for the 512-bit register state (XGETBV)
    if (avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512vl")) {
      all[count++] = detail::kAvx512Kernels;
    }
#endif
#if defined(__aarch64__)
    all[count++] = detail::kNeonKernels;  // Advanced SIMD is mandatory on AArch64
#endif
  }
};

const KernelTable& table() {
  static const KernelTable t;  // built once, in static storage
  return t;
}

}  // namespace

const PixelKernels* availablePixelKernels(int& count) {
  count = table().count;
  return table().all;
}

const PixelKernels& pixelKernels() { return table().all[table().count - 1]; }

}  // namespace arreg::vision
