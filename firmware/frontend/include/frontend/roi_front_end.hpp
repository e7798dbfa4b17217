#pragma once
/// @file roi_front_end.hpp
/// ROI tracking, detection stage: the CCC front end run only inside the predicted windows (roi_predictor.hpp),
/// built from the vision stages, with results bit-identical to the full-frame front end (frontend::FrontEnd) for every
/// CCC it reports.
///
/// Per window W (tile-aligned): thresholds from the tile statistics of W grown by one tile on each side (clipped to
/// the frame), so that every tile of W sees its whole 3x3 tile neighbourhood, exactly as in the full frame
/// (window_threshold.hpp); masks of W's search box B (RoiWindow: the predicted square, whole pixels), which tile
/// rounding would otherwise grow to up to twice its area. Then labelling and pairing of the mid-level mask and,
/// only when it did not give as many white CCCs as the window expects, of the white-CCC mask (the full frame keeps
/// a mid-level candidate over a white-mask duplicate, so skipping the second mask only drops candidates). The black-CCC mask is not labelled: the
/// tracked patterns are white CCCs. Candidates are offset to frame coordinates (centroids by whole pixels,
/// moments are translation invariant, so exactly) and refined on the full frame, which makes the grey refinement
/// identical too.
///
/// Exactness: a candidate is kept only when its ring does not touch B's edge (pairing's border test) and every tile
/// under its bounding box grown by one pixel is an edge tile. Its mask pixels then equal the full frame's, so its ring and centre are the
/// same components with the same moments, and it is the same candidate, refined to the same bits. The threshold
/// has two rules that are not local, and what is done about them:
/// - no-edge tiles take the threshold of the nearest edge tile, however far: candidates touching one are dropped;
/// - a tile is an edge tile only if its range is at least noiseFloorFactor times the frame's noise floor (lower
///   quartile of all the frame's tile ranges), which a window cannot know without reading every tile of the frame.
///   A tile counts as exact only when it is an edge tile and its pixels get the same bits for every noise floor up
///   to WindowThreshold::kMaxNoiseFloor (12 grey levels, sensor noise of sigma ~5); candidates on other tiles are
///   dropped. So the windows are exact whenever the frame's noise floor is at most 12; above that they may differ
///   from the full frame, and FrameLoopConfig::roiTracking switches the mode off for byte-exact comparisons.
/// Windows may drop CCCs the full frame finds (a ring cut by the window), never add or change one. Morphology
/// (Params::openSize / closeSize, off by default) is not supported: run() then fails with kUnsupported.
///
/// Lifecycle: construct once (~2.9 MB of workspace, sized from limits.hpp: make it static); run() once per frame.
/// Frame-loop call; no allocation.
#include <cstdint>

#include "core/geometry.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "frontend/roi_windows.hpp"
#include "frontend/stage_observer.hpp"
#include "vision/candidate_merge.hpp"
#include "vision/ccc.hpp"
#include "vision/labelling.hpp"
#include "vision/luma.hpp"
#include "vision/pairing.hpp"
#include "vision/params.hpp"
#include "vision/refinement.hpp"
#include "vision/window_threshold.hpp"

namespace arreg::frontend {

struct RoiFrontEndInput {
  vision::LumaView frame;                       ///< the whole frame
  const IVector<RoiWindow>* windows = nullptr;  ///< disjoint, tile-aligned (RoiPredictor output)
  const vision::Params* params = nullptr;       ///< the full-frame front end's parameters (derived fields set)
};

/// What one run() did; the counts add up over the windows.
struct RoiFrontEndStats {
  uint32_t windows = 0;
  uint32_t pixels = 0;          ///< pixels of the windows' search boxes (what the masks and labelling cover)
  uint32_t masksLabelled = 0;   ///< mid-level plus white-CCC masks labelled over all windows
  uint32_t candidates = 0;      ///< kept candidates (after the exactness filter)
  uint32_t inexactDropped = 0;  ///< candidates dropped by the exactness filter
  uint32_t refinementRejects = 0;
  uint32_t cccs = 0;
  uint32_t overflows = 0;  ///< a stage capacity was hit in some window (that window's results dropped)
  /// The frame budget's bounds of the windows' labelling and of the refinement (core/limits.hpp), instructions.
  uint32_t labellingWork = 0, refinementWork = 0;
};

class RoiFrontEnd {
 public:
  /// `observer` (optional, not owned, must outlive the object) is told where each stage ends.
  explicit RoiFrontEnd(StageObserver* observer = nullptr) : observer_(observer) {}
  RoiFrontEnd(const RoiFrontEnd&) = delete;
  RoiFrontEnd& operator=(const RoiFrontEnd&) = delete;

  /// CCCs inside the windows into `out` (cleared first), in frame coordinates. Errors: kBadInput (null input,
  /// empty frame, a window outside it, not tile-aligned or larger than kMaxRoiWindowPx), kUnsupported
  /// (morphology on).
  Status<RoiError> run(const RoiFrontEndInput& in, IVector<vision::Ccc>& out, RoiFrontEndStats& stats);

 private:
  bool runWindow(const vision::LumaView& frame, const RoiWindow& w, RoiFrontEndStats& stats);
  uint32_t pairAndKeep(const vision::PackedMask& mask, bool white, bool black, RoiFrontEndStats& stats, bool& fatal);
  bool exact(const vision::Component& ring, int w, int h, int dx, int dy) const;

  void ended(FrontEndStage stage) const { notifyStageEnded(observer_, stage); }

  StageObserver* observer_;
  vision::Params windowParams_{};
  vision::FrameRunBudget runBudget_;  ///< the full frame's run budget, over all windows
  vision::WindowThreshold threshold_;
  vision::LabellingOutput labelling_;
  vision::PairingOutput pairing_;
  vision::CandidateMergeOutput windowMerge_;             ///< one window's candidates (search box coordinates)
  int boxX_ = 0, boxY_ = 0;                              ///< the window's search box, in window coordinates
  StaticVector<bool, limits::kMaxCccCandidates> exact_;  ///< per windowMerge_.merged entry: passed the filter
  StaticVector<vision::CccCandidate, limits::kMaxCccCandidates> all_;  ///< every window's, frame coordinates
};

}  // namespace arreg::frontend
