#pragma once
/// @file gyro_predictor_impl.hpp
/// GyroPredictor's member definitions, for its instantiations (src/gyro_predictor.cpp: Q32; tests: the reference
/// scalar).
#include <algorithm>

#include "core/scalar.hpp"
#include "fusion/gyro_predictor.hpp"

namespace arreg::fusion {
namespace detail {

template <typename S>
Vec3<S> add(const Vec3<S>& a, const Vec3<S>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

template <typename S>
Vec3<S> sub(const Vec3<S>& a, const Vec3<S>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

template <typename S>
Vec3<S> scaled(const Vec3<S>& a, S k) {
  return {a[0] * k, a[1] * k, a[2] * k};
}

/// Nanoseconds as seconds in S (n < 2^31).
template <typename S>
S seconds(int64_t ns) {
  return S(int(ns)) / S(1000000000);
}

template <typename S>
struct Quat {
  S w = S(1), x = S(0), y = S(0), z = S(0);
};

/// q * exp(theta / 2) for a small rotation vector theta (rad): the series to third order, whose error
/// (|theta|^5 / 3840) stays below 1e-9 for the 0.1 rad a stretch turns at 600 deg/s over 10 ms.
template <typename S>
Quat<S> turned(const Quat<S>& q, const Vec3<S>& theta) {
  const S t2 = theta[0] * theta[0] + theta[1] * theta[1] + theta[2] * theta[2];
  const S dw = S(1) - t2 / S(8);
  const Vec3<S> d = scaled(theta, S(1) / S(2) - t2 / S(48));
  return {q.w * dw - q.x * d[0] - q.y * d[1] - q.z * d[2], q.w * d[0] + q.x * dw + q.y * d[2] - q.z * d[1],
          q.w * d[1] - q.x * d[2] + q.y * dw + q.z * d[0], q.w * d[2] + q.x * d[1] - q.y * d[0] + q.z * dw};
}

/// The transpose of q's rotation matrix (q normalised first): the inverse rotation.
template <typename S>
Mat3<S> inverseMatrixOf(Quat<S> q) {
  const S n = sqrtOf(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  q = {q.w / n, q.x / n, q.y / n, q.z / n};
  const S two(2);
  return {{{S(1) - two * (q.y * q.y + q.z * q.z), two * (q.x * q.y + q.w * q.z), two * (q.x * q.z - q.w * q.y)},
           {two * (q.x * q.y - q.w * q.z), S(1) - two * (q.x * q.x + q.z * q.z), two * (q.y * q.z + q.w * q.x)},
           {two * (q.x * q.z + q.w * q.y), two * (q.y * q.z - q.w * q.x), S(1) - two * (q.x * q.x + q.y * q.y)}}};
}

}  // namespace detail

template <typename S>
void GyroPredictor<S>::add(uint64_t timeNs, const Vec3<S>& rateImu) {
  if (count_ > 0 && timeNs <= at(count_ - 1).tNs) {
    ++rejected_;
    return;
  }
  if (count_ > 0 && timeNs - at(count_ - 1).tNs > params_.maxGapNs) count_ = 0;  // a gap: the old rates say nothing
  const Vec3<S> rate = times(params_.cameraFromImu, rateImu);
  learnBias(rate);
  ring_[head_] = Sample{timeNs, rate};
  head_ = (head_ + 1) % kCapacity;
  if (count_ < kCapacity) ++count_;
}

template <typename S>
void GyroPredictor<S>::learnBias(const Vec3<S>& rate) {
  const S limit = params_.stillRateRadPerS;
  const bool still = absOf(rate[0]) < limit && absOf(rate[1]) < limit && absOf(rate[2]) < limit;
  stillRun_ = still ? stillRun_ + 1 : 0;
  if (stillRun_ < params_.stillSamples) return;
  const S step = S(1) / S(1 << params_.biasShift);
  bias_ = detail::add(bias_, detail::scaled(detail::sub(rate, bias_), step));
}

/// Every bias-corrected rate from the sample before `t0Ns` to the newest is inside the dead band.
template <typename S>
bool GyroPredictor<S>::still(uint64_t t0Ns) const {
  const S band = params_.deadbandRadPerS;
  for (std::size_t i = count_; i-- > 0;) {
    const Vec3<S> r = detail::sub(at(i).rate, bias_);
    if (!(absOf(r[0]) < band && absOf(r[1]) < band && absOf(r[2]) < band)) return false;
    if (at(i).tNs <= t0Ns) break;
  }
  return true;
}

template <typename S>
std::size_t GyroPredictor<S>::firstAtOrAfter(uint64_t tNs) const {
  std::size_t lo = 0, hi = count_;  // the samples are in time order: bisect
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (at(mid).tNs < tNs) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/// The bias-corrected rate at tNs (>= the oldest sample): interpolated between the samples around it, or
/// aheadRate() past the newest.
template <typename S>
Vec3<S> GyroPredictor<S>::rateAt(uint64_t tNs) const {
  if (tNs > at(count_ - 1).tNs) return aheadRate(tNs);
  const std::size_t i = std::min(std::max<std::size_t>(firstAtOrAfter(tNs), 1), count_ - 1);
  const Sample& a = at(i - 1);
  const Sample& b = at(i);
  const S u = S(int(int64_t(tNs) - int64_t(a.tNs))) / S(int(b.tNs - a.tNs));
  return detail::sub(detail::add(a.rate, detail::scaled(detail::sub(b.rate, a.rate), u)), bias_);
}

/// Past the newest sample n (p and q before it, h1 = n - p, h2 = p - q): the line through p and n, plus, per axis,
/// the parabola's part from the second difference d = (n - p) - (p - q) h1 / h2 once shrunk by the curvature band
/// (rate'' = 2 d / (h1 (h1 + h2)), so the band is |d| <= band h1 (h1 + h2) / 2). With u = (t - n) / h1 the
/// parabola through the three samples adds d u (1 + u) h1 / (h1 + h2).
template <typename S>
Vec3<S> GyroPredictor<S>::aheadRate(uint64_t tNs) const {
  const Sample& n = at(count_ - 1);
  const Sample& p = at(count_ - 2);
  const uint64_t h1Ns = n.tNs - p.tNs;
  const S u = S(int(tNs - n.tNs)) / S(int(h1Ns));
  Vec3<S> r = detail::add(n.rate, detail::scaled(detail::sub(n.rate, p.rate), u));
  const uint64_t h2Ns = count_ >= 3 ? p.tNs - at(count_ - 3).tNs : 0;
  if (h2Ns >= kMinCurvaturePeriodNs && h1Ns >= kMinCurvaturePeriodNs) {
    const Sample& q = at(count_ - 3);
    const S h1 = detail::seconds<S>(int64_t(h1Ns)), h2 = detail::seconds<S>(int64_t(h2Ns));
    const S band = params_.curvatureBandRadPerS3 * h1 * (h1 + h2) / S(2);
    const S k = u * (S(1) + u) * h1 / (h1 + h2), ratio = h1 / h2;
    for (std::size_t j = 0; j < 3; ++j) {
      const S d = (n.rate[j] - p.rate[j]) - (p.rate[j] - q.rate[j]) * ratio;
      const S m = absOf(d);
      if (m > band) r[j] = r[j] + (d < S(0) ? band - m : m - band) * k;
    }
  }
  return detail::sub(r, bias_);
}

template <typename S>
GyroGap GyroPredictor<S>::motion(uint64_t t0Ns, uint64_t t1Ns, Mat3<S>& M) const {
  M = identity3<S>();
  if (count_ < 2) return GyroGap::kTooFewSamples;
  if (t0Ns < at(0).tNs) return GyroGap::kBeforeHistory;
  const uint64_t newest = at(count_ - 1).tNs;
  if (t1Ns > newest + params_.maxExtrapolationNs || t0Ns > newest + params_.maxExtrapolationNs)
    return GyroGap::kTooFarAhead;
  if (still(t0Ns)) return GyroGap::kNone;  // the identity: below the dead band the gyro shows only its noise
  detail::Quat<S> q;
  uint64_t a = t0Ns;
  Vec3<S> rateA = rateAt(a);
  // stretches end at every sample time inside (t0, t1), where the rate is the sample's, and at t1: the rate is
  // linear inside each
  for (std::size_t i = firstAtOrAfter(t0Ns + 1); i <= count_ && a < t1Ns; ++i) {
    const bool atSample = i < count_ && at(i).tNs < t1Ns;
    const uint64_t b = atSample ? at(i).tNs : t1Ns;
    const Vec3<S> rateB = atSample ? detail::sub(at(i).rate, bias_) : rateAt(b);
    // inside the samples the rate is linear: the trapezoid; past the newest it may be a parabola: Simpson's rule,
    // exact for both
    const S span = detail::seconds<S>(int64_t(b - a));
    const Vec3<S> theta =
        atSample || b <= newest
            ? detail::scaled(detail::add(rateA, rateB), span / S(2))
            : detail::scaled(detail::add(detail::add(rateA, rateB), detail::scaled(rateAt(a + (b - a) / 2), S(4))),
                             span / S(6));
    q = detail::turned(q, theta);
    a = b;
    rateA = rateB;
  }
  // the camera turned by q; a world-fixed point turns the other way in camera coordinates
  M = detail::inverseMatrixOf(q);
  return GyroGap::kNone;
}

}  // namespace arreg::fusion
