#pragma once
/// @file roi_seeds.hpp
/// ROI tracking by seeds: refinement candidates ("seeds") for each tracked pattern's five CCCs straight from
/// the prediction, so a tracked frame can skip the masks, labelling and pairing (roi_front_end.hpp) and go to the
/// grey refinement (vision/refinement.hpp) at once.
///
/// A seed is what pairing would give the refinement: the centre (the predicted one, roi_predictor.hpp) and the
/// covariance of the filled region. The covariance is the CCC's predicted area (pi r^2, r the predicted ring radius,
/// from the last frame's grey areas) in the shape of the pattern's image: the affine map A from the model plane
/// to the image that takes the mean sides of the model's rectangle P0..P3 to the mean sides of the predicted one,
/// so Cov = r^2 / 4 A A^T / |det A| (a disc of radius r has Cov = r^2 / 4 I). The refinement of seeds
/// (RefinementInput::seeds) runs its precise pass in that window at once, and once more around its result when
/// the centre moved further than the prediction may be off; what the seed does not carry is a CCC's own perspective
/// (the shape is the quadrilateral's mean), and a centre predicted more than maxRefineShiftRel r2 off is rejected.
/// So the seeded CCCs are as close to the truth as the full frame's, not bit-identical with them (measured in
/// roi_tracking_test); the frame loop searches the full frame when they do not give every tracked pattern a pose.
///
/// Integer arithmetic only; no allocation. Frame-loop call.
#include "core/geometry.hpp"
#include "core/static_vector.hpp"
#include "core/work_model.hpp"
#include "frontend/roi_windows.hpp"
#include "vision/ccc.hpp"
#include "vision/luma.hpp"
#include "vision/pairing.hpp"
#include "vision/params.hpp"

namespace arreg::frontend {

/// Appends five seeds (P0..P4, white CCCs) per predicted pattern of `prediction` to `out` (cleared first). False
/// when a pattern's predicted rectangle is degenerate or `out` is full (then `out` holds no seeds).
bool seedCandidates(const RoiPredictOutput& prediction, const TargetModel& target, IVector<vision::CccCandidate>& out);

/// The seeded tier's check of the refinement's output: every seed refined (`cccs` in seed order, as
/// vision::run(RefinementInput) gives them when none is rejected) and each ring radius within a quarter of its
/// predicted one (the prediction comes from the last frame's grey areas, so a CCC of another size is something
/// else). The refinement has checked the rest: contrast, the calibrated area ratio, concentricity, and a centre
/// within maxRefineShiftRel r2 of the seed.
bool seedsConfirmed(const RoiPredictOutput& prediction, const IVector<vision::Ccc>& cccs);

/// Asks the memory system for every cache line of the seeds' refinement windows (the filled region's box grown by
/// its surround, 1.5 x r2 each side) before the refinement reads them. A frame fresh from the camera is in no
/// cache, and without the masks' pass over the windows the refinement's rows would wait for one line at a time.
/// A hint only (no effect on any result).
void prefetchSeedWindows(const vision::LumaView& frame, const IVector<vision::CccCandidate>& seeds);

/// The seeded tier's front end, as the frame loop runs it: `seeds` from the prediction, kept within the frame's
/// refinement budget, their windows prefetched, refined (RefinementInput::seeds) into `cccs` (cleared first) and
/// confirmed (seedsConfirmed). True when confirmed; `recentred` adds the seeds whose precise pass ran twice;
/// `refinementWork` (optional) gets the refinement's bound (work::refinementWorkBound, for the frame budget).
bool refineSeeds(const vision::LumaView& frame, const RoiPredictOutput& prediction, const TargetModel& target,
                 const vision::Params& params, IVector<vision::CccCandidate>& seeds, IVector<vision::Ccc>& cccs,
                 uint32_t& recentred, uint32_t* refinementWork = nullptr);

}  // namespace arreg::frontend
