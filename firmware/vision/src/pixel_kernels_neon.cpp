// NEON pixel kernels (pixel_kernels.hpp) for aarch64, where Advanced SIMD is always present. vrhaddq_u8 is the
// same rounding-up average as SSE2's pavgb and the reference's mean2; vld2q_u8 splits YUYV into luma and chroma.
// Partial tiles and words at the row end go to the scalar reference.
#if defined(__aarch64__)
#include <arm_neon.h>

#include <algorithm>

#include "pixel_kernels_impl.hpp"

namespace arreg::vision::detail {
namespace {

constexpr int kTile = 16;

inline const uint8_t* pairRow(const uint8_t* top, std::ptrdiff_t stride, int rows, int y) {
  return top + std::ptrdiff_t(std::min(y, rows - 1)) * stride;
}

inline void clearWords(uint64_t* dst, int width) {
  for (int k = 0; k < (width + 63) / 64; ++k) dst[k] = 0;
}

/// 16 luma bytes from pixel x: grey as is, YUYV de-interleaved (the even bytes).
inline uint8x16_t loadLuma16(const uint8_t* row, int stepBytes, int x) {
  if (stepBytes == 1) return vld1q_u8(row + x);
  return vld2q_u8(row + 2 * x).val[0];
}

void tileStatsBandNeon(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int width, uint8_t* lo,
                       uint8_t* hi) {
  const int full = width / kTile;
  const uint8x16_t oddBytes = vreinterpretq_u8_u16(vdupq_n_u16(0xFF00));  // odd lanes: neutral for min and max
  for (int t = 0; t < full; ++t) {
    uint8x16_t mn = vdupq_n_u8(0xFF), mx = vdupq_n_u8(0);
    for (int y = 0; y < rows; y += 2) {
      const uint8x16_t vert = vrhaddq_u8(loadLuma16(pairRow(top, stride, rows, y), stepBytes, t * kTile),
                                         loadLuma16(pairRow(top, stride, rows, y + 1), stepBytes, t * kTile));
      // even lanes: the 2x2 mean of columns 2i, 2i + 1
      const uint8x16_t q = vrhaddq_u8(vert, vextq_u8(vert, vdupq_n_u8(0), 1));
      mn = vminq_u8(mn, vorrq_u8(q, oddBytes));
      mx = vmaxq_u8(mx, vbicq_u8(q, oddBytes));
    }
    lo[t] = std::min(lo[t], vminvq_u8(mn));
    hi[t] = std::max(hi[t], vmaxvq_u8(mx));
  }
  if (full * kTile >= width) return;
  for (int y = 0; y < rows; y += 2) {
    tileStatsPairScalar(pairRow(top, stride, rows, y), pairRow(top, stride, rows, y + 1), stepBytes, full * kTile,
                        width, lo, hi);
  }
}

/// 64 bits from four compare results (bit i = lane i of c[i / 16]): each lane keeps its bit weight (1, 2, .. 128
/// within each 8 lanes) and three pairwise adds fold the 64 lanes into 8 bytes.
inline uint64_t foldBits(const uint8x16_t c[4]) {
  static const uint8_t kWeights[16] = {1, 2, 4, 8, 16, 32, 64, 128, 1, 2, 4, 8, 16, 32, 64, 128};
  const uint8x16_t w = vld1q_u8(kWeights);
  const uint8x16_t p = vpaddq_u8(vpaddq_u8(vandq_u8(c[0], w), vandq_u8(c[1], w)),
                                 vpaddq_u8(vandq_u8(c[2], w), vandq_u8(c[3], w)));
  return vgetq_lane_u64(vreinterpretq_u64_u8(vpaddq_u8(p, p)), 0);
}

/// The mask word of pixels x .. x + 63 from their luma l[4] against thr.
inline uint64_t greater64(const uint8x16_t l[4], const uint8_t* thr) {
  uint8x16_t c[4];
  for (int i = 0; i < 4; ++i) c[i] = vcgtq_u8(l[i], vld1q_u8(thr + 16 * i));
  return foldBits(c);
}

inline void loadLuma64(const uint8_t* row, int stepBytes, int x, uint8x16_t l[4]) {
  for (int i = 0; i < 4; ++i) l[i] = loadLuma16(row, stepBytes, x + 16 * i);
}

void compareRowNeon(const uint8_t* row, int stepBytes, int width, const uint8_t* thr, uint64_t* dst) {
  clearWords(dst, width);
  const int full = width / 64;
  for (int k = 0; k < full; ++k) {
    uint8x16_t l[4];
    loadLuma64(row, stepBytes, 64 * k, l);
    dst[k] = greater64(l, thr + 64 * k);
  }
  compareTailScalar(row, stepBytes, full * 64, width, thr, dst);
}

void compareRow3Neon(const uint8_t* row, int stepBytes, int width, const uint8_t* const thr[3],
                     uint64_t* const dst[3]) {
  for (int m = 0; m < 3; ++m) clearWords(dst[m], width);
  const int full = width / 64;
  for (int k = 0; k < full; ++k) {
    uint8x16_t l[4];
    loadLuma64(row, stepBytes, 64 * k, l);  // one read of the pixels for the three masks
    for (int m = 0; m < 3; ++m) dst[m][k] = greater64(l, thr[m] + 64 * k);
  }
  for (int m = 0; m < 3; ++m) compareTailScalar(row, stepBytes, full * 64, width, thr[m], dst[m]);
}

}  // namespace

const PixelKernels kNeonKernels{"neon", tileStatsBandNeon, compareRowNeon, compareRow3Neon};

}  // namespace arreg::vision::detail
#endif
