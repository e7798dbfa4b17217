#pragma once
/// @file params.hpp
/// Every tolerance of the CCC front end in one struct (WhyCon style), with the defaults documented where they are
/// declared. The fields marked "derived" follow from the target's ring radii: call `Params::forGeometry` whenever
/// the target changes (cheap, no allocation, allowed in the frame loop).
#include <cstdint>

#include "core/fixed.hpp"
#include "core/geometry.hpp"

namespace arreg::vision {

enum class ThresholdMode : uint8_t {
  kLocalTiles,   ///< AprilTag style: per-tile (min+max)/2 over the 3x3 tile neighbourhood (the default)
  kGlobalFixed,  ///< the paper's baseline: one threshold `globalThreshold` for the whole frame
};

struct Params {
  // ---- threshold ----
  ThresholdMode thresholdMode = ThresholdMode::kLocalTiles;
  /// kGlobalFixed: pixel is white when grey > globalThreshold.
  uint8_t globalThreshold = 127;
  /// kLocalTiles: a 3x3 tile neighbourhood whose max - min (of 2x2 pixel means) is below this is 'no-edge' and
  /// takes the threshold of the nearest tile that has contrast. 24: noise of sigma 6 grey levels spans ~19 levels
  /// in the 576 2x2 means of a 48x48 neighbourhood (+-3.2 sigma of sigma/2), and a CCC at 1/5 of full contrast
  /// (~40 levels) still counts as an edge.
  uint8_t minTileContrast = 24;
  /// ... and whose max - min is below this percentage of its max is 'no-edge' too: a smooth illumination gradient
  /// (11% over 48 px in tests/unit/threshold_test.cpp, far steeper than real light) plus noise must not count as an
  /// edge, while a CCC (albedo ratio ~10:1, range/max ~ 0.9; ~0.5 when small and blurred) always does.
  uint8_t minTileContrastPercent = 25;
  /// ... and whose max - min is below noiseFloorFactor times the frame's noise floor (the lower quartile of the
  /// single tiles' max - min, i.e. what noise plus illumination slope do to a uniform 16x16 tile) is 'no-edge' too.
  /// 3: a 48x48 neighbourhood spans ~1.3x the noise range of one tile and 3x its slope; a CCC's range is several
  /// times either.
  uint8_t noiseFloorFactor = 3;
  /// kLocalTiles: also write the two kind-biased masks (threshold.hpp) and pair on them (FrontEnd).
  bool kindBiasedMasks = true;
  /// Threshold of the white-CCC mask, percent of the neighbourhood range above its min: 60 keeps a blurred 1-1.5
  /// px dark ring (40-60% of the contrast) black while the centre disc's peak (~75%) stays white.
  uint8_t whiteCccThresholdPercent = 60;
  /// Threshold of the black-CCC mask: the mirror image, 40.
  uint8_t blackCccThresholdPercent = 40;

  // ---- morphology (square structuring element of side n; 0 or 1 = off) ----
  /// Opening (erode then dilate) element side: removes white regions that hold no n x n white square.
  /// Closing (dilate then erode) element side: removes black regions that hold no n x n black square.
  /// Default 0 (off) for both, unlike the paper's 3x3: every closing breaks the black ring of a small or tilted
  /// white CCC where it is thinner than the element (and every opening a black CCC's white ring), and the pairing
  /// and grey tests reject the specks these filters are for anyway. Measured on 80 golden frames
  /// (tests/golden/ccc_accuracy_test.cpp scenes, r2 >= 5 px): recall 94% off, 89% with 2x2, 54% with 3x3.
  /// 3 reproduces the paper; 2 is a 2x2 element; n > 3 repeats 3x3 steps.
  uint8_t openSize = 0;
  uint8_t closeSize = 0;

  // ---- pairing ----
  /// Smallest centre component, px. 4: a centre disc of r1 ~ 1.2 px (ring r2 ~ 2.5 px) is the least worth trying.
  int32_t minCentreAreaPx = 4;
  /// Holes smaller than this are noise and do not count against a ring having exactly one hole, px.
  int32_t minHoleAreaPx = 3;
  /// derived: (r1/r2)^2, the centre disc's share of the filled outer disc (0.25 for the default 6/12 mm target).
  Q16 areaRatio = Q16::fromRatio(1, 4);
  /// Accepted measured r1/r2 = sqrt(centre area / filled area) (mask areas): r1/r2 +- (radiusRatioTolerance +
  /// radiusRatioTolPx / r2). A blur of sigma 1.5 px moves the mid-level contour of a 2.5 px wide ring or disc by up
  /// to ~0.7 px, which at r2 = 5 px moves 2.5/5 to anywhere in 0.25..0.75; the pixel term covers that, and the
  /// refinement's contrast calibration (`contrastScaleMin/Max`, from blur-invariant grey sums) rejects what it lets
  /// through, e.g. a small 'O' glyph (~0.77). 1.25 px rather than 1: a small white centre whose blurred peak stays
  /// at ~75% of the contrast shrinks further (golden frame 48: 4 px of 99 at r2 = 5.6 px, ratio 0.20).
  Q16 radiusRatioTolerance = Q16::fromRatio(12, 100);
  Q16 radiusRatioTolPx = Q16::fromRatio(5, 4);
  /// Centroids of centre and ring (mask) may differ by centreTolPx + centreTolRel * r2 (px). The perspective
  /// offset between them is k r2^2 with k r2 ~ 0.03 at 65 deg tilt (0.6 px at r2 = 20 px, 260 mm: see
  /// tests/unit/refinement_test.cpp); binarisation of small blurred rings adds up to ~1 px (hence 1.25 px).
  /// The sim's eccentric rings (disc offset 40-50% of the hole radius, often merged with the ring) differ by
  /// >= 0.1 r2; the grey concentricity test of the refinement (concentricTol*) rejects those that pass here.
  Q16 centreTolPx = Q16::fromRatio(5, 4);
  Q16 centreTolRel = Q16::fromRatio(4, 100);
  /// Ring shape consistency: the centre's and the filled outer region's normalised second moments
  /// (covariance / trace) may differ by this (entrywise, max of |dxx - dyy|/2 and |dxy|) plus shapeTolPx / r1
  /// (r1 from the centre's area), because pixelisation disturbs small centres: a 6-pixel 2x3 centre differs from a
  /// disc by 0.23. Concentric circles seen in perspective give the same ellipse shape.
  Q16 shapeTol = Q16::fromRatio(6, 100);
  Q16 shapeTolPx = Q16::fromRatio(6, 10);
  /// The filled region's area over that of the ellipse with its second moments (4 pi sqrt(det Cov)) must lie in
  /// [1 - ellipseFillTol, 1 + ellipseFillTol]: 1 for an ellipse (pixelised r2 = 5 px discs stay within 4%), 0.95
  /// for a square, 0.82 for the plus-shaped ring that the four cells around a checkerboard cell form.
  Q16 ellipseFillTol = Q16::fromRatio(8, 100);
  /// Smallest minor/major axis ratio of the filled outer ellipse. The target is used up to 65 deg tilt from the
  /// optical axis; off-axis that is up to ~75 deg from the line of sight (the sim's PoseRanges::maxViewAngleDeg),
  /// i.e. an axis ratio down to cos(75 deg) ~ 0.26, less once blur and pixels thicken the minor axis less than the
  /// major one. 0.2 (cos 78 deg); 0.3 lost every CCC of a golden frame seen at 74 deg.
  Q16 minAxisRatio = Q16::fromRatio(2, 10);

  /// Label the kind-biased masks only in windows around the mid-level mask's suspects (bias_windows.hpp), not over
  /// the whole frame: the same candidates for every ring the windows cover, at about a third of the labelling.
  bool biasWindows = true;
  /// Suspects of bias_windows.hpp: mid-level components of at least this many pixels (noise specks are not: 6 is
  /// below half the arc of the smallest ring, r2 = 5 px; 10 lost a golden CCC, 3 found none more) ...
  int32_t minSuspectAreaPx = 6;
  /// ... as arcs (rings or broken rings of the other kind) up to this longer side, px: the rings that the mid-level
  /// threshold breaks are small (r2 <= ~6 px, blur sigma >= 1). 16: 12 lost one golden CCC, 24 found none more.
  int32_t maxArcSidePx = 16;
  /// ... and as blobs (regions that swallowed a CCC's ring) with a longer side in this range, px: a CCC of r2 >= 5 px
  /// with its surround spans >= 12 px; 48 holds two neighbouring small CCCs merged (golden frame 26).
  int32_t minBlobSidePx = 12;
  int32_t maxBlobSidePx = 48;

  /// Candidates of one kind from different masks whose centroids lie within mergeTolRel * r2 are one CCC
  /// (candidate_merge.hpp): distinct ones are >= 2 r2 apart, one CCC's centroids on two masks ~1 px.
  Q16 mergeTolRel = Q16::fromRatio(1, 2);

  // ---- refinement ----
  /// derived: r1/r2 (0.5 by default); sets the zones (in units of the outer ellipse, s = 1 at the ring's outer
  /// edge): centre-disc moments over s <= (1+rho)/2, ring moments over s <= 1 + (1-rho)/2 (a black CCC's black
  /// surround ends at s = 2 - rho), ring-colour level from s in [rho + (1-rho)/4, rho + 3(1-rho)/4], centre-colour
  /// level from s <= rho/2 and s in [1 + (1-rho)/4, 1 + 3(1-rho)/4].
  Q16 radiusRatio = Q16::fromRatio(1, 2);
  /// Apply the two-circle perspective correction (refinement.hpp); false reports the centre disc's grey centroid
  /// e1 (tests compare the two).
  bool correctPerspective = true;
  /// Grey levels between centre and ring below which a candidate is dropped in refinement.
  uint8_t minContrast = 10;
  /// Accepted contrast calibration mu (refinement.cpp, calibrateContrast): the ring level measured mid-ring over
  /// the true one. 1 for a sharp ring, down to ~0.4 for a 1.5 px wide ring under a blur of sigma 1.5 px; above 1
  /// only by noise. A ring of the wrong radius ratio ('O' glyph: ~4) falls outside.
  Q16 contrastScaleMin = Q16::fromRatio(30, 100);
  Q16 contrastScaleMax = Q16::fromRatio(135, 100);
  /// Grey concentricity: the ring and centre-disc grey centroids differ by the perspective offset k r2^2 only,
  /// <= concentricTolRel * r2 (k r2 <= ~0.03 at 65 deg, 300 mm) plus concentricTolPx for noise.
  Q16 concentricTolRel = Q16::fromRatio(4, 100);
  Q16 concentricTolPx = Q16::fromRatio(3, 10);
  /// The refined centre may move at most this fraction of r2 from the mask centroid, else the candidate is dropped.
  Q16 maxRefineShiftRel = Q16::fromRatio(1, 4);

  /// `base` with the derived fields set from the target's ring radii (inner < outer, both > 0; otherwise `base`
  /// unchanged).
  static Params forGeometry(const CccGeometry& geometry, const Params& base);
  /// The defaults with the derived fields set from `geometry`.
  static Params forGeometry(const CccGeometry& geometry);
};

inline Params Params::forGeometry(const CccGeometry& geometry, const Params& base) {
  Params p = base;
  if (geometry.innerRadiusMm.raw() <= 0 || geometry.outerRadiusMm <= geometry.innerRadiusMm) return p;
  const Q16 rho = (geometry.innerRadiusMm / geometry.outerRadiusMm).convert<16, int32_t>();
  p.radiusRatio = rho;
  p.areaRatio = rho * rho;
  return p;
}

inline Params Params::forGeometry(const CccGeometry& geometry) { return forGeometry(geometry, Params{}); }

}  // namespace arreg::vision
