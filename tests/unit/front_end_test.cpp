// FrontEnd: sequencing, stats (counts, stage ends timed by an observer on a fake clock, overflow counters), debug
// masks, YUYV.
#include "frontend/front_end.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "ccc_painter.hpp"
#include "fixed_double.hpp"
#include "hal/clock.hpp"
#include "stage_times.hpp"

namespace arreg {
namespace {

/// Advances 1000 ns per reading, so every stage takes exactly 1000 ns.
class StepClock : public hal::Clock {
 public:
  uint64_t nowNs() override { return t_ += 1000; }

 private:
  uint64_t t_ = 0;
};

using CccList = StaticVector<vision::Ccc, limits::kMaxCccs>;

test::TestImage twoCccs() {
  return test::paint(320, 240, {test::cccShape(80.3, 90.6, 10, 20, true), test::cccShape(220.4, 150.2, 8, 16, false)},
                     {.supersample = 4, .gradientX = 0.2, .noiseSigma = 2});
}

TEST(FrontEnd, FindsBothKindsAndFillsStats) {
  StepClock clock;
  test::StageTimes times(clock);
  auto fe = std::make_unique<frontend::FrontEnd>(&times);
  vision::Params wholeMasks;
  wholeMasks.biasWindows = false;
  fe->setParams(wholeMasks);
  auto out = std::make_unique<CccList>();
  const auto img = twoCccs();
  frontend::FrontEndStats stats;
  ASSERT_TRUE(fe->run(img.cview(), CccGeometry{}, *out, stats).isOk());
  ASSERT_EQ(out->size(), 2u);
  const auto& w = (*out)[0].kind == vision::CccKind::kWhite ? (*out)[0] : (*out)[1];
  const auto& b = (*out)[0].kind == vision::CccKind::kWhite ? (*out)[1] : (*out)[0];
  EXPECT_NEAR(test::toDouble(w.x), 80.3, 0.05);
  EXPECT_NEAR(test::toDouble(w.y), 90.6, 0.05);
  EXPECT_NEAR(test::toDouble(b.x), 220.4, 0.05);
  EXPECT_NEAR(test::toDouble(b.y), 150.2, 0.05);
  EXPECT_NEAR(test::toDouble(w.outerRadiusPx), 20, 1.0);
  EXPECT_EQ(stats.cccs, 2u);
  EXPECT_EQ(stats.candidates, 2u);
  EXPECT_GE(stats.components, 6u);  // background, 2x (disc, ring), black surround
  EXPECT_GE(stats.runs, 240u);
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kThreshold), 1000u);
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kMorphology), 1000u);
  // three masks labelled and paired: mid-level, white-CCC biased, black-CCC biased
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kLabelling), 3000u);
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kPairing), 3000u);
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kRefinement), 1000u);
  EXPECT_EQ(times.totalNs(), 9000u);
  EXPECT_EQ(stats.duplicateCandidates, 2u);  // each CCC found again on its kind's biased mask
  EXPECT_EQ(stats.runOverflows + stats.componentOverflows + stats.candidateOverflows + stats.outputOverflows, 0u);
}

TEST(FrontEnd, BiasWindowsLabelTheBiasedMasksOnlyAroundSuspects) {
  StepClock clock;
  test::StageTimes times(clock);
  auto fe = std::make_unique<frontend::FrontEnd>(&times);
  auto out = std::make_unique<CccList>();
  const auto img = twoCccs();
  frontend::FrontEndStats stats;
  ASSERT_TRUE(fe->run(img.cview(), CccGeometry{}, *out, stats).isOk());
  EXPECT_EQ(out->size(), 2u);
  // both CCCs paired on the mid-level mask, so their rings and centres are no suspects; the black CCC's black
  // surround is a blob: one window of the black-CCC mask, which finds that CCC again (a duplicate)
  EXPECT_EQ(stats.biasWindows, 1u);
  EXPECT_LE(stats.biasWindowPixels, 52u * 52u);  // its box (48 px) grown by 2 px
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kLabelling), 2000u);
  EXPECT_EQ(stats.duplicateCandidates, 1u);
}

TEST(FrontEnd, WithoutKindBiasedMasksOneMaskIsLabelled) {
  StepClock clock;
  test::StageTimes times(clock);
  auto fe = std::make_unique<frontend::FrontEnd>(&times);
  vision::Params p;
  p.kindBiasedMasks = false;
  fe->setParams(p);
  auto out = std::make_unique<CccList>();
  frontend::FrontEndStats stats;
  ASSERT_TRUE(fe->run(twoCccs().cview(), CccGeometry{}, *out, stats).isOk());
  EXPECT_EQ(stats.cccs, 2u);
  EXPECT_EQ(stats.candidates, 2u);
  EXPECT_EQ(stats.duplicateCandidates, 0u);
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kLabelling), 1000u);
  EXPECT_EQ(times.ns(frontend::FrontEndStage::kPairing), 1000u);
  EXPECT_EQ(times.totalNs(), 5000u);
}

TEST(FrontEnd, DebugMasksAreTheStageOutputs) {
  auto fe = std::make_unique<frontend::FrontEnd>();
  auto out = std::make_unique<CccList>();
  const auto img = twoCccs();
  frontend::FrontEndStats stats;
  ASSERT_TRUE(fe->run(img.cview(), CccGeometry{}, *out, stats).isOk());
  test::TestImage m(320, 240, 7);
  fe->unpackMask(frontend::MaskStage::kThresholded, m.view());
  EXPECT_EQ(m.at(80, 90), 255);  // white centre
  EXPECT_EQ(m.at(95, 90), 0);    // black ring
  EXPECT_EQ(m.at(5, 5), 255);    // white background
  EXPECT_EQ(m.at(220, 150), 0);  // black centre of the black CCC
  for (uint8_t v : m.pixels) ASSERT_TRUE(v == 0 || v == 255);
  fe->unpackMask(frontend::MaskStage::kFiltered, m.view());
  EXPECT_EQ(m.at(95, 90), 0);
}

TEST(FrontEnd, YuyvGivesTheSameCccs) {
  auto fe = std::make_unique<frontend::FrontEnd>();
  auto a = std::make_unique<CccList>();
  auto b = std::make_unique<CccList>();
  const auto img = twoCccs();
  std::vector<uint8_t> yuyv(img.pixels.size() * 2);
  for (std::size_t k = 0; k < img.pixels.size(); ++k) {
    yuyv[2 * k] = img.pixels[k];
    yuyv[2 * k + 1] = uint8_t(k * 13);
  }
  frontend::FrontEndStats stats;
  ASSERT_TRUE(fe->run(img.cview(), CccGeometry{}, *a, stats).isOk());
  ASSERT_TRUE(fe->run(vision::ConstYuyvView{yuyv.data(), 320, 240, 640}, CccGeometry{}, *b, stats).isOk());
  ASSERT_EQ(a->size(), b->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i].x, (*b)[i].x);
    EXPECT_EQ((*a)[i].y, (*b)[i].y);
  }
  EXPECT_FALSE(fe->run(vision::ConstYuyvView{yuyv.data(), 319, 240, 640}, CccGeometry{}, *b, stats).isOk());
}

TEST(FrontEnd, AnyFrameSizeUpToTheLimit) {
  auto fe = std::make_unique<frontend::FrontEnd>();
  auto out = std::make_unique<CccList>();
  frontend::FrontEndStats stats;
  for (const auto& [w, h] : {std::pair{1280, 1024}, std::pair{333, 197}, std::pair{65, 61}}) {
    // CCCs near two opposite corners (so every tile column/row and the last partial word are exercised)
    // at most 50 px, the largest CCC at 300 mm from a 1280x1024 camera (the refinement's pixel budget is sized for
    // such CCCs, limits::refinementPixelBudget)
    const double r2 = std::min(50.0, std::min(w, h) / 6.0);
    const auto img = test::paint(w, h,
                                 {test::cccShape(1.6 * r2 + 0.3, 1.6 * r2 + 0.1, r2 / 2, r2, true),
                                  test::cccShape(w - 1.6 * r2 - 0.2, h - 1.6 * r2 - 0.4, r2 / 2, r2, false)},
                                 {.supersample = 6, .noiseSigma = 2});
    ASSERT_TRUE(fe->run(img.cview(), CccGeometry{}, *out, stats).isOk()) << w << "x" << h;
    EXPECT_EQ(out->size(), 2u) << w << "x" << h;
    for (const auto& c : *out) {
      const bool white = c.kind == vision::CccKind::kWhite;
      EXPECT_NEAR(test::toDouble(c.x), white ? 1.6 * r2 + 0.3 : w - 1.6 * r2 - 0.2, 0.05);
      EXPECT_NEAR(test::toDouble(c.y), white ? 1.6 * r2 + 0.1 : h - 1.6 * r2 - 0.4, 0.05);
    }
  }
  test::TestImage tooBig(1281, 4, 100);
  EXPECT_FALSE(fe->run(tooBig.cview(), CccGeometry{}, *out, stats).isOk());
}

TEST(FrontEnd, ReportsBadInputAndCountsOverflows) {
  auto fe = std::make_unique<frontend::FrontEnd>();
  auto out = std::make_unique<CccList>();
  frontend::FrontEndStats stats;
  const auto bad = fe->run(ConstGreyView{}, CccGeometry{}, *out, stats);
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.error(), frontend::FrontEndError::kBadInput);
  // a frame of alternating columns has more runs than limits::kMaxRuns
  test::TestImage stripes(1280, 1024);
  for (int y = 0; y < 1024; ++y)
    for (int x = 0; x < 1280; ++x) stripes.at(x, y) = (x % 2) ? 250 : 5;
  for (int i = 0; i < 2; ++i) {
    const auto s = fe->run(stripes.cview(), CccGeometry{}, *out, stats);
    ASSERT_FALSE(s.isOk());
    EXPECT_EQ(s.error(), frontend::FrontEndError::kRunOverflow);
  }
  EXPECT_EQ(stats.runOverflows, 2u);
  EXPECT_EQ(out->size(), 0u);
  // 640x480 stripes 4 px wide: 160 runs a row, 76 800 in all, over the frame's budget (limits::labellingRunBudget)
  auto fresh = std::make_unique<frontend::FrontEnd>();
  test::TestImage vga(640, 480);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) vga.at(x, y) = (x / 4 % 2) ? 250 : 5;
  const auto over = fresh->run(vga.cview(), CccGeometry{}, *out, stats);
  ASSERT_FALSE(over.isOk());
  EXPECT_EQ(over.error(), frontend::FrontEndError::kRunOverflow);
  EXPECT_EQ(stats.runs, limits::labellingRunBudget(640, 480)) << "labelled up to the budget";
  EXPECT_EQ(stats.runOverflows, 1u);
  EXPECT_EQ(out->size(), 0u);
  // an output vector with room for one CCC: the first is kept, the overflow reported and counted
  StaticVector<vision::Ccc, 1> one;
  const auto img = twoCccs();
  const auto s = fe->run(img.cview(), CccGeometry{}, one, stats);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), frontend::FrontEndError::kOutputOverflow);
  EXPECT_EQ(one.size(), 1u);
  EXPECT_EQ(stats.outputOverflows, 1u);
}

}  // namespace
}  // namespace arreg
