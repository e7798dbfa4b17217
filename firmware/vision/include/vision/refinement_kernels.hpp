#pragma once
/// @file refinement_kernels.hpp
/// The per-pixel kernels of the grey-level refinement's interval sums (refinement_sums.cpp), in implementations
/// that give identical bits: the scalar reference (the definition), AVX2 on x86-64 (chosen at run time), NEON on
/// aarch64. Luma is read as grey (stepBytes 1) or from packed YUYV (stepBytes 2). Integer only, no allocation,
/// allowed in the frame loop; tests/unit/refinement_kernels_test.cpp runs every implementation against the scalar.
#include <cstddef>
#include <cstdint>

namespace arreg::vision {

/// Sums over the n pixels p[k * stepBytes], k = 0..n-1: sum of grey and sum of k * grey.
struct GreySums {
  int64_t sum = 0, sumK = 0;
};
/// Sets `out` to the sums of p[0 .. n-1] (n >= 1, n <= kMaxFrameWidth).
using GreySpanFn = void (*)(const uint8_t* p, int stepBytes, int n, GreySums& out);

/// One row of the ring-ness weights, for the pixels x >= lo of the row (k = x - lo): C(k) = cLo + k cStep (grey
/// Q16), 1/(C - R)(k) = invLo + ((k invStepQ16) >> 16) (Q20), and w(k) = clamp(((C(k) - (I << 16)) >> 8) *
/// 1/(C - R)(k) >> 16, 0, 4096) (Q12), every product in (wrapping) 64-bit arithmetic.
struct WeightLine {
  int64_t cLo, cStep, invLo, invStepQ16;
};
struct WeightTotals {
  int64_t w = 0, wk = 0;  ///< sum w (Q12), sum w k
};
/// Adds the weights of the pixels a..b of the row (none when a > b; lo <= a, b - lo < kMaxFrameWidth) to `acc`.
using WeightSpanFn = void (*)(const uint8_t* row, int stepBytes, int lo, int a, int b, const WeightLine& line,
                              WeightTotals& acc);

struct RefinementKernels {
  const char* name;  ///< "scalar", "avx2", "neon"
  GreySpanFn greySpan;
  WeightSpanFn weightSpan;
};

/// The implementations this build has and this CPU can run, the scalar reference first; `count` gets how many.
/// Static storage, valid for the program's life.
const RefinementKernels* availableRefinementKernels(int& count);

/// The implementation the refinement uses: the last available one, chosen on the first call.
const RefinementKernels& refinementKernels();

}  // namespace arreg::vision
