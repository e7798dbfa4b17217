// End-to-end property of recognition + pose on synthetic CCC lists: with lens distortion, centre noise and
// clutter, every target in view gets a pose of the right pattern, and no accepted pose is wrong.
#include <gtest/gtest.h>

#include <cstdio>

#include "app/target_pipeline.hpp"
#include "pose_reference.hpp"

namespace arreg::app {
namespace {

constexpr uint64_t kSeed = 31337;

bool inFrame(const test::DCamera& cam, const std::array<Eigen::Vector2d, 5>& px) {
  for (const auto& p : px)
    if (p.x() < 15 || p.y() < 15 || p.x() > cam.width - 15 || p.y() > cam.height - 15) return false;
  return true;
}

TEST(PipelineProperty, PosesEveryTargetAndNoImpostorThroughABarrelLens) {
  std::mt19937_64 rng(kSeed);
  TargetModel model;
  test::fillDefaultModel(model);
  test::DCamera cam;
  cam.k1 = -0.25;
  cam.k2 = 0.08;
  const CameraIntrinsics ci = cam.toFixed();
  target::Recogniser rec;
  pose::PoseEstimator est;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches;
  StaticVector<pose::TargetPose, limits::kMaxTargetPoses> poses;
  int scenes = 0, posed = 0, wrong = 0, alternates = 0;
  double worstRot = 0;
  for (int i = 0; scenes < 3000; ++i) {
    const test::DPose truth = test::randomPose(rng, 300, 1500, 65);
    const int pat = i % 2;
    if (!inFrame(cam, test::projectPattern(cam, truth, model.patterns[pat]))) continue;
    ++scenes;
    StaticVector<vision::Ccc, 32> cccs;
    test::appendPatternCccs(cam, truth, model.patterns[pat], cccs, &rng, 0.05);
    std::uniform_real_distribution<double> ux(0, 640), uy(0, 480), ur(3, 14);
    for (int k = 0; k < 8; ++k) {
      const double r = ur(rng);
      (void)cccs.push_back(test::makeCcc(ux(rng), uy(rng), r, r / 2, 120));
    }
    TargetPipelineReport report;
    if (!runTargetPipeline(cccs, model, ci, rec, est, matches, poses, report).isOk()) continue;
    alternates += int(report.alternatesUsed);
    for (const pose::TargetPose& p : poses) {
      const double rot = test::rotationDiffDeg(test::rotationOf(p), truth.R);
      const bool right =
          p.patternIndex == pat && rot < 2 && (test::translationOf(p) - truth.t).norm() < 0.02 * truth.t.norm();
      if (right) {
        ++posed;
        worstRot = std::max(worstRot, rot);
      } else {
        ++wrong;
        std::printf(
            "wrong pose in scene %d: pattern %d (true %d), rotation error %.3f deg, translation error %.3f%%,"
            " distance %.0f mm, reprojection %.3f px\n",
            scenes, p.patternIndex, pat, rot, 100.0 * (test::translationOf(p) - truth.t).norm() / truth.t.norm(),
            truth.t.norm(), test::toDouble(p.reprojRmsPx));
      }
    }
  }
  std::printf(
      "seed %llu: %d scenes (k1 -0.25, 0.05 px noise, 8 clutter CCCs): posed %d, wrong poses %d, "
      "alternates used %d, worst rotation error %.3f deg\n",
      static_cast<unsigned long long>(kSeed), scenes, posed, wrong, alternates, worstRot);
  EXPECT_GE(posed, scenes * 995 / 1000);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(alternates, 0);  // the fallback path was exercised (an impostor beat a true target to shared CCCs)
}

}  // namespace
}  // namespace arreg::app
