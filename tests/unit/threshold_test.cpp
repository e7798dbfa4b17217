// Threshold stage: local tiles on gradients and low contrast, the SSE2 row path against the scalar reference, the
// global baseline, YUYV input.
#include "vision/threshold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>

#include "ccc_painter.hpp"

namespace arreg {
namespace {

using vision::LumaView;

/// Pixels whose mask bit disagrees with the albedo (sampled at the pixel centre), ignoring pixels within `margin`
/// of an albedo change (blurred/mixed pixels); only pixels where `keep(x, y)` when given.
int misclassified(const vision::PackedMask& m, const test::TestImage& albedoMap, int margin,
                  const std::function<bool(int, int)>& keep = {}) {
  int bad = 0;
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      if (keep && !keep(x, y)) continue;
      const uint8_t a = albedoMap.at(x, y);
      bool nearEdge = false;
      for (int j = -margin; j <= margin && !nearEdge; ++j)
        for (int i = -margin; i <= margin && !nearEdge; ++i) {
          const int xx = std::clamp(x + i, 0, m.width() - 1), yy = std::clamp(y + j, 0, m.height() - 1);
          nearEdge = albedoMap.at(xx, yy) != a;
        }
      if (!nearEdge && m.get(x, y) != (a > 127)) ++bad;
    }
  }
  return bad;
}

std::vector<test::AlbedoFn> checkerOfCccs() {
  std::vector<test::AlbedoFn> shapes;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 6; ++i) shapes.push_back(test::cccShape(50 + 100 * i, 60 + 110 * j, 10, 20, (i + j) % 2));
  return shapes;
}

/// Within 30 px of a CCC centre of checkerOfCccs() (r2 = 20, black surround to 30).
bool nearCcc(int x, int y) {
  const int i = std::clamp((x - 50 + 50) / 100, 0, 5), j = std::clamp((y - 60 + 55) / 110, 0, 3);
  return std::hypot(x - (50 + 100 * i), y - (60 + 110 * j)) < 30;
}

TEST(Threshold, LocalTilesSurviveAStrongGradientWhereGlobalFails) {
  auto out = std::make_unique<vision::ThresholdOutput>();
  const auto shapes = checkerOfCccs();
  const auto truth = test::paint(640, 480, shapes, {.supersample = 1, .gain = 255});
  // illumination from 0.25 at the left to 1.75 at the right (7:1), noise 4
  const auto img = test::paint(640, 480, shapes, {.supersample = 2, .gain = 200, .gradientX = 0.75, .noiseSigma = 4});
  vision::Params local;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &local}, *out).isOk());
  const int badLocal = misclassified(out->mask, truth, 1, nearCcc);
  const int badLocalAll = misclassified(out->mask, truth, 1);
  // away from the CCCs, the darkest third (illumination < 0.75, where a 4-level noise plus the gradient reach the
  // 25% relative contrast) may turn to noise; the rest stays clean
  const int badLocalBright = misclassified(out->mask, truth, 1, [](int x, int) { return x > 220; });
  vision::Params global;
  global.thresholdMode = vision::ThresholdMode::kGlobalFixed;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &global}, *out).isOk());
  const int badGlobal = misclassified(out->mask, truth, 1, nearCcc);
  std::printf("misclassified near CCCs: local %d, global %d; local over the whole frame %d\n", badLocal, badGlobal,
              badLocalAll);
  EXPECT_LT(badLocal, 20);  // isolated noise pixels at most
  EXPECT_GT(badGlobal, 5000);
  EXPECT_LT(badLocalBright, 40);
}

TEST(Threshold, ModerateGradientKeepsUniformAreasClean) {
  auto out = std::make_unique<vision::ThresholdOutput>();
  const auto shapes = checkerOfCccs();
  const auto truth = test::paint(640, 480, shapes, {.supersample = 1, .gain = 255});
  // illumination 0.6 .. 1.4 diagonally, noise 6 (the sim's worst)
  const auto img = test::paint(640, 480, shapes,
                               {.supersample = 2, .gain = 220, .gradientX = 0.25, .gradientY = 0.15, .noiseSigma = 6});
  vision::Params p;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &p}, *out).isOk());
  EXPECT_LT(misclassified(out->mask, truth, 1), 60);
}

TEST(Threshold, LowContrastAndUnderexposure) {
  auto out = std::make_unique<vision::ThresholdOutput>();
  const auto shapes = checkerOfCccs();
  const auto truth = test::paint(640, 480, shapes, {.supersample = 1, .gain = 255});
  // white 0.85 -> 43, black 0.08 -> 14+8: contrast ~30 grey levels, dark frame
  const auto img = test::paint(640, 480, shapes, {.supersample = 2, .gain = 40, .offset = 8, .noiseSigma = 2});
  vision::Params p;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &p}, *out).isOk());
  EXPECT_LT(misclassified(out->mask, truth, 1), 20);
}

TEST(Threshold, UniformAreasTakeTheirNeighboursThreshold) {
  auto out = std::make_unique<vision::ThresholdOutput>();
  // a big black square on white, with noise: the square's interior tiles have no contrast and must stay black
  const auto shapes = std::vector<test::AlbedoFn>{
      [](double x, double y) { return (x > 100 && x < 400 && y > 80 && y < 380) ? 0.1 : -1.0; }};
  const auto truth = test::paint(640, 480, shapes, {.supersample = 1});
  const auto img = test::paint(640, 480, shapes, {.supersample = 1, .noiseSigma = 6, .seed = 3});
  vision::Params p;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &p}, *out).isOk());
  EXPECT_GT(out->noEdgeTiles, 100u);
  EXPECT_LT(misclassified(out->mask, truth, 1), 5);
}

/// A white disc in one corner and a smooth grey ramp (albedo 0.3 .. 0.8, noise 4) everywhere else: the ramp's tiles
/// have no edge and borrow a threshold from the disc's tiles (~160, between the ramp and the disc), which the ramp
/// crosses two thirds of the way along. Each takes one colour, the side of that threshold its own middle is on, in
/// all three masks; compared pixel by pixel they would turn a band of the ramp into dither (the golden frames'
/// worst: 40 k runs, labelling 2.5x a typical frame's).
TEST(Threshold, NoEdgeTilesAreOneColourEach) {
  auto out = std::make_unique<vision::ThresholdOutput>();
  const auto shapes = std::vector<test::AlbedoFn>{test::discShape(60, 60, 40, 0.95),
                                                  [](double x, double) { return 0.3 + 0.5 * x / 640; }};
  const auto img = test::paint(640, 480, shapes, {.supersample = 2, .noiseSigma = 4, .seed = 5});
  vision::Params p;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &p}, *out).isOk());
  ASSERT_GT(out->noEdgeTiles, 1000u);
  ASSERT_LT(out->noEdgeTiles, uint32_t(out->tilesX * out->tilesY));
  const vision::PackedMask* masks[3] = {&out->mask, &out->whiteCccMask, &out->blackCccMask};
  int mixedTiles = 0;
  for (int ty = 0; ty < out->tilesY; ++ty) {
    for (int tx = 0; tx < out->tilesX; ++tx) {
      if (out->tileDistance[std::size_t(ty * out->tilesX + tx)] == 0) continue;  // an edge tile
      bool mixed = false;
      for (const vision::PackedMask* m : masks) {
        const bool first = m->get(tx * 16, ty * 16);
        for (int y = ty * 16; y < ty * 16 + 16; ++y)
          for (int x = tx * 16; x < tx * 16 + 16; ++x) mixed = mixed || m->get(x, y) != first;
      }
      mixedTiles += mixed ? 1 : 0;
    }
  }
  EXPECT_EQ(mixedTiles, 0);
  // the ramp's dark end below the borrowed mid-level is black, its bright end white, in every mask
  for (const vision::PackedMask* m : masks) {
    EXPECT_FALSE(m->get(100, 300));
    EXPECT_TRUE(m->get(600, 300));
  }
}

TEST(Threshold, FlatFrameIsOneColour) {
  auto out = std::make_unique<vision::ThresholdOutput>();
  test::TestImage img(100, 70, 90);
  vision::Params p;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &p}, *out).isOk());
  int white = 0;
  for (int y = 0; y < 70; ++y)
    for (int x = 0; x < 100; ++x) white += out->mask.get(x, y);
  EXPECT_TRUE(white == 0 || white == 7000);
  EXPECT_EQ(out->noEdgeTiles, uint32_t(out->tilesX * out->tilesY));
}

// The kernels' bit equality with the scalar reference: pixel_kernels_test.cpp.

TEST(Threshold, YuyvGivesTheSameMaskAsGrey) {
  auto g = std::make_unique<vision::ThresholdOutput>();
  auto y = std::make_unique<vision::ThresholdOutput>();
  const auto img = test::paint(322, 201, checkerOfCccs(), {.supersample = 2, .gradientY = 0.4, .noiseSigma = 3});
  std::vector<uint8_t> yuyv(std::size_t(img.width) * 2 * img.height);
  for (int r = 0; r < img.height; ++r)
    for (int x = 0; x < img.width; ++x) {
      yuyv[(std::size_t(r) * img.width + x) * 2] = img.at(x, r);
      yuyv[(std::size_t(r) * img.width + x) * 2 + 1] = uint8_t(x * 7);  // chroma must be ignored
    }
  vision::Params p;
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::grey(img.cview()), &p}, *g).isOk());
  const vision::ConstYuyvView yv{yuyv.data(), img.width, img.height, std::ptrdiff_t(img.width) * 2};
  ASSERT_TRUE(vision::run(vision::ThresholdInput{LumaView::yuyv(yv), &p}, *y).isOk());
  for (int r = 0; r < img.height; ++r)
    for (int k = 0; k < g->mask.wordsPerRow(); ++k) ASSERT_EQ(g->mask.row(r)[k], y->mask.row(r)[k]);
}

TEST(Threshold, RejectsBadInput) {
  auto out = std::make_unique<vision::ThresholdOutput>();
  vision::Params p;
  EXPECT_FALSE(vision::run(vision::ThresholdInput{LumaView{}, &p}, *out).isOk());
  std::vector<uint8_t> big(2000);
  EXPECT_FALSE(vision::run(vision::ThresholdInput{LumaView{big.data(), 1281, 1, 1281, 1}, &p}, *out).isOk());
}

}  // namespace
}  // namespace arreg
