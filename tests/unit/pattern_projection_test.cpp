// track::projectPattern against a double pinhole with OpenCV distortion: the five centres and the rings' radii of
// a tilted, shifted pose, and the refusal of a point behind the camera.
#include <gtest/gtest.h>

#include <cmath>

#include "track/pattern_projection.hpp"

namespace arreg::track {
namespace {

double d(Q32 v) { return double(v.raw()) / 4294967296.0; }
Q32 q(double v) { return Q32::fromRaw(int64_t(std::llround(v * 4294967296.0))); }

TEST(PatternProjection, CentresAndRadiiMatchThePinholeWithDistortion) {
  CameraIntrinsics cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = q(800);
  cam.fy = q(780);
  cam.cx = q(320.5);
  cam.cy = q(240.5);
  cam.k1 = q(-0.2);
  cam.k2 = q(0.05);
  cam.p1 = q(0.001);
  cam.p2 = q(-0.002);
  const double a = 0.3;  // turned about y
  PoseQ32 pose;
  pose.R = {{{q(std::cos(a)), Q32(), q(std::sin(a))},
             {Q32(), Q32::fromInt(1), Q32()},
             {q(-std::sin(a)), Q32(), q(std::cos(a))}}};
  pose.tMm = {q(30), q(-20), q(600)};
  const std::array<Point2, 5> pts = {
      {{q(-80), q(-50)}, {q(80), q(-50)}, {q(80), q(50)}, {q(-80), q(50)}, {q(20), q(-50)}}};
  PatternHint h;
  ASSERT_TRUE(projectPattern(pose, pts, Q32::fromInt(12), cam, h));
  for (std::size_t i = 0; i < 5; ++i) {
    const double X = std::cos(a) * d(pts[i].x) + 30, Y = d(pts[i].y) - 20, Z = -std::sin(a) * d(pts[i].x) + 600;
    const double x = X / Z, y = Y / Z, r2 = x * x + y * y, radial = 1 - 0.2 * r2 + 0.05 * r2 * r2;
    const double xd = x * radial + 2 * 0.001 * x * y - 0.002 * (r2 + 2 * x * x);
    const double yd = y * radial + 0.001 * (r2 + 2 * y * y) - 2 * 0.002 * x * y;
    EXPECT_NEAR(d(h.pointsPx[i].x), 800 * xd + 320.5, 1e-5) << i;  // Q32 rounding of the inputs: ~2e-6 px
    EXPECT_NEAR(d(h.pointsPx[i].y), 780 * yd + 240.5, 1e-5) << i;
    EXPECT_NEAR(double(h.outerRadiusPx[i].raw()) / 65536.0, 12 * 800 / Z, 1e-4) << i;
  }
}

TEST(PatternProjection, APointBehindTheCameraHasNoImagePosition) {
  CameraIntrinsics cam;
  cam.fx = cam.fy = Q32::fromInt(800);
  PoseQ32 pose;
  pose.R = {{{Q32::fromInt(1), Q32(), Q32()}, {Q32(), Q32::fromInt(1), Q32()}, {Q32(), Q32(), Q32::fromInt(1)}}};
  pose.tMm = {Q32(), Q32(), Q32::fromInt(-10)};
  const std::array<Point2, 5> pts{};
  PatternHint h;
  EXPECT_FALSE(projectPattern(pose, pts, Q32::fromInt(12), cam, h));
}

}  // namespace
}  // namespace arreg::track
