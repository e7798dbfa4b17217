// The NEON weight kernel of refinement_kernels.hpp (Advanced SIMD is mandatory on AArch64): eight pixels per step
// as two 4-lane halves in 32 bits, the 64-bit product of the reference by vmull_s32 and an arithmetic 64-bit shift.
// Rows whose values do not fit the lanes (fitsLanes) and the pixels past the last full vector go to the scalar
// reference. Tested against it under qemu-aarch64 (tests/property/refinement_sums_property_test.cpp).
#if defined(__aarch64__)
#include <arm_neon.h>

#include "refinement_kernels_impl.hpp"

namespace arreg::vision::detail {
namespace {

/// w for four pixels: clamp(((C >> 8) - (I << 8)) * inv >> 16, 0, 4096); |product| < 2^46, so >> 16 fits int32.
inline int32x4_t weights4(int32x4_t grey, int32x4_t cAt, int32x4_t inv) {
  const int32x4_t num = vsubq_s32(vshrq_n_s32(cAt, 8), vshlq_n_s32(grey, 8));
  const int64x2_t pl = vshrq_n_s64(vmull_s32(vget_low_s32(num), vget_low_s32(inv)), 16);
  const int64x2_t ph = vshrq_n_s64(vmull_high_s32(num, inv), 16);
  const int32x4_t p = vcombine_s32(vmovn_s64(pl), vmovn_s64(ph));
  return vminq_s32(vmaxq_s32(p, vdupq_n_s32(0)), vdupq_n_s32(4096));
}

/// Per-lane sums (a lane sees at most kMaxFrameWidth / 8 = 160 pixels: sum w k < 2^31).
struct Lanes {
  int32x4_t w = vdupq_n_s32(0), wk = vdupq_n_s32(0), inW = vdupq_n_s32(0), inWK = vdupq_n_s32(0);
};

/// The ranges of a row as lane bounds: valid k < kEnd, inner inLo < k < inHi.
struct Bounds {
  int32x4_t kEnd, inLo, inHi;
};

inline void accumulate(Lanes& s, int32x4_t w, int32x4_t k, const Bounds& b) {
  w = vandq_s32(w, vreinterpretq_s32_u32(vcgtq_s32(b.kEnd, k)));
  const int32x4_t wk = vmulq_s32(w, k);
  const int32x4_t inM = vreinterpretq_s32_u32(vandq_u32(vcgtq_s32(k, b.inLo), vcgtq_s32(b.inHi, k)));
  s.w = vaddq_s32(s.w, w);
  s.wk = vaddq_s32(s.wk, wk);
  s.inW = vaddq_s32(s.inW, vandq_s32(w, inM));
  s.inWK = vaddq_s32(s.inWK, vandq_s32(wk, inM));
}

/// Eight luma values as two 4-lane halves (grey: 8 bytes; YUYV: 16 bytes, the even ones).
inline void loadLuma8(const uint8_t* row, int stepBytes, int x, int32x4_t& g0, int32x4_t& g1) {
  const uint8x8_t v = stepBytes == 1 ? vld1_u8(row + x) : vld2_u8(row + 2 * x).val[0];
  const uint16x8_t w = vmovl_u8(v);
  g0 = vreinterpretq_s32_u32(vmovl_u16(vget_low_u16(w)));
  g1 = vreinterpretq_s32_u32(vmovl_high_u16(w));
}

/// The vector part of a row from x = a while eight pixels fit in the row; returns the first pixel not done.
int weightVectors(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                  const WeightLine& l, WeightTotals& out) {
  const int64_t ka = a - lo;
  const int32_t laneInit[4] = {0, 1, 2, 3};
  const int32x4_t lane = vld1q_s32(laneInit);
  const int32_t cStep = int32_t(uint32_t(uint64_t(l.cStep)));  // lanes wrap as the true values do mod 2^32
  int32x4_t k = vaddq_s32(vdupq_n_s32(int32_t(ka)), lane);
  int32x4_t cAt =
      vaddq_s32(vdupq_n_s32(int32_t(uint32_t(uint64_t(l.cLo + ka * l.cStep)))), vmulq_s32(lane, vdupq_n_s32(cStep)));
  const int32x4_t cStep4 = vdupq_n_s32(int32_t(uint32_t(cStep) * 4u));
  // (k invStep) >> 16 = k A + ((k B) >> 16) with invStep = 65536 A + B, 0 <= B < 65536 (k B < 2^27)
  const int32x4_t vA = vdupq_n_s32(int32_t(uint32_t(uint64_t(l.invStepQ16 >> 16))));
  const int32x4_t vB = vdupq_n_s32(int32_t(l.invStepQ16 & 0xFFFF));
  const int32x4_t invLo = vdupq_n_s32(int32_t(l.invLo));
  const Bounds bounds{vdupq_n_s32(b - lo + 1), vdupq_n_s32(ia <= ib ? ia - lo - 1 : 0x7FFFFFFF),
                      vdupq_n_s32(ib - lo + 1)};
  auto invAt = [&](int32x4_t kk) {
    return vaddq_s32(vaddq_s32(invLo, vmulq_s32(kk, vA)), vshrq_n_s32(vmulq_s32(kk, vB), 16));
  };
  Lanes s;
  int x = a;
  for (; x <= b && x + 8 <= width; x += 8) {
    int32x4_t g0, g1;
    loadLuma8(row, stepBytes, x, g0, g1);
    const int32x4_t k1 = vaddq_s32(k, vdupq_n_s32(4)), c1 = vaddq_s32(cAt, cStep4);
    accumulate(s, weights4(g0, cAt, invAt(k)), k, bounds);
    accumulate(s, weights4(g1, c1, invAt(k1)), k1, bounds);
    k = vaddq_s32(k, vdupq_n_s32(8));
    cAt = vaddq_s32(c1, cStep4);
  }
  out.w += vaddlvq_s32(s.w);
  out.wk += vaddlvq_s32(s.wk);
  out.inW += vaddlvq_s32(s.inW);
  out.inWK += vaddlvq_s32(s.inWK);
  return x;
}

void weightRowNeon(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                   const WeightLine& line, WeightTotals& out) {
  out = WeightTotals{};
  int x = a;
  if (b - a >= 7 && fitsLanes(line, a - lo, b - lo)) {
    x = weightVectors(row, stepBytes, width, lo, a, b, ia, ib, line, out);
  }
  if (x <= b) weightRangeScalar(row, stepBytes, lo, x, b, ia, ib, line, out);
}

}  // namespace

// no NEON rows by the form yet (rowsByForm false): on aarch64 the refinement finds the zones' interval ends
const RefinementKernels kNeonRefinementKernels{"neon",
                                               weightRowNeon,
                                               levelRowScalar,
                                               weightRowByFormScalar,
                                               false,
                                               levelRowsEach<levelRowScalar>,
                                               weightRowsEach<weightRowByFormScalar>};

}  // namespace arreg::vision::detail
#endif
