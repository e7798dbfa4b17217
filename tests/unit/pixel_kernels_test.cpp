// Every pixel-kernel implementation this CPU runs (SSE2/AVX2 on x86-64, NEON on aarch64, also under qemu-aarch64)
// against the scalar reference, bit for bit: random rows and the edge cases (odd widths, widths that are not a
// multiple of any vector size, stride > width, bands of 1..16 rows, 1..3 masks, all 0, all 255, full-range
// alternation, thresholds equal to a pixel, grey and YUYV).
#include "vision/pixel_kernels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace arreg {
namespace {

constexpr int kMaxWidth = 1280;
constexpr int kTiles = kMaxWidth / 16;
constexpr int kWords = kMaxWidth / 64;
constexpr uint64_t kCanary = 0xA5A5A5A5A5A5A5A5ULL;

/// The widths tried besides random ones: around every vector size (16, 32, 64 pixels) and the frame sizes.
const int kEdgeWidths[] = {1,  2,  3,  15,  16,  17,  31,  32,  33,  47,   63,
                           64, 65, 95, 127, 128, 129, 639, 640, 641, 1279, 1280};

enum class Fill { kRandom, kZero, kFull, kAlternate, kTwoLevels };

struct Band {
  std::vector<uint8_t> bytes;
  std::ptrdiff_t stride = 0;
  int rows = 0, width = 0, step = 1;
};

Band makeBand(std::mt19937& rng, int width, int rows, int step, Fill fill) {
  Band b;
  b.width = width;
  b.rows = rows;
  b.step = step;
  b.stride = std::ptrdiff_t(width) * step + std::ptrdiff_t(rng() % 40);  // stride > width most of the time
  b.bytes.resize(std::size_t(b.stride) * std::size_t(rows) + 64);
  for (std::size_t i = 0; i < b.bytes.size(); ++i) {
    switch (fill) {
      case Fill::kRandom: b.bytes[i] = uint8_t(rng()); break;
      case Fill::kZero: b.bytes[i] = 0; break;
      case Fill::kFull: b.bytes[i] = 255; break;
      case Fill::kAlternate: b.bytes[i] = (i / std::size_t(step)) % 2 ? 255 : 0; break;
      case Fill::kTwoLevels: b.bytes[i] = rng() % 2 ? 128 : 127; break;
    }
  }
  return b;
}

std::string where(const char* kernel, const Band& b, int fill) {
  return std::string(kernel) + " width " + std::to_string(b.width) + " rows " + std::to_string(b.rows) + " step " +
         std::to_string(b.step) + " stride " + std::to_string(b.stride) + " fill " + std::to_string(fill);
}

/// The scalar reference and kernel `k` on one band: the same tile minima and maxima (merged into the same seeds).
void checkTileStats(const vision::PixelKernels& ref, const vision::PixelKernels& k, const Band& b, std::mt19937& rng,
                    int fill) {
  uint8_t lo1[kTiles], hi1[kTiles], lo2[kTiles], hi2[kTiles];
  for (int t = 0; t < kTiles; ++t) {
    lo1[t] = lo2[t] = uint8_t(rng() % 3 == 0 ? 255 : rng());
    hi1[t] = hi2[t] = uint8_t(rng() % 3 == 0 ? 0 : rng());
  }
  ref.tileStatsBand(b.bytes.data(), b.stride, b.rows, b.step, b.width, lo1, hi1);
  k.tileStatsBand(b.bytes.data(), b.stride, b.rows, b.step, b.width, lo2, hi2);
  for (int t = 0; t < kTiles; ++t) {
    ASSERT_EQ(lo1[t], lo2[t]) << where(k.name, b, fill) << " tile " << t;
    ASSERT_EQ(hi1[t], hi2[t]) << where(k.name, b, fill) << " tile " << t;
  }
}

/// Tile thresholds for a band: random, all 0, all 255, or each equal to one of its tile's pixels (or one below),
/// the boundary of '>'.
std::vector<uint8_t> makeThresholds(std::mt19937& rng, const Band& b, int mode) {
  std::vector<uint8_t> thr(kTiles + 1);
  for (int t = 0; t < int(thr.size()); ++t) {
    const int x = std::min(16 * t + int(rng() % 16), b.width - 1), y = int(rng() % unsigned(b.rows));
    const uint8_t pixel = b.bytes[std::size_t(y * b.stride + x * b.step)];
    switch (mode) {
      case 0: thr[std::size_t(t)] = uint8_t(rng()); break;
      case 1: thr[std::size_t(t)] = 0; break;
      case 2: thr[std::size_t(t)] = 255; break;
      default: thr[std::size_t(t)] = uint8_t(pixel - (rng() % 2)); break;
    }
  }
  return thr;
}

/// Mask rows of one band, kWords + 3 words apart; the words between rows must stay kCanary.
struct MaskRows {
  static constexpr int kStride = kWords + 3;
  std::vector<uint64_t> words = std::vector<uint64_t>(std::size_t(kStride) * 16, kCanary);
  uint64_t* row(int y) { return words.data() + std::ptrdiff_t(y) * kStride; }
};

void checkCompare(const vision::PixelKernels& ref, const vision::PixelKernels& k, const Band& b, std::mt19937& rng,
                  int fill) {
  const int masks = 1 + int(rng() % 3);
  std::vector<uint8_t> thr[3];
  MaskRows want[3], got[3];
  vision::CompareBand band{b.bytes.data(), b.stride, b.rows, b.step, b.width, masks, {}, {}, MaskRows::kStride};
  for (int m = 0; m < 3; ++m) {
    thr[m] = makeThresholds(rng, b, int(rng() % 4));
    band.tileThreshold[m] = thr[m].data();
  }
  static std::vector<uint8_t> scratch(vision::kCompareScratchBytes);
  for (int m = 0; m < masks; ++m) band.dst[m] = want[m].row(0);
  ref.compareBand(band, scratch.data());
  std::fill(scratch.begin(), scratch.end(), uint8_t(rng()));  // the kernel must not depend on what is there
  for (int m = 0; m < masks; ++m) band.dst[m] = got[m].row(0);
  k.compareBand(band, scratch.data());
  const int words = (b.width + 63) / 64;
  const uint64_t lastMask = b.width % 64 == 0 ? ~uint64_t(0) : (uint64_t(1) << (b.width % 64)) - 1;
  for (int m = 0; m < 3; ++m) {
    for (int y = 0; y < 16; ++y) {
      for (int w = 0; w < MaskRows::kStride; ++w) {
        const bool written = m < masks && y < b.rows && w < words;
        ASSERT_EQ(want[m].row(y)[w], got[m].row(y)[w])
            << where(k.name, b, fill) << " masks " << masks << " mask " << m << " row " << y << " word " << w;
        if (!written) {
          ASSERT_EQ(got[m].row(y)[w], kCanary) << where(k.name, b, fill) << ": wrote past the row";
        }
      }
      if (m < masks && y < b.rows) {
        ASSERT_EQ(want[m].row(y)[words - 1] & ~lastMask, 0u) << "bits past the width";
      }
    }
  }
}

/// The implementations a build must have: SSE2 on x86-64, NEON on aarch64 (so this test cannot pass by having
/// nothing to compare).
TEST(PixelKernels, VectorImplementationsArePresent) {
  int n = 0;
  const vision::PixelKernels* all = vision::availablePixelKernels(n);
  ASSERT_GE(n, 1);
  EXPECT_STREQ(all[0].name, "scalar");
  for (int i = 0; i < n; ++i) std::printf("kernel %d: %s\n", i, all[i].name);
#if defined(__x86_64__)
  ASSERT_GE(n, 2);
  EXPECT_STREQ(all[1].name, "sse2");
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    EXPECT_STREQ(all[n - 1].name, "avx512");
    EXPECT_STREQ(all[n - 2].name, "avx2");
  } else if (__builtin_cpu_supports("avx2")) {
    EXPECT_STREQ(all[n - 1].name, "avx2");
  }
#elif defined(__aarch64__)
  ASSERT_GE(n, 2);
  EXPECT_STREQ(all[1].name, "neon");
#endif
  EXPECT_STREQ(vision::pixelKernels().name, all[n - 1].name);
}

TEST(PixelKernels, EveryImplementationMatchesTheScalarReferenceBitForBit) {
  constexpr uint32_t kSeed = 20261214;
  std::printf("seed %u\n", kSeed);
  std::mt19937 rng(kSeed);
  int n = 0;
  const vision::PixelKernels* all = vision::availablePixelKernels(n);
  std::vector<int> widths(std::begin(kEdgeWidths), std::end(kEdgeWidths));
  for (int i = 0; i < 60; ++i) widths.push_back(1 + int(rng() % kMaxWidth));
  for (int i = 1; i < n; ++i) {
    for (int width : widths) {
      for (int step : {1, 2}) {
        for (int fill = 0; fill < 5; ++fill) {
          const int rows = fill == 0 ? 1 + int(rng() % 16) : (width % 2 ? 15 : 16);
          const Band b = makeBand(rng, width, rows, step, Fill(fill));
          checkTileStats(all[0], all[i], b, rng, fill);
          checkCompare(all[0], all[i], b, rng, fill);
          if (testing::Test::HasFatalFailure()) return;
        }
      }
    }
  }
}

/// The scalar reference itself against the definitions written out per pixel (so a wrong reference cannot make
/// every implementation agree on a wrong answer).
TEST(PixelKernels, ScalarReferenceFollowsItsDefinition) {
  std::mt19937 rng(7);
  int n = 0;
  const vision::PixelKernels& ref = vision::availablePixelKernels(n)[0];
  for (int width : {1, 17, 33, 640}) {
    for (int step : {1, 2}) {
      const Band b = makeBand(rng, width, 5, step, Fill::kRandom);
      auto at = [&](int x, int y) { return int(b.bytes[std::size_t(y * b.stride + x * step)]); };
      uint8_t lo[kTiles], hi[kTiles];
      std::memset(lo, 255, sizeof lo);
      std::memset(hi, 0, sizeof hi);
      ref.tileStatsBand(b.bytes.data(), b.stride, b.rows, step, width, lo, hi);
      for (int t = 0; t * 16 < width; ++t) {
        int mn = 255, mx = 0;
        for (int y = 0; y < 5; y += 2) {
          const int y1 = std::min(y + 1, 4);
          for (int x = 16 * t; x < std::min(16 * t + 16, width); x += 2) {
            const int x1 = std::min(x + 1, width - 1);
            const int m = (((at(x, y) + at(x, y1) + 1) >> 1) + ((at(x1, y) + at(x1, y1) + 1) >> 1) + 1) >> 1;
            mn = std::min(mn, m);
            mx = std::max(mx, m);
          }
        }
        ASSERT_EQ(lo[t], mn) << "width " << width << " tile " << t;
        ASSERT_EQ(hi[t], mx) << "width " << width << " tile " << t;
      }
      const std::vector<uint8_t> thr = makeThresholds(rng, b, 0);
      MaskRows dst;
      uint8_t scratch[vision::kCompareScratchBytes];
      ref.compareBand(vision::CompareBand{b.bytes.data(),
                                          b.stride,
                                          b.rows,
                                          step,
                                          width,
                                          1,
                                          {thr.data()},
                                          {dst.row(0)},
                                          MaskRows::kStride},
                      scratch);
      for (int y = 0; y < 5; ++y) {
        for (int x = 0; x < width; ++x) {
          ASSERT_EQ((dst.row(y)[x / 64] >> (x % 64)) & 1u, at(x, y) > thr[std::size_t(x / 16)] ? 1u : 0u)
              << "x " << x << " y " << y;
        }
      }
    }
  }
}

}  // namespace
}  // namespace arreg
