#pragma once
/// @file refinement_budget.hpp
/// The work bound of the refinement stage: its cost is proportional to the pixels its windows read, so the
/// candidates of a frame are refined only while the sum of their window sizes fits limits::refinementPixelBudget.
/// A candidate's size is the bounding box of its widest zone (the surround band's outer edge, normalised radius
/// s = 1 + 3 (1 - rho) / 4, refinement.hpp) counted three times: the first pass reads it once, the second up to
/// twice (its window is rescaled to the grey area, by at most 2x). Candidates beyond the budget are dropped in
/// order (the mid-level mask's, in raster order, come first) and counted. No allocation; allowed in the frame loop.
#include <cstdint>

#include "core/static_vector.hpp"
#include "vision/pairing.hpp"
#include "vision/params.hpp"

namespace arreg::vision {

/// Pixels candidate `c`'s refinement may read (see the file comment); 0 for a degenerate covariance.
uint32_t refinementPixels(const CccCandidate& c, const Params& params);

/// Keeps the leading candidates whose refinement pixels fit `budgetPixels` (at most limits::kMaxRefinementPixels)
/// and drops the rest; returns how many were dropped.
uint32_t keepWithinRefinementBudget(IVector<CccCandidate>& candidates, const Params& params,
                                    uint32_t budgetPixels);

}  // namespace arreg::vision
