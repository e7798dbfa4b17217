#pragma once
/// @file pose_filter.hpp
/// Still-frame pose averaging. When head and object are still, successive poses of one target differ only by
/// measurement noise; averaging them makes the overlay stop jittering. When they move, the filter must not lag,
/// so it restarts from the new measurement.
///
/// Rule (per target, one PoseFilter per pattern):
/// - agreement: the measured pose is compared with the current mean by projecting the pattern's four corners
///   with both (pinhole fx, fy, no distortion: this compares poses, it is not a reprojection of the image) and
///   taking the largest corner displacement, in camera pixels. The corner centroids are good to ~0.05-0.1 px, so
///   still frames agree to a few tenths of a pixel; a 100 deg/s head turn moves the image ~20 px per frame at
///   60 Hz. gatePx (default 0.75 px) sits between the two, so one frame of real motion resets the filter.
/// - agree: running mean, M_n = M_{n-1} + (X - M_{n-1}) / n, for translation and for the nine rotation entries,
///   with n capped at maxSamples (then an exponential average of weight 1 / maxSamples, so a slow drift is still
///   followed). The mean rotation matrix is re-orthonormalised (Gram-Schmidt on its columns) for output.
///   Averaging n poses divides the jitter's standard deviation by ~sqrt(n): 60 frames (1 s) by ~7.7.
/// - disagree (or first measurement, or after reset()): the mean restarts at the measurement (n = 1), so
///   during motion the output is the raw measurement, with no lag.
/// Integer (Q32) arithmetic only; allocation free; update() is a frame-loop call (~100 multiplies).
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/geometry.hpp"

namespace arreg::track {

/// camera_T_model: X_cam = R X_model + tMm. R row-major, entries Q32; tMm Q32 millimetres.
struct PoseQ32 {
  std::array<std::array<Q32, 3>, 3> R{};
  std::array<Q32, 3> tMm{};
};

struct PoseFilterParams {
  Q32 gatePx = Q32::fromRatio(3, 4);  ///< largest corner displacement (camera px) still counted as agreement
  uint32_t maxSamples = 64;           ///< running-mean length cap (>= 1)
};

struct PoseFilterOutput {
  PoseQ32 pose;            ///< the filtered pose
  uint32_t samples = 0;    ///< measurements in the mean (1 = raw measurement)
  bool restarted = false;  ///< this update restarted the mean
  Q32 deviationPx;         ///< the measurement's corner displacement from the previous mean (0 on restart)
};

class PoseFilter {
 public:
  /// Init time: parameters, the camera focal lengths (px) and the pattern's corners P0..P3 (model plane, mm).
  void configure(const PoseFilterParams& params, Q32 fxPx, Q32 fyPx, const std::array<Point2, 4>& cornersMm);
  /// Forgets the mean; the next update restarts it.
  void reset() { samples_ = 0; }
  /// Feeds one measured pose and writes the filtered one.
  void update(const PoseQ32& measured, PoseFilterOutput& out);
  uint32_t samples() const { return samples_; }
  /// The current mean with its rotation re-orthonormalised.
  PoseQ32 orthonormal() const;

  /// Largest corner displacement (px) between the projections of the corners under poses a and b; a point at or
  /// behind the camera (z <= 1 mm) counts as an infinite displacement (Q32::max()).
  Q32 cornerDeviationPx(const PoseQ32& a, const PoseQ32& b) const;

 private:
  PoseFilterParams params_{};
  Q32 fx_, fy_;
  std::array<Point2, 4> cornersMm_{};
  uint32_t samples_ = 0;
  PoseQ32 mean_{};  ///< running mean; R not orthonormal
};

/// Gram-Schmidt on the columns of R (col0 normalised, col1 made orthogonal to it and normalised, col2 = col0 x
/// col1). Exposed for tests.
std::array<std::array<Q32, 3>, 3> orthonormalise(const std::array<std::array<Q32, 3>, 3>& R);

}  // namespace arreg::track
