#pragma once
/// @file inertial_track.hpp
/// Dead reckoning: one pattern's pose carried by the gyro from its last vision pose. The object is still in the
/// world and the head turns about a pivot c (the neck; pivotMm, in camera coordinates), so when the camera turns by
/// M (GyroPredictor::motion) the object's pose in the camera becomes (M R, M (t - c) + c). The head's own travel
/// is left out, and shows in the error bound.
///
/// Error bound, an angle (rad): (biasRadPerS + drift) x the time since the vision pose + (scale + pivotErrorMm /
/// depth) x the angle turned since then (the sum of each carry's angle). The bias term is the gyro's residual
/// bias after the online estimate; the scale term its scale-factor and axis-alignment error; the pivot term the
/// camera centre's travel that a pivot off by pivotErrorMm gets wrong, seen at the object's depth. The drift is
/// what the still-world assumption missed while vision still saw the object: each vision pose is compared with
/// the previous one carried to it, and the angle between the two directions to the object, per second, is its
/// measure (an object being carried away, or the head walking): it rises at once to a larger value and decays
/// by a quarter per vision pose. Times a focal length it is pixels: the
/// frame loop draws a dead-reckoned pose while the bound in display pixels is within drawBoundPx, and keeps it
/// for the tracking windows (re-acquisition) while the bound in camera pixels is within holdBoundPx and the time
/// since the vision pose within maxNs.
///
/// Q32 throughout; no allocation; carry() is one motion() and four matrix products, a frame-loop call.
#include <cstdint>

#include "core/fixed.hpp"
#include "fusion/gyro_predictor.hpp"

namespace arreg::fusion {

struct DeadReckoningParams {
  Q32 biasRadPerS = Q32::fromRatio(1745, 1000000);  ///< 0.1 deg/s residual bias
  Q32 scale = Q32::fromRatio(1, 200);               ///< 0.5 % of the angle turned
  Vec3<Q32> pivotMm{};                              ///< the head's pivot in camera coordinates (x right, y down)
  Q32 pivotErrorMm = Q32::fromInt(10);              ///< how far the true pivot may be from pivotMm
  Q32 drawBoundPx = Q32::fromInt(20);               ///< display px: drawn while the bound is within it
  Q32 holdBoundPx = Q32::fromInt(48);               ///< camera px: kept for the windows while within it
  uint64_t maxNs = 2000000000;                      ///< no dead reckoning longer than this after a vision pose
};

/// Why a track stopped carrying its pose (counted by the caller).
enum class TrackStop : uint8_t { kNone, kGyroGap, kTooLong, kBoundExceeded };

class InertialTrack {
 public:
  /// A vision pose at `ns`: the track restarts from it (bound zero, the drift updated).
  void restart(uint64_t ns, const Mat3<Q32>& R, const Vec3<Q32>& tMm);
  void stop() { active_ = false; }
  /// Carries the pose to `ns` by the gyro. A gyro that cannot say, a span past maxNs or a bound past holdBoundPx
  /// (at `cameraFocalPx`) stops the track and says why; kNone when it holds.
  TrackStop carry(uint64_t ns, const GyroPredictor<Q32>& gyro, const DeadReckoningParams& params, Q32 cameraFocalPx);
  /// The same with the gyro's motion from poseNs() to `ns` already known (the frame loop asks it once for every
  /// track: they all stand at the last capture); `gap` is what motion() returned.
  TrackStop carry(uint64_t ns, const Mat3<Q32>& M, GyroGap gap, const DeadReckoningParams& params, Q32 cameraFocalPx);
  /// The time the pose stands at.
  uint64_t poseNs() const { return poseNs_; }

  bool active() const { return active_; }
  /// Carried since the vision pose: the pose is dead-reckoned.
  bool carried() const { return active_ && carried_; }
  uint64_t visionNs() const { return visionNs_; }
  const Mat3<Q32>& R() const { return R_; }
  const Vec3<Q32>& tMm() const { return t_; }
  /// The error bound (file comment), rad, `aheadNs` past the pose's time (the display time, for drawing).
  Q32 boundRad(const DeadReckoningParams& params, uint64_t aheadNs = 0) const;
  Q32 driftRadPerS() const { return driftRadPerS_; }

 private:
  bool active_ = false, carried_ = false;
  uint64_t visionNs_ = 0, poseNs_ = 0;
  Mat3<Q32> R_ = identity3<Q32>();
  Vec3<Q32> t_{};
  Q32 turnedRad;  ///< the sum of each carry's rotation angle since the vision pose
  Q32 driftRadPerS_;
  /// The drift measured by a vision pose at `ns` against the pose carried to it.
  void observeDrift(uint64_t ns, const Vec3<Q32>& tMm);
};

}  // namespace arreg::fusion
