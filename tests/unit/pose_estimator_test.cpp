// Unit tests of the Q32 PoseEstimator stage and of the app's target pipeline (recognition then pose).
#include <gtest/gtest.h>

#include "app/target_pipeline.hpp"
#include "pose_reference.hpp"

namespace arreg::pose {
namespace {

using test::DCamera;
using test::DPose;
using test::toDouble;

DPose poseAt(double x, double y, double z, double tiltDeg, double rollDeg) {
  DPose p;
  p.R = Eigen::Matrix3d(Eigen::AngleAxisd(tiltDeg * test::kPi / 180, Eigen::Vector3d(0.6, -0.8, 0)) *
                        Eigen::AngleAxisd(rollDeg * test::kPi / 180, Eigen::Vector3d::UnitZ()));
  p.t = Eigen::Vector3d(x, y, z);
  return p;
}

class PoseEstimatorTest : public ::testing::Test {
 protected:
  void SetUp() override { test::fillDefaultModel(model_); }
  DCamera cam_;
  TargetModel model_;
  PoseEstimator est_;
};

TEST_F(PoseEstimatorTest, RecoversAnExactPoseWithIdAndPoints) {
  const DPose truth = poseAt(30, -20, 650, 40, 70);
  const auto px = test::projectPattern(cam_, truth, model_.patterns[1]);
  const target::TargetMatch m = test::matchFromPixels(px, 1);
  TargetPose p;
  ASSERT_TRUE(est_.run(m, model_, cam_.toFixed(), p).isOk());
  EXPECT_EQ(p.patternIndex, 1);
  EXPECT_STREQ(p.id.data(), "B");
  EXPECT_EQ(p.pointsPx, m.pointsPx);
  EXPECT_LT(test::rotationDiffDeg(test::rotationOf(p), truth.R), 1e-4);
  EXPECT_LT((test::translationOf(p) - truth.t).norm(), 1e-3);
  EXPECT_LT(toDouble(p.reprojRmsPx), 1e-4);  // Q16 quantisation of the centres only
  EXPECT_GT(toDouble(p.secondRmsPx), 0.1);   // 40 degrees at 650 mm: the flip does not fit
  EXPECT_LT(toDouble(p.ambiguity), 0.05);
  EXPECT_GT(p.iterations, 0);
}

TEST_F(PoseEstimatorTest, UndistortsTheCentresFirst) {
  cam_.k1 = -0.3;
  cam_.k2 = 0.1;
  cam_.p1 = 0.001;
  const DPose truth = poseAt(120, 80, 600, 30, 10);  // towards a corner, where distortion is large
  TargetPose p;
  ASSERT_TRUE(est_.run(test::matchFromPixels(test::projectPattern(cam_, truth, model_.patterns[0]), 0), model_,
                       cam_.toFixed(), p)
                  .isOk());
  EXPECT_LT(test::rotationDiffDeg(test::rotationOf(p), truth.R), 1e-3);
  EXPECT_LT((test::translationOf(p) - truth.t).norm(), 1e-2);
}

// Tracking mode: last frame's pose as the start. A target that moved a little is refined from it to the full
// solve's minimum (within the refinement's stopping threshold) and keeps the prior's ambiguity; a prior that does
// not verify falls back to the full solve, bit for bit; another pattern's prior, or warm start off, is ignored.
TEST_F(PoseEstimatorTest, WarmStartRefinesThePriorOrFallsBackToTheFullSolve) {
  const CameraIntrinsics ci = cam_.toFixed();
  TargetPose prior, warm, cold;
  ASSERT_TRUE(
      est_.run(test::matchFromPixels(test::projectPattern(cam_, poseAt(30, -20, 650, 40, 70), model_.patterns[1]), 1),
               model_, ci, prior)
          .isOk());
  const DPose moved = poseAt(34, -18, 656, 41, 69);
  const target::TargetMatch m = test::matchFromPixels(test::projectPattern(cam_, moved, model_.patterns[1]), 1);
  ASSERT_TRUE(est_.run(m, model_, ci, &prior, warm).isOk());
  EXPECT_EQ(est_.stats().warmStarts, 1u);
  ASSERT_TRUE(est_.run(m, model_, ci, cold).isOk());
  EXPECT_LT(test::rotationDiffDeg(test::rotationOf(warm), test::rotationOf(cold)), 1e-4);
  EXPECT_LT((test::translationOf(warm) - test::translationOf(cold)).norm(), 1e-3);
  EXPECT_LT(test::rotationDiffDeg(test::rotationOf(warm), moved.R), 1e-4);
  EXPECT_EQ(warm.ambiguity, prior.ambiguity);
  EXPECT_EQ(warm.secondRmsPx, prior.secondRmsPx);
  EXPECT_LT(warm.iterations, cold.iterations);

  TargetPose far = prior;  // a start 1 m away: its refinement does not come back within 0.5 px in 10 steps
  far.tMm[0] = far.tMm[0] + Q32(1000);
  far.tMm[2] = far.tMm[2] + Q32(3000);
  TargetPose fallback;
  ASSERT_TRUE(est_.run(m, model_, ci, &far, fallback).isOk());
  EXPECT_EQ(est_.stats().warmFallbacks, 1u);
  EXPECT_EQ(fallback.R, cold.R);
  EXPECT_EQ(fallback.tMm, cold.tMm);
  EXPECT_EQ(fallback.ambiguity, cold.ambiguity);

  TargetPose otherPattern = prior, ignored;
  otherPattern.patternIndex = 0;
  ASSERT_TRUE(est_.run(m, model_, ci, &otherPattern, ignored).isOk());
  EXPECT_EQ(ignored.R, cold.R);
  PoseParams off;
  off.warmStart = false;
  PoseEstimator noWarm(off);
  ASSERT_TRUE(noWarm.run(m, model_, ci, &prior, ignored).isOk());
  EXPECT_EQ(ignored.R, cold.R);
  EXPECT_EQ(noWarm.stats().warmStarts, 0u);
  EXPECT_EQ(est_.stats().warmStarts, 1u);
}

TEST_F(PoseEstimatorTest, RejectsFivePointsThatNoRigidTargetExplains) {
  const DPose truth = poseAt(0, 0, 800, 20, 0);
  auto px = test::projectPattern(cam_, truth, model_.patterns[0]);
  px[2] += Eigen::Vector2d(12, -9);  // one corner off by 15 px
  TargetPose p;
  const Status<PoseError> st = est_.run(test::matchFromPixels(px, 0), model_, cam_.toFixed(), p);
  ASSERT_FALSE(st.isOk());
  EXPECT_EQ(st.error(), PoseError::kReprojection);
  EXPECT_GT(toDouble(p.reprojRmsPx), 1.5);
  EXPECT_EQ(est_.stats().reprojectionRejected, 1u);
}

TEST_F(PoseEstimatorTest, RefusesBadInputs) {
  const auto px = test::projectPattern(cam_, poseAt(0, 0, 800, 20, 0), model_.patterns[0]);
  TargetPose p;
  EXPECT_EQ(est_.run(test::matchFromPixels(px, 5), model_, cam_.toFixed(), p).error(), PoseError::kBadPattern);
  CameraIntrinsics bad = cam_.toFixed();
  bad.fy = Q32();
  EXPECT_EQ(est_.run(test::matchFromPixels(px, 0), model_, bad, p).error(), PoseError::kBadIntrinsics);
  target::TargetMatch colinear = test::matchFromPixels(px, 0);
  colinear.pointsPx[2] = colinear.pointsPx[1];
  colinear.pointsPx[3] = colinear.pointsPx[0];
  EXPECT_EQ(est_.run(colinear, model_, cam_.toFixed(), p).error(), PoseError::kDegenerate);
}

TEST_F(PoseEstimatorTest, PipelineReportsBothTargetsWithTheirPoses) {
  StaticVector<vision::Ccc, 32> cccs;
  const DPose a = poseAt(-170, 10, 1100, 25, 5), b = poseAt(170, -10, 1000, 35, -20);
  test::appendPatternCccs(cam_, a, model_.patterns[0], cccs);
  test::appendPatternCccs(cam_, b, model_.patterns[1], cccs);
  (void)cccs.push_back(test::makeCcc(600, 30, 5, 2.5));  // clutter
  (void)cccs.push_back(test::makeCcc(20, 450, 7, 3.5));
  target::Recogniser rec;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches;
  StaticVector<TargetPose, limits::kMaxTargetPoses> poses;
  app::TargetPipelineReport report;
  ASSERT_TRUE(app::runTargetPipeline(cccs, model_, cam_.toFixed(), rec, est_, matches, poses, report).isOk());
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(report.matches, 2u);
  EXPECT_EQ(report.poseFailures, 0u);
  EXPECT_FALSE(report.recognitionCapHit);
  EXPECT_STREQ(poses[0].id.data(), "A");
  EXPECT_STREQ(poses[1].id.data(), "B");
  EXPECT_LT(test::rotationDiffDeg(test::rotationOf(poses[0]), a.R), 1e-3);
  EXPECT_LT(test::rotationDiffDeg(test::rotationOf(poses[1]), b.R), 1e-3);
  EXPECT_LT((test::translationOf(poses[0]) - a.t).norm(), 0.01);
  EXPECT_LT((test::translationOf(poses[1]) - b.t).norm(), 0.01);

  StaticVector<vision::Ccc, 4> none;
  EXPECT_EQ(app::runTargetPipeline(none, model_, cam_.toFixed(), rec, est_, matches, poses, report).error(),
            app::TargetPipelineError::kNoTarget);
  EXPECT_TRUE(poses.empty());
}

}  // namespace
}  // namespace arreg::pose
