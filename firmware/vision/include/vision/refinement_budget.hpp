#pragma once
/// @file refinement_budget.hpp
/// The work bound of the refinement stage. Its cost (refinement.cpp: two passes, each a level walk and a weight
/// walk over the rows of the candidate's window) is a fixed part, a part per row walked (the interval ends of
/// the zones, ~600 x86 instructions) and a part per pixel of those rows (~5): callgrind on single CCCs of outer
/// radius 6..60 px fits 6.9 k + 600 rows + 5.1 pixels within 4 % (by intervals; the AVX2 rows spend more a pixel
/// and less a row, about the same a CCC). So a
/// candidate's work is counted in pixel equivalents: kCandidateWorkPx + the sum over its row walks of rows x
/// (box width + kRowWorkPx). The rows are those the strides below leave (a bounded number in the first pass; the second pass's level walk every row up
/// to r2 ~ 47 px and its weight walk every row up to r2 ~ 51 px), so a candidate's work is bounded (r2 <= 128 px,
/// kMaxRefinedRadiusPx: <= 149 k pixel equivalents). The second pass's window is rescaled to the grey area, by at
/// most 2x, so its rows and widths are counted at 17/12 (above sqrt 2). The candidates of a frame are refined only
/// while the sum of their work fits the frame's RefinementBudget (limits::refinementPixelBudget, and the
/// instructions the frame budget leaves after the labelling): in full when all fit, else the later ones by the
/// placing pass only (the coarse tier), and those beyond that are dropped in order (the mid-level mask's, in raster
/// order, come first) and counted. No allocation; allowed in the frame loop.
#include <cstdint>

#include "core/static_vector.hpp"
#include "core/work_model.hpp"
#include "vision/pairing.hpp"
#include "vision/params.hpp"

namespace arreg::vision {

/// Rows each row walk keeps across its zone at least (every row of a smaller CCC): the first pass only places
/// and scales the second pass's window (its level planes: 12 rows across the surround's outer edge; its weights: 12
/// across the outer zone; ccc_miss_report: centre RMS 0.0490 -> 0.0493 px on the golden frames, 0.0297 -> 0.0302
/// px at FOCAL=550, where 20 and 16 rows give 0.0492 and 0.0299 at ~10 % more instructions); the second pass sets
/// the precision (refinement.cpp says what each costs in centre error).
inline constexpr int64_t kLevelRowsFirst = 12;
inline constexpr int64_t kWeightRowsFirst = 12;
inline constexpr int64_t kLevelRowsSecond = 64;
inline constexpr int64_t kWeightRowsSecond = 128;
/// Largest outer radius refined, px (a larger filled region is rejected): 2.5x the largest CCC the board sees
/// (r2 ~ 50 px at 300 mm from a 1280x1024 camera), and it keeps every product of the sums within int64.
inline constexpr int64_t kMaxRefinedRadiusPx = 128;
/// The cost model's fixed and per-row parts, in pixels of work (6.9 k and 600 instructions at 5.1 a pixel).
inline constexpr int64_t kCandidateWorkPx = 1400;
/// The placing pass alone costs more a pixel equivalent than both passes (its fixed part is spread over fewer rows):
/// a coarse candidate is charged this much more (fitted as an upper bound by callgrind over 156 golden frames
/// refined coarse only: up to 2.46 k more a candidate; ~29 k instructions for a ring of r2 = 9 px).
inline constexpr int64_t kCoarseCandidateWorkPx = 2800;
inline constexpr int64_t kRowWorkPx = 120;

/// The stride that leaves at least `rows` rows across a zone `heightPx` rows high: max(1, heightPx / rows).
inline int rowStride(int64_t heightPx, int64_t rows) { return int(heightPx / rows > 1 ? heightPx / rows : 1); }

/// Work (pixel equivalents, see the file comment) of refining candidate `c`; 0 for a degenerate covariance. A
/// `seed` (RefinementInput::seeds) takes at most two precise passes (the second in a window rescaled to the first's
/// grey area) instead of the placing pass and one precise pass.
uint32_t refinementPixels(const CccCandidate& c, const Params& params, bool seed = false);

/// What one frame's refinement may do: `pixels` pixel equivalents (limits::refinementPixelBudget, the memory and
/// work capacity) and `work` instructions by work::refinementWorkBound (what the frame budget leaves it).
struct RefinementBudget {
  uint32_t pixels = 0;
  uint32_t work = 0;
};
/// The refinement's share of a `width` x `height` frame whose labelling's bound (work::labellingWorkBound) is
/// `labellingWork`: what that leaves of work::kLabellingRefinementPool.
RefinementBudget frameRefinementBudget(int width, int height, uint32_t labellingWork);

/// What keepWithinRefinementBudget kept: the candidates dropped, how many of those kept take the precise pass (the
/// leading ones; RefinementInput::precise), their work in pixel equivalents and its instruction bound
/// (work::refinementWorkBound).
struct RefinementKept {
  uint32_t dropped = 0;
  uint32_t precise = 0;
  uint32_t pixels = 0;
  uint32_t work = 0;
};
/// Work of a candidate's placing pass alone (the coarse tier), pixel equivalents as refinementPixels.
uint32_t placingPassPixels(const CccCandidate& c, const Params& params);
/// Keeps the candidates' refinement within `budget` (pixels at most limits::kMaxRefinementPixels): every one in
/// full when they fit; else the coarse tier, the leading candidates that fit with the placing pass only, the first
/// of them with the precise pass too while that fits (kept.precise), and the rest dropped. `seeds`: they are seeds
/// (refinementPixels), kept in full or dropped.
RefinementKept keepWithinRefinementBudget(IVector<CccCandidate>& candidates, const Params& params,
                                          const RefinementBudget& budget, bool seeds = false);

}  // namespace arreg::vision
