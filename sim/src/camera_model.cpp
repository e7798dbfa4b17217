#include "sim/camera_model.hpp"

#include <Eigen/LU>

namespace arreg::sim {

bool CameraModel::hasDistortion() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0 || k3 != 0.0; }

Eigen::Vector2d CameraModel::distortNormalized(const Eigen::Vector2d& xn) const {
  const double x = xn.x();
  const double y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Matrix2d CameraModel::distortJacobian(const Eigen::Vector2d& xn) const {
  const double x = xn.x();
  const double y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double dRadial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);  // d(radial)/d(r2)
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2.0 * x * x * dRadial + 2.0 * p1 * y + 6.0 * p2 * x;
  j(0, 1) = 2.0 * x * y * dRadial + 2.0 * p1 * x + 2.0 * p2 * y;
  j(1, 0) = 2.0 * x * y * dRadial + 2.0 * p1 * x + 2.0 * p2 * y;
  j(1, 1) = radial + 2.0 * y * y * dRadial + 6.0 * p1 * y + 2.0 * p2 * x;
  return j;
}

Eigen::Vector2d CameraModel::normalizedToPixel(const Eigen::Vector2d& xn) const {
  const Eigen::Vector2d xd = distortNormalized(xn);
  return {fx * xd.x() + cx, fy * xd.y() + cy};
}

Eigen::Vector2d CameraModel::project(const Eigen::Vector3d& Xcam) const {
  return normalizedToPixel(Eigen::Vector2d(Xcam.x() / Xcam.z(), Xcam.y() / Xcam.z()));
}

Eigen::Vector2d CameraModel::undistortPixel(Eigen::Vector2d px) const {
  const Eigen::Vector2d xd((px.x() - cx) / fx, (px.y() - cy) / fy);
  if (!hasDistortion()) {
    return xd;
  }
  // Newton on distort(x) = xd from x = xd. The residual is halved-step guarded so a strong model far off-axis
  // cannot diverge; 1e-15 in normalized units is ~1e-12 px at f = 1000 px.
  Eigen::Vector2d x = xd;
  Eigen::Vector2d res = distortNormalized(x) - xd;
  for (int it = 0; it < 50 && res.norm() > 1e-15; ++it) {
    const Eigen::Vector2d step = distortJacobian(x).lu().solve(res);
    double scale = 1.0;
    Eigen::Vector2d next = x - step;
    Eigen::Vector2d nextRes = distortNormalized(next) - xd;
    while (nextRes.norm() > res.norm() && scale > 1e-6) {
      scale *= 0.5;
      next = x - scale * step;
      nextRes = distortNormalized(next) - xd;
    }
    if (nextRes.norm() >= res.norm()) {
      break;  // no further progress possible in double precision
    }
    x = next;
    res = nextRes;
  }
  return x;
}

}  // namespace arreg::sim
