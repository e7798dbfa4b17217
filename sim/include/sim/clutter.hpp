#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace arreg::sim {

/// Distractor shapes drawn in image space on the background. None of them holds a concentric ring pair.
enum class ClutterKind { Disc, Ellipse, Arc, EccentricRing, Text, Checker };

/// One distractor, pixel units. Every inked point lies within radiusPx of centrePx.
struct ClutterShape {
  ClutterKind kind = ClutterKind::Disc;
  Eigen::Vector2d centrePx{0.0, 0.0};
  double radiusPx = 10.0;   ///< Disc: radius; Ellipse: semi-major; Arc/EccentricRing: outer radius; else bound
  double angleRad = 0.0;    ///< orientation (Ellipse major axis, Arc start, Checker rotation)
  double inkAlbedo = 0.1;   ///< albedo of the inked area
  double altAlbedo = 0.85;  ///< Checker: albedo of the other cells
  double ratio = 0.5;       ///< Ellipse: minor/major; Arc/EccentricRing: inner/outer radius
  double spanRad = 4.0;     ///< Arc: angular extent, radians (200..300 deg)
  Eigen::Vector2d discOffsetPx{0.0, 0.0};  ///< EccentricRing: disc centre - ring centre, in the rotated frame
  double discRadiusPx = 0.0;               ///< EccentricRing: disc radius
  int cells = 4;                           ///< Checker: cells per side
  std::vector<std::array<Eigen::Vector2d, 2>> strokesPx;  ///< Text: stroke segments, absolute pixels
  double strokeHalfWidthPx = 1.0;                         ///< Text: half the stroke width
};

/// Albedo of shape at image point p (pixels), or nullopt where the shape leaves the background visible.
std::optional<double> clutterAlbedoAt(const ClutterShape& shape, const Eigen::Vector2d& p);

/// Conservative: false only if the shape's albedo is constant over the disc of radius rhoPx around p.
bool clutterEdgeNear(const ClutterShape& shape, const Eigen::Vector2d& p, double rhoPx);

/// Axis-aligned box in pixels.
struct BoxPx {
  Eigen::Vector2d min{0.0, 0.0};
  Eigen::Vector2d max{0.0, 0.0};
};

/// Options for makeClutter. Sizes are bounding radii in pixels.
struct ClutterOptions {
  int count = 0;
  double minSizePx = 8.0;
  double maxSizePx = 40.0;
  double marginPx = 6.0;  ///< clearance to plate footprints, to other shapes and to the frame edge
  std::uint64_t seed = 1;
  int maxAttemptsPerShape = 200;
};

/// Places up to options.count shapes (kinds, dark/bright inks, sizes drawn from the seed) so that no shape's
/// bounding circle comes within marginPx of any avoid box or of another shape. May return fewer when crowded.
std::vector<ClutterShape> makeClutter(int width, int height, const std::vector<BoxPx>& avoid,
                                      const ClutterOptions& options);

}  // namespace arreg::sim
