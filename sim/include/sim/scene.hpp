#pragma once

#include "sim/camera_model.hpp"
#include "sim/clutter.hpp"
#include "sim/pose.hpp"
#include "sim/target_model.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace arreg::sim {

/// Albedos (fraction of incident light reflected, 0..1) of the scene's materials.
struct Albedos {
  double white = 0.85;
  double black = 0.08;
  double background = 0.45;
};

/// A flat white plate on the model plane z = 0 carrying white CCCs (white disc r1, black ring r1..r2) and
/// black CCCs (black disc r1, white ring r1..r2, black surround r2..r3), placed in the camera frame by pose.
struct Plate {
  Pose pose;
  CccSpec ccc;
  std::vector<Eigen::Vector2d> whiteCccsMm;  ///< white CCC centres (pattern points P0..P4), mm
  std::vector<Eigen::Vector2d> blackCccsMm;  ///< black CCC centres, mm
};

/// Plate for target.patterns[patternIndex] plus all of target.fiducialsMm as black CCCs.
Plate makePlate(const Target& target, std::size_t patternIndex, const Pose& pose);

/// Plate rectangle on the model plane, mm: the circles' bounding box grown by 2 * r2 beyond the outermost edge.
struct PlateRect {
  Eigen::Vector2d minMm{0.0, 0.0};
  Eigen::Vector2d maxMm{0.0, 0.0};
};

/// The plate rectangle of plate.
PlateRect plateRect(const Plate& plate);

/// Points on the outermost edge of every CCC (r2 for white, r3 for black), samplesPerCircle each, mm.
std::vector<Eigen::Vector2d> cccOutlineMm(const Plate& plate, int samplesPerCircle);

/// Bounding box of the plate rectangle's projected outline (sampled, with distortion), pixels.
/// The whole image if any outline point lies behind the camera.
BoxPx plateFootprintPx(const CameraModel& cam, const Plate& plate);

/// Smooth background texture: three sinusoids of periods 60..200 px, relative amplitude amplitude.
struct BackgroundTexture {
  double amplitude = 0.0;  ///< 0 = flat background
  std::uint64_t seed = 7;
};

/// What the camera sees: plates (nearest in front wins), then image-space clutter on the background.
struct Scene {
  std::vector<Plate> plates;
  std::vector<ClutterShape> clutter;
  Albedos albedos;
  BackgroundTexture texture;
};

/// Albedo of the plate at model point pMm, or nullopt if pMm is off the plate rectangle.
std::optional<double> plateAlbedoAt(const Plate& plate, const PlateRect& rect, const Eigen::Vector2d& pMm,
                                    const Albedos& albedos);

}  // namespace arreg::sim
