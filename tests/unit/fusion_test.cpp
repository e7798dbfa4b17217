// fusion: GyroPredictor's rotation against closed forms (constant, linearly and quadratically changing rates,
// interpolated and extrapolated), its bias learning, dead band and gaps; the Q32 instantiation against the double one over a long
// run of turns; ImuClock's sample-counter unwrap and offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include "fixed_double.hpp"
#include "fusion/gyro_predictor_impl.hpp"
#include "fusion/imu_clock.hpp"

namespace arreg::fusion {
namespace {

constexpr uint64_t kPeriodNs = 5000000;  // 200 Hz

/// The angle (rad) of the rotation M and its z component of the axis times the angle, for rotations about z.
template <typename S>
double toD(S v) {
  if constexpr (std::is_same_v<S, double>) {
    return v;
  } else {
    return test::toDouble(v);
  }
}

template <typename S>
double zAngle(const Mat3<S>& m) {
  return std::atan2(toD(m[1][0]), toD(m[0][0]));
}

/// The angle between two rotations, rad.
template <typename A, typename B>
double angleBetween(const Mat3<A>& a, const Mat3<B>& b) {
  double trace = 0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      trace += toD(a[std::size_t(k)][std::size_t(i)]) * toD(b[std::size_t(k)][std::size_t(i)]);
  return std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0));
}

template <typename S>
Vec3<S> rate(double x, double y, double z) {
  if constexpr (std::is_same_v<S, double>) {
    return {x, y, z};
  } else {
    return {test::fromDouble<S>(x), test::fromDouble<S>(y), test::fromDouble<S>(z)};
  }
}

template <typename S>
class GyroPredictorTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, Q32>;
TYPED_TEST_SUITE(GyroPredictorTyped, Scalars);

TYPED_TEST(GyroPredictorTyped, ConstantRateTurnsTheWorldBackByRateTimesSpan) {
  using S = TypeParam;
  GyroPredictor<S> g;
  g.configure({});
  for (int i = 0; i <= 20; ++i) g.add(1000000000 + uint64_t(i) * kPeriodNs, rate<S>(0, 0, 1.0));  // 1 rad/s about z
  Mat3<S> m;
  // from a time between samples to one 20 ms past the newest: interpolated, then extrapolated
  const uint64_t t0 = 1000000000 + 17 * kPeriodNs + 1234567, t1 = 1000000000 + 20 * kPeriodNs + 20000000;
  ASSERT_EQ(g.motion(t0, t1, m), GyroGap::kNone);
  EXPECT_NEAR(zAngle(m), -1.0 * double(t1 - t0) * 1e-9, 1e-8);  // a world point turns the other way
  EXPECT_NEAR(toD(m[2][2]), 1.0, 1e-8);
}

TYPED_TEST(GyroPredictorTyped, LinearlyChangingRateIsIntegratedExactlyAheadToo) {
  using S = TypeParam;
  GyroPredictor<S> g;
  g.configure({});
  const double accel = 20.0;  // rad/s^2 about x: a head starting a fast turn
  for (int i = 0; i <= 10; ++i) {
    const double t = double(i) * 5e-3;
    g.add(uint64_t(i + 1) * kPeriodNs, rate<S>(accel * t, 0, 0));
  }
  Mat3<S> m;
  const double t0 = 30e-3, t1 = 50e-3 + 16.7e-3;  // rate a t, angle a (t1^2 - t0^2) / 2
  ASSERT_EQ(g.motion(kPeriodNs + uint64_t(t0 * 1e9), kPeriodNs + uint64_t(t1 * 1e9), m), GyroGap::kNone);
  const double expected = accel * (t1 * t1 - t0 * t0) / 2;
  EXPECT_NEAR(std::atan2(toD(m[1][2]), toD(m[2][2])), expected, 2e-6);  // M = Rx(-angle): m12 = sin(angle)
}

/// The angle (rad) about x from t0 to t1 (> 0) of the rate a GyroPredictor makes of samples of w(t) = a + b t +
/// c t^2 / 2 every h from t = 0 to tn: linear between the samples and, past tn, the parabola through the newest three
/// with its curvature c shrunk to cEff, w(t) - (c - cEff) / 2 (t - tn + h) (t - tn).
double bentAngle(double a, double b, double c, double cEff, double h, double tn, double t0, double t1) {
  const auto w = [&](double t) { return a + b * t + c * t * t / 2; };
  const auto rate = [&](double t) {
    if (t > tn) return w(t) - (c - cEff) / 2 * (t - tn + h) * (t - tn);
    const double lo = std::floor(t / h) * h;
    return w(lo) + (w(lo + h) - w(lo)) * (t - lo) / h;
  };
  double angle = 0;
  constexpr int kSteps = 20000;  // the midpoint rule, far finer than the tolerance
  for (int i = 0; i < kSteps; ++i) angle += rate(t0 + (t1 - t0) * (i + 0.5) / kSteps) * (t1 - t0) / kSteps;
  return angle;
}

TYPED_TEST(GyroPredictorTyped, AheadTheRateBendsByTheCurvatureBeyondTheBand) {
  using S = TypeParam;
  // an eased turn's rate (rate'' -4000 rad/s^3, the shake of sim/scenarios/fast_turns.json) and a gentle one
  // (300 rad/s^3, inside the 400 rad/s^3 band: the line through the newest two)
  for (const double c : {-4000.0, 300.0}) {
    GyroPredictor<S> g;
    g.configure({});
    const double a = 0.2, b = 30.0;
    for (int i = 0; i <= 10; ++i) {
      const double t = double(i) * 5e-3;
      g.add(uint64_t(i + 1) * kPeriodNs, rate<S>(a + b * t + c * t * t / 2, 0, 0));
    }
    const double cEff = std::abs(c) <= 400.0 ? 0.0 : c - std::copysign(400.0, c);
    Mat3<S> m;
    const double t0 = 30e-3, t1 = 50e-3 + 16.7e-3;
    ASSERT_EQ(g.motion(kPeriodNs + uint64_t(t0 * 1e9), kPeriodNs + uint64_t(t1 * 1e9), m), GyroGap::kNone);
    EXPECT_NEAR(std::atan2(toD(m[1][2]), toD(m[2][2])), bentAngle(a, b, c, cEff, 5e-3, 50e-3, t0, t1), 2e-6) << c;
  }
}

TYPED_TEST(GyroPredictorTyped, BiasIsLearnedWhileStillAndAStillHeadPredictsNoTurn) {
  using S = TypeParam;
  GyroPredictor<S> g;
  g.configure({});
  const double bias = 0.012;  // 0.7 deg/s, above the dead band until learned
  for (int i = 0; i < 1200; ++i) g.add(uint64_t(i + 1) * kPeriodNs, rate<S>(bias, -bias / 2, 0));
  EXPECT_NEAR(toD(g.bias()[0]), bias, 1e-6);
  EXPECT_NEAR(toD(g.bias()[1]), -bias / 2, 1e-6);
  Mat3<S> m;
  ASSERT_EQ(g.motion(1198 * kPeriodNs, 1201 * kPeriodNs + 16000000, m), GyroGap::kNone);
  EXPECT_EQ(angleBetween(m, identity3<double>()), 0.0) << "inside the dead band the rotation is the identity";
  // a real turn on top of the bias: the bias comes off
  for (int i = 1200; i < 1210; ++i) g.add(uint64_t(i + 1) * kPeriodNs, rate<S>(bias, -bias / 2, 0.5));
  ASSERT_EQ(g.motion(1205 * kPeriodNs, 1210 * kPeriodNs, m), GyroGap::kNone);
  EXPECT_NEAR(zAngle(m), -0.5 * 25e-3, 1e-6);
  EXPECT_LT(std::abs(toD(m[1][2])), 1e-6) << "no turn about x left from the bias";
}

TYPED_TEST(GyroPredictorTyped, SaysWhyItCannotPredict) {
  using S = TypeParam;
  GyroPredictor<S> g;
  g.configure({});
  Mat3<S> m;
  EXPECT_EQ(g.motion(0, 10, m), GyroGap::kTooFewSamples);
  g.add(100 * kPeriodNs, rate<S>(0, 0, 1));
  g.add(101 * kPeriodNs, rate<S>(0, 0, 1));
  EXPECT_EQ(g.motion(99 * kPeriodNs, 101 * kPeriodNs, m), GyroGap::kBeforeHistory);
  EXPECT_EQ(g.motion(101 * kPeriodNs, 101 * kPeriodNs + 200000000, m), GyroGap::kTooFarAhead);
  EXPECT_EQ(angleBetween(m, identity3<double>()), 0.0);
  g.add(101 * kPeriodNs, rate<S>(0, 0, 1));  // not newer
  EXPECT_EQ(g.rejected(), 1u);
  g.add(101 * kPeriodNs + 60000000, rate<S>(0, 0, 1));  // after a gap the history restarts
  EXPECT_EQ(g.samples(), 1u);
}

TEST(GyroPredictor, FixedPointFollowsTheDoubleReferenceOverALongRunOfTurns) {
  GyroPredictor<double> ref;
  GyroPredictor<Q32> fix;
  ref.configure({});
  fix.configure({});
  double worstDeg = 0;
  uint64_t t = 0;
  for (int i = 0; i < 200 * 60; ++i) {  // a minute at 200 Hz: turns up to 200 deg/s, nods, a shake, still moments
    t += kPeriodNs;
    const double s = double(t) * 1e-9;
    const double gate = std::fmod(s, 10.0) < 8.0 ? 1.0 : 0.0;
    const double wz = gate * 3.49 * std::sin(2.1 * s), wx = gate * 1.5 * std::sin(5.3 * s + 1),
                 wy = gate * 0.8 * std::sin(17 * s);
    ref.add(t, {wx, wy, wz});
    fix.add(t, rate<Q32>(wx, wy, wz));
    if (i % 3 != 0 || i < 10) continue;
    Mat3<double> a;
    Mat3<Q32> b;
    const uint64_t t0 = t - 2 * kPeriodNs - 1234567, t1 = t + 16666667;
    ASSERT_EQ(ref.motion(t0, t1, a), GyroGap::kNone);
    ASSERT_EQ(fix.motion(t0, t1, b), GyroGap::kNone);
    worstDeg = std::max(worstDeg, angleBetween(a, b) * 180 / M_PI);
  }
  std::printf("fixed point against double: worst %.2e deg over %d predictions\n", worstDeg, 200 * 60 / 3);
  EXPECT_LT(worstDeg, 0.01);
  EXPECT_GT(worstDeg, 0.0) << "the two instantiations really are different arithmetic";
}

TEST(ImuClock, UnwrapsTheSampleCounterAndTakesTheFastestArrivalAsTheOffset) {
  ImuClock clock;
  clock.configure(2000000);  // 2 ms transfer
  imu::ImuSample s;
  s.fields = imu::ImuSample::kHasSampleTimeFine;
  s.sampleTimeFine = 0xFFFFFFF0u;  // 16 ticks before the wrap
  s.arrivalNs = 5000000000;
  const uint64_t first = clock.sampleTimeNs(s);
  EXPECT_EQ(first, 5000000000u - 2000000u);
  s.sampleTimeFine = 0x00000010u;  // 32 ticks (3.2 ms) later, across the wrap, and it arrived 1 ms faster
  s.arrivalNs = 5000000000 + 3200000 - 1000000;
  EXPECT_EQ(clock.sampleTimeNs(s), 5000000000u + 3200000u - 1000000u - 2000000u);
  EXPECT_EQ(clock.offsetNs(), int64_t(5000000000 - 1000000 - 2000000) - int64_t(0xFFFFFFF0ull * 100000));
  imu::ImuSample noCounter;
  noCounter.arrivalNs = 7000000;
  EXPECT_EQ(clock.sampleTimeNs(noCounter), 5000000u);
}

}  // namespace
}  // namespace arreg::fusion
