#include "session/registration.hpp"

#include "session/firmware_setup.hpp"

namespace arreg::session {
namespace {

Eigen::Matrix3d toMatrix(const overlay::Mat3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = toDouble(m.at(i, j));
  return r;
}

Eigen::Vector3d toVector(const overlay::Vec3& v) { return {toDouble(v.x), toDouble(v.y), toDouble(v.z)}; }

}  // namespace

bool trueDisplayPx(const overlay::EyeCalibration& eye, const sim::Pose& truth, const Eigen::Vector3d& vertexMm,
                   Eigen::Vector2d& px) {
  const Eigen::Vector3d cam = truth.R * vertexMm + truth.t;
  const Eigen::Vector3d e = toMatrix(eye.eyeFromCamera.r) * cam + toVector(eye.eyeFromCamera.tMm);
  if (e.z() < toDouble(eye.display.nearMm)) return false;
  const double f = toDouble(eye.display.focalPx);
  px = {f * e.x() / e.z() + toDouble(eye.display.cx), f * e.y() / e.z() + toDouble(eye.display.cy)};
  return true;
}

void accumulateEyeError(const overlay::OverlayModel& model, const overlay::ProjectedOverlay& drawn,
                        const overlay::EyeCalibration& eye, const sim::Pose& truth, EyeError& acc) {
  const double w = eye.display.width - 0.5;
  const double h = eye.display.height - 0.5;
  for (const overlay::ProjectedVertex& v : drawn.vertices) {
    const Eigen::Vector2d d(toDouble(v.px.x), toDouble(v.px.y));
    if (d.x() < -0.5 || d.y() < -0.5 || d.x() > w || d.y() > h) continue;  // not on the display: not seen
    Eigen::Vector2d t;
    if (!trueDisplayPx(eye, truth, toVector(model.verticesMm()[v.vertex]), t)) continue;
    const double err = (d - t).norm();
    ++acc.vertices;
    acc.sumPx += err;
    if (err > acc.maxPx) acc.maxPx = err;
  }
}

}  // namespace arreg::session
