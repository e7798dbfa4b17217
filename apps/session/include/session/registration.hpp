#pragma once
/// @file registration.hpp
/// Registration error, computed on the host in double: for every overlay vertex the loop projected into an eye
/// (overlay::ProjectedVertex, drawn position) and that lies inside the display, the distance in display pixels to
/// where the TRUE object pose at display time puts it (same eye calibration, pinhole in double).
#include <Eigen/Core>

#include "overlay/eye.hpp"
#include "overlay/model.hpp"
#include "overlay/project_stage.hpp"
#include "sim/pose.hpp"
#include "track/pose_filter.hpp"

namespace arreg::session {

struct EyeError {
  int vertices = 0;  ///< vertices compared
  double sumPx = 0.0;
  double maxPx = 0.0;
  double meanPx() const { return vertices > 0 ? sumPx / vertices : 0.0; }
};

/// Where `vertexMm` (object frame) appears in the eye's display under camera_T_object `truth`; false when it is
/// not in front of the eye's near plane.
bool trueDisplayPx(const overlay::EyeCalibration& eye, const sim::Pose& truth, const Eigen::Vector3d& vertexMm,
                   Eigen::Vector2d& px);

/// Adds the errors of every drawn vertex of `drawn` (projected from `model`) that lies inside the display.
void accumulateEyeError(const overlay::OverlayModel& model, const overlay::ProjectedOverlay& drawn,
                        const overlay::EyeCalibration& eye, const sim::Pose& truth, EyeError& acc);

/// The predictions scored side by side on every frame (the frame loop draws one of them): the pose measured at
/// capture (none), that pose continued at the constant velocity of the last two (vision), and the gyro's
/// prediction the frame loop drew (inertial).
enum class Prediction : uint8_t { kNone, kVision, kInertial };
inline constexpr std::size_t kPredictionCount = 3;
/// "none", "vision", "inertial".
const char* predictionName(Prediction p);

sim::Pose toSimPose(const track::PoseQ32& p);

/// Adds the error of `shown` against `truth` at every vertex of `drawn` that lies on the display (the vertices the
/// firmware drew), both projected in double, so the three predictions are scored on the same points.
void accumulatePoseError(const overlay::OverlayModel& model, const overlay::ProjectedOverlay& drawn,
                         const overlay::EyeCalibration& eye, const sim::Pose& shown, const sim::Pose& truth,
                         EyeError& acc);

/// The pose `last` (at lastS) continued to tS at the constant rotation rate and velocity from `prev` (at prevS).
sim::Pose extrapolatePose(const sim::Pose& prev, double prevS, const sim::Pose& last, double lastS, double tS);

}  // namespace arreg::session
