// fusion over whole sessions: the scenarios' IMU streams (sim/include/sim/imu_stream.hpp, the MTi's Xbus bytes),
// parsed by the firmware's parser and put on the frame clock by ImuClock, feed GyroPredictor<Q32> and the double
// reference instantiation the same samples. At every 60 Hz frame the two must agree within 0.01 deg on the
// rotation to display time (capture -> capture + one frame), on the rotation since the previous capture, and on
// the rotation composed frame to frame since the start of the session (what dead reckoning draws).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/static_vector.hpp"
#include "fixed_double.hpp"
#include "fusion/gyro_predictor_impl.hpp"
#include "fusion/imu_clock.hpp"
#include "imu/imu_parser.hpp"
#include "sim/imu_stream.hpp"
#include "sim/scenario.hpp"

namespace arreg::fusion {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

double toD(double v) { return v; }
double toD(Q32 v) { return test::toDouble(v); }

/// The angle between two rotations, degrees: of D = a^T b, atan2 of the axis part |vee(D - D^T)| / 2 (the sine)
/// and (trace D - 1) / 2 (the cosine), well conditioned at small angles where the trace alone (acos) would turn a
/// Q32 rounding of 1e-10 in D into 1e-5 rad.
template <typename A, typename B>
double angleDeg(const Mat3<A>& a, const Mat3<B>& b) {
  double d[3][3];
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      d[i][j] = 0;
      for (std::size_t k = 0; k < 3; ++k) d[i][j] += toD(a[k][i]) * toD(b[k][j]);
    }
  const double sx = d[2][1] - d[1][2], sy = d[0][2] - d[2][0], sz = d[1][0] - d[0][1];
  const double sine = std::sqrt(sx * sx + sy * sy + sz * sz) / 2, cosine = (d[0][0] + d[1][1] + d[2][2] - 1) / 2;
  return std::atan2(sine, cosine) * kDegPerRad;
}

/// The rotation angle of m, degrees.
template <typename S>
double turnDeg(const Mat3<S>& m) {
  return angleDeg(m, identity3<double>());
}

/// How far m is from a rotation: the largest |(m^T m - I)_ij|.
double orthogonalityError(const Mat3<Q32>& m) {
  double worst = 0;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      double d = 0;
      for (std::size_t k = 0; k < 3; ++k) d += toD(m[k][i]) * toD(m[k][j]);
      worst = std::max(worst, std::abs(d - (i == j ? 1.0 : 0.0)));
    }
  return worst;
}

struct SessionFigures {
  int frames = 0;
  int predicted = 0;         ///< frames where both gave a rotation to display time
  double aheadDeg = 0;       ///< worst angle between the two rotations to display time
  double sinceDeg = 0;       ///< worst angle between the two rotations since the previous capture
  double composedDeg = 0;    ///< worst angle between the two compositions since the start
  double finalTurnDeg = 0;   ///< the double composition's angle at the end
  double maxTurnDeg = 0;     ///< the largest rotation to display time (the session really turns)
  double orthogonality = 0;  ///< the Q32 composition's worst departure from a rotation
  uint32_t samples = 0;
};

/// Runs the scenario's IMU stream through the parser, the clock and both predictors, frame by frame.
SessionFigures runSession(const std::string& scenarioFile) {
  SessionFigures f;
  sim::Scenario scenario;
  std::string error;
  EXPECT_TRUE(sim::loadScenario(scenarioFile, scenario, error)) << error;
  // as apps/session/src/session_runner.cpp makes the session's IMU
  sim::ImuStreamGenerator stream(scenario.head, scenario.imu, scenario.seed + 17, scenario.durationS + 1.0);
  imu::ImuParser parser;
  EXPECT_TRUE(parser.init(imu::XbusOutputConfig{}).isOk());
  ImuClock clock;
  clock.configure(0);
  GyroPredictor<Q32> fix;
  GyroPredictor<double> ref;
  fix.configure({});
  ref.configure({});
  Mat3<Q32> composedFix = identity3<Q32>();
  Mat3<double> composedRef = identity3<double>();
  std::vector<uint8_t> bytes(limits::kImuReadChunkBytes);
  StaticVector<imu::ImuSample, limits::kMaxImuSamplesPerRead> samples;
  const uint64_t latencyNs = uint64_t(std::llround(1e9 / scenario.frameRateHz));
  uint64_t previous = 0;
  for (int k = 0; k < scenario.frameCount(); ++k) {
    const uint64_t capture = scenario.frameTimeNs(k);
    // the frame loop's drain: every byte up to the capture, in read-sized chunks
    for (;;) {
      const std::size_t n = stream.generate(capture, bytes.data(), bytes.size());
      if (n == 0) break;
      samples.clear();
      EXPECT_TRUE(parser.feed(bytes.data(), n, capture, samples).isOk());
      for (const imu::ImuSample& s : samples) {
        const uint64_t t = clock.sampleTimeNs(s);
        fix.add(t, s.rateRadPerS);
        ref.add(t, {toD(s.rateRadPerS[0]), toD(s.rateRadPerS[1]), toD(s.rateRadPerS[2])});
        ++f.samples;
      }
    }
    ++f.frames;
    Mat3<Q32> aheadFix, sinceFix;
    Mat3<double> aheadRef, sinceRef;
    const GyroGap a = fix.motion(capture, capture + latencyNs, aheadFix);
    EXPECT_EQ(a, ref.motion(capture, capture + latencyNs, aheadRef)) << "frame " << k;
    if (a == GyroGap::kNone) {
      ++f.predicted;
      f.aheadDeg = std::max(f.aheadDeg, angleDeg(aheadFix, aheadRef));
      f.maxTurnDeg = std::max(f.maxTurnDeg, turnDeg(aheadRef));
    }
    if (k > 0) {
      const GyroGap s = fix.motion(previous, capture, sinceFix);
      EXPECT_EQ(s, ref.motion(previous, capture, sinceRef)) << "frame " << k;
      if (s == GyroGap::kNone) {
        f.sinceDeg = std::max(f.sinceDeg, angleDeg(sinceFix, sinceRef));
        // the camera-frame motion of a world point since the start: the newest step applied last
        composedFix = times(sinceFix, composedFix);
        composedRef = times(sinceRef, composedRef);
      }
    }
    f.composedDeg = std::max(f.composedDeg, angleDeg(composedFix, composedRef));
    f.orthogonality = std::max(f.orthogonality, orthogonalityError(composedFix));
    previous = capture;
  }
  f.finalTurnDeg = turnDeg(composedRef);
  std::printf(
      "%s: %d frames, %u samples, %d predicted (largest turn to display time %.3f deg): fixed point against double, "
      "worst to display time %.2e deg, since the previous capture %.2e deg, composed over the session %.2e deg "
      "(composition %.2f deg from the start at the end, |R^T R - I| up to %.1e)\n",
      scenario.name.c_str(), f.frames, f.samples, f.predicted, f.maxTurnDeg, f.aheadDeg, f.sinceDeg, f.composedDeg,
      f.finalTurnDeg, f.orthogonality);
  return f;
}

void expectWithinAHundredthOfADegree(const SessionFigures& f, int frames) {
  EXPECT_EQ(f.frames, frames);
  EXPECT_GT(f.predicted, frames * 9 / 10) << "the gyro predicts almost every frame";
  EXPECT_GT(f.maxTurnDeg, 0.5) << "the head really turns";
  EXPECT_LE(f.aheadDeg, 0.01);
  EXPECT_LE(f.sinceDeg, 0.01);
  EXPECT_LE(f.composedDeg, 0.01);
  EXPECT_GT(f.sinceDeg, 0.0) << "the two instantiations really are different arithmetic";
}

TEST(FusionSession, PcMaintenanceFixedPointWithinAHundredthOfADegreeOfDouble) {
  expectWithinAHundredthOfADegree(runSession(ARREG_SCENARIO_DIR "/pc_maintenance.json"), 1200);
}

TEST(FusionSession, FastTurnsFixedPointWithinAHundredthOfADegreeOfDouble) {
  expectWithinAHundredthOfADegree(runSession(ARREG_SCENARIO_DIR "/fast_turns.json"), 720);
}

}  // namespace
}  // namespace arreg::fusion
