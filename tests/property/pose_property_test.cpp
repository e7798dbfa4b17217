// Property tests of the pose stage on thousands of seeded random poses:
// - the Q32 firmware against the same math on double (same quantised inputs);
// - accuracy against ground truth with centre noise (the acceptance figures: median and p95 of rotation and distance);
// - the ambiguity figure's behaviour.
// Each test prints its seed and its worst case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "pose_reference.hpp"

namespace arreg::pose {
namespace {

using test::DCamera;
using test::DPose;
using test::toDouble;

constexpr uint64_t kSeed = 20261214;

struct Compare {
  double worstRotDeg = 0, worstTransRel = 0;
  int worstIndex = -1;
  int branchSwaps = 0;  // fixed and double chose different (equally good) hypotheses
};

/// Runs the Q32 estimator and the double reference on `n` random poses; returns the worst differences.
Compare compareFixedToReference(const DCamera& cam, int n, double sigmaPx, uint64_t seed) {
  std::mt19937_64 rng(seed);
  TargetModel model;
  test::fillDefaultModel(model);
  const CameraIntrinsics ci = cam.toFixed();
  PoseEstimator est;
  Compare out;
  for (int i = 0; i < n; ++i) {
    const DPose truth = test::randomPose(rng, 300, 1500, 65);
    const uint8_t pat = uint8_t(i % 2);
    const auto px = test::projectPattern(cam, truth, model.patterns[pat], &rng, sigmaPx);
    const target::TargetMatch m = test::matchFromPixels(px, pat);
    TargetPose fp;
    const Status<PoseError> st = est.run(m, model, ci, fp);
    EXPECT_TRUE(st.isOk()) << "pose " << i << " seed " << seed;
    PoseSolution<double> ref;
    EXPECT_EQ(estimatePlanarPose<double>(test::referenceProblem(m, model.patterns[pat], ci), ref), EstimateStatus::kOk);
    const Eigen::Matrix3d fr = test::rotationOf(fp);
    const Eigen::Vector3d ft = test::translationOf(fp);
    double rot = test::rotationDiffDeg(fr, ref.best.R);
    double trans = (ft - ref.best.t).norm() / ref.best.t.norm();
    // When both hypotheses fit equally well (ambiguity ~1), rounding may pick the other one: compare like with like.
    if (ref.hasSecond && rot > 1e-3 && toDouble(fp.ambiguity) > 0.98) {
      rot = test::rotationDiffDeg(fr, ref.second.R);
      trans = (ft - ref.second.t).norm() / ref.second.t.norm();
      ++out.branchSwaps;
    }
    if (rot > out.worstRotDeg || trans > out.worstTransRel) out.worstIndex = i;
    out.worstRotDeg = std::max(out.worstRotDeg, rot);
    out.worstTransRel = std::max(out.worstTransRel, trans);
  }
  return out;
}

void expectAgreement(const char* what, const Compare& c, uint64_t seed) {
  std::printf(
      "[%s] seed %llu: worst rotation difference %.3e deg, worst translation difference %.3e %% (pose #%d), "
      "equal-fit branch swaps %d\n",
      what, static_cast<unsigned long long>(seed), c.worstRotDeg, 100 * c.worstTransRel, c.worstIndex, c.branchSwaps);
  EXPECT_LT(c.worstRotDeg, 0.01) << what << " seed " << seed;
  EXPECT_LT(c.worstTransRel, 1e-4) << what << " seed " << seed;
}

TEST(PoseFixedVsReference, ExactCentres) {
  expectAgreement("exact", compareFixedToReference(DCamera{}, 2000, 0, kSeed), kSeed);
}

TEST(PoseFixedVsReference, NoisyCentres) {
  expectAgreement("noise 0.05 px", compareFixedToReference(DCamera{}, 2000, 0.05, kSeed + 1), kSeed + 1);
}

TEST(PoseFixedVsReference, NoisyCentresWithLensDistortion) {
  DCamera cam;
  cam.k1 = -0.25;
  cam.k2 = 0.08;
  cam.p1 = 0.0008;
  cam.p2 = -0.0005;
  expectAgreement("noise 0.05 px, distortion", compareFixedToReference(cam, 1000, 0.05, kSeed + 2), kSeed + 2);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

struct Accuracy {
  double rotMedian, rotP95, transMedian, transP95;
};

Accuracy accuracy(const DCamera& cam, int n, double sigmaPx, uint64_t seed) {
  std::mt19937_64 rng(seed);
  TargetModel model;
  test::fillDefaultModel(model);
  const CameraIntrinsics ci = cam.toFixed();
  PoseEstimator est;
  std::vector<double> rot, trans;
  for (int i = 0; i < n; ++i) {
    const DPose truth = test::randomPose(rng, 300, 1500, 65);
    const uint8_t pat = uint8_t(i % 2);
    const auto px = test::projectPattern(cam, truth, model.patterns[pat], &rng, sigmaPx);
    TargetPose fp;
    EXPECT_TRUE(est.run(test::matchFromPixels(px, pat), model, ci, fp).isOk());
    rot.push_back(test::rotationDiffDeg(test::rotationOf(fp), truth.R));
    trans.push_back((test::translationOf(fp) - truth.t).norm() / truth.t.norm());
  }
  const Accuracy a{percentile(rot, 0.5), percentile(rot, 0.95), percentile(trans, 0.5), percentile(trans, 0.95)};
  std::printf(
      "seed %llu, sigma %.3f px, %d poses: rotation error median %.4f deg, p95 %.4f deg; translation median "
      "%.4f %%, p95 %.4f %% of distance\n",
      static_cast<unsigned long long>(seed), sigmaPx, n, a.rotMedian, a.rotP95, 100 * a.transMedian, 100 * a.transP95);
  return a;
}

TEST(PoseAccuracy, ExactCentresReachGroundTruth) {
  const Accuracy a = accuracy(DCamera{}, 1000, 0, kSeed + 3);
  EXPECT_LT(a.rotP95, 1e-4);
  EXPECT_LT(a.transP95, 1e-6);
}

// The acceptance figures (median <= 0.05 deg / p95 <= 0.3 deg; median <= 0.05 % / p95 <= 0.2 % of distance), with
// 0.03 px RMS per coordinate on the centres, camera fx=800, fy=780, cx=320.5, cy=240.5, 640x480.
TEST(PoseAccuracy, MeetsAcceptanceWithCentreNoise) {
  const Accuracy a = accuracy(DCamera{}, 3000, 0.03, kSeed + 4);
  EXPECT_LE(a.rotMedian, 0.05);
  EXPECT_LE(a.rotP95, 0.3);
  EXPECT_LE(a.transMedian, 5e-4);
  EXPECT_LE(a.transP95, 2e-3);
}

// Ambiguity: near 1 for a small, face-on target (the tilt's sign is not in the data), small for a near, tilted one.
TEST(PoseAmbiguity, HighWhenFaceOnAndFarLowWhenNearAndTilted) {
  TargetModel model;
  test::fillDefaultModel(model);
  const DCamera cam;
  PoseEstimator est;
  std::mt19937_64 rng(kSeed + 5);
  auto ambiguityAt = [&](double tiltDeg, double dist) {
    DPose p;
    p.R = Eigen::Matrix3d(Eigen::AngleAxisd(tiltDeg * test::kPi / 180, Eigen::Vector3d::UnitY()));
    p.t = Eigen::Vector3d(0, 0, dist);
    TargetPose fp;
    EXPECT_TRUE(est.run(test::matchFromPixels(test::projectPattern(cam, p, model.patterns[0], &rng, 0.05), 0), model,
                        cam.toFixed(), fp)
                    .isOk());
    return toDouble(fp.ambiguity);
  };
  const double faceOnFar = ambiguityAt(2, 1500);
  const double tiltedNear = ambiguityAt(50, 350);
  std::printf("ambiguity: face-on at 1500 mm %.3f, 50 deg at 350 mm %.3f\n", faceOnFar, tiltedNear);
  EXPECT_GT(faceOnFar, 0.5);
  EXPECT_LE(faceOnFar, 1.0);
  EXPECT_LT(tiltedNear, 0.2);
  EXPECT_GT(tiltedNear, 0.0);
}

}  // namespace
}  // namespace arreg::pose
