#include "vision/refinement_budget.hpp"

#include <algorithm>

#include "core/limits.hpp"

namespace arreg::vision {

uint32_t refinementPixels(const CccCandidate& c, const Params& params) {
  if (c.covXXQ8 <= 0 || c.covYYQ8 <= 0) return 0;
  // half extent of the ellipse x^T Cov^-1 x = 4 s^2 along x: 2 s sqrt(cxx); s in Q16, cxx in px^2 Q8
  const int64_t s = 65536 + 3 * (65536 - int64_t(params.radiusRatio.raw())) / 4;
  auto halfExtent = [s](int64_t varQ8) {
    const int64_t sdQ4 = int64_t(detail::isqrtRound<uint64_t>(uint64_t(varQ8)));  // px Q4
    return (2 * s * sdQ4 >> 20) + 1;                                                // px, rounded up
  };
  const int64_t w = 2 * halfExtent(c.covXXQ8) + 3, h = 2 * halfExtent(c.covYYQ8) + 3;
  return uint32_t(std::min<int64_t>(3 * w * h, int64_t(limits::kMaxRefinementPixels) + 1));
}

uint32_t keepWithinRefinementBudget(IVector<CccCandidate>& candidates, const Params& params,
                                    uint32_t budgetPixels) {
  const uint32_t budget = std::min(budgetPixels, limits::kMaxRefinementPixels);
  uint32_t used = 0;
  std::size_t kept = 0;
  for (; kept < candidates.size(); ++kept) {
    const uint32_t px = refinementPixels(candidates[kept], params);
    if (px > budget - used) break;
    used += px;
  }
  const uint32_t dropped = uint32_t(candidates.size() - kept);
  candidates.truncate(kept);
  return dropped;
}

}  // namespace arreg::vision
