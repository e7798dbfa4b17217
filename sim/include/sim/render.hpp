#pragma once

#include "sim/camera_model.hpp"
#include "sim/image.hpp"
#include "sim/pose.hpp"
#include "sim/scene.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace arreg::sim {

/// Illumination field multiplying the albedo:
/// illum(x, y) = (1 + gradient * ((x - W/2) cos(dir) + (y - H/2) sin(dir)) / (W/2)) * (1 - vignette * r^2 / rc^2),
/// r the distance to the image centre and rc that of a corner, pixels. Clamped at 0.
struct Illumination {
  double gradient = 0.0;      ///< relative change from the centre to the image side along dir
  double directionDeg = 0.0;  ///< gradient direction, degrees from +x towards +y
  double vignette = 0.0;      ///< relative fall-off at the corners
};

/// Exposure: grey = gain * 255 * value + offset, before noise, rounding and clamping to 0..255.
struct Exposure {
  double gain = 1.0;
  double offset = 0.0;  ///< grey levels
};

/// Rendering options, in pipeline order: supersampled albedo x illumination -> blur -> exposure -> noise.
struct RenderOptions {
  int supersample = 4;  ///< s x s samples per edge pixel (uniform pixels use one)
  Illumination illumination;
  double blurSigmaPx = 0.0;  ///< Gaussian blur sigma, pixels; 0 = none
  Exposure exposure;
  double noiseSigma = 0.0;      ///< additive Gaussian noise, grey levels
  std::uint64_t noiseSeed = 1;  ///< seed of the noise sequence (row-major, one deviate per pixel)
};

/// Ground truth of one CCC.
struct CccTruth {
  Eigen::Vector2d centrePx{0.0, 0.0};  ///< projection (with distortion) of the circle centre, pixels
  bool white = true;                   ///< white CCC (pattern point) or black CCC (fiducial)
  double outerRadiusPx = 0.0;          ///< mean distance centre -> projected r2 circle, 64 samples, pixels
  bool fullyInFrame = false;           ///< all 64 r2-circle samples in front and inside [-0.5, W-0.5]x[-0.5, H-0.5]
  int plateIndex = 0;                  ///< index into Scene::plates
  int pointIndex = 0;                  ///< index into whiteCccsMm or blackCccsMm
};

/// A rendered frame with its ground truth.
struct RenderResult {
  Image image;
  std::vector<CccTruth> cccs;    ///< white CCCs of each plate, then its black CCCs, plate by plate
  std::vector<Pose> platePoses;  ///< Scene::plates[i].pose
};

/// Renders scene through cam with options. Deterministic: same inputs give the same bytes.
RenderResult render(const CameraModel& cam, const Scene& scene, const RenderOptions& options);

/// Linear albedo image (W * H, row-major): area average over each pixel from supersample^2 samples on an
/// n-rooks grid (each sample its own row and column at 1/s^2 spacing). adaptive = true takes one sample in pixels
/// whose footprint provably crosses no edge (same result to rounding); false supersamples every pixel.
std::vector<double> renderAlbedo(const CameraModel& cam, const Scene& scene, int supersample, bool adaptive = true);

/// Multiplies a linear W x H image by the illumination field.
void applyIllumination(std::vector<double>& img, int width, int height, const Illumination& illum);

/// Separable Gaussian blur of a linear W x H image in place; symmetric-reflect borders, so the image sum is kept.
void gaussianBlur(std::vector<double>& img, int width, int height, double sigmaPx);

/// Exposure, additive noise (seeded), rounding and clamping of a linear image to 8 bits.
Image expose(const std::vector<double>& img, int width, int height, const Exposure& exposure, double noiseSigma,
             std::uint64_t noiseSeed);

/// Ground truth for every CCC of scene.
std::vector<CccTruth> computeTruth(const CameraModel& cam, const Scene& scene);

}  // namespace arreg::sim
