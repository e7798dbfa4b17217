#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace arreg::sim {

/// Concentric Contrasting Circle dimensions, millimetres on the model plane.
struct CccSpec {
  double innerRadiusMm = 6.0;   ///< r1: centre disc radius
  double outerRadiusMm = 12.0;  ///< r2: outer edge of the ring
};

/// Radius of the black surround of a black CCC: r3 = r2 + (r2 - r1), mm.
double blackSurroundRadiusMm(const CccSpec& ccc);

/// One five-point pattern: P0..P3 rectangle corners in order, P4 the fifth point on side P0->P1. Model plane z = 0.
struct TargetPattern {
  std::string id;                           ///< "A" or "B"
  std::array<Eigen::Vector2d, 5> pointsMm;  ///< white CCC centres, mm
};

/// A planar target: the CCC geometry, the recognisable patterns and extra black-CCC fiducials.
struct Target {
  CccSpec ccc;
  std::vector<TargetPattern> patterns;
  std::vector<Eigen::Vector2d> fiducialsMm;  ///< black CCC centres, mm
};

/// Patterns A ([-80,-50],[80,-50],[80,50],[-80,50],[20,-50]) and B (fifth point [-20,-50]); no black fiducials.
Target defaultTarget();

/// Three black-CCC fiducial positions clear of both patterns' circles (for scenes that want black CCCs), mm.
std::vector<Eigen::Vector2d> defaultBlackFiducialsMm();

}  // namespace arreg::sim
