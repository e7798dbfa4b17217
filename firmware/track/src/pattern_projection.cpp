#include "track/pattern_projection.hpp"

namespace arreg::track {
namespace {

/// OpenCV's distortion of a normalised point (x, y).
Point2 distorted(const CameraIntrinsics& c, Q32 x, Q32 y) {
  if (!c.hasDistortion()) return {x, y};
  const Q32 xx = x * x, yy = y * y, xy = x * y, r2 = xx + yy, two = Q32::fromInt(2);
  const Q32 radial = Q32::fromInt(1) + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  return {x * radial + two * c.p1 * xy + c.p2 * (r2 + two * xx), y * radial + c.p1 * (r2 + two * yy) + two * c.p2 * xy};
}

}  // namespace

bool projectPattern(const PoseQ32& pose, const std::array<Point2, 5>& pointsMm, Q32 outerRadiusMm,
                    const CameraIntrinsics& camera, PatternHint& out) {
  for (std::size_t i = 0; i < 5; ++i) {
    std::array<Q32, 3> X;
    for (std::size_t r = 0; r < 3; ++r)
      X[r] = pose.R[r][0] * pointsMm[i].x + pose.R[r][1] * pointsMm[i].y + pose.tMm[r];
    if (X[2] < Q32::fromInt(1)) return false;
    const Q32 inv = Q32::fromInt(1) / X[2];
    const Point2 d = distorted(camera, X[0] * inv, X[1] * inv);
    out.pointsPx[i] = {camera.fx * d.x + camera.cx, camera.fy * d.y + camera.cy};
    out.outerRadiusPx[i] = (outerRadiusMm * camera.fx * inv).convert<16, int32_t>();
  }
  return true;
}

}  // namespace arreg::track
