// Display model, stereo disparity, near-plane and viewport clipping.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fixed_double.hpp"
#include "overlay/eye.hpp"
#include "overlay/model.hpp"
#include "overlay/project_stage.hpp"

namespace arreg::overlay {
namespace {

using test::fromDouble;
using test::toDouble;

EyeCalibration centredEye(int w = 640, int h = 480) {
  DisplayParams p;
  p.width = w;
  p.height = h;
  EyeCalibration e;
  e.display = makeDisplay(p).value();
  return e;
}

ObjectPose poseAt(int64_t x, int64_t y, int64_t z) { return ObjectPose{Mat3::identity(), vec3Mm(x, y, z)}; }

TEST(Display, ThirtyDegreesAcross640PixelsGivesTheTextbookFocalLength) {
  const DisplayModel d = centredEye().display;
  const double expected = 320.0 / std::tan(15.0 * std::numbers::pi / 180.0);  // 1194.256 px
  EXPECT_NEAR(toDouble(d.focalPx), expected, 1e-6);
  EXPECT_DOUBLE_EQ(toDouble(d.cx), 319.5);
  EXPECT_DOUBLE_EQ(toDouble(d.cy), 239.5);
  // The display's outer pixel edges are +-15 degrees off axis.
  const Point2 edge = projectToDisplay(d, Vec3{fromDouble<Q32>(std::tan(15.0 * std::numbers::pi / 180.0) * 1000.0),
                                               Q32(), Q32::fromInt(1000)});
  EXPECT_NEAR(toDouble(edge.x), 639.5, 1e-5);
}

TEST(Display, InvalidParametersAreRejected) {
  DisplayParams p;
  p.width = 0;
  EXPECT_EQ(makeDisplay(p).error(), OverlayError::kBadDisplay);
  p = DisplayParams{};
  p.height = limits::kMaxDisplayHeight + 1;
  EXPECT_EQ(makeDisplay(p).error(), OverlayError::kBadDisplay);
  p = DisplayParams{};
  p.nearMm = Q32();
  EXPECT_EQ(makeDisplay(p).error(), OverlayError::kBadDisplay);
  HeadModel h;
  h.ipdMm = Q32::fromInt(-1);
  EXPECT_EQ(makeStereo(h, DisplayParams{}).error(), OverlayError::kBadDisplay);
}

TEST(Stereo, EyesDifferByIpdTimesFocalOverDepth) {
  HeadModel head;  // ipd 64 mm, camera 20 mm in front of the eyes
  const StereoCalibration s = makeStereo(head, DisplayParams{}).value();
  OverlayModel m;
  m.reset("P");
  ASSERT_TRUE(addLine(m, vec3Mm(0, 60, 0), vec3Mm(1, 60, 0)).isOk());  // y = 60 puts it level with the eyes
  ProjectStage stage;
  ProjectedOverlay left, right;
  const double f = toDouble(s.left.display.focalPx);
  for (int64_t z : {300, 500, 1000, 2000, 5000}) {
    ASSERT_TRUE(stage.run(m, poseAt(0, 0, z), s.left, left).isOk());
    ASSERT_TRUE(stage.run(m, poseAt(0, 0, z), s.right, right).isOk());
    ASSERT_EQ(left.vertices.size(), 2u);
    ASSERT_EQ(right.vertices.size(), 2u);
    const double eyeDepth = double(z) + 20.0;
    const double disparity = toDouble(left.vertices[0].px.x) - toDouble(right.vertices[0].px.x);
    EXPECT_NEAR(disparity, 64.0 * f / eyeDepth, 1e-6) << "z = " << z;
    EXPECT_NEAR(toDouble(left.vertices[0].px.y), 239.5, 1e-6);  // level with the eyes: on the centre row
    EXPECT_EQ(left.vertices[0].px.y, right.vertices[0].px.y);
    // The point is straight ahead of the midpoint: the eyes see it symmetrically about the centre column.
    EXPECT_NEAR(toDouble(left.vertices[0].px.x) - 319.5, 319.5 - toDouble(right.vertices[0].px.x), 1e-6);
  }
}

TEST(ClipNear, InsideCrossingBehindAndBehindTheEye) {
  const Q32 nearMm = Q32::fromInt(50);
  bool clipped = true;
  Vec3 a = vec3Mm(-10, 5, 100), b = vec3Mm(10, -5, 300);
  ASSERT_TRUE(clipNear(a, b, nearMm, clipped));
  EXPECT_FALSE(clipped);
  EXPECT_EQ(a, vec3Mm(-10, 5, 100));
  EXPECT_EQ(b, vec3Mm(10, -5, 300));

  a = vec3Mm(-100, 0, 0), b = vec3Mm(100, 40, 100);  // crosses z = 50 half way
  ASSERT_TRUE(clipNear(a, b, nearMm, clipped));
  EXPECT_TRUE(clipped);
  EXPECT_EQ(a, vec3Mm(0, 20, 50));
  EXPECT_EQ(b, vec3Mm(100, 40, 100));

  a = vec3Mm(10, 0, 400), b = vec3Mm(10, 0, -200);  // far end behind the eye
  ASSERT_TRUE(clipNear(a, b, nearMm, clipped));
  EXPECT_TRUE(clipped);
  EXPECT_EQ(b, vec3Mm(10, 0, 50));

  a = vec3Mm(0, 0, 49), b = vec3Mm(5, 5, 10);  // in front of the eye but inside the near plane
  EXPECT_FALSE(clipNear(a, b, nearMm, clipped));
  a = vec3Mm(0, 0, -10), b = vec3Mm(5, 5, -300);  // behind the eye
  EXPECT_FALSE(clipNear(a, b, nearMm, clipped));
}

TEST(ClipRect, InsideCrossingThroughAndOutside) {
  const Point2 lo{fromDouble<Q32>(-0.5), fromDouble<Q32>(-0.5)};
  const Point2 hi{fromDouble<Q32>(639.5), fromDouble<Q32>(479.5)};
  const auto pt = [](double x, double y) { return Point2{fromDouble<Q32>(x), fromDouble<Q32>(y)}; };
  bool clipped = true;
  Point2 a = pt(10, 10), b = pt(600, 400);
  ASSERT_TRUE(clipRect(a, b, lo, hi, clipped));
  EXPECT_FALSE(clipped);
  EXPECT_EQ(a, pt(10, 10));

  a = pt(-100.5, 100), b = pt(99.5, 300);  // crosses the left edge at y = 200
  ASSERT_TRUE(clipRect(a, b, lo, hi, clipped));
  EXPECT_TRUE(clipped);
  EXPECT_EQ(a, pt(-0.5, 200));
  EXPECT_EQ(b, pt(99.5, 300));

  a = pt(-1000, 240), b = pt(2000, 240);  // through, both ends outside
  ASSERT_TRUE(clipRect(a, b, lo, hi, clipped));
  EXPECT_EQ(a, pt(-0.5, 240));
  EXPECT_EQ(b, pt(639.5, 240));

  a = pt(-10, 5), b = pt(5, -10);  // passes the top-left corner outside (x + y = -5): Cohen-Sutherland's hard case
  EXPECT_FALSE(clipRect(a, b, lo, hi, clipped));
  a = pt(700, 10), b = pt(800, 400);  // entirely right of the display
  EXPECT_FALSE(clipRect(a, b, lo, hi, clipped));
}

TEST(ProjectStage, ClipsToTheViewportAndCountsWhatItDropped) {
  OverlayModel m;
  m.reset("V");
  ASSERT_TRUE(addLine(m, vec3Mm(-1000, 0, 0), vec3Mm(1000, 0, 0)).isOk());    // wider than the view
  ASSERT_TRUE(addLine(m, vec3Mm(-10, -10, 0), vec3Mm(10, 10, 0)).isOk());     // inside
  ASSERT_TRUE(addLine(m, vec3Mm(5000, 0, 0), vec3Mm(5000, 100, 0)).isOk());   // far right: outside
  ASSERT_TRUE(addLine(m, vec3Mm(0, 0, -2000), vec3Mm(0, 10, -1500)).isOk());  // behind the eye
  ASSERT_TRUE(addLine(m, vec3Mm(0, 0, 0), vec3Mm(0, 0, -2000)).isOk());       // towards and past the eye
  const EyeCalibration eye = centredEye();
  ProjectStage stage;
  ProjectedOverlay out;
  ASSERT_TRUE(stage.run(m, poseAt(0, 0, 1000), eye, out).isOk());
  EXPECT_EQ(out.width, 640);
  EXPECT_EQ(out.height, 480);
  EXPECT_EQ(out.edgesBehind, 1);
  EXPECT_EQ(out.edgesOutside, 1);
  EXPECT_EQ(out.edgesNearClipped, 1);
  ASSERT_EQ(out.segments.size(), 3u);
  EXPECT_EQ(out.segments[0].edge, 0);
  EXPECT_DOUBLE_EQ(toDouble(out.segments[0].x0), -0.5);
  EXPECT_DOUBLE_EQ(toDouble(out.segments[0].x1), 639.5);
  EXPECT_NEAR(toDouble(out.segments[0].y0), 239.5, 1e-4);
  EXPECT_EQ(out.segments[1].edge, 1);
  EXPECT_EQ(out.segments[2].edge, 4);
  for (const Segment2& s : out.segments) {
    for (Q16 x : {s.x0, s.x1}) EXPECT_TRUE(toDouble(x) >= -0.5 && toDouble(x) <= 639.5);
    for (Q16 y : {s.y0, s.y1}) EXPECT_TRUE(toDouble(y) >= -0.5 && toDouble(y) <= 479.5);
  }
  // Vertices in front of the near plane, whether in view or not: both of edges 0, 1, 2, and (0,0,0) of edge 4.
  EXPECT_EQ(out.vertices.size(), 7u);
}

}  // namespace
}  // namespace arreg::overlay
