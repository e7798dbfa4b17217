// Run-based labelling against a naive flood fill: same components, areas and moments (summed on demand), both
// colours.
#include "vision/labelling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "ccc_painter.hpp"
#include "mask_util.hpp"
#include "naive_label.hpp"

namespace arreg {
namespace {

struct Buffers {
  vision::PackedMask mask;
  vision::LabellingOutput out;
};

/// Each component's colour and moments, summed from the runs (componentMoments), whose area must be the
/// component's own.
std::vector<test::NaiveComponent> fromStage(const vision::LabellingOutput& out) {
  std::vector<test::NaiveComponent> v;
  for (uint32_t i = 0; i < out.components.size(); ++i) {
    const vision::Component& c = out.components[i];
    vision::Moments m, none;
    vision::componentMoments(out, i, i, m, none);
    EXPECT_EQ(m.area, c.area) << "component " << i;
    EXPECT_EQ(none.area, 0) << "component " << i;
    v.push_back({c.white, m.area, m.sumX, m.sumY, m.sumXX, m.sumXY, m.sumYY});
  }
  return v;
}

class LabellingTest : public ::testing::TestWithParam<std::tuple<int, int, double>> {};

TEST_P(LabellingTest, MatchesFloodFill) {
  const auto [w, h, density] = GetParam();
  auto b = std::make_unique<Buffers>();
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    const auto bin = test::randomBinary(w, h, density, seed * 31u + uint32_t(w * h));
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk());
    std::vector<int> labels;
    auto ref = test::naiveLabel(bin, w, h, &labels);
    auto got = fromStage(b->out);
    // components are numbered in raster order of their first pixel, like the flood fill
    ASSERT_EQ(got.size(), ref.size()) << "seed " << seed;
    EXPECT_EQ(got, ref) << "seed " << seed;
    // every run's label maps to its component's index
    for (int y = 0; y < h; ++y) {
      for (uint32_t k = b->out.rowStart[std::size_t(y)]; k < b->out.rowStart[std::size_t(y) + 1]; ++k) {
        const vision::Run& r = b->out.runs[k];
        for (int x = r.x0; x < r.x1; ++x) {
          ASSERT_EQ(int(vision::componentOf(b->out, r)), labels[std::size_t(y) * w + x]);
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, LabellingTest,
                         ::testing::Values(std::make_tuple(1, 1, 0.5), std::make_tuple(7, 1, 0.5),
                                           std::make_tuple(1, 7, 0.5), std::make_tuple(64, 64, 0.5),
                                           std::make_tuple(65, 20, 0.3), std::make_tuple(129, 50, 0.55),
                                           std::make_tuple(300, 40, 0.9), std::make_tuple(1280, 8, 0.5)));

TEST(Labelling, EnclosingIsTheRingAroundTheDisc) {
  auto b = std::make_unique<Buffers>();
  const auto img = test::paint(60, 50, {test::cccShape(30.3, 24.6, 6, 12, true)}, {.supersample = 2});
  std::vector<uint8_t> bin(img.pixels.size());
  for (std::size_t i = 0; i < bin.size(); ++i) bin[i] = img.pixels[i] > 127;
  test::toMask(bin, 60, 50, b->mask);
  ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk());
  ASSERT_EQ(b->out.components.size(), 3u);  // background, ring, disc
  const auto& bg = b->out.components[0];
  const auto& ring = b->out.components[1];
  const auto& disc = b->out.components[2];
  EXPECT_EQ(bg.white, 1);
  EXPECT_TRUE(bg.touchesBorder);
  EXPECT_EQ(bg.enclosing, vision::kNoComponent);
  EXPECT_EQ(ring.white, 0);
  EXPECT_EQ(ring.enclosing, 0u);
  EXPECT_EQ(disc.white, 1);
  EXPECT_EQ(disc.enclosing, 1u);
  EXPECT_FALSE(disc.touchesBorder);
  vision::Moments md, mr;
  vision::componentMoments(b->out, 2, 1, md, mr);
  EXPECT_EQ(md.area, disc.area);
  EXPECT_EQ(mr.area, ring.area);
  EXPECT_NEAR(double(md.sumX) / double(md.area), 30.3, 0.1);
  EXPECT_NEAR(double(mr.sumX) / double(mr.area), 30.3, 0.1);
  EXPECT_NEAR(double(mr.sumY) / double(mr.area), 24.6, 0.1);
  EXPECT_NEAR(double(disc.area), 3.14159 * 36, 8);
}

TEST(Labelling, ReportsRunOverflow) {
  auto b = std::make_unique<Buffers>();
  // alternate columns: 1280 runs per row; 1024 rows need 1.3M runs > kMaxRuns
  std::vector<uint8_t> bin(std::size_t(1280) * 1024);
  for (std::size_t i = 0; i < bin.size(); ++i) bin[i] = (i % 2);
  test::toMask(bin, 1280, 1024, b->mask);
  const auto s = vision::run(vision::LabellingInput{&b->mask}, b->out);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), vision::VisionError::kRunOverflow);
  EXPECT_GT(b->out.runs.overflowCount(), 0u);
}

TEST(Labelling, StopsAtTheCallersRunBudget) {
  auto b = std::make_unique<Buffers>();
  // 100 x 50, one colour change every 5 px: 20 runs a row, 1000 in all
  std::vector<uint8_t> bin(std::size_t(100) * 50);
  for (std::size_t i = 0; i < bin.size(); ++i) bin[i] = (i % 100) / 5 % 2;
  test::toMask(bin, 100, 50, b->mask);
  ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask, 1000}, b->out).isOk());  // exactly the budget
  EXPECT_EQ(b->out.runs.size(), 1000u);
  const uint32_t before = b->out.runs.overflowCount();
  const auto s = vision::run(vision::LabellingInput{&b->mask, 999}, b->out);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), vision::VisionError::kRunOverflow);
  EXPECT_EQ(b->out.runs.overflowCount(), before + 1) << "the refused run is counted";
  EXPECT_EQ(b->out.runs.size(), 999u) << "labelled up to the budget, no further";
  EXPECT_FALSE(vision::run(vision::LabellingInput{&b->mask, 0}, b->out).isOk());
}

TEST(Labelling, FrameRunBudgetIsSharedByTheMasksOfAFrame) {
  auto b = std::make_unique<Buffers>();
  // 256 x 256, one colour change every 4 px: 64 runs a row, 16 384 in all; the budget of 256 x 256 is 4096 runs
  std::vector<uint8_t> bin(std::size_t(256) * 256);
  for (std::size_t i = 0; i < bin.size(); ++i) bin[i] = (i % 256) / 4 % 2;
  test::toMask(bin, 256, 256, b->mask);
  std::vector<uint8_t> part(std::size_t(256) * 40);  // 40 runs a row, 1600 in all
  for (std::size_t i = 0; i < part.size(); ++i) part[i] = (i % 256) * 40 / 256 % 2;
  auto smallMask = std::make_unique<vision::PackedMask>();
  vision::PackedMask& small = *smallMask;
  test::toMask(part, 256, 40, small);
  vision::FrameRunBudget budget;
  budget.reset(256, 256);
  ASSERT_EQ(budget.left(), limits::labellingRunBudget(256, 256));
  ASSERT_EQ(budget.left(), 4096u);
  ASSERT_TRUE(budget.label(small, b->out).isOk());
  ASSERT_TRUE(budget.label(small, b->out).isOk());
  EXPECT_EQ(budget.left(), 896u) << "charged the 2 x 1600 runs produced";
  const auto s = budget.label(small, b->out);  // 1600 more do not fit in 896
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), vision::VisionError::kRunOverflow);
  EXPECT_TRUE(budget.spent());
  EXPECT_FALSE(budget.label(small, b->out).isOk()) << "a spent budget labels nothing";
  budget.reset(256, 256);  // the next frame
  EXPECT_FALSE(budget.label(b->mask, b->out).isOk()) << "16 384 runs exceed the frame's 4096";
  EXPECT_EQ(b->out.runs.size(), 4096u);
  EXPECT_EQ(limits::labellingRunBudget(640, 480), 19200u) << "a run per 16 px above the small frames' 4096";
}

TEST(Labelling, ReportsComponentOverflow) {
  auto b = std::make_unique<Buffers>();
  // isolated white pixels every 3rd column and row: 427 * 342 = 146k components > kMaxComponents
  std::vector<uint8_t> bin(std::size_t(1280) * 1024, 0);
  for (int y = 0; y < 1024; y += 3)
    for (int x = 0; x < 1280; x += 3) bin[std::size_t(y) * 1280 + x] = 1;
  test::toMask(bin, 1280, 1024, b->mask);
  const auto s = vision::run(vision::LabellingInput{&b->mask}, b->out);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), vision::VisionError::kComponentOverflow);
}

TEST(Labelling, ReportsComponentOverflowInABusyRow) {
  auto b = std::make_unique<Buffers>();
  // a white dot every 4th column, shifted by 2 on odd rows (no two touch under 6-connectivity): 640-641 runs in
  // every row, so every row after the first is a busy row (BusyCursor), and 320 new components a row exceed
  // kMaxComponents
  std::vector<uint8_t> bin(std::size_t(1280) * 1024, 0);
  for (int y = 0; y < 1024; ++y)
    for (int x = 2 * (y % 2); x < 1280; x += 4) bin[std::size_t(y) * 1280 + x] = 1;
  test::toMask(bin, 1280, 1024, b->mask);
  const uint32_t before = b->out.components.overflowCount();
  const auto s = vision::run(vision::LabellingInput{&b->mask}, b->out);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), vision::VisionError::kComponentOverflow);
  EXPECT_EQ(b->out.components.size(), limits::kMaxComponents) << "labelled up to the capacity";
  EXPECT_EQ(b->out.components.overflowCount(), before + 1) << "the refused component is counted";
  // the runs labelled so far are those of whole rows plus a prefix of the row that overflowed
  const std::size_t rows = b->out.rowStart.size() - 1;
  EXPECT_EQ(b->out.rowStart[rows], rows * 640 + rows / 2);  // 640 runs in even rows, 641 in odd ones
  EXPECT_LT(b->out.runs.size() - b->out.rowStart[rows], 641u);
}

}  // namespace
}  // namespace arreg
