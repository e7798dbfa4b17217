#pragma once
/// @file pattern_projection.hpp
/// Where a pose puts a pattern's five CCCs in the image: each model point (plane z = 0, mm) through
/// camera_T_model, the pinhole with its aspect ratio and the OpenCV radial-tangential distortion, and each ring's
/// outer radius scaled by focal length over depth. The tracking windows of a gyro-carried pose are placed on it
/// (roi_predictor.hpp, PatternHint). Q32; no allocation; a frame-loop call.
#include <array>

#include "core/fixed.hpp"
#include "core/geometry.hpp"
#include "track/pose_filter.hpp"
#include "track/roi_predictor.hpp"

namespace arreg::track {

/// Fills `out.pointsPx` and `out.outerRadiusPx` (patternIndex and uncertaintyPx are the caller's). False when a
/// point lies within 1 mm of the camera plane or behind it (no image position).
bool projectPattern(const PoseQ32& pose, const std::array<Point2, 5>& pointsMm, Q32 outerRadiusMm,
                    const CameraIntrinsics& camera, PatternHint& out);

}  // namespace arreg::track
