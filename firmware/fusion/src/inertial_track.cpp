#include "fusion/inertial_track.hpp"

#include "core/scalar.hpp"

namespace arreg::fusion {
namespace {

Mat3<Q32> transposed(const Mat3<Q32>& m) {
  Mat3<Q32> r;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) r[i][j] = m[j][i];
  return r;
}

/// One Bjorck step R (3 I - R^T R) / 2: a product of many rotations stays a rotation.
Mat3<Q32> reorthonormalised(const Mat3<Q32>& r) {
  Mat3<Q32> k = times(transposed(r), r);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) k[i][j] = (i == j ? Q32::fromInt(3) : Q32()) - k[i][j];
  Mat3<Q32> out = times(r, k);
  for (auto& row : out)
    for (Q32& v : row) v = v / Q32::fromInt(2);
  return out;
}

/// The rotation angle of M, from its skew part: |vee(M - M^T)| / 2 = sin(angle), the angle itself for the few
/// degrees one frame turns (an underestimate past that, by 0.5 % at 10 degrees).
Q32 angleOf(const Mat3<Q32>& m) {
  const Q32 x = m[2][1] - m[1][2], y = m[0][2] - m[2][0], z = m[1][0] - m[0][1];
  return sqrtOf(x * x + y * y + z * z) / Q32::fromInt(2);
}

/// The direction to a point, unit length (the zero vector for the origin).
Vec3<Q32> directionOf(const Vec3<Q32>& v) {
  const Q32 n = sqrtOf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n.raw() == 0) return v;
  return {v[0] / n, v[1] / n, v[2] / n};
}

}  // namespace

void InertialTrack::observeDrift(uint64_t ns, const Vec3<Q32>& tMm) {
  if (!active_ || !carried_ || poseNs_ != ns || ns <= visionNs_) {
    if (!active_) driftRadPerS_ = Q32();
    return;
  }
  const Vec3<Q32> a = directionOf(t_), b = directionOf(tMm);
  const Q32 dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  const Q32 rate = sqrtOf(dx * dx + dy * dy + dz * dz) / (Q32(int((ns - visionNs_) / 1000)) / Q32::fromInt(1000000));
  driftRadPerS_ = rate > driftRadPerS_ ? rate : driftRadPerS_ - (driftRadPerS_ - rate) / Q32::fromInt(4);
}

void InertialTrack::restart(uint64_t ns, const Mat3<Q32>& R, const Vec3<Q32>& tMm) {
  observeDrift(ns, tMm);
  active_ = true;
  carried_ = false;
  visionNs_ = poseNs_ = ns;
  R_ = R;
  t_ = tMm;
  turnedRad = Q32();
}

TrackStop InertialTrack::carry(uint64_t ns, const GyroPredictor<Q32>& gyro, const DeadReckoningParams& params,
                               Q32 cameraFocalPx) {
  if (!active_ || ns <= poseNs_) return TrackStop::kNone;
  Mat3<Q32> M;
  const GyroGap gap = gyro.motion(poseNs_, ns, M);
  return carry(ns, M, gap, params, cameraFocalPx);
}

TrackStop InertialTrack::carry(uint64_t ns, const Mat3<Q32>& M, GyroGap gap, const DeadReckoningParams& params,
                               Q32 cameraFocalPx) {
  if (!active_ || ns <= poseNs_) return TrackStop::kNone;
  if (gap != GyroGap::kNone) {
    active_ = false;
    return TrackStop::kGyroGap;
  }
  R_ = reorthonormalised(times(M, R_));
  const Vec3<Q32>& c = params.pivotMm;
  const Vec3<Q32> turned = times(M, Vec3<Q32>{t_[0] - c[0], t_[1] - c[1], t_[2] - c[2]});
  t_ = {turned[0] + c[0], turned[1] + c[1], turned[2] + c[2]};
  turnedRad = turnedRad + angleOf(M);
  poseNs_ = ns;
  carried_ = true;
  if (ns - visionNs_ > params.maxNs) {
    active_ = false;
    return TrackStop::kTooLong;
  }
  if (boundRad(params) * cameraFocalPx > params.holdBoundPx) {
    active_ = false;
    return TrackStop::kBoundExceeded;
  }
  return TrackStop::kNone;
}

Q32 InertialTrack::boundRad(const DeadReckoningParams& params, uint64_t aheadNs) const {
  const Q32 elapsedS = Q32(int((poseNs_ + aheadNs - visionNs_) / 1000)) / Q32::fromInt(1000000);
  const Q32 depthMm = t_[2] > Q32::fromInt(1) ? t_[2] : Q32::fromInt(1);
  return (params.biasRadPerS + driftRadPerS_) * elapsedS + (params.scale + params.pivotErrorMm / depthMm) * turnedRad;
}

}  // namespace arreg::fusion
