// The threshold stage against its plain per-pixel reference (tests/support/threshold_reference.hpp), bit for bit:
// the three masks, the three tile thresholds, the noise floor, the no-edge tiles and their count. Random frames
// built to reach every branch of the tile rules: flat areas (no-edge tiles and propagation), frames with no
// contrast at all, gradients, noise, discs and bars at random levels, one-tile-wide slivers, sizes that are not
// multiples of 16 (or odd), grey and YUYV, and parameter sets that move the edge criterion and the biases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "threshold_reference.hpp"
#include "vision/threshold.hpp"

namespace arreg {
namespace {

struct Frame {
  int width = 0, height = 0, step = 1;
  std::vector<uint8_t> bytes;  ///< rows of width * step bytes (YUYV: luma in the even bytes, random chroma)
  vision::LumaView view() const {
    return vision::LumaView{bytes.data(), width, height, std::ptrdiff_t(width) * step, step};
  }
};

/// A random scene: a background level with an optional gradient, some discs and bars at random levels (some of
/// low contrast), noise of a random sigma; or (kind 0) a nearly flat frame.
Frame makeFrame(std::mt19937& rng, int kind) {
  Frame f;
  const int sizes[] = {16, 17, 31, 33, 64, 100, 161, 255, 320, 640};
  f.width = rng() % 3 == 0 ? sizes[rng() % 10] : 1 + int(rng() % 700);
  f.height = rng() % 3 == 0 ? sizes[rng() % 10] : 1 + int(rng() % 500);
  f.step = rng() % 4 == 0 ? 2 : 1;
  std::vector<int> grey(std::size_t(f.width) * f.height);
  const int base = int(rng() % 256);
  const double gx = kind == 0 ? 0.0 : (int(rng() % 200) - 100) / 400.0;
  const double gy = kind == 0 ? 0.0 : (int(rng() % 200) - 100) / 400.0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) grey[std::size_t(y) * f.width + x] = base + int(gx * x + gy * y);
  const int shapes = kind == 0 ? 0 : int(rng() % 12);
  for (int s = 0; s < shapes; ++s) {
    const int cx = int(rng() % unsigned(f.width)), cy = int(rng() % unsigned(f.height));
    const int r = 2 + int(rng() % 60), level = int(rng() % 256), thin = int(rng() % 3);
    for (int y = std::max(0, cy - r); y < std::min(f.height, cy + r); ++y)
      for (int x = std::max(0, cx - r); x < std::min(f.width, cx + r); ++x) {
        const bool in = thin == 0 ? (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r : std::abs(x - cx) < thin * 2;
        if (in) grey[std::size_t(y) * f.width + x] = level;
      }
  }
  const int sigma = kind == 0 ? int(rng() % 3) : int(rng() % 12);
  std::normal_distribution<double> noise(0.0, sigma);
  f.bytes.resize(std::size_t(f.width) * f.height * f.step);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    const int v = std::clamp(grey[i] + (sigma ? int(noise(rng)) : 0), 0, 255);
    f.bytes[i * std::size_t(f.step)] = uint8_t(v);
    if (f.step == 2) f.bytes[i * 2 + 1] = uint8_t(rng());
  }
  return f;
}

vision::Params makeParams(std::mt19937& rng) {
  vision::Params p;
  switch (rng() % 6) {
    case 0: break;  // the defaults
    case 1: p.kindBiasedMasks = false; break;
    case 2: p.thresholdMode = vision::ThresholdMode::kGlobalFixed, p.globalThreshold = uint8_t(rng()); break;
    case 3: p.noiseFloorFactor = 0, p.minTileContrast = uint8_t(rng() % 8), p.minTileContrastPercent = 0; break;
    default:
      p.minTileContrast = uint8_t(rng() % 64);
      p.minTileContrastPercent = uint8_t(rng() % 60);
      p.noiseFloorFactor = uint8_t(rng() % 6);
      p.whiteCccThresholdPercent = uint8_t(rng() % 101);
      p.blackCccThresholdPercent = uint8_t(rng() % 101);
  }
  return p;
}

/// First difference between the stage's output and the reference, or "".
std::string compare(const vision::ThresholdOutput& out, const test::ReferenceThreshold& ref, int width, int height) {
  if (out.tilesX != ref.tilesX || out.tilesY != ref.tilesY) return "tile grid";
  const bool local = !ref.distance.empty();
  for (std::size_t k = 0; k < ref.mid.size(); ++k) {
    if (out.tileThreshold[k] != ref.mid[k]) return "mid threshold of tile " + std::to_string(k);
    if (out.kindBiased && out.tileThresholdWhiteCcc[k] != ref.white[k]) return "white, tile " + std::to_string(k);
    if (out.kindBiased && out.tileThresholdBlackCcc[k] != ref.black[k]) return "black, tile " + std::to_string(k);
    if (local && (out.tileDistance[k] == 0) != (ref.distance[k] == 0)) return "edge flag of tile " + std::to_string(k);
  }
  if (out.noEdgeTiles != ref.noEdgeTiles) return "noEdgeTiles " + std::to_string(out.noEdgeTiles);
  const vision::PackedMask* masks[3] = {&out.mask, &out.whiteCccMask, &out.blackCccMask};
  for (int m = 0; m < (out.kindBiased ? 3 : 1); ++m) {
    if (masks[m]->width() != width || masks[m]->height() != height) return "mask size";
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        if (masks[m]->get(x, y) != (ref.masks[m][std::size_t(y)][std::size_t(x)] != 0)) {
          return "mask " + std::to_string(m) + " pixel " + std::to_string(x) + "," + std::to_string(y);
        }
      }
      const uint64_t last = masks[m]->row(y)[masks[m]->wordsPerRow() - 1];
      if ((last & ~masks[m]->lastWordMask()) != 0) return "bits past the width, row " + std::to_string(y);
    }
  }
  return "";
}

TEST(ThresholdProperty, StageMatchesThePlainReferenceBitForBit) {
  const char* env = std::getenv("ARREG_PROPERTY_SEED");
  const uint32_t seed = env != nullptr ? uint32_t(std::strtoul(env, nullptr, 0)) : 20261215u;
  std::printf("[ seed     ] ARREG_PROPERTY_SEED=%u\n", seed);
  std::mt19937 rng(seed);
  auto out = std::make_unique<vision::ThresholdOutput>();
  int flat = 0, noEdge = 0, biased = 0;
  for (int i = 0; i < 120; ++i) {
    const Frame f = makeFrame(rng, i % 8 == 0 ? 0 : 1);
    const vision::Params p = makeParams(rng);
    ASSERT_TRUE(vision::run(vision::ThresholdInput{f.view(), &p}, *out).isOk());
    const test::ReferenceThreshold ref = test::referenceThreshold(f.view(), p);
    const std::string diff = compare(*out, ref, f.width, f.height);
    ASSERT_EQ(diff, "") << "frame " << i << " " << f.width << "x" << f.height << " step " << f.step;
    if (p.thresholdMode == vision::ThresholdMode::kLocalTiles) {
      EXPECT_EQ(out->noiseFloor, ref.noiseFloor) << "frame " << i;
      flat += ref.noEdgeTiles == ref.mid.size() ? 1 : 0;
      noEdge += ref.noEdgeTiles > 0 && ref.noEdgeTiles < ref.mid.size() ? 1 : 0;
    }
    biased += out->kindBiased ? 1 : 0;
  }
  // the frames reached the branches they were built for
  EXPECT_GE(flat, 3);
  EXPECT_GE(noEdge, 20);
  EXPECT_GE(biased, 30);
}

}  // namespace
}  // namespace arreg
