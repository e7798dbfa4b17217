#include "pose/pose_estimator.hpp"

#include "core/fixed_eigen.hpp"
#include "pose/estimate.hpp"

namespace arreg::pose {
namespace {

static_assert(limits::kPoseHypotheses == 2, "estimatePlanarPose refines the closed-form pose and its flip");

Vec2<Q32> vec(const Point2& p) { return Vec2<Q32>(p.x, p.y); }

PoseProblem<Q32> makeProblem(const target::TargetMatch& match, const PatternModel& pattern, const CameraIntrinsics& cam,
                             const PoseParams& params) {
  PoseProblem<Q32> pr;
  for (int i = 0; i < 5; ++i) {
    pr.modelMm[i] = vec(pattern.pointsMm[i]);
    pr.pixels[i] = vec(match.pointsPx[i]);
  }
  pr.camera = Pinhole<Q32>{cam.fx, cam.fy, cam.cx, cam.cy};
  pr.distortion = Distortion<Q32>{cam.k1, cam.k2, cam.p1, cam.p2, cam.k3};
  pr.distorted = cam.hasDistortion();
  pr.undistortIterations = params.undistortIterations;
  pr.refine.maxIterations = params.maxIterations;
  return pr;
}

void fill(const PoseSolution<Q32>& sol, TargetPose& out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.R[r][c] = sol.best.R(r, c);
    out.tMm[r] = sol.best.t(r);
  }
  out.reprojRmsPx = sol.rmsBestPx;
  out.secondRmsPx = sol.rmsSecondPx;
  out.ambiguity = sol.ambiguity;
  out.iterations = uint8_t(sol.iterations);
}

Pose<Q32> poseOf(const TargetPose& p) {
  Pose<Q32> q;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) q.R(r, c) = p.R[r][c];
    q.t(r) = p.tMm[r];
  }
  return q;
}

int clampInt(int v, int hi) { return v < 1 ? 1 : (v > hi ? hi : v); }

}  // namespace

PoseEstimator::PoseEstimator(const PoseParams& params) : params_(params) {
  params_.maxIterations = clampInt(params_.maxIterations, limits::kMaxPoseIterations);
  params_.undistortIterations = clampInt(params_.undistortIterations, limits::kMaxUndistortIterations);
}

Status<PoseError> PoseEstimator::run(const target::TargetMatch& match, const TargetModel& model,
                                     const CameraIntrinsics& camera, TargetPose& out) {
  return run(match, model, camera, nullptr, out);
}

Status<PoseError> PoseEstimator::run(const target::TargetMatch& match, const TargetModel& model,
                                     const CameraIntrinsics& camera, const TargetPose* prior, TargetPose& out) {
  ++stats_.runs;
  if (match.patternIndex >= model.patterns.size()) return ++stats_.failures, PoseError::kBadPattern;
  if (!(camera.fx > Q32()) || !(camera.fy > Q32())) return ++stats_.failures, PoseError::kBadIntrinsics;
  const PatternModel& pattern = model.patterns[match.patternIndex];
  out.patternIndex = match.patternIndex;
  out.id = pattern.id;
  out.pointsPx = match.pointsPx;
  const PoseProblem<Q32> problem = makeProblem(match, pattern, camera, params_);
  PoseSolution<Q32> sol;
  if (params_.warmStart && prior != nullptr && prior->patternIndex == match.patternIndex) {
    if (refineFromStart<Q32>(problem, poseOf(*prior), sol) == EstimateStatus::kOk &&
        !(sol.rmsBestPx > params_.maxReprojRmsPx)) {
      const Q32 ambiguity = prior->ambiguity, secondRms = prior->secondRmsPx;  // prior may alias out
      fill(sol, out);
      out.ambiguity = ambiguity;
      out.secondRmsPx = secondRms;
      ++stats_.warmStarts;
      return Status<PoseError>::ok();
    }
    ++stats_.warmFallbacks;
  }
  const EstimateStatus st = estimatePlanarPose<Q32>(problem, sol);
  if (st == EstimateStatus::kDegenerate) return ++stats_.failures, PoseError::kDegenerate;
  if (st == EstimateStatus::kBehindCamera) return ++stats_.failures, PoseError::kBehindCamera;
  fill(sol, out);
  if (sol.flipWins) ++stats_.flipChosen;
  if (out.reprojRmsPx > params_.maxReprojRmsPx) {
    ++stats_.reprojectionRejected;
    return ++stats_.failures, PoseError::kReprojection;
  }
  return Status<PoseError>::ok();
}

}  // namespace arreg::pose
