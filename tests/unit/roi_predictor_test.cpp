// Unit tests of firmware/track's ROI window prediction: constant-velocity extrapolation (values against the
// closed form), tile alignment and clipping, merging of overlapping windows, the capacities (patterns, window
// size) with their counters, the loss of a track when a pattern is not observed, and the inertial hints (windows
// on a gyro-carried pose, re-acquisition from a hint alone, the uncertainty's cap).
#include <gtest/gtest.h>

#include "core/limits.hpp"
#include "track/roi_predictor.hpp"

namespace arreg::track {
namespace {

constexpr uint64_t kFrameNs = 16666667;

/// Pattern `index` with its five CCCs on a row at (x0 + 100 i, y), ring radius r.
PatternObservation row(uint8_t index, uint64_t ns, double x0, double y, double r = 10.0) {
  PatternObservation o;
  o.patternIndex = index;
  o.captureNs = ns;
  for (std::size_t i = 0; i < 5; ++i) {
    o.pointsPx[i] = {Q32::fromRaw(int64_t((x0 + 100.0 * double(i)) * 4294967296.0)),
                     Q32::fromRaw(int64_t(y * 4294967296.0))};
    o.outerRadiusPx[i] = Q16::fromRaw(int32_t(r * 65536.0));
  }
  return o;
}

double px(Q32 v) { return double(v.raw()) / 4294967296.0; }

bool contains(const RoiWindow& w, double x, double y, double margin) {
  return x - margin >= w.x0 && y - margin >= w.y0 && x + margin < w.x1 && y + margin < w.y1;
}

TEST(RoiPredictor, NothingTrackedBeforeAnObservation) {
  RoiPredictor p;
  RoiPredictOutput out;
  EXPECT_FALSE(p.tracking());
  const auto s = p.run({kFrameNs, 640, 480}, out);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), RoiError::kNothingTracked);
}

/// Pattern 0's row at x0 = 100, y = 200, then one frame later at 110, 195: moving +10, -5 px a frame.
void observeMovingRow(RoiPredictor& p) {
  p.observe(row(0, 0, 100, 200));
  p.endFrame(0);
  p.observe(row(0, kFrameNs, 110, 195));
  p.endFrame(kFrameNs);
}

TEST(RoiPredictor, ConstantVelocityExtrapolatesTheCentres) {
  RoiPredictor p;
  observeMovingRow(p);
  RoiPredictOutput out;
  // one frame later: +10, -5 again; two frames later (a dropped frame): +20, -10
  ASSERT_TRUE(p.run({2 * kFrameNs, 640, 480}, out));
  ASSERT_EQ(out.patterns.size(), 1u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(px(out.predictedPx[0][i].x), 120.0 + 100.0 * double(i), 1e-3);
    EXPECT_NEAR(px(out.predictedPx[0][i].y), 190.0, 1e-3);
  }
  ASSERT_TRUE(p.run({3 * kFrameNs, 640, 480}, out));
  EXPECT_NEAR(px(out.predictedPx[0][0].x), 130.0, 1e-3);
  EXPECT_NEAR(px(out.predictedPx[0][0].y), 185.0, 1e-3);
}

TEST(RoiPredictor, WindowsAreTileAlignedAndHoldTheRingPlusMargin) {
  RoiPredictor p;
  observeMovingRow(p);
  RoiPredictOutput out;
  ASSERT_TRUE(p.run({2 * kFrameNs, 640, 480}, out));
  // CCCs 100 px apart with half = 5/4 * 10 + 4 + 10/4 = 19 px: five separate windows
  ASSERT_EQ(out.windows.size(), 5u);
  int expected = 0;
  for (const RoiWindow& w : out.windows) {
    EXPECT_EQ(w.x0 % limits::kThresholdTilePx, 0);
    EXPECT_EQ(w.y0 % limits::kThresholdTilePx, 0);
    EXPECT_TRUE(w.x1 % limits::kThresholdTilePx == 0 || w.x1 == 640);
    EXPECT_TRUE(w.y1 % limits::kThresholdTilePx == 0 || w.y1 == 480);
    expected += w.expectedCccs;
  }
  EXPECT_EQ(expected, 5);
  for (std::size_t i = 0; i < 5; ++i) {
    bool inside = false;
    for (const RoiWindow& w : out.windows) inside = inside || contains(w, 120.0 + 100.0 * double(i), 190.0, 19.0);
    EXPECT_TRUE(inside) << "CCC " << i;
  }
  for (std::size_t a = 0; a < out.windows.size(); ++a)
    for (std::size_t b = a + 1; b < out.windows.size(); ++b) {
      const RoiWindow &u = out.windows[a], &v = out.windows[b];
      EXPECT_FALSE(u.x0 <= v.x1 && v.x0 <= u.x1 && u.y0 <= v.y1 && v.y0 <= u.y1) << "windows overlap or touch";
    }
}

TEST(RoiPredictor, SearchBoxesAreThePredictedSquaresInsideTheirWindows) {
  RoiPredictor p;
  observeMovingRow(p);
  RoiPredictOutput out;
  ASSERT_TRUE(p.run({2 * kFrameNs, 640, 480}, out));
  ASSERT_EQ(out.windows.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    // centre (120 + 100 i, 190) +- 19 px: pixels 101 + 100 i .. 139 + 100 i and 171 .. 209
    const RoiWindow& w = out.windows[i];
    ASSERT_TRUE(w.hasBox());
    EXPECT_EQ(w.bx0, 101 + 100 * int(i));
    EXPECT_EQ(w.bx1, 140 + 100 * int(i));
    EXPECT_EQ(w.by0, 171);
    EXPECT_EQ(w.by1, 210);
    EXPECT_TRUE(w.x0 <= w.bx0 && w.bx0 - w.x0 < limits::kThresholdTilePx && w.bx1 <= w.x1 &&
                w.x1 - w.bx1 < limits::kThresholdTilePx);
    EXPECT_TRUE(w.y0 <= w.by0 && w.by0 - w.y0 < limits::kThresholdTilePx && w.by1 <= w.y1 &&
                w.y1 - w.by1 < limits::kThresholdTilePx);
  }
}

TEST(RoiPredictor, OverlappingWindowsMerge) {
  RoiPredictor p;
  PatternObservation o = row(0, 0, 100, 200);
  for (std::size_t i = 0; i < 5; ++i) o.pointsPx[i].x = Q32::fromInt(100 + 10 * int(i));  // 10 px apart
  p.observe(o);
  p.endFrame(0);
  RoiPredictOutput out;
  ASSERT_TRUE(p.run({kFrameNs, 640, 480}, out));
  ASSERT_EQ(out.windows.size(), 1u);
  EXPECT_EQ(out.windows[0].expectedCccs, 5);
  // one observation: half = 12.5 + 4 + 16 = 32.5 px around x = 100..140, y = 200
  EXPECT_EQ(out.windows[0].x0, 64);
  EXPECT_EQ(out.windows[0].x1, 176);
  EXPECT_EQ(out.windows[0].y0, 160);
  EXPECT_EQ(out.windows[0].y1, 240);
  // the boxes' bounding rectangle: x 100 - 32.5 .. 140 + 32.5, y 200 +- 32.5
  EXPECT_EQ(out.windows[0].bx0, 67);
  EXPECT_EQ(out.windows[0].bx1, 173);
  EXPECT_EQ(out.windows[0].by0, 167);
  EXPECT_EQ(out.windows[0].by1, 233);
}

TEST(RoiPredictor, LeavingTheFrameIsNotTracked) {
  RoiPredictor p;
  p.observe(row(0, 0, 200, 200));
  p.endFrame(0);
  p.observe(row(0, kFrameNs, 220, 200));  // next prediction: the last CCC at x = 640, its ring beyond the frame
  p.endFrame(kFrameNs);
  RoiPredictOutput out;
  const auto s = p.run({2 * kFrameNs, 640, 480}, out);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), RoiError::kOutOfFrame);
  EXPECT_EQ(p.stats().outOfFrame, 1u);
  EXPECT_TRUE(out.windows.empty());
}

TEST(RoiPredictor, PatternCapacityIsCountedNotExceeded) {
  RoiPredictor p;
  for (uint8_t k = 0; k < limits::kMaxTrackedPatterns + 1; ++k) p.observe(row(k, 0, 30, 30 + 80.0 * k, 6.0));
  p.endFrame(0);
  RoiPredictOutput out;
  const auto s = p.run({kFrameNs, 640, 480}, out);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), RoiError::kTooManyPatterns);
  EXPECT_EQ(p.stats().tooManyPatterns, 1u);
  EXPECT_TRUE(out.windows.empty());
  EXPECT_LE(out.patterns.size(), limits::kMaxTrackedPatterns);
}

TEST(RoiPredictor, OversizeWindowIsRefused) {
  RoiPredictor p;
  p.observe(row(0, 0, 100, 200, 60.0));  // r2 = 60 px: 2 x (75 + 20) px > kMaxRoiWindowPx
  p.endFrame(0);
  RoiPredictOutput out;
  const auto s = p.run({kFrameNs, 1280, 1024}, out);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), RoiError::kWindowTooLarge);
  EXPECT_EQ(p.stats().windowTooLarge, 1u);
}

TEST(RoiPredictor, WorstCaseWindowsStayWithinTheLimits) {
  // the largest trackable rings everywhere: every window within kMaxRoiWindowPx, at most kMaxRoiWindows
  RoiPredictor p;
  for (uint8_t k = 0; k < limits::kMaxTrackedPatterns; ++k) p.observe(row(k, 0, 60, 60 + 200.0 * k, 30.0));
  p.endFrame(0);
  RoiPredictOutput out;
  const auto s = p.run({kFrameNs, 640, 480}, out);
  if (s) {
    EXPECT_LE(out.windows.size(), limits::kMaxRoiWindows);
    for (const RoiWindow& w : out.windows) {
      EXPECT_LE(w.width(), limits::kMaxRoiWindowPx);
      EXPECT_LE(w.height(), limits::kMaxRoiWindowPx);
    }
  } else {
    EXPECT_EQ(s.error(), RoiError::kWindowTooLarge);
  }
}

TEST(RoiPredictor, UnobservedPatternLosesItsTrack) {
  RoiPredictor p;
  p.observe(row(0, 0, 100, 200));
  p.endFrame(0);
  EXPECT_TRUE(p.tracking());
  p.endFrame(kFrameNs);  // not registered in this frame
  EXPECT_FALSE(p.tracking());
}

TEST(RoiPredictor, StaleObservationIsNotUsed) {
  RoiPredictor p;
  p.observe(row(0, 0, 100, 200));
  p.endFrame(0);
  RoiPredictOutput out;
  const auto s = p.run({10 * kFrameNs, 640, 480}, out);  // 167 ms later > maxAgeNs
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), RoiError::kNothingTracked);
}

}  // namespace
}  // namespace arreg::track

namespace arreg::track {
namespace {

/// A hint for pattern `index`: five CCCs on a row at (x0 + 100 i, y), radius r, uncertainty u.
PatternHint hintRow(uint8_t index, double x0, double y, double r, double u) {
  PatternHint h;
  h.patternIndex = index;
  for (std::size_t i = 0; i < 5; ++i) {
    h.pointsPx[i] = {Q32::fromRaw(int64_t((x0 + 100.0 * double(i)) * 4294967296.0)),
                     Q32::fromRaw(int64_t(y * 4294967296.0))};
    h.outerRadiusPx[i] = Q16::fromRaw(int32_t(r * 65536.0));
  }
  h.uncertaintyPx = Q16::fromRaw(int32_t(u * 65536.0));
  return h;
}

TEST(RoiPredictorHints, AHintPlacesTheWindowsInsteadOfTheImageMotion) {
  RoiPredictor p;
  observeMovingRow(p);  // constant velocity would put the row at 120, 190
  p.hint(hintRow(0, 60, 300, 10, 2));
  RoiPredictOutput out;
  ASSERT_TRUE(p.run({2 * kFrameNs, 640, 480}, out));
  EXPECT_EQ(out.hinted, 1);
  EXPECT_FALSE(out.reacquiring) << "the pattern is also tracked in the image";
  EXPECT_NEAR(px(out.predictedPx[0][0].x), 60.0, 1e-6);
  EXPECT_NEAR(px(out.predictedPx[0][0].y), 300.0, 1e-6);
  // half side 1.25 r + margin 4 + uncertainty 2 = 18.5 px around each hinted centre
  for (std::size_t i = 0; i < 5; ++i) {
    bool inside = false;
    for (const RoiWindow& w : out.windows) inside = inside || contains(w.searchBox(), 60 + 100.0 * double(i), 300, 18);
    EXPECT_TRUE(inside) << i;
  }
  // the hint holds for one run: the next frame predicts from the image again
  ASSERT_TRUE(p.run({2 * kFrameNs, 640, 480}, out));
  EXPECT_EQ(out.hinted, 0);
  EXPECT_NEAR(px(out.predictedPx[0][0].x), 120.0, 1e-3);
}

TEST(RoiPredictorHints, AHintAloneReacquiresAndIsLeftOutWhileOutOfTheFrame) {
  RoiPredictor p;
  EXPECT_FALSE(p.tracking());
  p.hint(hintRow(3, 100, 200, 10, 0));
  EXPECT_TRUE(p.tracking());
  RoiPredictOutput out;
  ASSERT_TRUE(p.run({kFrameNs, 640, 480}, out));
  EXPECT_TRUE(out.reacquiring);
  ASSERT_EQ(out.patterns.size(), 1u);
  EXPECT_EQ(out.patterns[0], 3);
  // a held pattern whose last ring would be cut by the frame edge is not tracked, and fails nothing
  p.hint(hintRow(3, 200, 200, 10, 0));  // the last centre at x = 600, its ring's extent to 612.5 of 640: inside
  ASSERT_TRUE(p.run({kFrameNs, 640, 480}, out));
  p.hint(hintRow(3, 230, 200, 10, 0));  // the last ring reaches 642.5
  const auto s = p.run({kFrameNs, 640, 480}, out);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), RoiError::kNothingTracked);
  EXPECT_TRUE(out.windows.empty());
}

TEST(RoiPredictorHints, TheUncertaintyIsCappedAndTouchingWindowsStayApartWhenTheirUnionIsTooLarge) {
  RoiPredictor p;
  // a huge uncertainty: capped at maxHintMarginPx (8), so each window's box is 2 x (12.5 + 4 + 8) = 49 px
  p.hint(hintRow(0, 100, 200, 10, 40));
  RoiPredictOutput out;
  ASSERT_TRUE(p.run({kFrameNs, 640, 480}, out));
  for (const RoiWindow& w : out.windows) {
    EXPECT_LE(w.searchBox().width(), 50);
    EXPECT_LE(w.width(), limits::kMaxRoiWindowPx);
  }
  // windows never share a pixel
  for (std::size_t i = 0; i < out.windows.size(); ++i)
    for (std::size_t j = i + 1; j < out.windows.size(); ++j) {
      const RoiWindow& a = out.windows[i];
      const RoiWindow& b = out.windows[j];
      EXPECT_FALSE(a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) << i << " " << j;
    }
}

}  // namespace
}  // namespace arreg::track
