// Unit tests of firmware/track's still-frame pose averaging: noise reduction on still poses (seeded, printed),
// restart on motion, the running-mean cap, and the re-orthonormalisation. Tolerances are stated where asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "track/pose_filter.hpp"

namespace arreg::track {
namespace {

double d(Q32 q) { return double(q.raw()) / 4294967296.0; }
Q32 q(double v) { return Q32::fromRaw(int64_t(std::llround(v * 4294967296.0))); }

const std::array<Point2, 4> kCorners = {Point2{Q32::fromInt(-80), Q32::fromInt(-50)},
                                        Point2{Q32::fromInt(80), Q32::fromInt(-50)},
                                        Point2{Q32::fromInt(80), Q32::fromInt(50)},
                                        Point2{Q32::fromInt(-80), Q32::fromInt(50)}};

/// A pose rotated by small angles (rad) about x, y, z and translated, as Q32 (exact rotation, Rodrigues).
PoseQ32 makePose(double ax, double ay, double az, double tx, double ty, double tz) {
  const double th = std::sqrt(ax * ax + ay * ay + az * az);
  double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (th > 0) {
    const double k[3] = {ax / th, ay / th, az / th};
    const double c = std::cos(th), s = std::sin(th);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[i][j] = (i == j ? c : 0) + (1 - c) * k[i] * k[j];
    R[0][1] -= s * k[2];
    R[0][2] += s * k[1];
    R[1][0] += s * k[2];
    R[1][2] -= s * k[0];
    R[2][0] -= s * k[1];
    R[2][1] += s * k[0];
  }
  PoseQ32 p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.R[std::size_t(i)][std::size_t(j)] = q(R[i][j]);
  p.tMm = {q(tx), q(ty), q(tz)};
  return p;
}

PoseFilter makeFilter(uint32_t maxSamples = 64) {
  PoseFilter f;
  PoseFilterParams p;
  p.maxSamples = maxSamples;
  f.configure(p, Q32::fromInt(792), Q32::fromInt(792), kCorners);
  return f;
}

TEST(PoseFilter, AveragingStillPosesCutsTheJitter) {
  const unsigned seed = 20261214;
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> angle(0.0, 1e-4);  // ~0.08 px of corner motion at f = 792 px
  std::normal_distribution<double> mm(0.0, 0.05);
  PoseFilter f = makeFilter();
  const PoseQ32 truth = makePose(0.1, -0.2, 0.05, 10, -5, 550);
  double rawSq = 0, filtSq = 0;
  int n = 0;
  for (int i = 0; i < 200; ++i) {
    const PoseQ32 m =
        makePose(0.1 + angle(rng), -0.2 + angle(rng), 0.05 + angle(rng), 10 + mm(rng), -5 + mm(rng), 550 + 4 * mm(rng));
    PoseFilterOutput out;
    f.update(m, out);
    EXPECT_EQ(out.restarted, i == 0) << "noise must stay inside the gate, frame " << i;
    if (i >= 100) {  // the mean has settled (64-sample cap)
      const double r = d(f.cornerDeviationPx(m, truth));
      const double e = d(f.cornerDeviationPx(out.pose, truth));
      rawSq += r * r;
      filtSq += e * e;
      ++n;
    }
  }
  const double rawRms = std::sqrt(rawSq / n), filtRms = std::sqrt(filtSq / n);
  std::printf("raw corner jitter %.4f px rms, filtered %.4f px rms\n", rawRms, filtRms);
  // An exponential average of weight 1/64 keeps sqrt(1/127) of white noise: ~0.09x. Allow 0.25x.
  EXPECT_LT(filtRms, 0.25 * rawRms);
}

TEST(PoseFilter, MotionRestartsWithTheMeasurement) {
  PoseFilter f = makeFilter();
  PoseFilterOutput out;
  const PoseQ32 a = makePose(0, 0, 0, 0, 0, 550);
  for (int i = 0; i < 10; ++i) f.update(a, out);
  EXPECT_EQ(out.samples, 10u);
  // 2 mm sideways at 550 mm is ~2.9 px: beyond the 0.75 px gate.
  const PoseQ32 b = makePose(0, 0, 0, 2, 0, 550);
  f.update(b, out);
  EXPECT_TRUE(out.restarted);
  EXPECT_EQ(out.samples, 1u);
  EXPECT_EQ(out.pose.tMm[0], b.tMm[0]) << "no lag after a restart";
  // 0.2 mm (0.29 px) is inside the gate: averaged, half way after two samples.
  const PoseQ32 c = makePose(0, 0, 0, 2.2, 0, 550);
  f.update(c, out);
  EXPECT_FALSE(out.restarted);
  EXPECT_NEAR(d(out.pose.tMm[0]), 2.1, 1e-6);
  EXPECT_NEAR(d(out.deviationPx), 0.2 * 792 / 550, 0.01);
}

TEST(PoseFilter, RunningMeanIsCapped) {
  PoseFilter f = makeFilter(4);
  PoseFilterOutput out;
  for (int i = 0; i < 10; ++i) f.update(makePose(0, 0, 0, 0, 0, 550), out);
  EXPECT_EQ(out.samples, 4u);
  // With the cap at 4 a step of 0.1 mm is followed with weight 1/4.
  f.update(makePose(0, 0, 0, 0.1, 0, 550), out);
  EXPECT_NEAR(d(out.pose.tMm[0]), 0.025, 1e-6);
}

TEST(PoseFilter, OrthonormaliseRepairsAnAveragedRotation) {
  // The mean of rotations by +-0.2 rad about z is a scaled rotation (cos 0.2 on the diagonal): fix it.
  const PoseQ32 a = makePose(0, 0, 0.2, 0, 0, 0), b = makePose(0, 0, -0.2, 0, 0, 0);
  std::array<std::array<Q32, 3>, 3> m{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) m[i][j] = (a.R[i][j] + b.R[i][j]).divInt(2);
  EXPECT_NEAR(d(m[0][0]), std::cos(0.2), 1e-9);
  const auto r = orthonormalise(m);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(d(r[i][j]), i == j ? 1.0 : 0.0, 1e-8) << i << j;
}

TEST(PoseFilter, BehindTheCameraIsInfinitelyFar) {
  PoseFilter f = makeFilter();
  EXPECT_EQ(f.cornerDeviationPx(makePose(0, 0, 0, 0, 0, 550), makePose(0, 0, 0, 0, 0, -10)), Q32::max());
}

}  // namespace
}  // namespace arreg::track
