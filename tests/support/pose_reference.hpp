#pragma once
/// The floating-point reference: the firmware's scalar-generic pose math instantiated on double, fed with the
/// same (fixed-point) inputs as the Q32 PoseEstimator.
#include "pose/estimate.hpp"
#include "pose/pose_estimator.hpp"
#include "synth_target.hpp"

namespace arreg::test {

inline pose::PoseProblem<double> referenceProblem(const target::TargetMatch& m, const PatternModel& pat,
                                                  const CameraIntrinsics& c, const pose::PoseParams& params = {}) {
  pose::PoseProblem<double> pr;
  for (int i = 0; i < 5; ++i) {
    pr.modelMm[i] = {toDouble(pat.pointsMm[i].x), toDouble(pat.pointsMm[i].y)};
    pr.pixels[i] = {toDouble(m.pointsPx[i].x), toDouble(m.pointsPx[i].y)};
  }
  pr.camera = {toDouble(c.fx), toDouble(c.fy), toDouble(c.cx), toDouble(c.cy)};
  pr.distortion = {toDouble(c.k1), toDouble(c.k2), toDouble(c.p1), toDouble(c.p2), toDouble(c.k3)};
  pr.distorted = c.hasDistortion();
  pr.undistortIterations = params.undistortIterations;
  pr.refine.maxIterations = params.maxIterations;
  return pr;
}

/// A TargetMatch from projected pixel positions (quantised to Q16 like the front end's output).
inline target::TargetMatch matchFromPixels(const std::array<Eigen::Vector2d, 5>& px, uint8_t pattern) {
  target::TargetMatch m;
  m.patternIndex = pattern;
  for (int i = 0; i < 5; ++i)
    m.pointsPx[i] =
        Point2{fromDouble<Q16>(px[i].x()).convert<32, int64_t>(), fromDouble<Q16>(px[i].y()).convert<32, int64_t>()};
  return m;
}

inline Eigen::Matrix3d rotationOf(const pose::TargetPose& p) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = toDouble(p.R[i][j]);
  return r;
}
inline Eigen::Vector3d translationOf(const pose::TargetPose& p) {
  return {toDouble(p.tMm[0]), toDouble(p.tMm[1]), toDouble(p.tMm[2])};
}

}  // namespace arreg::test
