#pragma once
/// @file pairing.hpp
/// Stage 4: components -> CCC candidates. A candidate is a hole-free centre component C and the component E
/// around it (C.enclosing, opposite colour) that pass, with the tolerances of `Params`:
/// - E has exactly one hole of at least minHoleAreaPx (C), neither touches the frame edge, C >= minCentreAreaPx;
/// - area ratio: sqrt(area(C) / (area(C) + area(E))) within r1/r2 +- (radiusRatioTolerance + radiusRatioTolPx/r2)
///   (r1/r2 = 0.5 by default);
/// - centroid coincidence: |centroid(C) - centroid(E)| <= centreTolPx + centreTolRel * r2;
/// - the filled region is an ellipse: its area matches that of its second moments (ellipseFillTol);
/// - ring shape consistency: C and the filled region C+E have the same normalised second moments (concentric
///   circles in perspective are ellipses of one shape) within shapeTol + shapeTolPx / r2, and the filled region's
///   minor/major axis ratio is >= minAxisRatio;
/// - the paper's classification: the mask pixel at C's centroid has C's colour (white CCC: white centre).
/// This rejects filled discs (no enclosing ring with one hole), arcs (no closed ring), ellipses and glyphs (area
/// ratio), eccentric rings (centroids). Cost: one pass over the components (~10 x86 instructions each: a component
/// that is no significant hole of anything, or whose enclosing region has several, costs no more), then the rings
/// with exactly one hole (their centre's cheap tests, in raster order), plus ~1.5 k instructions for each
/// pair that reaches the moment tests (at most PairingInput::maxShapeTests) and the walk over the ring's rows that
/// sums the pair's moments (labelling.hpp componentMoments: at most PairingInput::maxMomentWork rows and runs a
/// call, plus one ring's); no allocation.
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "vision/ccc.hpp"
#include "vision/error.hpp"
#include "vision/labelling.hpp"
#include "vision/mask.hpp"
#include "vision/params.hpp"

namespace arreg::vision {

struct CccCandidate {
  uint32_t centre = 0;  ///< component index of the centre disc
  uint32_t ring = 0;    ///< component index of the ring
  CccKind kind = CccKind::kWhite;
  Q16 x, y;  ///< centroid of the filled region (centre + ring), px
  /// Covariance of the filled region, px^2 in Q24.8 (int64): the outer ellipse has x^T Cov^-1 x = 4 on its edge.
  int64_t covXXQ8 = 0, covXYQ8 = 0, covYYQ8 = 0;
  int64_t centreArea = 0, ringArea = 0;  ///< px
};

/// Rejection counters of one frame, one per test (PX4 style: a counter per rejection reason).
struct PairingRejects {
  uint32_t noRing = 0;  ///< no enclosing component, border, too small, has holes, ring with several holes
  uint32_t areaRatio = 0;
  uint32_t centroid = 0;
  uint32_t shape = 0;
  uint32_t colour = 0;
};

struct PairingInput {
  const LabellingOutput* labelling = nullptr;  ///< the components, and the runs their moments are summed from
  const PackedMask* mask = nullptr;            ///< the mask the components came from (for the centroid colour)
  const Params* params = nullptr;
  /// Which kinds of candidate to report: a kind-biased mask (threshold.hpp) is trusted for its own kind only.
  bool acceptWhite = true;
  bool acceptBlack = true;
  /// Pairs that may reach the moment tests (the costly part; at most limits::kMaxPairingShapeTests): the caller's
  /// share of its frame budget. Reaching it ends the search.
  uint32_t maxShapeTests = limits::kMaxPairingShapeTests;
  /// Rows plus runs the moment walks may read (at most limits::kMaxPairingMomentWork): the caller's share of its
  /// frame budget. Reaching it ends the search.
  uint32_t maxMomentWork = limits::kMaxPairingMomentWork;
};

/// Caller-owned output and workspace (~108 KB).
struct PairingOutput {
  StaticVector<CccCandidate, limits::kMaxCccCandidates> candidates;
  PairingRejects rejects;
  uint32_t shapeTests = 0;       ///< pairs that reached the moment tests
  uint32_t momentWork = 0;       ///< rows walked plus runs read by their moment walks (componentMoments)
  bool shapeTestCapHit = false;  ///< maxShapeTests or maxMomentWork ended the search before the last component
  // Workspace (~128 KB). holeOf: per component 0 (no significant hole), i + 1 (its one hole is component i) or
  // 0xFFFFFFFF (several); all zero between runs (a run resets the entries it set, so no pass clears it).
  std::array<uint32_t, limits::kMaxComponents> holeOf{};
  std::array<uint16_t, limits::kMaxComponents> rings{};  ///< components with a significant hole, first-hole order
  uint32_t ringCount = 0;
};
static_assert(limits::kMaxComponents <= 65536, "PairingOutput keeps component indices in 16 bits");

/// `c` found in a window whose first pixel is frame pixel (dx, dy), in frame coordinates. Exact: the centroid moves
/// by whole pixels (its rounding sees the same remainder) and the covariance and areas do not change.
CccCandidate movedBy(const CccCandidate& c, int dx, int dy);
/// The same for every candidate of `candidates`, in place.
void moveBy(IVector<CccCandidate>& candidates, int dx, int dy);

/// Errors: kBadInput (null input); kCandidateOverflow when more than kMaxCccCandidates pass or the shape-test budget
/// runs out first: the search ends there, the candidates found so far (in raster order) are kept, and
/// candidates.overflowCount() / shapeTestCapHit say which. Allowed in the frame loop.
Status<VisionError> run(const PairingInput& in, PairingOutput& out);

}  // namespace arreg::vision
