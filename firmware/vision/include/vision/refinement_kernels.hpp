#pragma once
/// @file refinement_kernels.hpp
/// The per-pixel kernels of the grey-level refinement's sums (refinement_sums.cpp): the ring-ness weights of a row,
/// and the rows of both passes classified by the form, in implementations that give identical bits: the scalar
/// reference (the definition), AVX2 and AVX-512 on x86-64 (chosen at run time; the last the CPU can run), NEON on
/// aarch64 (the weights only: its rows by the form are the scalar ones, which the refinement does not use there).
/// Luma is read as grey (stepBytes 1) or from packed YUYV (stepBytes 2).
/// Integer only, no allocation, allowed in the frame loop; tests/property/refinement_sums_property_test.cpp runs
/// every implementation against the scalar one.
#include <cstddef>
#include <cstdint>

#include "vision/refinement_sums.hpp"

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
  int64_t inN = 0, inK = 0;   ///< over [ia, ib]: the count and sum k (weightRowByForm only; weightRow leaves 0)
};
/// Sets `out` to the weight sums of the pixels a..b of a row of `width` pixels (lo <= a <= b < width, b - lo <
/// kMaxFrameWidth), and of ia..ib (empty when ia > ib, else a <= ia <= ib <= b). Reads no pixel past the row.
using WeightRowFn = void (*)(const uint8_t* row, int stepBytes, int width, int lo, int a, int b, int ia, int ib,
                             const WeightLine& line, WeightTotals& out);

/// One row of the level pass: pixel lo + k has the quadratic form q(k) = q0 + k dq0 + k (k - 1) / 2 ddq (px^4 Q24,
/// wrapping 64-bit; the true values are within +-2^62: a refined window's are >= 0 and below 2^56) and joins the
/// centre sums when q <= tCore or tSurLo <= q <= tSurHi, else the ring sums when tRingLo <= q <= tRingHi (the
/// classification of refinement_sums_reference.cpp).
struct LevelLine {
  int64_t q0, dq0, ddq;
  int64_t tCore, tRingLo, tRingHi, tSurLo, tSurHi;
};
/// The sums over one row's pixels of a zone, u = x - x0: count, sum u, sum u^2, sum grey, sum u grey.
using LevelTotals = refine::RowSums;
/// Sets `centre` and `ring` to the sums of pixels lo..hi of a row of `width` pixels (0 <= lo <= hi < width), u0 =
/// lo - x0 (|u| < 2^31). Reads no pixel past the row.
using LevelRowFn = void (*)(const uint8_t* row, int stepBytes, int width, int lo, int hi, int64_t u0,
                            const LevelLine& line, LevelTotals& centre, LevelTotals& ring);

/// Rows a LevelRowsFn or WeightRowsFn call takes at most: refinement_sums.cpp hands over a window's rows in batches
/// of this many, and the AVX-512 kernels' lane sums are bounded for it.
inline constexpr int kRowBatch = 32;

/// One row of a window's level pass: its pixels [lo, hi] (0 <= lo <= hi < width), u0 = lo - x0, v = y - y0, and
/// the form at lo (LevelLine's q0 and dq0).
struct LevelRowSpan {
  const uint8_t* row;
  int64_t q0, dq0;
  int32_t lo, hi, u0, v;
};
/// Adds into `centre` and `ring` the plane sums (refine::PlaneSums, u = x - x0 and v = y - y0) of `count` rows (at
/// most kRowBatch), each classified as levelRow does with `zones` (its ddq and thresholds; q0, dq0 from the row).
/// |u0|, |v| < 2^31.
using LevelRowsFn = void (*)(int stepBytes, int width, const LevelLine& zones, const LevelRowSpan* rows, int count,
                             refine::PlaneSums& centre, refine::PlaneSums& ring);

/// The zones of a row of the weight pass by the form (as LevelLine's q): pixel lo + k is in the outer range when
/// q(k) <= tOut and in the inner one when also q(k) <= tIn.
struct WeightForm {
  int64_t q0, dq0, ddq, tIn, tOut;
};
/// Sets `out` to the weight sums (WeightRowFn's, with inN and inK) of the pixels of lo..hi of a row of `width`
/// pixels (0 <= lo <= hi < width, hi - lo < kMaxFrameWidth) in the outer and inner ranges of `form`. Reads no
/// pixel past the row.
using WeightRowByFormFn = void (*)(const uint8_t* row, int stepBytes, int width, int lo, int hi, const WeightLine& line,
                                   const WeightForm& form, WeightTotals& out);

/// One row of a window's weight pass: its pixels [lo, hi] (0 <= lo <= hi < width, hi - lo < kMaxFrameWidth), u0 =
/// lo - x0, v = y - y0, its WeightLine and the form at lo (WeightForm's q0 and dq0).
struct WeightRowSpan {
  const uint8_t* row;
  WeightLine line;
  int64_t q0, dq0;
  int32_t lo, hi, u0, v;
};
/// Adds into `s` the weight sums (refine::WeightSums' ring* and in*; u = x - x0, v = y - y0) of `count` rows (at
/// most kRowBatch), each as weightRowByForm with `zones` (its ddq, tIn, tOut; q0, dq0 from the row).
/// |u0|, |v| < 2^31.
using WeightRowsFn = void (*)(int stepBytes, int width, const WeightForm& zones, const WeightRowSpan* rows, int count,
                              refine::WeightSums& s);

struct RefinementKernels {
  const char* name;  ///< "scalar", "avx2", "avx512", "neon"
  WeightRowFn weightRow;
  LevelRowFn levelRow;
  WeightRowByFormFn weightRowByForm;
  /// True when levelRow and weightRowByForm classify several pixels at once, so that both passes pay by whole
  /// rows; else they find the zones' interval ends (refinement_sums.cpp), cheaper than a scalar test per pixel.
  bool rowsByForm;
  /// levelRow over several rows with their plane sums: a row at a time with levelRow, or (AVX-512) the rows' sums
  /// kept in vector lanes from row to row and reduced once.
  LevelRowsFn levelRows;
  /// weightRowByForm over several rows, in the same two ways.
  WeightRowsFn weightRows;
};

/// The implementations this build has and this CPU can run, the scalar reference first; `count` gets how many.
/// Static storage, valid for the program's life.
const RefinementKernels* availableRefinementKernels(int& count);

/// The implementation the refinement uses: the last available one, chosen on the first call.
const RefinementKernels& refinementKernels();

}  // namespace arreg::vision
