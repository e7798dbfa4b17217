#pragma once
/// @file bias_windows.hpp
/// Stage 4c: where the kind-biased masks (threshold.hpp) are worth labelling. A biased mask only finds a CCC that
/// the mid-level mask lost: a small blurred ring that the mid-level threshold broke open (its arcs remain) or
/// thinned until the area-ratio or shape tests failed (the ring remains). Either way the mid-level mask holds a
/// small component of the ring's colour there: black for a white CCC, white for a black one. So the biased masks
/// are labelled only in windows around such *suspects* instead of over the whole frame (two thirds of the
/// labelling before).
///
/// Suspects are the mid-level components that do not touch the frame edge, have at least minSuspectAreaPx
/// pixels and are not part of a candidate the mid-level mask already gave, in two roles:
/// - arc: a box of at most maxArcSidePx on its longer side. A ring, or an arc of a broken one, of the other kind's
///   CCC (a black arc: a white CCC). Window: its box grown by half its longer side plus 2 px on every side: a
///   ring contains each of its arcs, and an arc spans at least half the ring in one direction, so the whole ring
///   plus a pixel of surround lies inside.
/// - blob: a longer side in [minBlobSidePx, maxBlobSidePx]. A region of its own kind that swallowed a CCC's ring
///   (a black CCC's white ring whose blurred level fell below the mid level leaves one black blob), window: its box
///   grown by 2 px.
/// Windows of one mask that overlap are merged into their bounding box, and clipped to the frame. A candidate found
/// in a window is the full-frame biased mask's candidate, bit for bit, when its ring does not touch the window's
/// edge (pairing's border test sees to that): the same pixels form the same components, whose moments shift exactly
/// by the window origin. On the golden frames (tests/golden/ccc_accuracy_test.cpp) the windows find every CCC
/// the whole biased masks found, in 9 % of the frame's pixels (median).
///
/// Bounded: at most limits::kMaxBiasSuspects suspects (in raster order), limits::kMaxBiasWindows windows and
/// limits::kMaxBiasWindowPixels pixels per frame; suspects beyond that are counted in `dropped`. Cost: linear in
/// the components, plus suspects x windows for the merge.
/// No allocation; allowed in the frame loop.
#include <array>
#include <cstdint>

#include "core/limits.hpp"
#include "core/static_vector.hpp"
#include "vision/labelling.hpp"
#include "vision/luma.hpp"
#include "vision/mask.hpp"
#include "vision/pairing.hpp"
#include "vision/params.hpp"
#include "vision/threshold.hpp"

namespace arreg::vision {

/// Pixels [x0, x1) x [y0, y1) of the frame, of the white-CCC mask (`white`) or of the black-CCC mask.
struct BiasWindow {
  int16_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  uint8_t white = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  uint32_t pixels() const { return uint32_t(width()) * uint32_t(height()); }
};

struct BiasWindowInput {
  const IVector<Component>* components = nullptr;  ///< the mid-level mask's components
  const IVector<CccCandidate>* found = nullptr;    ///< the mid-level mask's candidates (not suspects)
  int width = 0, height = 0;                       ///< the frame
  const Params* params = nullptr;
  /// The frame's pairing budgets (limits::kMaxPairingShapeTests, kMaxPairingMomentWork) are spent: every window
  /// would be skipped unlabelled, so none is chosen and the suspects x windows search is not paid for.
  bool pairingSpent = false;
};

struct BiasWindowOutput {
  StaticVector<BiasWindow, limits::kMaxBiasWindows> windows;  ///< the white-CCC mask's first
  uint32_t suspects = 0;  ///< components that qualified (also those beyond kMaxBiasSuspects)
  uint32_t pixels = 0;    ///< pixels of the windows
  uint32_t dropped = 0;   ///< suspects whose window did not fit the window or pixel capacity
  /// Workspace: per component, 1 when it is a found candidate's part; all zero between runs (a run resets the
  /// entries it set, so no pass over all components clears it).
  std::array<uint8_t, limits::kMaxComponents> found{};
};

/// Fills `out` (cleared first). Never fails: bad input gives no windows.
void run(const BiasWindowInput& in, BiasWindowOutput& out);

/// The kind-biased mask of window w (white-CCC when w.white), thresholded from `image` against the frame's biased
/// tile thresholds in `thr` (threshold.hpp, kindBiased): the same bits as the whole biased mask there. `aligned`
/// is workspace (the window widened left to the tile grid); `dst` is reshaped to the window. False when the window
/// is not inside the frame or the thresholds are not set. Uses thr's kernel scratch.
bool biasWindowMask(const LumaView& image, ThresholdOutput& thr, const BiasWindow& w, PackedMask& aligned,
                    PackedMask& dst);

/// Copies window w of `src` (a full-frame mask) into `dst`, reshaped to the window's size (bit x of dst's row y is
/// src's pixel (w.x0 + x, w.y0 + y)). False when the window does not lie inside src.
bool extractWindow(const PackedMask& src, const BiasWindow& w, PackedMask& dst);

}  // namespace arreg::vision
