#include "vision/refinement_budget.hpp"

#include <algorithm>

#include "core/limits.hpp"
#include "core/work_model.hpp"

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

/// Pixel equivalents of the placing pass alone (with its fixed part) and of the whole refinement.
struct CandidateWork {
  int64_t placing = 0, whole = 0;
};

CandidateWork candidateWork(const CccCandidate& c, const Params& params, bool seed) {
  if (c.covXXQ8 <= 0 || c.covYYQ8 <= 0) return {};
  const int64_t ring = 65536 - int64_t(params.radiusRatio.raw());
  const int64_t sLevel = 65536 + 3 * ring / 4, sWeight = 65536 + ring / 2;  // the walks' outermost zones
  const int64_t hl = boxPx(c.covYYQ8, sLevel), wl = boxPx(c.covXXQ8, sLevel);
  const int64_t hw = boxPx(c.covYYQ8, sWeight), ww = boxPx(c.covXXQ8, sWeight);
  auto up = [](int64_t v) { return (17 * v + 11) / 12; };  // a rescaled window: up to 2x the area
  const int64_t precise = walkPx(up(hl), up(wl), kLevelRowsSecond) + walkPx(up(hw), up(ww), kWeightRowsSecond);
  const int64_t placing = seed ? precise : walkPx(hl, wl, kLevelRowsFirst) + walkPx(hw, ww, kWeightRowsFirst);
  return CandidateWork{kCandidateWorkPx + kCoarseCandidateWorkPx + placing, kCandidateWorkPx + placing + precise};
}

uint32_t capped(int64_t work) { return uint32_t(std::min<int64_t>(work, int64_t(limits::kMaxRefinementPixels) + 1)); }

/// Whether `n` candidates of `pixels` pixel equivalents in all fit `budget` (pixels and the instruction bound).
bool fits(uint64_t pixels, std::size_t n, const RefinementBudget& budget) {
  if (pixels > std::min(budget.pixels, limits::kMaxRefinementPixels)) return false;
  return work::refinementWorkBound(uint32_t(pixels), uint32_t(n)) <= budget.work;
}

}  // namespace

uint32_t refinementPixels(const CccCandidate& c, const Params& params, bool seed) {
  return capped(candidateWork(c, params, seed).whole);
}

uint32_t placingPassPixels(const CccCandidate& c, const Params& params) {
  return capped(candidateWork(c, params, false).placing);
}

RefinementBudget frameRefinementBudget(int width, int height, uint32_t labellingWork) {
  const uint32_t pool = work::kLabellingRefinementPool;
  return RefinementBudget{limits::refinementPixelBudget(width, height),
                          labellingWork < pool ? pool - labellingWork : 0};
}

namespace {

/// How many leading candidates fit `budget`, each charged `px(candidate)`; `sum` gets their pixel equivalents.
template <class Px>
std::size_t leadingThatFit(const IVector<CccCandidate>& candidates, const RefinementBudget& budget, Px px,
                           uint64_t& sum) {
  sum = 0;
  std::size_t n = 0;
  for (; n < candidates.size(); ++n) {
    const uint32_t p = px(candidates[n]);
    if (!fits(sum + p, n + 1, budget)) break;
    sum += p;
  }
  return n;
}

/// How many of the first `n` candidates, all charged their placing pass in `sum`, can take the precise pass too,
/// in order, within `budget`; `sum` is updated.
std::size_t preciseThatFit(const IVector<CccCandidate>& candidates, std::size_t n, const Params& params,
                           const RefinementBudget& budget, uint64_t& sum) {
  std::size_t precise = 0;
  for (; precise < n; ++precise) {
    const CandidateWork w = candidateWork(candidates[precise], params, false);  // both passes' work at once
    const uint64_t upgraded = sum - capped(w.placing) + capped(w.whole);
    if (!fits(upgraded, n, budget)) break;
    sum = upgraded;
  }
  return precise;
}

}  // namespace

RefinementKept keepWithinRefinementBudget(IVector<CccCandidate>& candidates, const Params& params,
                                          const RefinementBudget& budget, bool seeds) {
  uint64_t sum = 0;
  std::size_t n = leadingThatFit(
      candidates, budget, [&](const CccCandidate& c) { return refinementPixels(c, params, seeds); }, sum);
  std::size_t precise = n;
  if (n < candidates.size() && !seeds) {  // the coarse tier (seeds have no placing pass to fall back on)
    n = leadingThatFit(
        candidates, budget, [&](const CccCandidate& c) { return placingPassPixels(c, params); }, sum);
    precise = preciseThatFit(candidates, n, params, budget, sum);
  }
  RefinementKept kept;
  kept.precise = uint32_t(precise);
  kept.pixels = uint32_t(sum);
  kept.work = work::refinementWorkBound(kept.pixels, uint32_t(n));
  kept.dropped = uint32_t(candidates.size() - n);
  candidates.truncate(n);
  return kept;
}

}  // namespace arreg::vision
