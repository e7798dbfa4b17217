#pragma once
/// @file recogniser.hpp
/// 5-point target recognition and identification (paper §3.2): from the white CCCs of a frame, find every
/// rectangle-plus-side-point pattern of the target model and say which pattern (A, B, ...) it is.
///
/// Search (bounded: at most limits::kMaxTargetCccs CCCs, C(24,3) triples, limits::kMaxColinearTriples of them
/// searched further, each against at most C(21,2) corner pairs):
/// 1. keep the white CCCs whose inner/outer radius ratio fits the ring (±ringRatioTol), sorted by a total order
///    (contrast, radius, position) so the result never depends on the input order; beyond the cap the weakest
///    are dropped and counted;
/// 2. every triple is tested for colinearity in exact integer arithmetic on the Q16 centres; the two farthest
///    apart are the side's corners, the third must lie between them (the fifth point P4);
/// 3. every pair of other CCCs on one side of that line, far enough from it, completes the quadrilateral; the side
///    they lie on fixes which end is P0 (the model's turning sense, P0 -> P1 -> P2, is kept by the camera, image
///    y down like the model's y), and convexity with that sense decides which of the pair is P2;
/// 4. the homography from the unit square to the four corners maps P4 back to projective coordinates (u, v) on
///    the square, which are perspective-invariant: u is its place along P0 -> P1 (0.625 for A, 0.375 for B), v
///    its distance off the side (0). The nearest pattern within sideTolU / sideTolV is the identification;
/// 5. the five radii must agree with perspective: each ring's measured radius against the one the homography
///    predicts there (its local area scale times the ring's model area: r^2 = |det dH(u,v)| R^2 / A_model, within
///    a factor ringScaleTol), and r_i times the depth factor w_i constant across the five (max/min <=
///    radiusSpread);
/// 6. candidates sharing a CCC are resolved by score (|du| + |dv|), best first; the losers are kept as
///    alternates() so that the app can fall back on one when the winner's pose does not verify (an impostor
///    made of a target's side plus two clutter rings can out-score the true target under lens distortion).
/// Rejections are counted per reason in RecogniserStats. Lifecycle: construct once (holds its scratch
/// buffers, no allocation), then run() once per frame; run() is allowed in the frame loop.
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "target/projective.hpp"
#include "vision/ccc.hpp"

namespace arreg::target {

enum class TargetError : uint8_t {
  kBadModel,   ///< no pattern, a degenerate pattern, or patterns of opposite turning sense
  kNoTarget,   ///< no complete 5-point target in the frame (the normal "not in view" outcome)
  kOutputFull  ///< more targets than the output vector holds; the best ones were stored (counted there)
};

/// One recognised target: which pattern, and its five centres in model order.
struct TargetMatch {
  uint8_t patternIndex = 0;            ///< index into TargetModel::patterns
  std::array<Point2, 5> pointsPx{};    ///< P0..P4 measured centres, px (Q32, exact copies of the CCCs' Q16)
  std::array<Q16, 5> outerRadiusPx{};  ///< their ring radii, px
  Q32 sideU;                           ///< P4's projective coordinate along P0 -> P1 (0 at P0, 1 at P1)
  Q32 sideV;                           ///< P4's projective coordinate off the side (0 on it, 1 at P3)
  Q32 score;                           ///< |sideU - model| + |sideV - model|; lower is better
  uint32_t cccMask = 0;                ///< which CCCs it uses (bits of the frame's ranked list): overlap tests only
};

/// All tolerances of the recogniser, in one place (WhyCon style). Units in the names.
struct RecogniserParams {
  /// Colinearity: the middle CCC may lie this far off the chord of the two ends...
  Q16 colinearTolPx = Q16::fromRatio(3, 2);
  /// ...or this fraction of the chord length, whichever is larger (lens bending grows with it: a 300 px side near
  /// the corner of a k1 = -0.25 lens sags by about 2 px). 1/40 let random clutter through far too often.
  Q32 colinearTolRel = Q32::fromRatio(1, 100);
  /// P4 must lie between the ends, at least this fraction of the chord from either.
  Q32 middleMarginRel = Q32::fromRatio(1, 10);
  /// The other two corners must be at least this fraction of the chord length off the line...
  Q32 cornerOffsetRel = Q32::fromRatio(1, 10);
  /// ...and at most this many chord lengths (the model's 100/160 = 0.63, foreshortened by up to 1/cos 65 deg =
  /// 2.4 and stretched by perspective: 3 is generous).
  Q32 cornerOffsetMaxRel = Q32::fromInt(3);
  /// The two corners' distances from the line may differ by at most this factor (perspective makes the far
  /// side converge: at 65 degrees of tilt and 300 mm, 2x).
  Q32 cornerOffsetRatioMax = Q32::fromInt(3);
  /// Tolerance on P4's projective coordinate u along the side against the pattern's (A and B are 0.25 apart):
  /// 0.05 of a 160 mm side is 8 mm, against centroid noise and bias of well below 1 mm.
  Q32 sideTolU = Q32::fromRatio(5, 100);
  /// Tolerance on its coordinate v off the side (in units of the rectangle's height, 100 mm: 3 mm).
  Q32 sideTolV = Q32::fromRatio(3, 100);
  /// Relative tolerance on each CCC's inner/outer radius ratio against the model's (skipped when a radius is 0).
  Q32 ringRatioTol = Q32::fromRatio(35, 100);
  /// Largest max/min of r_i * w_i over the five CCCs (perspective radius consistency; skipped when a radius is 0).
  Q32 radiusSpread = Q32::fromRatio(3, 2);
  /// Side length over ring radius (outer), as a factor either way around the model's (160 / 12 = 13.3 for the
  /// default target): foreshortening moves it by 1/sqrt(cos 65 deg) = 1.54 either way, perspective and radius
  /// bias a little more. A cheap first filter on colinear triples, before any corner pair is tried.
  Q32 sideToRingTol = Q32::fromRatio(5, 2);
  /// Largest max/min of the outer radii of a side's three CCCs, and of a corner's radius against their mean:
  /// depth varies by 1.6x along a 160 mm side tilted 65 degrees at 300 mm.
  Q32 radiusRatioMax = Q32::fromRatio(9, 4);
  /// Largest factor between a ring's measured radius and the homography's prediction (either way). The front end
  /// reports the mean radius of an ellipse, the prediction is the geometric mean of its axes: 10 % apart at 65
  /// degrees of tilt; 1.5 leaves room for blur and thresholding. Skipped when a radius is 0.
  Q32 ringScaleTol = Q32::fromRatio(3, 2);
};

/// Counters of the last run() (reset at its start), one per rejection reason (PX4 style).
struct RecogniserStats {
  uint32_t whiteCccs = 0;     ///< white CCCs in the input
  uint32_t outOfRange = 0;    ///< white CCCs beyond +-4096 px or with negative radii (front-end error)
  uint32_t ringRejected = 0;  ///< white CCCs whose radius ratio does not fit the ring
  uint32_t cccsDropped = 0;   ///< beyond kMaxTargetCccs (the cap was hit when > 0)
  uint32_t triplesTested = 0;
  uint32_t tripleRadiiRejected = 0;  ///< ring sizes unequal (tested first), or not to a colinear side's scale
  uint32_t colinearTriples = 0;      ///< triples that passed colinearity and radii (including those beyond the cap)
  bool tripleCapHit = false;         ///< more than kMaxColinearTriples colinear triples: search stopped there
  uint32_t pairsTested = 0;          ///< pairs of plausible corners (ring size and offset fit the side)
  uint32_t quadsTested = 0;      ///< convex quadrilaterals whose homography was taken (including the one past the cap)
  bool quadCapHit = false;       ///< more than kMaxQuadTests quadrilaterals: search stopped there
  bool candidateCapHit = false;  ///< kMaxTargetCandidates full and one more found: search stopped there
  uint32_t sideRejected = 0;     ///< corner too close to the line or too far, or a pair not on one side of it
  uint32_t pairRadiiRejected = 0;  ///< a corner's ring size unlike the side's
  uint32_t convexRejected = 0;     ///< no convex quadrilateral with the model's turning sense
  uint32_t patternRejected = 0;    ///< P4 matches no pattern's place on the side (u, v)
  uint32_t radiusRejected = 0;     ///< radii inconsistent with each other under perspective (r_i w_i)
  uint32_t scaleRejected = 0;      ///< a ring's size does not fit the quadrilateral's (clutter at the wrong scale)
  uint32_t candidatesDropped = 0;  ///< beyond kMaxTargetCandidates
  uint32_t overlapsRejected = 0;   ///< candidates sharing a CCC with a better one
};

class Recogniser {
 public:
  explicit Recogniser(const RecogniserParams& params = {}) : params_(params) {}

  /// Finds every target of `model` among `cccs` (black ones ignored) and appends them to `out` (cleared first),
  /// sorted by pattern index, then P0 (y, x). Returns kNoTarget when none, kOutputFull when `out` overflowed (it
  /// then holds the best ones), kBadModel for an unusable model. The result never depends on the order of `cccs`
  /// as long as the CCC cap is not hit (and then only through which of equally ranked CCCs are kept).
  Status<TargetError> run(const IVector<vision::Ccc>& cccs, const TargetModel& model, IVector<TargetMatch>& out);

  const RecogniserStats& stats() const { return stats_; }
  /// Candidates of the last run() that lost to a better-scoring overlapping one, best score first (at most
  /// kMaxTargetCandidates). Each overlaps (cccMask) at least one match of run()'s output.
  const IVector<TargetMatch>& alternates() const { return alternates_; }
  const RecogniserParams& params() const { return params_; }

  /// Projective coordinates of a pattern's P4 in the unit-square frame of its corners, and the turning sense.
  struct PatternFrame {
    Q32 u, v;
    int sense = 0;      ///< sign of (P1 - P0) x (P2 - P1): +1 clockwise on screen (y down), -1 the other way
    Q32 ringAreaRatio;  ///< outer ring radius^2 / area of the corners' parallelogram (both mm^2)
  };

 private:
  struct Candidate {
    TargetMatch match;
    std::array<uint8_t, 5> ccc{};  ///< indices into cccs_
  };

  bool preparePatterns(const TargetModel& model);
  void collectCccs(const IVector<vision::Ccc>& cccs, const TargetModel& model);
  void searchTriples();
  bool colinear(int e0, int mid, int e1, int64_t len2) const;
  bool radiiAlike(int64_t r0, int64_t r1) const;
  void preparePairTables();
  bool searchTriple(int i, int j, int k);
  struct Corner {
    int index;     ///< into cccs_
    int64_t s;     ///< signed offset from the side's line: cross(P0, P1, corner), Q16 raw squared
    int64_t absS;  ///< |s| (< 2^60)
    int sign;      ///< of s
    /// absS x cornerOffsetRatioMax, saturated at INT64_MAX (which is above every absS, so the pair test's compares
    /// with it are the exact product's)
    int64_t absSTimesRatio;
    int64_t x, y;    ///< the corner's centre, Q16 raw
    UCornerTerms u;  ///< its terms of P4's u estimate, in the frame its offset's sign gives (P0 = e0 or e1)
  };
  std::size_t sideCorners(int e0, int mid, int e1, std::array<Corner, limits::kMaxTargetCccs>& out);
  bool sideToRingFits(int e0, int mid, int e1, int64_t len2) const;
  void searchPairs(int e0, int mid, int e1);
  bool uFitsAnyPattern(Q32 u) const;
  bool p0ScaleFitsSomePattern(int i0, const SquareHomography& hom) const;
  int bestPattern(const Point2& uv, Q32& bestScore) const;
  bool homographyAtScale(int i0, const std::array<Point2, 4>& quad, SquareHomography& hom);
  void tryQuad(const std::array<int, 5>& idx, const UCornerTerms& u2, const UCornerTerms& u3);
  bool radiiFit(const std::array<int, 5>& idx, const std::array<Point2, 5>& local, const SquareHomography& hom,
                const Point2& uv, const PatternFrame& pattern);
  void resolve(IVector<TargetMatch>& out);

  RecogniserParams params_;
  RecogniserStats stats_;
  StaticVector<vision::Ccc, limits::kMaxTargetCccs> cccs_;
  StaticVector<PatternFrame, limits::kMaxPatterns> patterns_;
  StaticVector<Candidate, limits::kMaxTargetCandidates> candidates_;
  StaticVector<TargetMatch, limits::kMaxTargetCandidates> alternates_;
  std::array<std::array<int64_t, limits::kMaxTargetCccs>, limits::kMaxTargetCccs> dist2_{};  ///< Q16 raw squared
  std::array<uint32_t, limits::kMaxTargetCccs> alike_{};  ///< bit j of alike_[i]: radii i, j alike
  std::array<Q32, limits::kMaxTargetCccs> measured2_{};   ///< (outer radius / 64 px)^2 per CCC, for radiiFit
  int sense_ = 0;
  /// Each pattern's u window widened by kUPrefilterMargin: the division-free rejection before the homography.
  std::array<Q32, limits::kMaxPatterns> uLo_{}, uHi_{};
  Q32 sideToRing2Lo_, sideToRing2Hi_;  ///< bounds on (side length / ring radius)^2 over the patterns
  int64_t colinearRelDen_ = 100;       ///< 1 / params_.colinearTolRel, once per run
};

}  // namespace arreg::target
