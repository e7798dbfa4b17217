#pragma once
/// @file refinement.hpp
/// Stage 5: grey frame + candidates -> `vision::Ccc` list with sub-pixel centres (Q15.16).
///
/// Per candidate, in a window around the mask ellipse of the filled region (s = 1 on its outer edge; zones below
/// are in s, rho = r1/r2 = Params::radiusRatio):
/// 1. local levels: least-squares planes of the centre colour C(x, y) (samples s <= rho/2 and the surround band
///    s in [1 + (1-rho)/4, 1 + 3(1-rho)/4]) and of the ring colour R(x, y) (s in the middle half of the ring), so a
///    linear illumination gradient leaves the weights below unbiased;
/// 2. ring-ness w = (C - I) / (C - R) per pixel, clamped to [0, 1] (1 in the ring, 0 in the centre disc and
///    surround; linear in I across the blurred edges,
///    so blur and zero-mean noise do not bias the moments); ring centroid e_ring = weighted centroid of w over
///    s <= 1 + (1-rho)/2; centre centroid e1 = weighted centroid of 1 - w over s <= (1+rho)/2;
/// 3. perspective correction: the image centroid of a disc of radius r sits k r^2 from the image of its centre
///    (to first order), and the annulus r1..r2 then at k (r1^2 + r2^2), so the centre is
///    p = e1 + (r1/r2)^2 (e1 - e_ring)   [= ((r1^2 + r2^2) e1 - r1^2 e_ring) / r2^2].
/// 4. contrast calibration: the mid-ring level of a small blurred ring is not the true ring level, so w is too large
///    by a factor; the known r1/r2 fixes it (calibrateContrast in refinement.cpp), and a factor outside
///    [contrastScaleMin, contrastScaleMax] rejects rings of another ratio ('O' glyphs);
/// 5. a second pass re-centres the zones on the result and scales them to the grey effective area;
/// 6. concentricity: |e1 - e_ring| <= concentricTolPx + concentricTolRel * r2.
/// Radii come from the calibrated weight sums (effective areas), so innerRadiusPx / outerRadiusPx = r1/r2. Candidates with too little contrast, a contrast of the wrong
/// sign, degenerate weights, or a refined centre more than maxRefineShiftRel * r2 from the mask centroid are
/// dropped and counted. Cost: proportional to the candidates' window areas only; the zone sums are taken over
/// exact per-row intervals (refinement_sums.hpp, the same bits as a per-pixel test). No allocation.
#include <cstddef>
#include <cstdint>

#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "vision/ccc.hpp"
#include "vision/error.hpp"
#include "vision/luma.hpp"
#include "vision/pairing.hpp"
#include "vision/params.hpp"

namespace arreg::vision {

struct RefinementInput {
  LumaView image;
  const IVector<CccCandidate>* candidates = nullptr;
  const Params* params = nullptr;
  /// The candidates are seeds (frontend/roi_seeds.hpp: a predicted centre and the last frame's grey area), not mask
  /// candidates: the first pass (which only places and scales the window) is skipped unless the precise pass moves
  /// the centre by more than max(1/4 px, r2 / 24), when it is run once more around its result.
  bool seeds = false;
  /// Candidates [precise, end) take the placing pass only (the frame budget's coarse tier,
  /// refinement_budget.hpp): its centre, from at least 12 rows a zone in the mask's window, not rescaled.
  std::size_t precise = SIZE_MAX;
};

struct RefinementOutput {
  IVector<Ccc>* cccs = nullptr;  ///< caller-owned; cleared, then one entry per accepted candidate
  uint32_t rejected = 0;         ///< candidates dropped this frame
  uint32_t recentred = 0;        ///< seeds whose precise pass ran twice (RefinementInput::seeds)
  uint32_t coarse = 0;           ///< candidates that took the placing pass only (RefinementInput::precise)
};

/// Errors: kBadInput (null pointers, empty image); kOutputOverflow when `cccs` fills up (the rest are counted in
/// its overflowCount()). Allowed in the frame loop.
Status<VisionError> run(const RefinementInput& in, RefinementOutput& out);

}  // namespace arreg::vision
