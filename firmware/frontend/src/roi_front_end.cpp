#include "frontend/roi_front_end.hpp"

#include <algorithm>

#include "core/work_model.hpp"
#include "vision/refinement_budget.hpp"

namespace arreg::frontend {
namespace {

constexpr int kTile = limits::kThresholdTilePx;

/// Inside the frame, on the tile grid (or ending at the frame edge), at most kMaxRoiWindowPx on a side; its search
/// box inside it.
bool valid(const RoiWindow& w, const vision::LumaView& f) {
  const bool inside = w.x0 >= 0 && w.y0 >= 0 && w.x1 <= f.width && w.y1 <= f.height && w.width() > 0 && w.height() > 0;
  const bool aligned = w.x0 % kTile == 0 && w.y0 % kTile == 0 && (w.x1 % kTile == 0 || w.x1 == f.width) &&
                       (w.y1 % kTile == 0 || w.y1 == f.height);
  const RoiWindow b = w.searchBox();
  const bool boxInside = b.x0 >= w.x0 && b.y0 >= w.y0 && b.x1 <= w.x1 && b.y1 <= w.y1;
  return inside && aligned && boxInside && w.width() <= limits::kMaxRoiWindowPx &&
         w.height() <= limits::kMaxRoiWindowPx;
}

}  // namespace

/// The ring's bounding box grown by one pixel (the pixels whose colour decides the ring component; the ring does
/// not touch the search box's edge, pairing checks that) must lie on edge tiles only: a no-edge tile's threshold
/// comes from far away. The ring is in box coordinates: (dx, dy) is the box's origin in the window's.
bool RoiFrontEnd::exact(const vision::Component& ring, int w, int h, int dx, int dy) const {
  const int x0 = std::max(ring.minX - 1, 0) + dx, y0 = std::max(ring.minY - 1, 0) + dy;
  const int x1 = std::min(ring.maxX + 1, w - 1) + dx, y1 = std::min(ring.maxY + 1, h - 1) + dy;
  for (int ty = y0 / kTile; ty <= y1 / kTile; ++ty) {
    for (int tx = x0 / kTile; tx <= x1 / kTile; ++tx) {
      if (!threshold_.edge(tx, ty)) return false;
    }
  }
  return true;
}

/// Labels and pairs one mask of the grown window and merges its candidates into windowMerge_ (window
/// coordinates), each flagged exact or not; returns how many exact white ones it added. Inexact candidates stay in
/// the merge list so that a later mask's duplicate of one is dropped, as the full frame drops it. `fatal`: a
/// capacity was hit, the window is unusable.
uint32_t RoiFrontEnd::pairAndKeep(const vision::PackedMask& mask, bool white, bool black, RoiFrontEndStats& stats,
                                  bool& fatal) {
  ++stats.masksLabelled;
  fatal = !runBudget_.label(mask, labelling_);
  ended(FrontEndStage::kLabelling);
  if (fatal) return 0;
  fatal = !vision::run(vision::PairingInput{&labelling_, &mask, &windowParams_, white, black}, pairing_);
  const std::size_t before = windowMerge_.merged.size();
  fatal = fatal || !vision::run(vision::CandidateMergeInput{&pairing_.candidates, &windowParams_}, windowMerge_);
  ended(FrontEndStage::kPairing);
  if (fatal) return 0;
  // the merge appended the non-duplicates in order: walk both lists (centre and ring indices identify a candidate
  // of this mask) to flag each appended one; its ring component is valid until the next labelling
  uint32_t whites = 0;
  std::size_t j = before;
  for (const vision::CccCandidate& c : pairing_.candidates) {
    if (j == windowMerge_.merged.size()) break;
    const vision::CccCandidate& m = windowMerge_.merged[j];
    if (m.centre != c.centre || m.ring != c.ring) continue;  // a duplicate of an earlier mask's candidate
    ++j;
    const bool ok = exact(labelling_.components[c.ring], mask.width(), mask.height(), boxX_, boxY_);
    if (!ok) ++stats.inexactDropped;
    (void)exact_.push_back(ok);  // same capacity as windowMerge_.merged
    whites += ok && c.kind == vision::CccKind::kWhite ? 1u : 0u;
  }
  return whites;
}

/// One window: its thresholds, the mid-level mask, the white-CCC mask when needed, candidates appended to all_ in
/// frame coordinates. False when a capacity was hit (the window's results are dropped).
bool RoiFrontEnd::runWindow(const vision::LumaView& frame, const RoiWindow& w, RoiFrontEndStats& stats) {
  const RoiWindow box = w.searchBox();
  boxX_ = box.x0 - w.x0;
  boxY_ = box.y0 - w.y0;
  threshold_.prepare(frame, w.x0, w.y0, w.x1, w.y1, box.x0, box.y0, box.x1, box.y1, windowParams_);
  const vision::PackedMask& mid = threshold_.mask();
  stats.pixels += uint32_t(box.width() * box.height());
  ended(FrontEndStage::kThreshold);
  windowMerge_.clear();
  exact_.clear();
  bool fatal = false;
  const uint32_t whites = pairAndKeep(mid, true, true, stats, fatal);
  if (fatal) return false;
  if (threshold_.kindBiased() && whites < w.expectedCccs) {
    const vision::PackedMask& white = threshold_.whiteMask();
    ended(FrontEndStage::kThreshold);
    (void)pairAndKeep(white, true, false, stats, fatal);
    if (fatal) return false;
  }
  for (std::size_t i = 0; i < windowMerge_.merged.size(); ++i) {
    if (!exact_[i]) continue;
    if (!all_.push_back(vision::movedBy(windowMerge_.merged[i], box.x0, box.y0))) return false;
  }
  return true;
}

Status<RoiError> RoiFrontEnd::run(const RoiFrontEndInput& in, IVector<vision::Ccc>& out, RoiFrontEndStats& stats) {
  stats = RoiFrontEndStats{};
  out.clear();
  all_.clear();
  if (in.windows == nullptr || in.params == nullptr || in.frame.empty()) return RoiError::kBadInput;
  // morphology near a window's edge sees outside pixels as neutral, unlike the full frame: not tracked
  if (in.params->openSize > 1 || in.params->closeSize > 1) return RoiError::kUnsupported;
  notifyRunStarted(observer_);
  windowParams_ = *in.params;
  runBudget_.reset(in.frame.width, in.frame.height);  // the full frame's, over all windows
  for (const RoiWindow& w : *in.windows)
    if (!valid(w, in.frame)) return RoiError::kBadInput;
  for (const RoiWindow& w : *in.windows) {
    ++stats.windows;
    if (!runWindow(in.frame, w, stats)) ++stats.overflows;
  }
  stats.candidates = uint32_t(all_.size());
  // the full frame's refinement budget (refinement_budget.hpp), after the windows' labelling bound (their pixels
  // as the bias windows': thresholded and labelled)
  const uint32_t spentRuns = limits::labellingRunBudget(in.frame.width, in.frame.height) - runBudget_.left();
  stats.labellingWork = work::labellingWorkBound(spentRuns, runBudget_.rows(), runBudget_.masks(), stats.pixels);
  const vision::RefinementKept kept = vision::keepWithinRefinementBudget(
      all_, *in.params, vision::frameRefinementBudget(in.frame.width, in.frame.height, stats.labellingWork));
  stats.refinementWork = kept.work;
  if (kept.dropped != 0) ++stats.overflows;
  vision::RefinementOutput refined{&out, 0};
  vision::RefinementInput rin{in.frame, &all_, in.params};
  rin.precise = kept.precise;
  const auto r = vision::run(rin, refined);
  ended(FrontEndStage::kRefinement);
  if (!r) ++stats.overflows;
  stats.refinementRejects = refined.rejected;
  stats.cccs = uint32_t(out.size());
  return Status<RoiError>::ok();
}

}  // namespace arreg::frontend
