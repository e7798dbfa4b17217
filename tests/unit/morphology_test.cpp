// Morphology against a naive per-pixel reference on random masks: identical bits.
#include "vision/morphology.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "ccc_painter.hpp"
#include "mask_util.hpp"

namespace arreg {
namespace {

using test::naiveStep;

struct Buffers {
  vision::PackedMask in, out;
  vision::MorphologyOutput morph;
  uint64_t ring[3 * vision::PackedMask::kMaxWordsPerRow];
};

class MorphologyTest : public ::testing::TestWithParam<std::tuple<int, int, double>> {};

TEST_P(MorphologyTest, StepMatchesNaiveReference) {
  const auto [w, h, density] = GetParam();
  auto b = std::make_unique<Buffers>();
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const auto bin = test::randomBinary(w, h, density, seed * 7919u + uint32_t(w));
    test::toMask(bin, w, h, b->in);
    for (bool erode : {true, false}) {
      for (bool square3 : {true, false}) {
        vision::morphologyStep(b->in, b->out, erode, square3 ? vision::Element::k3x3 : vision::Element::k2x2, b->ring);
        EXPECT_EQ(test::fromMask(b->out), naiveStep(bin, w, h, erode, square3))
            << "w=" << w << " h=" << h << " erode=" << erode << " 3x3=" << square3;
        EXPECT_TRUE(test::paddingClear(b->out));
      }
    }
  }
}

TEST_P(MorphologyTest, OpenCloseMatchesNaiveReference) {
  const auto [w, h, density] = GetParam();
  auto b = std::make_unique<Buffers>();
  // (open, close) element sides; n x n = one 2x2 step when n is even plus (n-1)/2 or (n-2)/2 3x3 steps
  for (const auto& [openSize, closeSize] : {std::pair{0, 0}, {2, 2}, {3, 3}, {2, 0}, {0, 3}, {5, 4}}) {
    const auto bin = test::randomBinary(w, h, density, 12345u + uint32_t(openSize * 10 + closeSize));
    test::toMask(bin, w, h, b->in);
    vision::Params p;
    p.openSize = uint8_t(openSize);
    p.closeSize = uint8_t(closeSize);
    ASSERT_TRUE(vision::run(vision::MorphologyInput{&b->in, &p}, b->morph).isOk());
    auto ref = bin;
    auto pass = [&](int n, bool erode) {
      if (n > 1 && n % 2 == 0) ref = naiveStep(ref, w, h, erode, false);
      for (int i = 0; i < (n - 1) / 2; ++i) ref = naiveStep(ref, w, h, erode, true);
    };
    pass(openSize, true);
    pass(openSize, false);
    pass(closeSize, false);
    pass(closeSize, true);
    EXPECT_EQ(test::fromMask(b->morph.mask), ref) << "open " << openSize << " close " << closeSize;
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, MorphologyTest,
                         ::testing::Values(std::make_tuple(1, 1, 0.5), std::make_tuple(1, 9, 0.6),
                                           std::make_tuple(63, 5, 0.5), std::make_tuple(64, 7, 0.7),
                                           std::make_tuple(65, 33, 0.4), std::make_tuple(130, 40, 0.5),
                                           std::make_tuple(200, 50, 0.85), std::make_tuple(1280, 12, 0.5)));

TEST(Morphology, RemovesSpecksKeepsLargeRegions) {
  auto b = std::make_unique<Buffers>();
  const int w = 100, h = 60;
  std::vector<uint8_t> bin(std::size_t(w) * h, 0);
  for (int y = 10; y < 40; ++y)
    for (int x = 10; x < 50; ++x) bin[std::size_t(y) * w + x] = 1;  // white block
  bin[std::size_t(50) * w + 80] = 1;                                // white speck
  bin[std::size_t(20) * w + 30] = 0;                                // black speck in the block
  test::toMask(bin, w, h, b->in);
  vision::Params p;
  p.openSize = 3;
  p.closeSize = 3;
  ASSERT_TRUE(vision::run(vision::MorphologyInput{&b->in, &p}, b->morph).isOk());
  EXPECT_FALSE(b->morph.mask.get(80, 50));
  EXPECT_TRUE(b->morph.mask.get(30, 20));
  EXPECT_TRUE(b->morph.mask.get(10, 10));  // the block's corner survives open/close
  EXPECT_FALSE(b->morph.mask.get(9, 10));
}

TEST(Morphology, RejectsBadInput) {
  auto b = std::make_unique<Buffers>();
  vision::Params p;
  EXPECT_FALSE(vision::run(vision::MorphologyInput{nullptr, &p}, b->morph).isOk());
  EXPECT_FALSE(vision::run(vision::MorphologyInput{&b->in, nullptr}, b->morph).isOk());
}

}  // namespace
}  // namespace arreg
