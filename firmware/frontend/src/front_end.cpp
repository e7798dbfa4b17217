#include "frontend/front_end.hpp"

#include <algorithm>
#include "core/work_model.hpp"

namespace arreg::frontend {
namespace {

FrontEndError toFrontEnd(vision::VisionError e) {
  switch (e) {
    case vision::VisionError::kRunOverflow: return FrontEndError::kRunOverflow;
    case vision::VisionError::kComponentOverflow: return FrontEndError::kComponentOverflow;
    case vision::VisionError::kCandidateOverflow: return FrontEndError::kCandidateOverflow;
    case vision::VisionError::kOutputOverflow: return FrontEndError::kOutputOverflow;
    case vision::VisionError::kBadInput: break;
  }
  return FrontEndError::kBadInput;
}

void addRejects(vision::PairingRejects& sum, const vision::PairingRejects& r) {
  sum.noRing += r.noRing;
  sum.areaRatio += r.areaRatio;
  sum.centroid += r.centroid;
  sum.shape += r.shape;
  sum.colour += r.colour;
}

}  // namespace

Status<FrontEndError> FrontEnd::run(ConstGreyView frame, const CccGeometry& geometry, IVector<vision::Ccc>& out,
                                    FrontEndStats& stats) {
  return runLuma(vision::LumaView::grey(frame), geometry, out, stats);
}

Status<FrontEndError> FrontEnd::run(const vision::ConstYuyvView& frame, const CccGeometry& geometry,
                                    IVector<vision::Ccc>& out, FrontEndStats& stats) {
  if (frame.width % 2 != 0) {
    stats = FrontEndStats{};
    out.clear();
    return FrontEndError::kBadInput;
  }
  return runLuma(vision::LumaView::yuyv(frame), geometry, out, stats);
}

Status<FrontEndError> FrontEnd::fail(vision::VisionError e, FrontEndStats& stats) {
  return failWith(toFrontEnd(e), stats);
}

Status<FrontEndError> FrontEnd::failWith(FrontEndError fe, FrontEndStats& stats) {
  if (fe == FrontEndError::kRunOverflow) ++counters_.runOverflows;
  if (fe == FrontEndError::kComponentOverflow) ++counters_.componentOverflows;
  publishCounters(stats);
  return fe;
}

void FrontEnd::publishCounters(FrontEndStats& stats) const {
  stats.runOverflows = counters_.runOverflows;
  stats.componentOverflows = counters_.componentOverflows;
  stats.candidateOverflows = counters_.candidateOverflows;
  stats.outputOverflows = counters_.outputOverflows;
}

/// Labelling, pairing and merging of one mask; the labelling failures end the frame (`fatal`), candidate and
/// merge overflows only count. A window of a biased mask (bias_windows.hpp)
/// passes its origin: its candidates are moved to frame coordinates before the merge (whole pixels: exact).
Status<FrontEndError> FrontEnd::pairMask(const vision::PackedMask& mask, bool white, bool black, FrontEndStats& stats,
                                         bool& fatal, int x0, int y0) {
  fatal = false;
  const auto labelled = runBudget_.label(mask, labelling_);
  ended(FrontEndStage::kLabelling);
  stats.runs += uint32_t(labelling_.runs.size());
  stats.components += uint32_t(labelling_.components.size());
  if (!labelled) {
    fatal = true;
    return toFrontEnd(labelled.error());
  }
  const auto paired =
      vision::run(vision::PairingInput{&labelling_, &mask, &params_, white, black, shapeTestsLeft_, momentWorkLeft_},
                  pairing_);
  shapeTestsLeft_ -= std::min(shapeTestsLeft_, pairing_.shapeTests);
  momentWorkLeft_ -= std::min(momentWorkLeft_, pairing_.momentWork);
  stats.momentWork += pairing_.momentWork;
  stats.shapeTests += pairing_.shapeTests;
  addRejects(stats.pairingRejects, pairing_.rejects);
  vision::moveBy(pairing_.candidates, x0, y0);
  const auto merged = vision::run(vision::CandidateMergeInput{&pairing_.candidates, &params_}, merge_);
  ended(FrontEndStage::kPairing);
  if (!paired) return toFrontEnd(paired.error());
  if (!merged) return toFrontEnd(merged.error());
  return Status<FrontEndError>::ok();
}

/// The kind-biased masks: over the whole frame, or (Params::biasWindows) only in the windows around the mid-level
/// mask's suspects (bias_windows.hpp; labelling_ and pairing_ still hold the mid-level mask's results), in their
/// order (white-CCC windows first, as the whole masks). A window whose labelling overflows a capacity is dropped and
/// counted; one that overflows the frame's run budget (limits::labellingRunBudget, shared with the mid-level mask)
/// ends the frame with kRunOverflow, as the mid-level mask does.
Status<FrontEndError> FrontEnd::pairBiased(const vision::LumaView& frameLuma, FrontEndStats& stats, bool& fatal) {
  const int width = frameLuma.width, height = frameLuma.height;
  if (!params_.biasWindows) {  // whole masks (a comparison mode): each gets the frame's run budget
    runBudget_.reset(width, height);
    const auto w = pairMask(threshold_.whiteCccMask, true, false, stats, fatal);
    if (fatal) return w;
    runBudget_.reset(width, height);
    const auto b = pairMask(threshold_.blackCccMask, false, true, stats, fatal);
    return !w ? w : b;
  }
  // none is chosen when the mid-level mask spent the frame's pairing budgets (docs/timing_budget.md, pairing)
  vision::run(vision::BiasWindowInput{&labelling_.components, &pairing_.candidates, width, height, &params_,
                                      shapeTestsLeft_ == 0 || momentWorkLeft_ == 0},
              biasWindows_);
  stats.biasWindows = uint32_t(biasWindows_.windows.size());
  stats.biasWindowPixels = biasWindows_.pixels;
  stats.biasSuspectsDropped = biasWindows_.dropped;
  stats.biasSuspects = biasWindows_.suspects;
  Status<FrontEndError> result = Status<FrontEndError>::ok();
  for (const vision::BiasWindow& w : biasWindows_.windows) {  // white-CCC windows first
    // the frame's pairing budgets are spent: the rest would be cut short anyway
    if (shapeTestsLeft_ == 0 || momentWorkLeft_ == 0) {
      ++stats.biasWindowsSkipped;
      continue;
    }
    if (!vision::biasWindowMask(frameLuma, threshold_, w, alignedMask_, windowMask_)) continue;
    const auto s = pairMask(windowMask_, w.white != 0, w.white == 0, stats, fatal, w.x0, w.y0);
    if (fatal && s.error() == FrontEndError::kRunOverflow) return s;  // the frame's run budget is spent: it fails
    if (fatal) ++stats.biasWindowOverflows;
    else if (result && !s) result = s;
    fatal = false;
  }
  return result;
}

Status<FrontEndError> FrontEnd::runLuma(const vision::LumaView& frame, const CccGeometry& geometry,
                                        IVector<vision::Ccc>& out, FrontEndStats& stats) {
  stats = FrontEndStats{};
  out.clear();
  params_ = vision::Params::forGeometry(geometry, base_);
  notifyRunStarted(observer_);
  if (auto s = vision::run(vision::ThresholdInput{frame, &params_, !params_.biasWindows}, threshold_); !s) {
    return fail(s.error(), stats);
  }
  stats.noEdgeTiles = threshold_.noEdgeTiles;
  ended(FrontEndStage::kThreshold);
  if (auto s = vision::run(vision::MorphologyInput{&threshold_.mask, &params_}, morphology_); !s) {
    return fail(s.error(), stats);
  }
  ended(FrontEndStage::kMorphology);
  merge_.clear();
  shapeTestsLeft_ = limits::kMaxPairingShapeTests;
  momentWorkLeft_ = limits::kMaxPairingMomentWork;
  runBudget_.reset(frame.width, frame.height);  // the mid-level mask and the bias windows
  // the mid-level mask first (its candidates are kept over duplicates), then each kind from its biased mask
  bool fatal = false;
  Status<FrontEndError> paired = pairMask(morphology_.mask, true, true, stats, fatal);
  if (!fatal && threshold_.kindBiased) {
    const auto b = pairBiased(frame, stats, fatal);
    if (paired && !b) paired = b;
  }
  if (fatal) return failWith(paired.error(), stats);
  stats.candidates = uint32_t(merge_.merged.size());
  stats.duplicateCandidates = merge_.duplicates;
  if (!paired) ++counters_.candidateOverflows;  // kCandidateOverflow only: refine the ones kept
  // the frame's run budget counted the masks and their rows (in the comparison mode below, the last mask's only)
  stats.labellingWork =
      work::labellingWorkBound(stats.runs, runBudget_.rows(), runBudget_.masks(), stats.biasWindowPixels);
  vision::RefinementBudget budget = vision::frameRefinementBudget(frame.width, frame.height, stats.labellingWork);
  // the whole biased masks are a comparison mode outside the frame budget (three masks labelled in full)
  if (threshold_.kindBiased && !params_.biasWindows) budget.work = UINT32_MAX;
  const vision::RefinementKept kept = vision::keepWithinRefinementBudget(merge_.merged, params_, budget);
  stats.refinementDropped = kept.dropped;
  stats.refinementWork = kept.work;
  if (stats.refinementDropped != 0) ++counters_.candidateOverflows;
  vision::RefinementOutput refined{&out, 0};
  vision::RefinementInput rin{frame, &merge_.merged, &params_};
  rin.precise = kept.precise;
  const auto r = vision::run(rin, refined);
  ended(FrontEndStage::kRefinement);
  if (!r) ++counters_.outputOverflows;
  stats.cccs = uint32_t(out.size());
  stats.refinementRejects = refined.rejected;
  stats.refinementCoarse = refined.coarse;
  if (!paired) return failWith(paired.error(), stats);
  if (!r) return fail(r.error(), stats);
  publishCounters(stats);
  return Status<FrontEndError>::ok();
}

void FrontEnd::unpackMask(MaskStage which, GreyView out) const { mask(which).unpack(out); }

}  // namespace arreg::frontend
