#include "sim/target_model.hpp"

namespace arreg::sim {

double blackSurroundRadiusMm(const CccSpec& ccc) { return ccc.outerRadiusMm + (ccc.outerRadiusMm - ccc.innerRadiusMm); }

Target defaultTarget() {
  Target target;
  target.patterns.push_back({"A",
                             {Eigen::Vector2d(-80, -50), Eigen::Vector2d(80, -50), Eigen::Vector2d(80, 50),
                              Eigen::Vector2d(-80, 50), Eigen::Vector2d(20, -50)}});
  target.patterns.push_back({"B",
                             {Eigen::Vector2d(-80, -50), Eigen::Vector2d(80, -50), Eigen::Vector2d(80, 50),
                              Eigen::Vector2d(-80, 50), Eigen::Vector2d(-20, -50)}});
  return target;
}

std::vector<Eigen::Vector2d> defaultBlackFiducialsMm() {
  // Inside the rectangle, >= 30 mm (r2 + r3) from every pattern point and from each other, off the P0-P1 line.
  return {Eigen::Vector2d(-40, 10), Eigen::Vector2d(0, 10), Eigen::Vector2d(40, 10)};
}

}  // namespace arreg::sim
