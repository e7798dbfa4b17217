#pragma once
/// @file refinement_kernels.hpp
/// The per-pixel kernel of the grey-level refinement's interval sums (refinement_sums.cpp), the ring-ness weights
/// of a row, in implementations that give identical bits: the scalar reference (the definition), AVX2 on x86-64
/// (chosen at run time), NEON on aarch64. Luma is read as grey (stepBytes 1) or from packed YUYV (stepBytes 2).
/// Integer only, no allocation, allowed in the frame loop; tests/property/refinement_sums_property_test.cpp runs
/// every implementation against the scalar one.
#include <cstddef>
#include <cstdint>

namespace arreg::vision {

/// One row of the ring-ness weights, for the pixels x >= lo of the row (k = x - lo): C(k) = cLo + k cStep (grey
/// Q16), 1/(C - R)(k) = invLo + ((k invStepQ16) >> 16) (Q20), and w(k) = clamp(((C(k) - (I << 16)) >> 8) *
/// 1/(C - R)(k) >> 16, 0, 4096) (Q12), every product in (wrapping) 64-bit arithmetic.
struct WeightLine {
  int64_t cLo, cStep, invLo, invStepQ16;
};
/// Sums of w over the outer range [a, b] of a row and over its inner range [ia, ib].
struct WeightTotals {
  int64_t w = 0, wk = 0;      ///< over [a, b]: sum w (Q12), sum w k
  int64_t inW = 0, inWK = 0;  ///< over [ia, ib]: the same
};
/// Sets `out` to the weight sums of the pixels a..b of a row of `width` pixels (lo <= a <= b < width, b - lo <
/// kMaxFrameWidth), and of ia..ib (empty when ia > ib, else a <= ia <= ib <= b). Reads no pixel past the row.
using WeightRowFn = void (*)(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                             const WeightLine& line, WeightTotals& out);

struct RefinementKernels {
  const char* name;  ///< "scalar", "avx2", "neon"
  WeightRowFn weightRow;
};

/// The implementations this build has and this CPU can run, the scalar reference first; `count` gets how many.
/// Static storage, valid for the program's life.
const RefinementKernels* availableRefinementKernels(int& count);

/// The implementation the refinement uses: the last available one, chosen on the first call.
const RefinementKernels& refinementKernels();

}  // namespace arreg::vision
