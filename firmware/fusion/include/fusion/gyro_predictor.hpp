#pragma once
/// @file gyro_predictor.hpp
/// Inertial prediction: the gyro's recent samples, rotated into the camera frame and corrected by an online bias
/// estimate, give the camera's rotation between two instants, so a pose measured at capture time can be carried
/// forward to the moment the overlay's light reaches the eye (docs/architecture.md, "Inertial prediction").
///
/// The rate is piecewise linear through the samples (its integral over each stretch is the trapezoid, exact for
/// that rate) and extrapolated past the newest sample along the line through the newest two, bent by the curvature
/// of the newest three where it stands out of the gyro's noise (a parabola, integrated by Simpson's rule). A span
/// whose rates all stay inside a dead band is a still head: no rotation. The rotation is
/// composed as a quaternion, one third-order step per stretch, normalised once. A world-fixed point seen from the
/// camera moves by the inverse of the camera's rotation, so motion() returns that inverse.
/// Bias: while the rate stays below stillRateRadPerS on every axis for stillSamples samples in a row, the bias moves
/// a 2^-biasShift step towards the rate (a still head is the only moment the gyro shows its bias alone).
///
/// Scalar-generic: the frame loop instantiates it on Q32, the tests on the reference scalar, and the two are compared.
/// Lifecycle: configure() at init (it resets), add() per IMU sample in time order, motion() per drawn target.
/// All calls are frame-loop calls: no allocation, bounded work (kGyroHistory samples).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/limits.hpp"

namespace arreg::fusion {

/// Plain arrays (no Eigen in this header: the frame loop's header includes it), row-major.
template <typename S>
using Vec3 = std::array<S, 3>;
template <typename S>
using Mat3 = std::array<std::array<S, 3>, 3>;

template <typename S>
constexpr Mat3<S> identity3() {
  return {{{S(1), S(0), S(0)}, {S(0), S(1), S(0)}, {S(0), S(0), S(1)}}};
}

template <typename S>
struct GyroParams {
  Mat3<S> cameraFromImu = identity3<S>();  ///< rotation taking IMU-frame vectors to the camera frame
  S stillRateRadPerS = S(1) / S(32);       ///< 1.8 deg/s: below it on every axis a sample counts as still
  /// 0.6 deg/s: when every bias-corrected rate of a span is below it on every axis, the span is a still head and
  /// its rotation the identity (ten times the simulated MTi's per-sample noise; a slower turn is missed by at most
  /// 0.6 deg/s x the latency, 0.01 deg at 17 ms).
  S deadbandRadPerS = S(1) / S(96);
  uint32_t stillSamples = 20;               ///< still samples in a row before the bias learns (0.2 s at 100 Hz)
  int biasShift = 6;                        ///< the bias moves 1/64 of the way to each still sample
  uint64_t maxGapNs = 50000000;             ///< a longer gap between samples restarts the history
  uint64_t maxExtrapolationNs = 100000000;  ///< no prediction further than this past the newest sample
  /// 400 rad/s^3: the extrapolation bends only by the part of the newest three samples' curvature (rate'') beyond
  /// it. The simulated MTi's noise (0.1 deg/s per sample at 200 Hz) makes a curvature of 170 rad/s^3 rms, so a
  /// smooth turn's noise is not amplified by the horizon squared (pc_maintenance: motion p95 0.45 px, 0.80 with
  /// no band), while an eased turn's curvature (the 0.12 s segments of a shake: 1900 rad/s^3) mostly passes
  /// (fast_turns with the IMU on time, up to 110 deg/s: p95 1.31 px, 2.36 along the line alone).
  S curvatureBandRadPerS3 = S(400);
};

/// m v.
template <typename S>
Vec3<S> times(const Mat3<S>& m, const Vec3<S>& v) {
  Vec3<S> r;
  for (std::size_t i = 0; i < 3; ++i) r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  return r;
}

/// a b.
template <typename S>
Mat3<S> times(const Mat3<S>& a, const Mat3<S>& b) {
  Mat3<S> r;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

/// Why motion() gave no rotation (counted by the caller).
enum class GyroGap : uint8_t { kNone, kTooFewSamples, kBeforeHistory, kTooFarAhead };

template <typename S>
class GyroPredictor {
 public:
  void configure(const GyroParams<S>& params) {
    params_ = params;
    reset();
  }
  void reset() {
    count_ = 0;
    head_ = 0;
    stillRun_ = 0;
    bias_ = {S(0), S(0), S(0)};
    rejected_ = 0;
  }

  /// One sample: its time on the frame clock (ns) and the rate in the IMU frame (rad/s). A sample not newer than
  /// the last one is ignored and counted (rejected()).
  void add(uint64_t timeNs, const Vec3<S>& rateImu);

  /// The rotation M with p(t1) = M p(t0) for a world-fixed point p in camera coordinates (t1 >= t0), the camera
  /// rotating as the gyro says. kNone on success; otherwise M is the identity and the reason is returned.
  GyroGap motion(uint64_t t0Ns, uint64_t t1Ns, Mat3<S>& M) const;

  const Vec3<S>& bias() const { return bias_; }
  std::size_t samples() const { return count_; }
  uint32_t rejected() const { return rejected_; }

 private:
  struct Sample {
    uint64_t tNs = 0;
    Vec3<S> rate{S(0), S(0), S(0)};  ///< camera frame, bias included
  };
  static constexpr std::size_t kCapacity = limits::kGyroHistory;
  /// i-th sample, 0 the oldest.
  const Sample& at(std::size_t i) const { return ring_[(head_ + kCapacity - count_ + i) % kCapacity]; }
  Vec3<S> rateAt(uint64_t tNs) const;
  /// The index of the first sample at or after tNs (count_ when none is).
  std::size_t firstAtOrAfter(uint64_t tNs) const;
  bool still(uint64_t t0Ns) const;
  /// The rate past the newest sample (see the file comment).
  Vec3<S> aheadRate(uint64_t tNs) const;
  /// Shorter sample periods (a faster IMU than 1 kHz, or a sample time's jitter) bend no extrapolation: the
  /// second difference would be noise over a tiny baseline, and its ratio h1 / h2 unbounded.
  static constexpr uint64_t kMinCurvaturePeriodNs = 1000000;
  void learnBias(const Vec3<S>& rate);

  GyroParams<S> params_{};
  std::array<Sample, kCapacity> ring_{};
  std::size_t count_ = 0, head_ = 0;  ///< samples held; where the next one goes
  uint32_t stillRun_ = 0;
  uint32_t rejected_ = 0;
  Vec3<S> bias_{S(0), S(0), S(0)};
};

}  // namespace arreg::fusion
