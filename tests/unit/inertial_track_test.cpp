// fusion::InertialTrack (dead reckoning) against closed forms: a pose carried by a constant yaw rate turns by
// rate x time about the camera centre or about a pivot; the error bound grows as documented with time, the angle
// turned and the drift a moving object shows; the track stops past maxNs, past its hold bound, on a gyro gap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fixed_double.hpp"
#include "fusion/gyro_predictor.hpp"
#include "fusion/inertial_track.hpp"

namespace arreg::fusion {
namespace {

constexpr uint64_t kPeriodNs = 5000000;  // 200 Hz
constexpr uint64_t kFrameNs = 16666667;
constexpr uint64_t kStartNs = 1000000000;

double d(Q32 v) { return test::toDouble(v); }
Q32 q(double v) { return test::fromDouble<Q32>(v); }

/// A gyro turning at `yawRadPerS` about the camera's y axis (down) from kStartNs until `endS` seconds later, its
/// samples handed out as time goes on (the history holds the last kGyroHistory of them, as in the frame loop).
struct TurningGyro {
  GyroPredictor<Q32> g;
  double yawRadPerS = 0.0;
  uint64_t nextNs = kStartNs, endNs = 0;
  TurningGyro(double yaw, double endS) : yawRadPerS(yaw), endNs(kStartNs + uint64_t(endS * 1e9)) {
    g.configure(GyroParams<Q32>{});
    advance(kStartNs);
  }
  void advance(uint64_t ns) {
    for (; nextNs <= ns && nextNs <= endNs; nextNs += kPeriodNs) g.add(nextNs, {Q32(), q(yawRadPerS), Q32()});
  }
};

/// Carries `tr` frame by frame from kStartNs + frame to `untilNs` (every frame one carry, as the frame loop does).
TrackStop carryFrames(InertialTrack& tr, TurningGyro& gyro, const DeadReckoningParams& p, uint64_t untilNs) {
  for (uint64_t t = kStartNs + kFrameNs; t <= untilNs; t += kFrameNs) {
    gyro.advance(t);
    const TrackStop s = tr.carry(t, gyro.g, p, Q32::fromInt(800));
    if (s != TrackStop::kNone) return s;
  }
  return TrackStop::kNone;
}

TEST(InertialTrack, CarriedPoseTurnsTheOtherWayByRateTimesTime) {
  const double rate = 1.0;  // rad/s, the camera turning right about y
  TurningGyro g(rate, 0.3);
  InertialTrack tr;
  tr.restart(kStartNs, identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(500)});
  DeadReckoningParams p;
  p.holdBoundPx = Q32::fromInt(1000);
  const uint64_t end = kStartNs + 15 * kFrameNs;  // 0.25 s
  ASSERT_EQ(carryFrames(tr, g, p, end), TrackStop::kNone);
  EXPECT_TRUE(tr.carried());
  // the object straight ahead is seen turned by -rate t about y: x = -500 sin(rate t), z = 500 cos(rate t)
  const double angle = rate * double(end - kStartNs) * 1e-9;
  EXPECT_NEAR(d(tr.tMm()[0]), -500 * std::sin(angle), 1e-3);
  EXPECT_NEAR(d(tr.tMm()[2]), 500 * std::cos(angle), 1e-3);
  EXPECT_NEAR(d(tr.R()[0][2]), -std::sin(angle), 1e-6);
  // still a rotation after 15 products
  double off = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = 0;
      for (int k = 0; k < 3; ++k)
        dot += d(tr.R()[std::size_t(k)][std::size_t(i)]) * d(tr.R()[std::size_t(k)][std::size_t(j)]);
      off = std::max(off, std::abs(dot - (i == j ? 1.0 : 0.0)));
    }
  EXPECT_LT(off, 1e-8);
}

TEST(InertialTrack, AboutAPivotTheCameraCentreTravels) {
  const double rate = 1.0;
  TurningGyro g(rate, 0.3);
  InertialTrack tr;
  tr.restart(kStartNs, identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(500)});
  DeadReckoningParams p;
  p.holdBoundPx = Q32::fromInt(1000);
  p.pivotMm = {Q32(), Q32(), Q32::fromInt(-100)};  // the neck 100 mm behind the camera
  const uint64_t end = kStartNs + 15 * kFrameNs;
  ASSERT_EQ(carryFrames(tr, g, p, end), TrackStop::kNone);
  // t' = M (t - c) + c with M = Ry(-angle): the object 600 mm from the pivot
  const double angle = rate * double(end - kStartNs) * 1e-9;
  EXPECT_NEAR(d(tr.tMm()[0]), -600 * std::sin(angle), 1e-3);
  EXPECT_NEAR(d(tr.tMm()[2]), 600 * std::cos(angle) - 100, 1e-3);
}

TEST(InertialTrack, BoundGrowsWithTimeAndAngleAsDocumented) {
  const double rate = 0.5;
  TurningGyro g(rate, 1.2);
  InertialTrack tr;
  tr.restart(kStartNs, identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(500)});
  const DeadReckoningParams p;                    // bias 0.1 deg/s, scale 0.5 %, pivot error 10 mm, no drift yet
  const uint64_t end = kStartNs + 30 * kFrameNs;  // 0.5 s
  ASSERT_EQ(carryFrames(tr, g, p, end), TrackStop::kNone);
  const double elapsed = double(end - kStartNs) * 1e-9, turned = rate * elapsed;
  const double expected = 0.1 * M_PI / 180 * elapsed + (0.005 + 10.0 / (500 * std::cos(turned))) * turned;
  EXPECT_NEAR(d(tr.boundRad(p)), expected, 2e-4 * expected);
  // at the display time, one frame further
  EXPECT_GT(d(tr.boundRad(p, kFrameNs)), d(tr.boundRad(p)));
}

TEST(InertialTrack, StopsPastItsHoldBoundItsTimeLimitAndOnAGyroGap) {
  TurningGyro fast(3.0, 1.0);
  InertialTrack tr;
  tr.restart(kStartNs, identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(500)});
  DeadReckoningParams p;
  EXPECT_EQ(carryFrames(tr, fast, p, kStartNs + 60 * kFrameNs), TrackStop::kBoundExceeded);
  EXPECT_FALSE(tr.active());

  TurningGyro slow(0.01, 2.5);
  tr.restart(kStartNs, identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(500)});
  p.maxNs = 1000000000;
  EXPECT_EQ(carryFrames(tr, slow, p, kStartNs + 90 * kFrameNs), TrackStop::kTooLong);

  TurningGyro brief(0.5, 0.1);  // samples end at 0.1 s: 100 ms extrapolation at most
  tr.restart(kStartNs, identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(500)});
  EXPECT_EQ(carryFrames(tr, brief, DeadReckoningParams{}, kStartNs + 20 * kFrameNs), TrackStop::kGyroGap);
}

TEST(InertialTrack, AnObjectMovingInTheWorldRaisesTheDriftAndTheBound) {
  TurningGyro still(0.0, 1.0);
  InertialTrack tr;
  const DeadReckoningParams p;
  tr.restart(kStartNs, identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(500)});
  // vision sees the object 5 mm further right every frame: 0.01 rad a frame, 0.6 rad/s
  for (int k = 1; k <= 5; ++k) {
    const uint64_t t = kStartNs + uint64_t(k) * kFrameNs;
    still.advance(t);
    ASSERT_EQ(tr.carry(t, still.g, p, Q32::fromInt(800)), TrackStop::kNone);
    tr.restart(t, identity3<Q32>(), {Q32::fromInt(5 * k), Q32(), Q32::fromInt(500)});
  }
  EXPECT_NEAR(d(tr.driftRadPerS()), 0.01 / (double(kFrameNs) * 1e-9), 0.02);
  // one frame of dead reckoning: the bound holds the drift of a frame
  still.advance(kStartNs + 6 * kFrameNs);
  ASSERT_EQ(tr.carry(kStartNs + 6 * kFrameNs, still.g, p, Q32::fromInt(800)), TrackStop::kNone);
  EXPECT_GT(d(tr.boundRad(p)), 0.009);
}

}  // namespace
}  // namespace arreg::fusion
