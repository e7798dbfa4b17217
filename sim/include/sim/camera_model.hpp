#pragma once

#include <Eigen/Core>

namespace arreg::sim {

/// Pinhole camera with OpenCV's radial-tangential (k1, k2, p1, p2, k3) distortion.
///
/// Pixel centres sit at integer coordinates (OpenCV convention): pixel (u, v) covers
/// [u - 0.5, u + 0.5] x [v - 0.5, v + 0.5]. Camera frame: x right, y down, z forward, millimetres.
struct CameraModel {
  int width = 640;    ///< image width, pixels
  int height = 480;   ///< image height, pixels
  double fx = 600.0;  ///< focal length, pixels
  double fy = 600.0;  ///< focal length, pixels
  double cx = 319.5;  ///< principal point, pixels
  double cy = 239.5;  ///< principal point, pixels
  double k1 = 0.0;    ///< radial distortion, r^2 term
  double k2 = 0.0;    ///< radial distortion, r^4 term
  double p1 = 0.0;    ///< tangential distortion
  double p2 = 0.0;    ///< tangential distortion
  double k3 = 0.0;    ///< radial distortion, r^6 term

  /// True if any distortion coefficient is non-zero.
  bool hasDistortion() const;

  /// Applies the distortion to normalized image coordinates (x/z, y/z); returns distorted normalized coords.
  Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xn) const;

  /// Jacobian d(distortNormalized)/d(xn) at xn.
  Eigen::Matrix2d distortJacobian(const Eigen::Vector2d& xn) const;

  /// Distorts normalized coords and maps them through the intrinsics; returns pixels.
  Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& xn) const;

  /// Projects a camera-frame point (mm, z > 0 expected) to pixels, with distortion.
  Eigen::Vector2d project(const Eigen::Vector3d& Xcam) const;

  /// Inverts normalizedToPixel: pixel -> undistorted normalized coords (x/z, y/z).
  /// Newton iteration on the distortion model, converged to ~1e-15; exact when there is no distortion.
  Eigen::Vector2d undistortPixel(Eigen::Vector2d px) const;
};

}  // namespace arreg::sim
