#pragma once
/// @file pose_estimator.hpp
/// The pose stage: one recognised target (five centres in model order) to its pose in the camera frame, in Q32.
/// The computation is the scalar-generic estimatePlanarPose (estimate.hpp) instantiated on Q32: undistortion of
/// the centres, Hung-Yeh-Harwood from the four corners, the flipped hypothesis, Levenberg-Marquardt over all five
/// points for both, the better one kept.
///
/// Q formats and ranges (all Q32 = Q31.32, step 2.3e-10): centres in px (< 2^15, exact copies of the CCCs' Q16);
/// normalised coordinates |x|, |y| < 4; R entries in [-1, 1]; t in mm, 300..5000 mm in use (< 20000 supported);
/// model points |X| < 5000 mm; the refinement's normal equations are Jacobi-scaled to [-1, 1] (refine.hpp).
/// Lifecycle: construct once with its parameters; run() allowed in the frame loop (no allocation, bounded:
/// 2 x maxIterations evaluations of 5 points, about 10 us on the host).
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "target/recogniser.hpp"

namespace arreg::pose {

enum class PoseError : uint8_t {
  kBadPattern,     ///< the match's pattern index is not in the model
  kBadIntrinsics,  ///< fx or fy not positive
  kDegenerate,     ///< corners (nearly) colinear in the model or the image
  kBehindCamera,   ///< the closed-form pose puts a point behind the camera
  kReprojection    ///< the best fit leaves more than maxReprojRmsPx: not this target (clutter); `out` is filled
};

/// A target's pose: X_cam = R X_model + t, camera x right, y down, z forward; model plane z = 0.
struct TargetPose {
  uint8_t patternIndex = 0;                        ///< index into TargetModel::patterns
  std::array<char, limits::kPatternIdChars> id{};  ///< a copy of the pattern's id
  std::array<Point2, 5> pointsPx{};                ///< P0..P4 as measured (distorted), px
  std::array<std::array<Q32, 3>, 3> R{};           ///< rotation, row-major R[row][col]
  std::array<Q32, 3> tMm{};                        ///< translation, mm
  Q32 reprojRmsPx;  ///< sqrt(mean over the 5 points of the squared 2-D error), ideal (undistorted) px
  Q32 ambiguity;    ///< (rmsBest + 2^-10) / (rmsSecond + 2^-10) in (0, 1]; near 1 = flip ambiguous; 0 = no second
  Q32 secondRmsPx;  ///< the other hypothesis' RMS, px (0 when none)
  uint8_t iterations = 0;  ///< refinement iterations, both hypotheses
};

struct PoseParams {
  int maxIterations = 10;        ///< LM iterations per hypothesis (<= limits::kMaxPoseIterations)
  int undistortIterations = 10;  ///< per centre (<= limits::kMaxUndistortIterations)
  /// Largest accepted RMS. True targets reproject at 0.01-0.1 px (rendered frames: front-end centres good to
  /// 0.05 px RMS; calibrated lens-model error adds ~0.1 px), so 0.5 px keeps a 5x margin. 1.5 px is too loose: a
  /// 5-CCC set of clutter and target rings fits at 1.0 px with the pose 76 degrees off (pipeline property test,
  /// seed 31337, scene 2118 of the aarch64-generated inputs).
  Q32 maxReprojRmsPx = Q32::fromRatio(1, 2);
  /// Tracking mode's warm start: given a prior pose of the same pattern (the previous frame's), refine it directly
  /// (no closed form, no flipped hypothesis) and keep it when it reprojects within maxReprojRmsPx; otherwise the
  /// full solve. About a quarter of the full solve's instructions. The result then depends on the prior: off, every
  /// pose is the full solve's (bit-identical whichever frames were tracked).
  bool warmStart = true;
};

/// Counters since construction.
struct PoseStats {
  uint32_t runs = 0;
  uint32_t failures = 0;  ///< any error returned
  uint32_t reprojectionRejected = 0;
  uint32_t flipChosen = 0;     ///< the flipped hypothesis fitted better than the closed-form one
  uint32_t warmStarts = 0;     ///< poses refined from a prior and kept
  uint32_t warmFallbacks = 0;  ///< priors whose refinement did not verify (the full solve ran)
};

class PoseEstimator {
 public:
  explicit PoseEstimator(const PoseParams& params = {});

  /// Pose of `match` (its pattern in `model`) seen by `camera`. On success `out` is complete; on kReprojection
  /// it is complete but should not be used as a pose; on other errors it is unspecified.
  Status<PoseError> run(const target::TargetMatch& match, const TargetModel& model, const CameraIntrinsics& camera,
                        TargetPose& out);
  /// The same with a prior (nullptr: none; used when PoseParams::warmStart and its pattern is the match's): the
  /// prior is refined over the five centres and kept when it verifies, with the prior's ambiguity and secondRmsPx
  /// (the flipped hypothesis is not re-solved); else the full solve.
  Status<PoseError> run(const target::TargetMatch& match, const TargetModel& model, const CameraIntrinsics& camera,
                        const TargetPose* prior, TargetPose& out);

  const PoseStats& stats() const { return stats_; }

 private:
  PoseParams params_;
  PoseStats stats_;
};

}  // namespace arreg::pose
