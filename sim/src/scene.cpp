#include "sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace arreg::sim {

Plate makePlate(const Target& target, std::size_t patternIndex, const Pose& pose) {
  Plate plate;
  plate.pose = pose;
  plate.ccc = target.ccc;
  const auto& points = target.patterns.at(patternIndex).pointsMm;
  plate.whiteCccsMm.assign(points.begin(), points.end());
  plate.blackCccsMm = target.fiducialsMm;
  return plate;
}

PlateRect plateRect(const Plate& plate) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d lo(inf, inf);
  Eigen::Vector2d hi(-inf, -inf);
  auto grow = [&](const Eigen::Vector2d& c, double edgeMm) {
    lo = lo.cwiseMin(c - Eigen::Vector2d::Constant(edgeMm));
    hi = hi.cwiseMax(c + Eigen::Vector2d::Constant(edgeMm));
  };
  for (const auto& c : plate.whiteCccsMm) {
    grow(c, plate.ccc.outerRadiusMm);
  }
  for (const auto& c : plate.blackCccsMm) {
    grow(c, blackSurroundRadiusMm(plate.ccc));
  }
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(2.0 * plate.ccc.outerRadiusMm);
  return {lo - margin, hi + margin};
}

std::vector<Eigen::Vector2d> cccOutlineMm(const Plate& plate, int samplesPerCircle) {
  std::vector<Eigen::Vector2d> out;
  auto ring = [&](const Eigen::Vector2d& c, double r) {
    for (int i = 0; i < samplesPerCircle; ++i) {
      const double a = 2.0 * std::numbers::pi * i / samplesPerCircle;
      out.emplace_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  };
  for (const auto& c : plate.whiteCccsMm) {
    ring(c, plate.ccc.outerRadiusMm);
  }
  for (const auto& c : plate.blackCccsMm) {
    ring(c, blackSurroundRadiusMm(plate.ccc));
  }
  return out;
}

BoxPx plateFootprintPx(const CameraModel& cam, const Plate& plate) {
  const PlateRect rect = plateRect(plate);
  const std::array<Eigen::Vector2d, 4> corners = {rect.minMm, Eigen::Vector2d(rect.maxMm.x(), rect.minMm.y()),
                                                  rect.maxMm, Eigen::Vector2d(rect.minMm.x(), rect.maxMm.y())};
  const double inf = std::numeric_limits<double>::infinity();
  BoxPx box{{inf, inf}, {-inf, -inf}};
  constexpr int kStepsPerSide = 64;  // distortion bows the sides; 64 steps keep the sag well under a pixel
  for (int side = 0; side < 4; ++side) {
    for (int s = 0; s < kStepsPerSide; ++s) {
      const double f = static_cast<double>(s) / kStepsPerSide;
      const Eigen::Vector2d m = (1.0 - f) * corners[side] + f * corners[(side + 1) % 4];
      const Eigen::Vector3d xc = plate.pose.apply(m);
      if (xc.z() <= 1e-6) {
        return {{-0.5, -0.5}, {cam.width - 0.5, cam.height - 0.5}};
      }
      const Eigen::Vector2d px = cam.project(xc);
      box.min = box.min.cwiseMin(px);
      box.max = box.max.cwiseMax(px);
    }
  }
  return box;
}

std::optional<double> plateAlbedoAt(const Plate& plate, const PlateRect& rect, const Eigen::Vector2d& pMm,
                                    const Albedos& albedos) {
  if (pMm.x() < rect.minMm.x() || pMm.y() < rect.minMm.y() || pMm.x() >= rect.maxMm.x() || pMm.y() >= rect.maxMm.y()) {
    return std::nullopt;
  }
  const double r1sq = plate.ccc.innerRadiusMm * plate.ccc.innerRadiusMm;
  const double r2sq = plate.ccc.outerRadiusMm * plate.ccc.outerRadiusMm;
  const double r3 = blackSurroundRadiusMm(plate.ccc);
  for (const auto& c : plate.whiteCccsMm) {
    const double d2 = (pMm - c).squaredNorm();
    if (d2 < r2sq) {
      return d2 < r1sq ? albedos.white : albedos.black;
    }
  }
  for (const auto& c : plate.blackCccsMm) {
    const double d2 = (pMm - c).squaredNorm();
    if (d2 < r3 * r3) {
      return (d2 < r1sq || d2 >= r2sq) ? albedos.black : albedos.white;
    }
  }
  return albedos.white;
}

}  // namespace arreg::sim
