// Bias windows (vision/bias_windows.hpp): which mid-level components become windows of which biased mask, their
// sizes, merging, the capacities; and the window copy of a mask against the per-pixel reference.
#include "vision/bias_windows.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace arreg {
namespace {

vision::Component box(int x0, int y0, int x1, int y1, bool white, int64_t area = 20) {
  vision::Component c;
  c.minX = int16_t(x0), c.minY = int16_t(y0), c.maxX = int16_t(x1), c.maxY = int16_t(y1);
  c.white = white ? 1 : 0;
  c.area = area;
  return c;
}

struct Rig {
  StaticVector<vision::Component, 512> comps;
  StaticVector<vision::CccCandidate, 8> found;
  vision::Params params;
  std::unique_ptr<vision::BiasWindowOutput> out = std::make_unique<vision::BiasWindowOutput>();
  void run(int width = 640, int height = 480, bool pairingSpent = false) {
    vision::run(vision::BiasWindowInput{&comps, &found, width, height, &params, pairingSpent}, *out);
  }
};

TEST(BiasWindows, NoneWhenTheFramesPairingBudgetIsSpent) {
  Rig r;
  (void)r.comps.push_back(box(100, 200, 109, 205, false));  // a suspect: an arc
  r.run();
  ASSERT_EQ(r.out->windows.size(), 1u);
  r.run(640, 480, true);  // the same frame once the mid-level mask spent the pairing budgets
  EXPECT_EQ(r.out->windows.size(), 0u);
  EXPECT_EQ(r.out->suspects, 0u);
  EXPECT_EQ(r.out->pixels, 0u);
  EXPECT_EQ(r.out->dropped, 0u);
}

TEST(BiasWindows, AnArcGetsAWindowOfTheOtherKindHoldingItsWholeRing) {
  Rig r;
  (void)r.comps.push_back(box(100, 200, 109, 205, false));  // a black arc 10 x 6 px: half of a white CCC's ring
  r.run();
  ASSERT_EQ(r.out->windows.size(), 1u);
  const vision::BiasWindow& w = r.out->windows[0];
  EXPECT_EQ(w.white, 1);  // the white-CCC mask
  // grown by 10 / 2 + 2 = 7 px on every side
  EXPECT_EQ(w.x0, 93);
  EXPECT_EQ(w.y0, 193);
  EXPECT_EQ(w.x1, 117);
  EXPECT_EQ(w.y1, 213);
  EXPECT_EQ(r.out->pixels, w.pixels());
  EXPECT_EQ(r.out->suspects, 1u);
}

TEST(BiasWindows, ABlobGetsATightWindowOfItsOwnKind) {
  Rig r;
  (void)r.comps.push_back(box(50, 60, 79, 79, false, 400));  // 30 x 20 px black region: may hold a black CCC
  r.run();
  ASSERT_EQ(r.out->windows.size(), 1u);
  const vision::BiasWindow& w = r.out->windows[0];
  EXPECT_EQ(w.white, 0);  // the black-CCC mask
  EXPECT_EQ(w.x0, 48);
  EXPECT_EQ(w.y0, 58);
  EXPECT_EQ(w.x1, 82);
  EXPECT_EQ(w.y1, 82);
}

TEST(BiasWindows, AComponentBetweenArcAndBlobSizesIsBoth) {
  Rig r;
  (void)r.comps.push_back(box(300, 300, 313, 313, true));  // 14 px: an arc (<= 16) and a blob (>= 12)
  r.run();
  ASSERT_EQ(r.out->windows.size(), 2u);
  EXPECT_NE(r.out->windows[0].white, r.out->windows[1].white);
}

TEST(BiasWindows, FoundCccsBorderSpecksAndLargeRegionsAreNotSuspects) {
  Rig r;
  (void)r.comps.push_back(box(10, 10, 20, 20, false));  // 0: the ring of a found candidate
  (void)r.comps.push_back(box(14, 14, 16, 16, true));   // 1: its centre
  vision::Component edge = box(0, 40, 8, 48, false);
  edge.touchesBorder = 1;
  (void)r.comps.push_back(edge);                                // 2: touches the frame edge
  (void)r.comps.push_back(box(200, 200, 201, 200, true, 2));    // 3: 2 px speck
  (void)r.comps.push_back(box(300, 100, 360, 130, true, 900));  // 4: 61 px wide: larger than any blob
  vision::CccCandidate cand;
  cand.ring = 0;
  cand.centre = 1;
  (void)r.found.push_back(cand);
  r.run();
  EXPECT_EQ(r.out->windows.size(), 0u);
  EXPECT_EQ(r.out->suspects, 0u);
}

TEST(BiasWindows, OverlappingWindowsOfOneMaskMergeAndOthersDoNot) {
  Rig r;
  (void)r.comps.push_back(box(100, 100, 105, 105, false));  // window x in [95, 111)
  (void)r.comps.push_back(box(108, 100, 113, 105, false));  // [103, 119): overlaps the first
  (void)r.comps.push_back(box(130, 100, 135, 105, false));  // [125, 141): apart
  (void)r.comps.push_back(box(110, 100, 111, 105, true));   // white arc: the black-CCC mask, overlapping in space
  r.run();
  ASSERT_EQ(r.out->windows.size(), 3u);
  int merged = 0;
  for (const vision::BiasWindow& w : r.out->windows) {
    if (w.white == 1 && w.x0 == 95 && w.x1 == 119) ++merged;
  }
  EXPECT_EQ(merged, 1);
  // the white-CCC mask's windows first (the order the front end labels them in, as the whole masks)
  EXPECT_EQ(r.out->windows[0].white, 1);
  EXPECT_EQ(r.out->windows[1].white, 1);
  EXPECT_EQ(r.out->windows[2].white, 0);
  uint32_t pixels = 0;
  for (const vision::BiasWindow& w : r.out->windows) pixels += w.pixels();
  EXPECT_EQ(r.out->pixels, pixels);
}

TEST(BiasWindows, WindowsAreClippedToTheFrame) {
  Rig r;
  (void)r.comps.push_back(box(1, 2, 10, 8, false));
  r.run(100, 50);
  ASSERT_EQ(r.out->windows.size(), 1u);
  EXPECT_EQ(r.out->windows[0].x0, 0);
  EXPECT_EQ(r.out->windows[0].y0, 0);
}

TEST(BiasWindows, CapacitiesDropAndCountSuspects) {
  Rig r;
  // 12 x 12 windows (4 px arcs grown by 4 / 2 + 2), 20 px apart: more than the window capacity
  const int perRow = 30;
  for (int i = 0; i < int(limits::kMaxBiasWindows) + 10; ++i) {
    const int x = 20 + (i % perRow) * 20, y = 20 + (i / perRow) * 20;
    (void)r.comps.push_back(box(x, y, x + 3, y + 3, false));
  }
  r.run(1280, 1024);
  EXPECT_EQ(r.out->windows.size(), limits::kMaxBiasWindows);
  EXPECT_EQ(r.out->dropped, 10u);
  EXPECT_LE(r.out->pixels, limits::kMaxBiasWindowPixels);
}

TEST(BiasWindows, SuspectCapacityBoundsTheWork) {
  Rig r;
  // 1 px apart in x so that all merge into few windows: only the first kMaxBiasSuspects are looked at
  for (int i = 0; i < int(limits::kMaxBiasSuspects) + 5; ++i) {
    const int x = 10 + i % 200, y = 10 + 20 * (i / 200);
    (void)r.comps.push_back(box(x, y, x + 3, y + 3, false));
  }
  r.run(1280, 1024);
  EXPECT_EQ(r.out->suspects, limits::kMaxBiasSuspects + 5);
  EXPECT_EQ(r.out->dropped, 5u);
}

TEST(BiasWindows, PixelCapacityBoundsTheWindows) {
  Rig r;
  r.params.maxBlobSidePx = 200;
  // 4 blobs of 150 x 150 (windows of 154^2 = 23.7 k pixels each): the fourth does not fit 76.8 k
  for (int i = 0; i < 4; ++i) (void)r.comps.push_back(box(10 + 160 * i, 10, 159 + 160 * i, 159, false, 5000));
  r.run(1280, 1024);
  EXPECT_EQ(r.out->windows.size(), 3u);
  EXPECT_EQ(r.out->dropped, 1u);
}

TEST(BiasWindows, ExtractWindowCopiesThePixels) {
  auto src = std::make_unique<vision::PackedMask>();
  auto dst = std::make_unique<vision::PackedMask>();
  std::mt19937 rng(7);
  ASSERT_TRUE(src->reshape(333, 97));
  for (int y = 0; y < 97; ++y)
    for (int x = 0; x < 333; ++x) src->set(x, y, (rng() & 1) != 0);
  for (int trial = 0; trial < 200; ++trial) {
    vision::BiasWindow w;
    w.x0 = int16_t(rng() % 333);
    w.y0 = int16_t(rng() % 97);
    w.x1 = int16_t(w.x0 + 1 + rng() % (333 - w.x0));
    w.y1 = int16_t(w.y0 + 1 + rng() % (97 - w.y0));
    ASSERT_TRUE(vision::extractWindow(*src, w, *dst));
    ASSERT_EQ(dst->width(), w.width());
    for (int y = 0; y < w.height(); ++y) {
      for (int x = 0; x < w.width(); ++x) ASSERT_EQ(dst->get(x, y), src->get(w.x0 + x, w.y0 + y)) << x << "," << y;
      // the bits past the width stay zero, as PackedMask promises
      ASSERT_EQ(dst->row(y)[dst->wordsPerRow() - 1] & ~dst->lastWordMask(), 0u);
    }
  }
  vision::BiasWindow outside;
  outside.x1 = 334;
  outside.y1 = 10;
  EXPECT_FALSE(vision::extractWindow(*src, outside, *dst));
}

}  // namespace
}  // namespace arreg
