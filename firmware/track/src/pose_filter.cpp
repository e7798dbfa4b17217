#include "track/pose_filter.hpp"

namespace arreg::track {
namespace {

using Vec = std::array<Q32, 3>;

Q32 dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec normalised(const Vec& a) {
  const Q32 n = sqrt(dot(a, a));
  if (n.raw() == 0) return a;
  return {a[0] / n, a[1] / n, a[2] / n};
}

Vec column(const std::array<std::array<Q32, 3>, 3>& R, int c) {
  return {R[0][std::size_t(c)], R[1][std::size_t(c)], R[2][std::size_t(c)]};
}

/// Pinhole projection of model point p (z = 0) under pose; false when not in front of the camera.
bool project(const PoseQ32& pose, const Point2& p, Q32 fx, Q32 fy, Q32& u, Q32& v) {
  Vec x;
  for (std::size_t r = 0; r < 3; ++r) x[r] = pose.R[r][0] * p.x + pose.R[r][1] * p.y + pose.tMm[r];
  if (x[2] <= Q32::one()) return false;
  u = fx * (x[0] / x[2]);
  v = fy * (x[1] / x[2]);
  return true;
}

}  // namespace

std::array<std::array<Q32, 3>, 3> orthonormalise(const std::array<std::array<Q32, 3>, 3>& R) {
  const Vec c0 = normalised(column(R, 0));
  const Vec col1 = column(R, 1);
  const Q32 d = dot(c0, col1);
  const Vec c1 = normalised({col1[0] - c0[0] * d, col1[1] - c0[1] * d, col1[2] - c0[2] * d});
  const Vec c2 = {c0[1] * c1[2] - c0[2] * c1[1], c0[2] * c1[0] - c0[0] * c1[2], c0[0] * c1[1] - c0[1] * c1[0]};
  std::array<std::array<Q32, 3>, 3> out{};
  for (std::size_t r = 0; r < 3; ++r) {
    out[r][0] = c0[r];
    out[r][1] = c1[r];
    out[r][2] = c2[r];
  }
  return out;
}

void PoseFilter::configure(const PoseFilterParams& params, Q32 fxPx, Q32 fyPx, const std::array<Point2, 4>& cornersMm) {
  params_ = params;
  if (params_.maxSamples < 1) params_.maxSamples = 1;
  fx_ = fxPx;
  fy_ = fyPx;
  cornersMm_ = cornersMm;
  samples_ = 0;
}

Q32 PoseFilter::cornerDeviationPx(const PoseQ32& a, const PoseQ32& b) const {
  Q32 worst;
  for (const Point2& p : cornersMm_) {
    Q32 ua, va, ub, vb;
    if (!project(a, p, fx_, fy_, ua, va) || !project(b, p, fx_, fy_, ub, vb)) return Q32::max();
    const Q32 du = ua - ub;
    const Q32 dv = va - vb;
    // Displacements beyond 10^4 px only need to be "large": clamp before squaring to stay in Q32's range.
    const Q32 lim = Q32::fromInt(10000);
    if (abs(du) > lim || abs(dv) > lim) return Q32::max();
    worst = max(worst, sqrt(du * du + dv * dv));
  }
  return worst;
}

PoseQ32 PoseFilter::orthonormal() const {
  PoseQ32 p = mean_;
  p.R = orthonormalise(mean_.R);
  return p;
}

void PoseFilter::update(const PoseQ32& measured, PoseFilterOutput& out) {
  out.deviationPx = samples_ == 0 ? Q32() : cornerDeviationPx(orthonormal(), measured);
  if (samples_ == 0 || out.deviationPx > params_.gatePx) {
    mean_ = measured;
    samples_ = 1;
    out.restarted = true;
    out.deviationPx = Q32();
  } else {
    if (samples_ < params_.maxSamples) ++samples_;
    const int64_t n = int64_t(samples_);
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 3; ++c) mean_.R[r][c] += (measured.R[r][c] - mean_.R[r][c]).divInt(n);
      mean_.tMm[r] += (measured.tMm[r] - mean_.tMm[r]).divInt(n);
    }
    out.restarted = false;
  }
  out.pose = orthonormal();
  out.samples = samples_;
}

}  // namespace arreg::track
