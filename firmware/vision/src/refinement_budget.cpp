#include "vision/refinement_budget.hpp"

#include <algorithm>

#include "core/limits.hpp"

namespace arreg::vision {
namespace {

/// Box of the ellipse x^T Cov^-1 x = 4 s^2 (s in Q16) along one axis of variance varQ8 (px^2 Q8): 2 s sqrt(var)
/// each side, rounded up, plus a pixel of the span's slack each side.
int64_t boxPx(int64_t varQ8, int64_t sQ16) {
  const int64_t sdQ4 = int64_t(detail::isqrtRound<uint64_t>(uint64_t(varQ8)));  // px Q4
  return 2 * ((2 * sQ16 * sdQ4 >> 20) + 1) + 3;
}

/// Rows x (width + per-row work) of one row walk over a zone `h` rows high and `w` wide, at a stride leaving at
/// least `rows` rows.
int64_t walkPx(int64_t h, int64_t w, int64_t rows) { return (h / rowStride(h, rows) + 1) * (w + kRowWorkPx); }

}  // namespace

uint32_t refinementPixels(const CccCandidate& c, const Params& params, bool seed) {
  if (c.covXXQ8 <= 0 || c.covYYQ8 <= 0) return 0;
  const int64_t ring = 65536 - int64_t(params.radiusRatio.raw());
  const int64_t sLevel = 65536 + 3 * ring / 4, sWeight = 65536 + ring / 2;  // the walks' outermost zones
  const int64_t hl = boxPx(c.covYYQ8, sLevel), wl = boxPx(c.covXXQ8, sLevel);
  const int64_t hw = boxPx(c.covYYQ8, sWeight), ww = boxPx(c.covXXQ8, sWeight);
  auto up = [](int64_t v) { return (17 * v + 11) / 12; };  // a rescaled window: up to 2x the area
  const int64_t precise = walkPx(up(hl), up(wl), kLevelRowsSecond) + walkPx(up(hw), up(ww), kWeightRowsSecond);
  const int64_t placing = seed ? precise : walkPx(hl, wl, kLevelRowsFirst) + walkPx(hw, ww, kWeightRowsFirst);
  const int64_t work = kCandidateWorkPx + placing + precise;
  return uint32_t(std::min<int64_t>(work, int64_t(limits::kMaxRefinementPixels) + 1));
}

uint32_t keepWithinRefinementBudget(IVector<CccCandidate>& candidates, const Params& params,
                                    uint32_t budgetPixels, bool seeds) {
  const uint32_t budget = std::min(budgetPixels, limits::kMaxRefinementPixels);
  uint32_t used = 0;
  std::size_t kept = 0;
  for (; kept < candidates.size(); ++kept) {
    const uint32_t px = refinementPixels(candidates[kept], params, seeds);
    if (px > budget - used) break;
    used += px;
  }
  const uint32_t dropped = uint32_t(candidates.size() - kept);
  candidates.truncate(kept);
  return dropped;
}

}  // namespace arreg::vision
