#pragma once
/// @file geometry.hpp
/// Plain data shared by the stages: camera intrinsics, the planar target model, 2-D points. Fixed point only.
/// Filled at init from the camera and target files (io/); read-only in the frame loop.
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/limits.hpp"
#include "core/static_vector.hpp"

namespace arreg {

/// A 2-D point or vector in Q31.32 (pixels or millimetres, as the owner says).
struct Point2 {
  Q32 x, y;
  friend constexpr bool operator==(const Point2&, const Point2&) = default;
};

/// Pinhole camera with aspect ratio (separate fx, fy) and principal point, plus optional OpenCV
/// radial-tangential distortion. Pixel centres are at integer coordinates (top-left pixel centre = (0,0)).
struct CameraIntrinsics {
  int width = 0;           ///< frame width the calibration is for, px
  int height = 0;          ///< frame height, px
  Q32 fx, fy;              ///< focal lengths, px
  Q32 cx, cy;              ///< principal point, px
  Q32 k1, k2, p1, p2, k3;  ///< distortion (dimensionless, on normalised coordinates); all zero = none
  bool hasDistortion() const {
    return k1.raw() != 0 || k2.raw() != 0 || p1.raw() != 0 || p2.raw() != 0 || k3.raw() != 0;
  }
};

/// The ring geometry shared by every CCC of a target: white disc (or black disc) of innerRadiusMm inside a ring of
/// outerRadiusMm.
struct CccGeometry {
  Q32 innerRadiusMm = Q32::fromInt(6);
  Q32 outerRadiusMm = Q32::fromInt(12);
};

/// One 5-point pattern: P0..P3 the rectangle corners in order, P4 the fifth point on side P0->P1; model plane z = 0,
/// millimetres.
struct PatternModel {
  std::array<char, limits::kPatternIdChars> id{};  ///< NUL-terminated, e.g. "A"
  std::array<Point2, 5> pointsMm{};
};

/// Everything the target file says: ring geometry, the patterns, and extra black CCC fiducials on the same plane.
struct TargetModel {
  CccGeometry ccc;
  StaticVector<PatternModel, limits::kMaxPatterns> patterns;
  StaticVector<Point2, limits::kMaxFiducials> fiducialsMm;
};

}  // namespace arreg
