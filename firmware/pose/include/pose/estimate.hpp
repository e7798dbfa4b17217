#pragma once
/// @file estimate.hpp
/// The whole pose computation for one 5-point target, scalar-generic: undistort the five measured centres,
/// Hung-Yeh-Harwood from the four corners, the flipped second hypothesis, refine both over all five points, keep
/// the better. The firmware's PoseEstimator runs it on Q32; the tests run the same code on the floating-point
/// reference scalar and compare. Allocation free, bounded (2 x maxIterations evaluations of 5 points plus
/// 5 x undistortIterations), allowed in the frame loop.
///
/// Reported figures:
/// - rms*Px: sqrt(sum_i |e_i|^2 / 5), e_i the 2-D error of point i in ideal (undistorted) pixels.
/// - ambiguity: (rmsBest + 2^-10) / (rmsSecond + 2^-10) in (0, 1]; 2^-10 px keeps it defined for noise-free
///   data. Near 1: both hypotheses explain the image equally well (small or face-on target: the tilt's sign is
///   not determined by the data; when both converged to the same pose this is harmless). Near 0: the second
///   hypothesis is clearly worse. Exactly 0 when no second hypothesis exists (target seen edge-on, or the flipped
///   start failed).
#include <array>

#include "pose/planar_pose.hpp"
#include "pose/refine.hpp"

namespace arreg::pose {

template <typename S>
struct PoseProblem {
  std::array<Vec2<S>, 5> modelMm;  ///< P0..P4 on the plane z = 0, mm
  std::array<Vec2<S>, 5> pixels;   ///< measured centres of P0..P4, px (distorted, as in the image)
  Pinhole<S> camera;
  Distortion<S> distortion;
  bool distorted = false;  ///< false: skip undistortion
  int undistortIterations = 10;
  RefineLimits refine;
};

enum class EstimateStatus { kOk, kDegenerate, kBehindCamera };

template <typename S>
struct PoseSolution {
  Pose<S> best;
  Pose<S> second;  ///< the other hypothesis after refinement (valid when hasSecond)
  bool hasSecond = false;
  bool flipWins = false;  ///< the flipped start gave the better fit
  S rmsBestPx = S(0);
  S rmsSecondPx = S(0);
  S ambiguity = S(0);
  int iterations = 0;              ///< refinement iterations, both hypotheses together
  std::array<Vec2<S>, 5> idealPx;  ///< the undistorted centres the refinement fitted
};

/// Undistorted ("ideal") pixel positions of the measured centres.
template <typename S>
std::array<Vec2<S>, 5> idealPixels(const PoseProblem<S>& pr, std::array<Vec2<S>, 5>& normalised) {
  std::array<Vec2<S>, 5> ideal;
  const Pinhole<S>& c = pr.camera;
  for (int i = 0; i < 5; ++i) {
    Vec2<S> n((pr.pixels[i].x() - c.cx) / c.fx, (pr.pixels[i].y() - c.cy) / c.fy);
    if (pr.distorted) n = undistortNormalised<S>(n, pr.distortion, pr.undistortIterations);
    normalised[i] = n;
    ideal[i] = Vec2<S>(c.fx * n.x() + c.cx, c.fy * n.y() + c.cy);
  }
  return ideal;
}

template <typename S>
S rmsFromCost(S costPx2) {
  return sqrtOf<S>(costPx2 / S(5));
}

template <typename S>
EstimateStatus estimatePlanarPose(const PoseProblem<S>& pr, PoseSolution<S>& out) {
  std::array<Vec2<S>, 5> normalised;
  out.idealPx = idealPixels<S>(pr, normalised);
  const std::array<Vec2<S>, 4> corners = {pr.modelMm[0], pr.modelMm[1], pr.modelMm[2], pr.modelMm[3]};
  const std::array<Vec2<S>, 4> cornersNorm = {normalised[0], normalised[1], normalised[2], normalised[3]};
  Pose<S> first;
  if (!hungYehHarwood<S>(corners, cornersNorm, first)) return EstimateStatus::kDegenerate;
  const Vec2<S> centre = (corners[0] + corners[1] + corners[2] + corners[3]) / S(4);
  Pose<S> flipped;
  const bool haveFlip = flipHypothesis<S>(first, centre, flipped);

  const RefineReport<S> r1 = refinePose<S, 5>(pr.modelMm, out.idealPx, pr.camera, pr.refine, first);
  if (!r1.ok) return EstimateStatus::kBehindCamera;
  RefineReport<S> r2;
  if (haveFlip) r2 = refinePose<S, 5>(pr.modelMm, out.idealPx, pr.camera, pr.refine, flipped);
  out.iterations = r1.iterations + r2.iterations;
  out.hasSecond = r2.ok;
  const bool flipWins = r2.ok && r2.costPx2 < r1.costPx2;
  out.flipWins = flipWins;
  out.best = flipWins ? flipped : first;
  out.rmsBestPx = rmsFromCost<S>(flipWins ? r2.costPx2 : r1.costPx2);
  if (r2.ok) {
    out.second = flipWins ? first : flipped;
    out.rmsSecondPx = rmsFromCost<S>(flipWins ? r1.costPx2 : r2.costPx2);
    const S floor = ratio<S>(1, 1 << 10);
    out.ambiguity = (out.rmsBestPx + floor) / (out.rmsSecondPx + floor);
  } else {
    out.rmsSecondPx = S(0);
    out.ambiguity = S(0);
  }
  return EstimateStatus::kOk;
}

/// Tracking mode's warm start: the refinement alone from `start` (undistortion, then Levenberg-Marquardt over the
/// five points); `out.best` and `out.rmsBestPx` are set, no second hypothesis.
template <typename S>
EstimateStatus refineFromStart(const PoseProblem<S>& pr, const Pose<S>& start, PoseSolution<S>& out) {
  std::array<Vec2<S>, 5> normalised;
  out.idealPx = idealPixels<S>(pr, normalised);
  out.best = start;
  const RefineReport<S> r = refinePose<S, 5>(pr.modelMm, out.idealPx, pr.camera, pr.refine, out.best);
  if (!r.ok) return EstimateStatus::kBehindCamera;
  out.iterations = r.iterations;
  out.hasSecond = out.flipWins = false;
  out.rmsBestPx = rmsFromCost<S>(r.costPx2);
  out.rmsSecondPx = out.ambiguity = S(0);
  return EstimateStatus::kOk;
}

}  // namespace arreg::pose
