#pragma once
// The implementations behind refinement_kernels.hpp (refinement_kernels*.cpp), internal to arreg_vision.
#include "vision/refinement_kernels.hpp"

namespace arreg::vision::detail {

/// The weight of pixel k of a row (the definition of WeightSpanFn; unsigned products wrap as the signed ones of
/// the reference refinement would, without undefined behaviour).
inline int64_t weightAt(const WeightLine& l, int64_t k, int64_t grey) {
  const int64_t cAt = int64_t(uint64_t(l.cLo) + uint64_t(k) * uint64_t(l.cStep));
  const int64_t inv = l.invLo + (int64_t(uint64_t(k) * uint64_t(l.invStepQ16)) >> 16);
  const int64_t num = (cAt - (grey << 16)) >> 8;
  const int64_t p = int64_t(uint64_t(num) * uint64_t(inv)) >> 16;
  return p < 0 ? 0 : (p > 4096 ? 4096 : p);
}

/// Adds the weights of pixels a..b (none when a > b) to w and wk (the scalar loop; the vector kernels' tails).
void weightSpanScalar(const uint8_t* row, int stepBytes, int lo, int a, int b, const WeightLine& line, int64_t& w,
                      int64_t& wk);
/// Adds the weights of pixels from..to (none when from > to) to out: w and wk, and inW and inWK for those in
/// [ia, ib] (empty when ia > ib).
void weightRangeScalar(const uint8_t* row, int stepBytes, int lo, int from, int to, int ia, int ib,
                       const WeightLine& line, WeightTotals& out);
void weightRowScalar(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                     const WeightLine& line, WeightTotals& out);

extern const RefinementKernels kScalarRefinementKernels;
#if defined(__x86_64__)
extern const RefinementKernels kAvx2RefinementKernels;
#endif
#if defined(__aarch64__)
extern const RefinementKernels kNeonRefinementKernels;
#endif

}  // namespace arreg::vision::detail
