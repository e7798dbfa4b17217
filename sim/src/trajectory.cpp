#include "sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace arreg::sim {
namespace {

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

bool sameKey(const Keyframe& a, const Keyframe& b) { return a.positionMm == b.positionMm && a.yprDeg == b.yprDeg; }

}  // namespace

Eigen::Matrix3d rotationFromYpr(const Eigen::Vector3d& yprDeg) {
  const Eigen::AngleAxisd yaw(rad(yprDeg.x()), Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd pitch(rad(yprDeg.y()), Eigen::Vector3d::UnitX());
  const Eigen::AngleAxisd roll(rad(yprDeg.z()), Eigen::Vector3d::UnitZ());
  return (yaw * pitch * roll).toRotationMatrix();
}

Trajectory::Trajectory(std::vector<Keyframe> keys) : keys_(std::move(keys)) {
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    Eigen::Quaterniond q(rotationFromYpr(keys_[i].yprDeg));
    if (i > 0 && quats_.back().dot(q) < 0.0) q.coeffs() = -q.coeffs();
    quats_.push_back(q);
  }
}

Pose Trajectory::at(double tS) const {
  Pose p;
  if (keys_.empty()) return p;
  if (tS <= keys_.front().tS) {
    p.R = quats_.front().toRotationMatrix();
    p.t = keys_.front().positionMm;
    return p;
  }
  if (tS >= keys_.back().tS) {
    p.R = quats_.back().toRotationMatrix();
    p.t = keys_.back().positionMm;
    return p;
  }
  // First keyframe strictly after tS; the interval is [k-1, k].
  const auto it =
      std::upper_bound(keys_.begin(), keys_.end(), tS, [](double t, const Keyframe& k) { return t < k.tS; });
  const std::size_t k = std::size_t(it - keys_.begin());
  const Keyframe& a = keys_[k - 1];
  const Keyframe& b = keys_[k];
  if (sameKey(a, b)) {
    // A hold: exactly the keyframe's pose (slerp of equal rotations would round differently with s).
    p.R = quats_[k - 1].toRotationMatrix();
    p.t = a.positionMm;
    return p;
  }
  const double u = (tS - a.tS) / (b.tS - a.tS);
  const double s = u * u * (3.0 - 2.0 * u);
  p.t = a.positionMm + s * (b.positionMm - a.positionMm);
  p.R = quats_[k - 1].slerp(s, quats_[k]).toRotationMatrix();
  return p;
}

bool Trajectory::stillOver(double t0S, double t1S) const {
  for (std::size_t k = 1; k < keys_.size(); ++k) {
    const bool overlaps = keys_[k].tS > t0S && keys_[k - 1].tS < t1S;
    if (overlaps && !sameKey(keys_[k - 1], keys_[k])) return false;
  }
  return true;
}

Eigen::Vector3d Trajectory::angularVelocityBody(double tS, double hS) const {
  const Eigen::Matrix3d r0 = at(tS - hS).R;
  const Eigen::Matrix3d r1 = at(tS + hS).R;
  // R(t+h) = R(t-h) * exp([w]x * 2h) with w in the body frame.
  const Eigen::AngleAxisd d(r0.transpose() * r1);
  return d.axis() * d.angle() / (2.0 * hS);
}

Eigen::Vector3d Trajectory::accelerationParent(double tS, double hS) const {
  return (at(tS + hS).t - 2.0 * at(tS).t + at(tS - hS).t) / (hS * hS);
}

}  // namespace arreg::sim
