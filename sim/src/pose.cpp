#include "sim/pose.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace arreg::sim {
namespace {

double degToRad(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

Eigen::Vector3d Pose::apply(const Eigen::Vector2d& modelMm) const {
  return R * Eigen::Vector3d(modelMm.x(), modelMm.y(), 0.0) + t;
}

Pose lookAt(const CameraModel& cam, const ViewSpec& view) {
  const Eigen::Vector2d xn = cam.undistortPixel(view.centrePx);
  const Eigen::Vector3d ray = Eigen::Vector3d(xn.x(), xn.y(), 1.0).normalized();
  const double axisRad = degToRad(view.tiltAxisDeg);
  const Eigen::AngleAxisd tilt(degToRad(view.tiltDeg), Eigen::Vector3d(std::cos(axisRad), std::sin(axisRad), 0.0));
  const Eigen::AngleAxisd roll(degToRad(view.rollDeg), Eigen::Vector3d::UnitZ());
  Pose pose;
  pose.R = (tilt * roll).toRotationMatrix();
  pose.t = view.distanceMm * ray;
  return pose;
}

bool pointsInFrame(const CameraModel& cam, const Pose& pose, const std::vector<Eigen::Vector2d>& modelMm,
                   double marginPx) {
  const double lo = -0.5 + marginPx;
  const double hiX = cam.width - 0.5 - marginPx;
  const double hiY = cam.height - 0.5 - marginPx;
  for (const auto& p : modelMm) {
    const Eigen::Vector3d xc = pose.apply(p);
    if (xc.z() <= 1e-6) {
      return false;
    }
    const Eigen::Vector2d px = cam.project(xc);
    if (px.x() < lo || px.x() > hiX || px.y() < lo || px.y() > hiY) {
      return false;
    }
  }
  return true;
}

std::optional<Pose> randomPose(const CameraModel& cam, const std::vector<Eigen::Vector2d>& keepInFrameMm,
                               const PoseRanges& ranges, Rng& rng) {
  const double cosMaxView = std::cos(degToRad(ranges.maxViewAngleDeg));
  for (int attempt = 0; attempt < ranges.maxAttempts; ++attempt) {
    ViewSpec view;
    view.distanceMm = rng.uniform(ranges.minDistanceMm, ranges.maxDistanceMm);
    view.tiltDeg = rng.uniform(0.0, ranges.maxTiltDeg);
    view.tiltAxisDeg = rng.uniform(0.0, 360.0);
    view.rollDeg = rng.uniform(0.0, 360.0);
    view.centrePx = {rng.uniform(0.0, cam.width - 1.0), rng.uniform(0.0, cam.height - 1.0)};
    const Pose pose = lookAt(cam, view);
    // Seen from the front: the plate normal (+z of the model) must point away from the camera, like R = I.
    const double cosView = pose.R.col(2).dot(pose.t.normalized());
    if (cosView < cosMaxView) {
      continue;
    }
    if (pointsInFrame(cam, pose, keepInFrameMm, ranges.marginPx)) {
      return pose;
    }
  }
  return std::nullopt;
}

}  // namespace arreg::sim
