// The session's registration-error computation (session/registration.hpp) against hand-derived numbers: the
// drawn positions come from firmware/overlay's ProjectStage, the truth side is double. A pose equal to the truth
// must score ~0; a pose shifted sideways by dx at depth Z must score f * dx / Z on every vertex.
#include <gtest/gtest.h>

#include "overlay/eye.hpp"
#include "overlay/pc_models.hpp"
#include "overlay/project_stage.hpp"
#include "session/firmware_setup.hpp"
#include "session/registration.hpp"

namespace arreg::session {
namespace {

struct Fixture {
  Fixture() {
    EXPECT_TRUE(overlay::buildPcMaintenanceLibrary(library).isOk());
    overlay::HeadModel head;  // camera 60 mm above and 20 mm in front of the eyes, axes parallel
    auto s = overlay::makeStereo(head, overlay::DisplayParams{});
    EXPECT_TRUE(s.isOk());
    stereo = s.value();
  }
  overlay::OverlayLibrary library;
  overlay::StereoCalibration stereo;
};

overlay::ObjectPose poseQ(double tx, double ty, double tz) {
  overlay::ObjectPose p;
  p.tMm = {toQ32(tx), toQ32(ty), toQ32(tz)};
  return p;
}

sim::Pose poseD(double tx, double ty, double tz) {
  sim::Pose p;
  p.t = {tx, ty, tz};
  return p;
}

TEST(RegistrationError, ZeroWhenDrawnAtTheTruePose) {
  static Fixture fx;
  static overlay::ProjectStage project;
  static overlay::ProjectedOverlay drawn;
  const overlay::OverlayModel& cover = fx.library.models[0];
  for (const overlay::EyeCalibration* eye : {&fx.stereo.left, &fx.stereo.right}) {
    ASSERT_TRUE(project.run(cover, poseQ(-40, 60, 580), *eye, drawn).isOk());
    EyeError e;
    accumulateEyeError(cover, drawn, *eye, poseD(-40, 60, 580), e);
    EXPECT_EQ(e.vertices, int(cover.verticesMm().size())) << "all of the cover model is on the display";
    EXPECT_LT(e.maxPx, 1e-6);
  }
}

TEST(RegistrationError, SidewaysShiftScoresFocalTimesShiftOverDepth) {
  static Fixture fx;
  static overlay::ProjectStage project;
  static overlay::ProjectedOverlay drawn;
  const overlay::OverlayModel& cover = fx.library.models[0];
  const overlay::EyeCalibration& eye = fx.stereo.left;
  ASSERT_TRUE(project.run(cover, poseQ(-39, 60, 580), eye, drawn).isOk());  // drawn 1 mm to the right
  EyeError e;
  accumulateEyeError(cover, drawn, eye, poseD(-40, 60, 580), e);
  // Model plane z = 0 at camera depth 580 is eye depth 600; f = 320 / tan 15 deg = 1194.26 px.
  const double expected = 320.0 / std::tan(15.0 * M_PI / 180.0) * 1.0 / 600.0;
  ASSERT_GT(e.vertices, 0);
  EXPECT_NEAR(e.meanPx(), expected, 1e-6);
  EXPECT_NEAR(e.maxPx, expected, 1e-6);
}

TEST(RegistrationError, OnlyVerticesOnTheDisplayCount) {
  static Fixture fx;
  static overlay::ProjectStage project;
  static overlay::ProjectedOverlay drawn;
  const overlay::OverlayModel& interior = fx.library.models[1];
  // Far to the right: the disk-controller outline (x = 100..220 mm) leaves the 30-degree display.
  ASSERT_TRUE(project.run(interior, poseQ(60, 60, 580), fx.stereo.right, drawn).isOk());
  EyeError e;
  accumulateEyeError(interior, drawn, fx.stereo.right, poseD(60, 60, 580), e);
  EXPECT_GT(e.vertices, 0);
  EXPECT_LT(e.vertices, int(interior.verticesMm().size()));
  EXPECT_LT(e.maxPx, 1e-6);
}

TEST(RegistrationError, TrueProjectionMatchesThePinhole) {
  static Fixture fx;
  Eigen::Vector2d px;
  // A point 600 mm in front of the right eye on its axis lands on the principal point.
  // Right eye = camera + (0, -60, 20) - (32, 0, 0): the camera point (32, 60, 580).
  ASSERT_TRUE(trueDisplayPx(fx.stereo.right, poseD(32, 60, 580), Eigen::Vector3d::Zero(), px));
  EXPECT_NEAR(px.x(), 319.5, 1e-9);
  EXPECT_NEAR(px.y(), 239.5, 1e-9);
  EXPECT_FALSE(trueDisplayPx(fx.stereo.right, poseD(0, 0, -100), Eigen::Vector3d::Zero(), px));
}

}  // namespace
}  // namespace arreg::session
