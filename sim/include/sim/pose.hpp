#pragma once

#include "sim/camera_model.hpp"
#include "sim/rng.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace arreg::sim {

/// Rigid transform model -> camera: X_cam = R * X_model + t, millimetres.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  /// Maps a point on the model plane (x, y, 0), mm, to the camera frame, mm.
  Eigen::Vector3d apply(const Eigen::Vector2d& modelMm) const;
};

/// How a plate is seen: its model origin on the ray through centrePx at distanceMm, then rotated.
/// R = Rot(tilt about the in-plane axis at tiltAxisDeg from camera x) * Rot(roll about the plate normal).
/// Tilt is measured from the optical axis, so tilt 0 is fronto-parallel (circles stay circles without distortion).
struct ViewSpec {
  double distanceMm = 600.0;               ///< camera centre to model origin, mm
  Eigen::Vector2d centrePx{319.5, 239.5};  ///< pixel the model origin projects to
  double tiltDeg = 0.0;                    ///< angle between plate normal and optical axis, degrees
  double tiltAxisDeg = 0.0;                ///< direction of the tilt axis in the image plane, degrees
  double rollDeg = 0.0;                    ///< rotation about the plate normal, degrees
};

/// Builds the pose described by view for camera cam.
Pose lookAt(const CameraModel& cam, const ViewSpec& view);

/// Ranges for randomPose.
struct PoseRanges {
  double minDistanceMm = 300.0;
  double maxDistanceMm = 1500.0;
  double maxTiltDeg = 65.0;
  double marginPx = 8.0;        ///< every keep-in-frame point at least this far inside the image area
  double maxViewAngleDeg = 75;  ///< plate normal vs line of sight, so the plate is seen from the front
  int maxAttempts = 2000;
};

/// Samples distance, tilt, tilt axis, roll (any) and image position uniformly until every point of
/// keepInFrameMm (model plane, mm) projects inside the frame with the margin. nullopt after maxAttempts.
std::optional<Pose> randomPose(const CameraModel& cam, const std::vector<Eigen::Vector2d>& keepInFrameMm,
                               const PoseRanges& ranges, Rng& rng);

/// True if every model point projects in front of the camera and inside the image shrunk by marginPx.
bool pointsInFrame(const CameraModel& cam, const Pose& pose, const std::vector<Eigen::Vector2d>& modelMm,
                   double marginPx);

}  // namespace arreg::sim
