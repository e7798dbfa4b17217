#include "sim/render.hpp"

#include <cmath>
#include <numbers>

namespace arreg::sim {
namespace {

CccTruth truthFor(const CameraModel& cam, const Plate& plate, const Eigen::Vector2d& centreMm, bool white) {
  constexpr int kSamples = 64;
  CccTruth t;
  t.white = white;
  t.centrePx = cam.project(plate.pose.apply(centreMm));
  t.fullyInFrame = plate.pose.apply(centreMm).z() > 0.0;
  double sum = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kSamples;
    const Eigen::Vector2d m = centreMm + plate.ccc.outerRadiusMm * Eigen::Vector2d(std::cos(a), std::sin(a));
    const Eigen::Vector3d xc = plate.pose.apply(m);
    const Eigen::Vector2d px = cam.project(xc);
    sum += (px - t.centrePx).norm();
    const bool inside =
        xc.z() > 0.0 && px.x() >= -0.5 && px.y() >= -0.5 && px.x() <= cam.width - 0.5 && px.y() <= cam.height - 0.5;
    t.fullyInFrame = t.fullyInFrame && inside;
  }
  t.outerRadiusPx = sum / kSamples;
  return t;
}

}  // namespace

std::vector<CccTruth> computeTruth(const CameraModel& cam, const Scene& scene) {
  std::vector<CccTruth> out;
  for (std::size_t p = 0; p < scene.plates.size(); ++p) {
    const Plate& plate = scene.plates[p];
    for (std::size_t i = 0; i < plate.whiteCccsMm.size(); ++i) {
      out.push_back(truthFor(cam, plate, plate.whiteCccsMm[i], true));
      out.back().plateIndex = static_cast<int>(p);
      out.back().pointIndex = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < plate.blackCccsMm.size(); ++i) {
      out.push_back(truthFor(cam, plate, plate.blackCccsMm[i], false));
      out.back().plateIndex = static_cast<int>(p);
      out.back().pointIndex = static_cast<int>(i);
    }
  }
  return out;
}

}  // namespace arreg::sim
