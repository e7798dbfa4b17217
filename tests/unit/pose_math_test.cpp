// Unit tests of the scalar-generic pose math, each step on double (the reference) and on Q32 (the firmware).
#include <gtest/gtest.h>

#include <random>

#include "pose_reference.hpp"

namespace arreg::pose {
namespace {

using test::fromDouble;
using test::toDouble;

template <typename S>
Vec3<S> v3(double x, double y, double z) {
  if constexpr (std::is_same_v<S, double>) return Vec3<S>(x, y, z);
  else return Vec3<S>(fromDouble<S>(x), fromDouble<S>(y), fromDouble<S>(z));
}

Eigen::Matrix3d toD(const Mat3<Q32>& m) {
  Eigen::Matrix3d d;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d(i, j) = toDouble(m(i, j));
  return d;
}

TEST(FixedEigen, ProductsNormsAndCrossMatchDouble) {
  Mat3<Q32> a;
  Eigen::Matrix3d ad;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      ad(i, j) = u(rng);
      a(i, j) = fromDouble<Q32>(ad(i, j));
      ad(i, j) = toDouble(a(i, j));
    }
  const Vec3<Q32> v = v3<Q32>(1.5, -2.25, 300.125);
  const Eigen::Vector3d vd(1.5, -2.25, 300.125);
  const Eigen::Vector3d prod = ad * vd;
  const Vec3<Q32> pq = a * v;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(toDouble(pq(i)), prod(i), 1e-7);
  EXPECT_NEAR(toDouble(v.norm()), vd.norm(), 1e-8);
  const Vec3<Q32> c = v.cross(pq);
  const Eigen::Vector3d cd = vd.cross(prod);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(toDouble(c(i)), cd(i), 1e-4);
  EXPECT_NEAR(toDouble((a * a).trace()), (ad * ad).trace(), 1e-5);
  EXPECT_EQ(toDouble(Mat3<Q32>::Identity()(1, 1)), 1.0);
  EXPECT_EQ(toDouble(Mat3<Q32>::Zero()(0, 1)), 0.0);
}

TEST(FixedEigen, IntegerConstructorIsExactAndExplicit) {
  EXPECT_EQ(Q32(3).raw(), int64_t(3) << 32);
  EXPECT_EQ(Q32(-2), Q32::fromInt(-2));
  EXPECT_EQ(Q16(7), Q16::fromInt(7));
  static_assert(!std::is_convertible_v<int, Q32>, "only explicit construction from integers");
  EXPECT_EQ(Eigen::NumTraits<Q32>::epsilon(), Q32::epsilon());
}

// eigen_assert is ours (core/fixed_eigen.hpp) and does not depend on NDEBUG: this test is built with -DNDEBUG.
TEST(FixedEigenDeathTest, EigenAssertSurvivesReleaseBuilds) {
#ifndef NDEBUG
  GTEST_SKIP() << "meaningful only with NDEBUG";
#endif
#ifdef ARREG_UNDER_EMULATOR
  // qemu-user does not survive gtest's fork-and-abort death tests (it spins); the host runs this one.
  GTEST_SKIP() << "death tests do not run under qemu-user";
#endif
  Vec3<Q32> v = Vec3<Q32>::Zero();
  volatile int index = 3;
  EXPECT_DEATH({ v(index) = Q32(1); }, "");
}

TEST(Cayley, IsTheRotationBy2AtanAboutA) {
  const Eigen::Vector3d a(0.1, -0.2, 0.05);
  const Mat3<double> c = cayley<double>(a);
  const Eigen::Matrix3d expect(Eigen::AngleAxisd(2 * std::atan(a.norm()), a.normalized()));
  EXPECT_LT((c - expect).norm(), 1e-14);
  const Mat3<Q32> cq = cayley<Q32>(v3<Q32>(0.1, -0.2, 0.05));
  EXPECT_LT((toD(cq) - expect).norm(), 1e-8);
  EXPECT_LT((toD(cq).transpose() * toD(cq) - Eigen::Matrix3d::Identity()).norm(), 1e-8);
}

TEST(Reorthonormalise, RemovesFirstOrderDrift) {
  Eigen::Matrix3d r(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  r(0, 1) += 1e-4;
  r(2, 2) -= 2e-4;
  const double before = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  const Eigen::Matrix3d o = reorthonormalise<double>(r);
  const double after = (o.transpose() * o - Eigen::Matrix3d::Identity()).norm();
  EXPECT_GT(before, 1e-4);
  EXPECT_LT(after, 3 * before * before);  // quadratic convergence
}

TEST(RotationFromColumns, RecoversARotationFromScaledColumns) {
  const Eigen::Matrix3d r(Eigen::AngleAxisd(1.1, Eigen::Vector3d(-1, 0.5, 2).normalized()));
  const Eigen::Matrix3d got = rotationFromColumns<double>(r.col(0) * 37.0, r.col(1) * 37.0);
  EXPECT_LT((got - r).norm(), 1e-12);
  Mat3<Q32> rq;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rq(i, j) = fromDouble<Q32>(r(i, j) * 37.0);
  EXPECT_LT((toD(rotationFromColumns<Q32>(rq.col(0), rq.col(1))) - r).norm(), 1e-8);
}

TEST(MinimalRotation, MapsNToMAndRefusesOpposites) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, -1).normalized();
  const Eigen::Vector3d m = Eigen::Vector3d(-0.1, 0.4, -1).normalized();
  Eigen::Matrix3d r;
  ASSERT_TRUE(minimalRotation<double>(n, m, r));
  EXPECT_LT((r * n - m).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT(std::abs((r * n.cross(m)).dot(n.cross(m).normalized()) - n.cross(m).norm()), 1e-12);  // axis fixed
  EXPECT_FALSE(minimalRotation<double>(n, Eigen::Vector3d(-n), r));
}

TEST(Undistort, InvertsTheOpenCvModelInBothScalars) {
  test::DCamera cam;
  cam.k1 = -0.28;
  cam.k2 = 0.09;
  cam.p1 = 0.001;
  cam.p2 = -0.0015;
  cam.k3 = -0.01;
  const CameraIntrinsics ci = cam.toFixed();
  const Distortion<Q32> kq{ci.k1, ci.k2, ci.p1, ci.p2, ci.k3};
  const Distortion<double> kd{cam.k1, cam.k2, cam.p1, cam.p2, cam.k3};
  double worstD = 0, worstQ = 0;
  for (double x = -0.4; x <= 0.4; x += 0.1)
    for (double y = -0.3; y <= 0.3; y += 0.1) {
      const Eigen::Vector2d px = cam.project(Eigen::Vector3d(x, y, 1));
      const Eigen::Vector2d xd((px.x() - cam.cx) / cam.fx, (px.y() - cam.cy) / cam.fy);
      const Vec2<double> ud = undistortNormalised<double>(xd, kd, 20);
      const Vec2<Q32> uq =
          undistortNormalised<Q32>(Vec2<Q32>(fromDouble<Q32>(xd.x()), fromDouble<Q32>(xd.y())), kq, 20);
      worstD = std::max(worstD, (ud - Eigen::Vector2d(x, y)).norm());
      worstQ = std::max(worstQ, std::hypot(toDouble(uq.x()) - x, toDouble(uq.y()) - y));
    }
  EXPECT_LT(worstD * cam.fx, 1e-3);  // px: 20 iterations reach the ideal point at the frame corner
  EXPECT_LT(worstQ * cam.fx, 1e-3);
}

TEST(SolveLdlt, SolvesSpdSystemsLikeEigen) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix<double, 6, 6> j;
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k) j(i, k) = u(rng);
  Eigen::Matrix<double, 6, 6> a = j.transpose() * j + Eigen::Matrix<double, 6, 6>::Identity() * 0.1;
  Eigen::Matrix<double, 6, 1> b;
  for (int i = 0; i < 6; ++i) b(i) = u(rng);
  Eigen::Matrix<double, 6, 1> x;
  ASSERT_TRUE((solveLdlt<double, 6>(a, b, x)));
  EXPECT_LT((a * x - b).norm(), 1e-12);
  MatN<Q32, 6> aq;
  VecN<Q32, 6> bq, xq;
  for (int i = 0; i < 6; ++i) {
    bq(i) = fromDouble<Q32>(b(i));
    for (int k = 0; k < 6; ++k) aq(i, k) = fromDouble<Q32>(a(i, k));
  }
  ASSERT_TRUE((solveLdlt<Q32, 6>(aq, bq, xq)));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(toDouble(xq(i)), x(i), 1e-6);
  a(3, 3) = -1;  // not positive definite
  EXPECT_FALSE((solveLdlt<double, 6>(a, b, x)));
}

struct Scene {
  test::DCamera cam;
  test::DPose pose;
  PatternModel pat = test::makePattern("A", 20);
  std::array<Vec2<double>, 4> modelD() const {
    std::array<Vec2<double>, 4> m;
    for (int i = 0; i < 4; ++i) m[i] = test::modelPoint(pat, i).head<2>();
    return m;
  }
  std::array<Vec2<double>, 4> imageNormD() const {
    std::array<Vec2<double>, 4> m;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = pose.R * test::modelPoint(pat, i) + pose.t;
      m[i] = p.head<2>() / p.z();
    }
    return m;
  }
};

Scene tiltedScene(double tiltDeg, double dist) {
  Scene s;
  s.pose.R = Eigen::Matrix3d(Eigen::AngleAxisd(tiltDeg * test::kPi / 180, Eigen::Vector3d(0.6, 0.8, 0)) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  s.pose.t = Eigen::Vector3d(40, -25, dist);
  return s;
}

TEST(HungYehHarwood, ExactOnNoiseFreeCornersInBothScalars) {
  for (double tilt : {0.0, 20.0, 45.0, 65.0}) {
    const Scene s = tiltedScene(tilt, 700);
    Pose<double> pd;
    ASSERT_TRUE(hungYehHarwood<double>(s.modelD(), s.imageNormD(), pd)) << tilt;
    EXPECT_LT(test::rotationDiffDeg(pd.R, s.pose.R), 1e-9) << tilt;
    EXPECT_LT((pd.t - s.pose.t).norm(), 1e-9) << tilt;
    std::array<Vec2<Q32>, 4> mq, iq;
    for (int i = 0; i < 4; ++i) {
      mq[i] = Vec2<Q32>(fromDouble<Q32>(s.modelD()[i].x()), fromDouble<Q32>(s.modelD()[i].y()));
      iq[i] = Vec2<Q32>(fromDouble<Q32>(s.imageNormD()[i].x()), fromDouble<Q32>(s.imageNormD()[i].y()));
    }
    Pose<Q32> pq;
    ASSERT_TRUE(hungYehHarwood<Q32>(mq, iq, pq)) << tilt;
    EXPECT_LT(test::rotationDiffDeg(toD(pq.R), s.pose.R), 1e-5) << tilt;
    EXPECT_LT(std::abs(toDouble(pq.t.z()) - s.pose.t.z()), 1e-4) << tilt;
  }
}

TEST(HungYehHarwood, RefusesColinearCorners) {
  Scene s = tiltedScene(10, 700);
  auto img = s.imageNormD();
  img[2] = (img[0] + img[1]) / 2;  // three image points on a line
  img[3] = (img[0] * 3 + img[1]) / 4;
  Pose<double> p;
  EXPECT_FALSE(hungYehHarwood<double>(s.modelD(), img, p));
}

TEST(FlipHypothesis, ReflectsTheNormalAboutTheLineOfSight) {
  const Scene s = tiltedScene(30, 1400);
  Pose<double> truth{s.pose.R, s.pose.t};
  Pose<double> flip;
  ASSERT_TRUE(flipHypothesis<double>(truth, Vec2<double>(0, 0), flip));
  const Eigen::Vector3d v = s.pose.t.normalized();
  const Eigen::Vector3d n = s.pose.R.col(2);
  EXPECT_LT((flip.R.col(2) - (2 * n.dot(v) * v - n)).norm(), 1e-12);
  EXPECT_LT((flip.t - truth.t).norm(), 1e-9);  // centre kept
  EXPECT_NEAR(test::rotationDiffDeg(flip.R, truth.R), 2 * std::acos(std::abs(n.dot(v))) * 180 / test::kPi, 1e-6);
}

TEST(RefinePose, ConvergesFromAPerturbedStartAndNeverRaisesTheCost) {
  const Scene s = tiltedScene(35, 900);
  std::array<Vec2<double>, 5> model, ideal;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d p = s.pose.R * test::modelPoint(s.pat, i) + s.pose.t;
    model[i] = test::modelPoint(s.pat, i).head<2>();
    ideal[i] = Vec2<double>(s.cam.fx * p.x() / p.z() + s.cam.cx, s.cam.fy * p.y() / p.z() + s.cam.cy);
  }
  const Pinhole<double> cam{s.cam.fx, s.cam.fy, s.cam.cx, s.cam.cy};
  Pose<double> p{Eigen::Matrix3d(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, -1, 0.5).normalized())) * s.pose.R,
                 s.pose.t + Eigen::Vector3d(8, -5, 30)};
  Pose<double> one = p;
  const RefineReport<double> r1 = refinePose<double, 5>(model, ideal, cam, RefineLimits{1}, one);
  const RefineReport<double> r = refinePose<double, 5>(model, ideal, cam, RefineLimits{20}, p);
  ASSERT_TRUE(r.ok);
  EXPECT_LT(test::rotationDiffDeg(p.R, s.pose.R), 1e-8);
  EXPECT_LT((p.t - s.pose.t).norm(), 1e-7);
  EXPECT_LT(r.costPx2, 1e-12);
  EXPECT_LE(r.costPx2, r1.costPx2);
  EXPECT_LT(r.iterations, 20);
}

}  // namespace
}  // namespace arreg::pose
