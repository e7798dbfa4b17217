// Properties of the run-length labelling on random masks (seeds printed): RLE encode/decode round trip, component
// areas add up to the per-colour pixel counts and both colours to the frame, moments (summed on demand from the
// runs, componentMoments) add up to the frame's, and every component field (order, area, box, enclosing, colour,
// border flag) and the moments, of a component alone and paired with the one around it, equal a naive flood fill's;
// likewise on combs, where one run joins hundreds of runs above in one row, on widths around the mask's word
// boundaries with rows of mixed busyness, and under a run budget of exactly the mask's runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <tuple>

#include "ccc_painter.hpp"
#include "mask_util.hpp"
#include "naive_label.hpp"
#include "vision/labelling.hpp"

namespace arreg {
namespace {

struct Buffers {
  vision::PackedMask mask, decoded;
  vision::LabellingOutput out;
};

/// Random masks of random size and density, some of them blobby (a random mask smoothed by majority).
std::vector<uint8_t> randomMask(std::mt19937& rng, int& w, int& h) {
  w = 1 + int(rng() % 700);
  h = 1 + int(rng() % 200);
  const double density = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  auto bin = test::randomBinary(w, h, density, uint32_t(rng()));
  if (rng() % 2) {
    auto sm = bin;
    for (int y = 1; y + 1 < h; ++y)
      for (int x = 1; x + 1 < w; ++x) {
        int n = 0;
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) n += bin[std::size_t(y + j) * w + x + i];
        sm[std::size_t(y) * w + x] = n >= 5;
      }
    bin = sm;
  }
  return bin;
}

class LabellingProperty : public ::testing::Test {
 protected:
  void SetUp() override {
    seed_ = 20261214u;  // fixed so CI is reproducible; ARREG_SEED explores others
    if (const char* s = std::getenv("ARREG_SEED")) seed_ = uint32_t(std::strtoul(s, nullptr, 10));
    std::printf("seed %u (rerun with ARREG_SEED=%u)\n", seed_, seed_);
  }
  uint32_t seed_ = 0;
};

TEST_F(LabellingProperty, RunsDecodeToTheMask) {
  std::mt19937 rng(seed_);
  auto b = std::make_unique<Buffers>();
  for (int iter = 0; iter < 60; ++iter) {
    int w, h;
    const auto bin = randomMask(rng, w, h);
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk());
    // decode: paint every run; runs must tile each row exactly, alternating colours
    std::vector<uint8_t> dec(bin.size(), 2);
    ASSERT_EQ(b->out.rowStart.size(), std::size_t(h) + 1);
    for (int y = 0; y < h; ++y) {
      int x = 0;
      for (uint32_t k = b->out.rowStart[std::size_t(y)]; k < b->out.rowStart[std::size_t(y) + 1]; ++k) {
        const vision::Run& r = b->out.runs[k];
        const uint8_t white = b->out.components[vision::componentOf(b->out, r)].white;
        ASSERT_EQ(r.x0, x);
        ASSERT_GT(r.x1, r.x0);
        if (k > b->out.rowStart[std::size_t(y)]) {
          ASSERT_NE(white, b->out.components[vision::componentOf(b->out, b->out.runs[k - 1])].white);
        }
        for (int i = r.x0; i < r.x1; ++i) dec[std::size_t(y) * w + i] = white;
        x = r.x1;
      }
      ASSERT_EQ(x, w);
    }
    ASSERT_EQ(dec, bin) << "iteration " << iter;
  }
}

TEST_F(LabellingProperty, AreasAndMomentsAddUp) {
  std::mt19937 rng(seed_ + 1);
  auto b = std::make_unique<Buffers>();
  for (int iter = 0; iter < 60; ++iter) {
    int w, h;
    const auto bin = randomMask(rng, w, h);
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk());
    int64_t white = 0, area[2] = {0, 0}, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) white += bin[std::size_t(y) * w + x];
    for (uint32_t i = 0; i < b->out.components.size(); ++i) {
      const vision::Component& c = b->out.components[i];
      vision::Moments m, none;
      vision::componentMoments(b->out, i, i, m, none);
      ASSERT_GT(c.area, 0);
      ASSERT_EQ(m.area, c.area);
      area[c.white] += c.area;
      sx += m.sumX;
      sy += m.sumY;
      sxx += m.sumXX;
      syy += m.sumYY;
      sxy += m.sumXY;
      // the bounding box holds the centroid
      ASSERT_LE(c.minX * m.area, m.sumX);
      ASSERT_GE(c.maxX * m.area, m.sumX);
      ASSERT_LE(c.minY * m.area, m.sumY);
      ASSERT_GE(c.maxY * m.area, m.sumY);
      if (c.enclosing != vision::kNoComponent) {
        ASSERT_NE(b->out.components[c.enclosing].white, c.white);
      }
    }
    ASSERT_EQ(area[1], white);                     // white components add up to the white pixels
    ASSERT_EQ(area[0] + area[1], int64_t(w) * h);  // both colours add up to the frame
    const int64_t n = int64_t(w) * h, ex = n * (w - 1) / 2, ey = n * (h - 1) / 2;
    ASSERT_EQ(sx, ex);
    ASSERT_EQ(sy, ey);
    ASSERT_EQ(sxx, int64_t(h) * (int64_t(w - 1) * w * (2 * w - 1) / 6));
    ASSERT_EQ(syy, int64_t(w) * (int64_t(h - 1) * h * (2 * h - 1) / 6));
    ASSERT_EQ(sxy, (int64_t(w - 1) * w / 2) * (int64_t(h - 1) * h / 2));
  }
}

TEST_F(LabellingProperty, EveryComponentFieldMatchesAFloodFill) {
  std::mt19937 rng(seed_ + 2);
  auto b = std::make_unique<Buffers>();
  for (int iter = 0; iter < 60; ++iter) {
    int w, h;
    const auto bin = randomMask(rng, w, h);
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk());
    std::vector<int> labels;
    const auto ref = test::naiveLabel(bin, w, h, &labels);
    ASSERT_EQ(b->out.components.size(), ref.size()) << "iteration " << iter;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const vision::Component& c = b->out.components[i];
      const test::NaiveComponent& r = ref[i];
      // the moments pairing sums on demand: of the component alone, and of it with the region around it in one
      // walk (the ring's box holds the centre's), each exactly the flood fill's
      vision::Moments m, none;
      vision::componentMoments(b->out, uint32_t(i), uint32_t(i), m, none);
      ASSERT_EQ(c.area, r.area) << "iteration " << iter << " component " << i;
      const test::NaiveComponent got{c.white, m.area, m.sumX, m.sumY, m.sumXX, m.sumXY, m.sumYY};
      ASSERT_EQ(got, r) << "iteration " << iter << " component " << i;  // colour and moments, raster order
      if (c.enclosing != vision::kNoComponent) {
        vision::Moments mc, me;
        vision::componentMoments(b->out, uint32_t(i), c.enclosing, mc, me);
        const test::NaiveComponent& re = ref[c.enclosing];
        ASSERT_EQ(got, (test::NaiveComponent{c.white, mc.area, mc.sumX, mc.sumY, mc.sumXX, mc.sumXY, mc.sumYY}))
            << "iteration " << iter << " component " << i << " with its enclosing one";
        ASSERT_EQ(re, (test::NaiveComponent{re.white, me.area, me.sumX, me.sumY, me.sumXX, me.sumXY, me.sumYY}))
            << "iteration " << iter << " enclosing component " << c.enclosing;
      }
      ASSERT_EQ(c.minX, r.minX) << "iteration " << iter << " component " << i;
      ASSERT_EQ(c.minY, r.minY) << "iteration " << iter << " component " << i;
      ASSERT_EQ(c.maxX, r.maxX) << "iteration " << iter << " component " << i;
      ASSERT_EQ(c.maxY, r.maxY) << "iteration " << iter << " component " << i;
      ASSERT_EQ(c.enclosing, r.enclosing < 0 ? vision::kNoComponent : uint32_t(r.enclosing)) << "iteration " << iter;
      ASSERT_EQ(c.touchesBorder != 0, r.touchesBorder) << "iteration " << iter << " component " << i;
    }
    // every run maps to the component of its pixels
    for (int y = 0; y < h; ++y) {
      for (uint32_t k = b->out.rowStart[std::size_t(y)]; k < b->out.rowStart[std::size_t(y) + 1]; ++k) {
        const vision::Run& r = b->out.runs[k];
        for (int x = r.x0; x < r.x1; ++x)
          ASSERT_EQ(int(vision::componentOf(b->out, r)), labels[std::size_t(y) * w + x]);
      }
    }
  }
}

/// Combs: teeth of one colour, each from a random row down to a bar across the bottom rows, so that one run of
/// the bar joins up to every other run of the row above (640 of them at 1280 px and pitch 2: the labelling defers
/// those joins to the end of the row, rowJoins). Randomly inverted in colour and flipped upside down (then the
/// gaps between the teeth are what joins).
std::vector<uint8_t> combMask(std::mt19937& rng, int& w, int& h, bool widest) {
  w = widest ? limits::kMaxFrameWidth : 2 + int(rng() % uint32_t(limits::kMaxFrameWidth - 1));
  h = 3 + int(rng() % 40);
  const int pitch = widest ? 2 : 2 + int(rng() % 7);
  const int tooth = widest ? 1 : 1 + int(rng() % uint32_t(pitch - 1));
  const int bar = 1 + int(rng() % 2);
  const uint8_t on = uint8_t(rng() % 2), flip = uint8_t(rng() % 2);
  std::vector<uint8_t> bin(std::size_t(w) * h, uint8_t(1 - on));
  for (int x0 = int(rng() % uint32_t(pitch)); x0 < w; x0 += pitch) {
    const int top = widest ? 0 : int(rng() % uint32_t(h - bar));
    for (int y = top; y < h; ++y)
      for (int x = x0; x < std::min(x0 + tooth, w); ++x) bin[std::size_t(y) * w + x] = on;
  }
  for (int y = h - bar; y < h; ++y)
    for (int x = 0; x < w; ++x) bin[std::size_t(y) * w + x] = on;
  if (flip)
    for (int y = 0; y < h / 2; ++y)
      std::swap_ranges(bin.begin() + std::ptrdiff_t(y) * w, bin.begin() + std::ptrdiff_t(y + 1) * w,
                       bin.begin() + std::ptrdiff_t(h - 1 - y) * w);
  return bin;
}

TEST_F(LabellingProperty, CombsJoinManyRunsInOneRowLikeAFloodFill) {
  std::mt19937 rng(seed_ + 3);
  auto b = std::make_unique<Buffers>();
  for (int iter = 0; iter < 40; ++iter) {
    int w, h;
    const auto bin = combMask(rng, w, h, iter == 0);
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk()) << "iteration " << iter;
    std::vector<int> labels;
    const auto ref = test::naiveLabel(bin, w, h, &labels);
    ASSERT_EQ(b->out.components.size(), ref.size()) << "iteration " << iter << " (" << w << " x " << h << ")";
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const vision::Component& c = b->out.components[i];
      const test::NaiveComponent& r = ref[i];
      const auto got = std::make_tuple(int(c.white), int64_t(c.area), int(c.minX), int(c.minY), int(c.maxX),
                                       int(c.maxY), c.touchesBorder != 0);
      ASSERT_EQ(got, std::make_tuple(r.white, r.area, r.minX, r.minY, r.maxX, r.maxY, r.touchesBorder))
          << "iteration " << iter << " component " << i;
      ASSERT_EQ(c.enclosing, r.enclosing < 0 ? vision::kNoComponent : uint32_t(r.enclosing)) << "iteration " << iter;
    }
    for (int y = 0; y < h; ++y) {
      for (uint32_t k = b->out.rowStart[std::size_t(y)]; k < b->out.rowStart[std::size_t(y) + 1]; ++k) {
        const vision::Run& r = b->out.runs[k];
        ASSERT_EQ(int(vision::componentOf(b->out, r)), labels[std::size_t(y) * w + r.x0]) << "iteration " << iter;
      }
    }
  }
}

/// Every component field of `out` and every run's component against the flood fill of `bin` (w x h).
void expectFloodFill(const vision::LabellingOutput& out, const std::vector<uint8_t>& bin, int w, int h,
                     const std::string& where) {
  std::vector<int> labels;
  const auto ref = test::naiveLabel(bin, w, h, &labels);
  ASSERT_EQ(out.components.size(), ref.size()) << where << " (" << w << " x " << h << ")";
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const vision::Component& c = out.components[i];
    const test::NaiveComponent& r = ref[i];
    ASSERT_EQ(std::make_tuple(int(c.white), int64_t(c.area), int(c.minX), int(c.minY), int(c.maxX), int(c.maxY),
                              c.touchesBorder != 0),
              std::make_tuple(r.white, r.area, r.minX, r.minY, r.maxX, r.maxY, r.touchesBorder))
        << where << " component " << i;
    ASSERT_EQ(c.enclosing, r.enclosing < 0 ? vision::kNoComponent : uint32_t(r.enclosing)) << where;
  }
  for (int y = 0; y < h; ++y) {
    for (uint32_t k = out.rowStart[std::size_t(y)]; k < out.rowStart[std::size_t(y) + 1]; ++k) {
      const vision::Run& r = out.runs[k];
      for (int x = r.x0; x < r.x1; ++x) ASSERT_EQ(int(vision::componentOf(out, r)), labels[std::size_t(y) * w + x]);
    }
  }
}

/// Widths at and around the mask's word boundaries (under one word the rows are walked in one word; at a multiple
/// of 64 the row's end is a word of its own), and rows of very different busyness, row by row: quiet rows (one
/// change a word at most) and busy ones (a run every pixel or two) after each other, so that the walk switches
/// between its branch-free and its busy form (the row above's run count chooses) in both directions.
TEST_F(LabellingProperty, WordBoundaryWidthsAndMixedBusyRowsMatchAFloodFill) {
  std::mt19937 rng(seed_ + 5);
  auto b = std::make_unique<Buffers>();
  const int widths[] = {1, 2, 3, 62, 63, 64, 65, 127, 128, 129, 191, 192, 640, limits::kMaxFrameWidth};
  const double densities[] = {0.0, 1.0, 0.003, 0.997, 0.5, 0.3};
  for (int iter = 0; iter < 70; ++iter) {
    const int w = iter < 2 * int(std::size(widths)) ? widths[iter / 2] : 1 + int(rng() % 300);
    const int h = 1 + int(rng() % 40);
    std::vector<uint8_t> bin(std::size_t(w) * h);
    for (int y = 0; y < h; ++y) {
      const double d = densities[rng() % std::size(densities)];
      std::bernoulli_distribution on(d);
      for (int x = 0; x < w; ++x) bin[std::size_t(y) * w + x] = on(rng) ? 1 : 0;
    }
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk()) << "iteration " << iter;
    expectFloodFill(b->out, bin, w, h, "iteration " + std::to_string(iter));
  }
}

/// A run budget of exactly the mask's runs labels the last rows with their capacity checks (fewer than a row's
/// width left): the same runs, labels and components as without a budget. One run fewer stops at that run: the
/// runs before it are the same, and the refused one is counted.
TEST_F(LabellingProperty, ABudgetOfExactlyTheRunsGivesTheSameLabels) {
  std::mt19937 rng(seed_ + 6);
  auto b = std::make_unique<Buffers>();
  auto tight = std::make_unique<vision::LabellingOutput>();
  for (int iter = 0; iter < 40; ++iter) {
    int w, h;
    const auto bin = randomMask(rng, w, h);
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk());
    const uint32_t n = uint32_t(b->out.runs.size());
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask, n}, *tight).isOk()) << "iteration " << iter;
    const auto same = [](const auto& u, const auto& v) {
      return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(*u.data())) == 0;
    };
    EXPECT_TRUE(same(tight->runs, b->out.runs)) << "iteration " << iter;
    EXPECT_TRUE(same(tight->rowStart, b->out.rowStart)) << "iteration " << iter;
    EXPECT_TRUE(same(tight->labelComponent, b->out.labelComponent)) << "iteration " << iter;
    expectFloodFill(*tight, bin, w, h, "iteration " + std::to_string(iter));
    if (n < 2) continue;
    const uint32_t refused = tight->runs.overflowCount();
    const auto s = vision::run(vision::LabellingInput{&b->mask, n - 1}, *tight);
    ASSERT_FALSE(s.isOk()) << "iteration " << iter;
    EXPECT_EQ(s.error(), vision::VisionError::kRunOverflow);
    EXPECT_EQ(tight->runs.overflowCount(), refused + 1) << "iteration " << iter;
    ASSERT_EQ(tight->runs.size(), n - 1) << "iteration " << iter;
    for (uint32_t k = 0; k + 1 < n; ++k) {
      ASSERT_EQ(tight->runs[k].x0, b->out.runs[k].x0) << "iteration " << iter << " run " << k;
      ASSERT_EQ(tight->runs[k].x1, b->out.runs[k].x1) << "iteration " << iter << " run " << k;
    }
  }
}

// componentMoments of any two components in one walk (pairing passes a centre and its ring, but the walk covers
// the union of both boxes, so a pair side by side or apart tests its row range and column cut-offs too): each sum
// against the flood fill's, which adds up the labelled pixels one by one (naive_label.hpp), not the runs.
TEST_F(LabellingProperty, MomentsOfAnyTwoComponentsMatchTheFloodFill) {
  std::mt19937 rng(seed_ + 4);
  auto b = std::make_unique<Buffers>();
  const auto moments = [](const test::NaiveComponent& r, const vision::Moments& m) {
    return test::NaiveComponent{r.white, m.area, m.sumX, m.sumY, m.sumXX, m.sumXY, m.sumYY};
  };
  int pairs = 0;
  for (int iter = 0; iter < 60; ++iter) {
    int w, h;
    const auto bin = randomMask(rng, w, h);
    test::toMask(bin, w, h, b->mask);
    ASSERT_TRUE(vision::run(vision::LabellingInput{&b->mask}, b->out).isOk());
    const auto ref = test::naiveLabel(bin, w, h);
    ASSERT_EQ(b->out.components.size(), ref.size()) << "iteration " << iter;
    const uint32_t n = uint32_t(ref.size());
    for (int k = 0; k < 40; ++k) {
      const uint32_t i = uint32_t(rng() % n), j = uint32_t(rng() % n);
      vision::Moments mi, mj;
      const uint32_t work = vision::componentMoments(b->out, i, j, mi, mj);
      ++pairs;
      ASSERT_EQ(moments(ref[i], mi), ref[i]) << "iteration " << iter << " components " << i << ", " << j;
      if (i == j) {
        ASSERT_EQ(mj.area, 0) << "iteration " << iter << " component " << i << " twice";
      } else {
        ASSERT_EQ(moments(ref[j], mj), ref[j]) << "iteration " << iter << " components " << i << ", " << j;
      }
      // the work reported: at least a row per row of the union box and a run per pixel-row of each component read
      const vision::Component& ci = b->out.components[i];
      const vision::Component& cj = b->out.components[j];
      ASSERT_GE(work, uint32_t(std::max(ci.maxY, cj.maxY) - std::min(ci.minY, cj.minY) + 1));
    }
  }
  std::printf("%d pairs of components\n", pairs);
}

}  // namespace
}  // namespace arreg
