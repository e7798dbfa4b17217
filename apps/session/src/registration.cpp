#include "session/registration.hpp"

#include <Eigen/Geometry>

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

const char* predictionName(Prediction p) {
  switch (p) {
    case Prediction::kVision: return "vision";
    case Prediction::kInertial: return "inertial";
    case Prediction::kNone: break;
  }
  return "none";
}

sim::Pose toSimPose(const track::PoseQ32& p) {
  sim::Pose out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.R(i, j) = toDouble(p.R[std::size_t(i)][std::size_t(j)]);
    out.t[i] = toDouble(p.tMm[std::size_t(i)]);
  }
  return out;
}

void accumulatePoseError(const overlay::OverlayModel& model, const overlay::ProjectedOverlay& drawn,
                         const overlay::EyeCalibration& eye, const sim::Pose& shown, const sim::Pose& truth,
                         EyeError& acc) {
  const double w = eye.display.width - 0.5;
  const double h = eye.display.height - 0.5;
  for (const overlay::ProjectedVertex& v : drawn.vertices) {
    const Eigen::Vector2d d(toDouble(v.px.x), toDouble(v.px.y));
    if (d.x() < -0.5 || d.y() < -0.5 || d.x() > w || d.y() > h) continue;  // not on the display: not seen
    const Eigen::Vector3d vertexMm = toVector(model.verticesMm()[v.vertex]);
    Eigen::Vector2d s, t;
    if (!trueDisplayPx(eye, shown, vertexMm, s) || !trueDisplayPx(eye, truth, vertexMm, t)) continue;
    const double err = (s - t).norm();
    ++acc.vertices;
    acc.sumPx += err;
    if (err > acc.maxPx) acc.maxPx = err;
  }
}

sim::Pose extrapolatePose(const sim::Pose& prev, double prevS, const sim::Pose& last, double lastS, double tS) {
  if (lastS <= prevS) return last;
  const double k = (tS - lastS) / (lastS - prevS);
  const Eigen::AngleAxisd step(last.R * prev.R.transpose());  // rotation over one interval, camera frame
  sim::Pose out;
  out.R = Eigen::AngleAxisd(step.angle() * k, step.axis()).toRotationMatrix() * last.R;
  out.t = last.t + (last.t - prev.t) * k;
  return out;
}

}  // namespace arreg::session
