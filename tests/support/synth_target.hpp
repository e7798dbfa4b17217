#pragma once
/// Synthetic targets for tests (host only): the default A/B target model, a double pinhole camera with OpenCV
/// distortion, seeded random poses, and CCC lists made by projecting the model points.
#include "core/fixed_eigen.hpp"  // before any Eigen header (it defines eigen_assert)

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "core/geometry.hpp"
#include "fixed_double.hpp"
#include "vision/ccc.hpp"

namespace arreg::test {

inline constexpr double kPi = 3.14159265358979323846;

/// Pattern A (fifth point at x = +20) and B (x = -20); ring 6/12 mm.
inline PatternModel makePattern(const char* id, double fifthX) {
  PatternModel p;
  std::strncpy(p.id.data(), id, p.id.size() - 1);
  const double pts[5][2] = {{-80, -50}, {80, -50}, {80, 50}, {-80, 50}, {fifthX, -50}};
  for (int i = 0; i < 5; ++i) p.pointsMm[i] = Point2{fromDouble<Q32>(pts[i][0]), fromDouble<Q32>(pts[i][1])};
  return p;
}

inline void fillDefaultModel(TargetModel& m) {
  m.patterns.clear();
  (void)m.patterns.push_back(makePattern("A", 20));
  (void)m.patterns.push_back(makePattern("B", -20));
}

struct DCamera {
  double fx = 800, fy = 780, cx = 320.5, cy = 240.5;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  int width = 640, height = 480;

  CameraIntrinsics toFixed() const {
    CameraIntrinsics c;
    c.width = width;
    c.height = height;
    c.fx = fromDouble<Q32>(fx);
    c.fy = fromDouble<Q32>(fy);
    c.cx = fromDouble<Q32>(cx);
    c.cy = fromDouble<Q32>(cy);
    c.k1 = fromDouble<Q32>(k1);
    c.k2 = fromDouble<Q32>(k2);
    c.p1 = fromDouble<Q32>(p1);
    c.p2 = fromDouble<Q32>(p2);
    c.k3 = fromDouble<Q32>(k3);
    return c;
  }
  /// Projection with distortion of a camera-frame point.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const double x = p.x() / p.z(), y = p.y() / p.z();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    return {fx * xd + cx, fy * yd + cy};
  }
};

struct DPose {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

/// A pose at `distance` mm along a random ray inside the field of view, the target tilted by up to `maxTiltDeg`
/// from facing the camera, rolled by any angle.
inline DPose randomPose(std::mt19937_64& rng, double minDist, double maxDist, double maxTiltDeg,
                        double maxOffAxis = 0.25) {
  std::uniform_real_distribution<double> uni(0, 1);
  const double dist = minDist + (maxDist - minDist) * uni(rng);
  const Eigen::Vector3d ray =
      Eigen::Vector3d(maxOffAxis * (2 * uni(rng) - 1), maxOffAxis * 0.75 * (2 * uni(rng) - 1), 1).normalized();
  const double roll = 2 * kPi * uni(rng);
  const double tilt = maxTiltDeg * kPi / 180 * std::sqrt(uni(rng));
  const double tiltAxisAngle = 2 * kPi * uni(rng);
  const Eigen::Vector3d tiltAxis(std::cos(tiltAxisAngle), std::sin(tiltAxisAngle), 0);
  DPose p;
  p.R = Eigen::Matrix3d(Eigen::AngleAxisd(tilt, tiltAxis) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()));
  p.t = ray * dist;
  return p;
}

inline Eigen::Vector3d modelPoint(const PatternModel& pat, int i) {
  return {toDouble(pat.pointsMm[i].x), toDouble(pat.pointsMm[i].y), 0};
}

/// Outer radius, px, of a ring of `radiusMm` at camera point p on a plane with normal n (foreshortened:
/// geometric mean of the ellipse axes).
inline double ringRadiusPx(const DCamera& cam, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double radiusMm) {
  const double cosView = std::abs(n.dot(p.normalized()));
  return 0.5 * (cam.fx + cam.fy) * radiusMm / p.z() * std::sqrt(cosView);
}

inline vision::Ccc makeCcc(double x, double y, double outerR, double innerR, uint8_t contrast = 200) {
  vision::Ccc c;
  c.x = fromDouble<Q16>(x);
  c.y = fromDouble<Q16>(y);
  c.outerRadiusPx = fromDouble<Q16>(outerR);
  c.innerRadiusPx = fromDouble<Q16>(innerR);
  c.kind = vision::CccKind::kWhite;
  c.contrast = contrast;
  return c;
}

/// The five projected centres (plus Gaussian noise of `sigmaPx` per coordinate, if > 0).
inline std::array<Eigen::Vector2d, 5> projectPattern(const DCamera& cam, const DPose& pose, const PatternModel& pat,
                                                     std::mt19937_64* rng = nullptr, double sigmaPx = 0) {
  std::array<Eigen::Vector2d, 5> out;
  std::normal_distribution<double> noise(0, sigmaPx > 0 ? sigmaPx : 1);
  for (int i = 0; i < 5; ++i) {
    out[i] = cam.project(pose.R * modelPoint(pat, i) + pose.t);
    if (rng && sigmaPx > 0) out[i] += Eigen::Vector2d(noise(*rng), noise(*rng));
  }
  return out;
}

/// Appends the pattern's five CCCs as the front end would report them.
template <typename Vec>
void appendPatternCccs(const DCamera& cam, const DPose& pose, const PatternModel& pat, Vec& out,
                       std::mt19937_64* rng = nullptr, double sigmaPx = 0) {
  const auto px = projectPattern(cam, pose, pat, rng, sigmaPx);
  const Eigen::Vector3d n = pose.R.col(2);
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d p = pose.R * modelPoint(pat, i) + pose.t;
    const double r = ringRadiusPx(cam, p, n, 12);
    (void)out.push_back(makeCcc(px[i].x(), px[i].y(), r, r / 2));
  }
}

/// Rotation difference, degrees (robust for small angles).
inline double rotationDiffDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double f = (a - b).norm() / (2 * std::sqrt(2.0));
  return 2 * std::asin(std::min(1.0, f)) * 180 / kPi;
}

}  // namespace arreg::test
