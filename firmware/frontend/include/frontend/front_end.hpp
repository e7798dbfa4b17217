#pragma once
/// @file front_end.hpp
/// The CCC front end: sequences the vision stages (threshold -> morphology -> labelling -> pairing -> merge ->
/// refinement) over one workspace and counts what happened; an optional StageObserver sees each stage end. With Params::kindBiasedMasks
/// (the default) labelling and pairing run on the filtered mid-level mask (both kinds), then on the threshold's
/// white-CCC mask (white CCCs only) and black-CCC mask (black CCCs only), which morphology does not filter; the
/// merge stage drops the candidates found twice. With Params::biasWindows (the default) the biased masks are
/// labelled only in the windows around the mid-level mask's suspects (vision/bias_windows.hpp), one labelling per
/// window, reusing one labelling and one pairing workspace throughout.
///
/// Lifecycle: construct once (the object holds every buffer, ~4.9 MB, sized from limits.hpp; make it static, e.g.
/// `static FrontEnd frontEnd;`), optionally `setParams`, then call `run` once per frame from the frame loop. `run`
/// never allocates, never throws, and is not reentrant (one frame at a time). The mask accessors are valid after a
/// run until the next one.
#include <cstdint>

#include "core/geometry.hpp"
#include "core/image_view.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "frontend/stage_observer.hpp"
#include "vision/bias_windows.hpp"
#include "vision/candidate_merge.hpp"
#include "vision/ccc.hpp"
#include "vision/labelling.hpp"
#include "vision/luma.hpp"
#include "vision/morphology.hpp"
#include "vision/pairing.hpp"
#include "vision/params.hpp"
#include "vision/refinement.hpp"
#include "vision/refinement_budget.hpp"
#include "vision/threshold.hpp"

namespace arreg::frontend {

enum class FrontEndError : uint8_t {
  kBadInput,           ///< empty frame, frame above limits::kMaxFrameWidth x kMaxFrameHeight, odd YUYV width
  kRunOverflow,        ///< the masks had more runs than the frame's budget (limits::labellingRunBudget): no CCCs
  kComponentOverflow,  ///< more than limits::kMaxComponents components: no CCCs this frame
  kCandidateOverflow,  ///< more than limits::kMaxCccCandidates candidates: the first ones were refined
  kOutputOverflow,     ///< the caller's vector filled up: it holds the first CCCs found
};

/// What one `run` did; the counts of labelling and pairing add up over the masks and bias windows labelled.
struct FrontEndStats {
  uint32_t runs = 0;        ///< runs in the labelled masks and windows, both colours
  uint32_t components = 0;  ///< connected components of the labelled masks, both colours
  uint32_t momentWork = 0;  ///< rows and runs pairing's moment walks read (limits::kMaxPairingMomentWork)
  uint32_t shapeTests = 0;  ///< centre/ring pairs through pairing's moment tests (limits::kMaxPairingShapeTests)
  uint32_t candidates = 0;  ///< centre/ring pairs that passed the mask tests, duplicates merged
  uint32_t duplicateCandidates = 0;  ///< candidates a kind-biased mask found again (merged away)
  uint32_t cccs = 0;                 ///< CCCs reported
  uint32_t refinementRejects = 0;
  uint32_t refinementDropped = 0;  ///< candidates beyond the refinement's budget (refinement_budget.hpp)
  uint32_t refinementCoarse = 0;   ///< candidates refined by the placing pass only (the budget's coarse tier)
  /// The frame budget's bounds (core/limits.hpp): the labelling's, by its runs, rows, masks and window pixels, and
  /// the refinement's, of the candidates kept; x86-64 instructions.
  uint32_t labellingWork = 0, refinementWork = 0;
  uint32_t noEdgeTiles = 0;  ///< threshold tiles without contrast (took a neighbour's threshold)
  uint32_t biasWindows = 0;  ///< windows the kind-biased masks were labelled in (Params::biasWindows)
  uint32_t biasWindowPixels = 0;
  uint32_t biasSuspects = 0;         ///< components that qualified as suspects (limits::kMaxBiasSuspects)
  uint32_t biasSuspectsDropped = 0;  ///< suspects left out: the window capacities were full
  uint32_t biasWindowOverflows = 0;  ///< windows whose labelling hit a capacity (dropped)
  uint32_t biasWindowsSkipped = 0;   ///< windows not labelled: the frame's pairing budget was spent
  vision::PairingRejects pairingRejects;
  /// Overflow counters since construction (or resetCounters), one per capacity: frames that hit it.
  uint32_t runOverflows = 0, componentOverflows = 0, candidateOverflows = 0, outputOverflows = 0;
};

/// Which mask `unpackMask` writes: the threshold output (the paper's Figure 2b) or the filtered one (2c).
/// kWhiteCcc / kBlackCcc: the kind-biased masks (threshold.hpp), valid when Params::kindBiasedMasks is on.
enum class MaskStage : uint8_t { kThresholded, kFiltered, kWhiteCcc, kBlackCcc };

class FrontEnd {
 public:
  /// `observer` (optional, not owned, must outlive the object) is told where each stage ends.
  explicit FrontEnd(StageObserver* observer = nullptr) : observer_(observer) {}
  FrontEnd(const FrontEnd&) = delete;
  FrontEnd& operator=(const FrontEnd&) = delete;

  /// Tolerances other than those derived from the ring geometry (which `run` derives from its `geometry`).
  void setParams(const vision::Params& params) { base_ = params; }
  const vision::Params& params() const { return base_; }

  /// Finds the CCCs of an 8-bit grey frame into `out` (cleared first). Frame-loop call; no allocation.
  /// Errors: see FrontEndError; `stats` is filled in every case.
  Status<FrontEndError> run(ConstGreyView frame, const CccGeometry& geometry, IVector<vision::Ccc>& out,
                            FrontEndStats& stats);
  /// The same for a YUYV 4:2:2 frame (luma = even bytes), converted on the fly.
  Status<FrontEndError> run(const vision::ConstYuyvView& frame, const CccGeometry& geometry, IVector<vision::Ccc>& out,
                            FrontEndStats& stats);

  /// Writes the last frame's mask as 0 (black) / 255 (white) into `out` (up to its size). Debug images; allowed in
  /// the frame loop but costs a pass over the pixels.
  void unpackMask(MaskStage which, GreyView out) const;
  const vision::PackedMask& mask(MaskStage which) const {
    switch (which) {  // the biased masks are whole only with Params::biasWindows off
      case MaskStage::kThresholded: return threshold_.mask;
      case MaskStage::kWhiteCcc: return threshold_.whiteCccMask;
      case MaskStage::kBlackCcc: return threshold_.blackCccMask;
      case MaskStage::kFiltered: break;
    }
    return morphology_.mask;
  }
  /// The components of the last mask labelled (the black-CCC mask when Params::kindBiasedMasks is on) and the
  /// merged candidates of the last frame (debugging, tests).
  const IVector<vision::Component>& components() const { return labelling_.components; }
  const IVector<vision::CccCandidate>& candidates() const { return merge_.merged; }

  void resetCounters() { counters_ = Counters{}; }

 private:
  struct Counters {
    uint32_t runOverflows = 0, componentOverflows = 0, candidateOverflows = 0, outputOverflows = 0;
  };
  Status<FrontEndError> runLuma(const vision::LumaView& frame, const CccGeometry& geometry, IVector<vision::Ccc>& out,
                                FrontEndStats& stats);
  Status<FrontEndError> pairMask(const vision::PackedMask& mask, bool white, bool black, FrontEndStats& stats,
                                 bool& fatal, int x0 = 0, int y0 = 0);
  Status<FrontEndError> pairBiased(const vision::LumaView& frame, FrontEndStats& stats, bool& fatal);
  Status<FrontEndError> fail(vision::VisionError e, FrontEndStats& stats);
  Status<FrontEndError> failWith(FrontEndError e, FrontEndStats& stats);
  void publishCounters(FrontEndStats& stats) const;
  void ended(FrontEndStage stage) const { notifyStageEnded(observer_, stage); }

  StageObserver* observer_;
  vision::Params base_{};
  vision::Params params_{};
  Counters counters_{};
  // the workspace: every buffer of the frame path
  vision::ThresholdOutput threshold_;
  vision::MorphologyOutput morphology_;
  vision::LabellingOutput labelling_;
  vision::PairingOutput pairing_;
  vision::CandidateMergeOutput merge_;
  vision::BiasWindowOutput biasWindows_;
  vision::PackedMask windowMask_;     ///< one bias window of a kind-biased mask
  vision::PackedMask alignedMask_;    ///< workspace: that window widened left to the tile grid
  uint32_t shapeTestsLeft_ = 0;       ///< this frame's pairing budget (limits::kMaxPairingShapeTests) still unused
  uint32_t momentWorkLeft_ = 0;       ///< and its moment-walk budget (limits::kMaxPairingMomentWork)
  vision::FrameRunBudget runBudget_;  ///< this frame's run budget, over the mid-level mask and the bias windows
};

}  // namespace arreg::frontend
