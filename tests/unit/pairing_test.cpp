// Pairing: accepts white and black CCCs (also tilted), rejects clutter that is not a concentric ring pair.
#include "vision/pairing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "fixed_double.hpp"
#include "stage_chain.hpp"

namespace arreg {
namespace {

using test::AlbedoFn;

std::size_t candidatesFor(const std::vector<AlbedoFn>& shapes, test::StageChain& c, double bg = 0.85) {
  const auto img = test::paint(200, 160, shapes, {.background = bg, .supersample = 4});
  EXPECT_TRUE(c.pair(img));
  return c.pairing.candidates.size();
}

TEST(Pairing, AcceptsWhiteAndBlackCccs) {
  auto c = std::make_unique<test::StageChain>();
  ASSERT_EQ(candidatesFor({test::cccShape(60.2, 70.7, 10, 20, true), test::cccShape(140.5, 80.1, 8, 16, false)}, *c),
            2u);
  const auto& a = c->pairing.candidates[0];
  const auto& b = c->pairing.candidates[1];
  EXPECT_EQ(a.kind, vision::CccKind::kWhite);
  EXPECT_EQ(b.kind, vision::CccKind::kBlack);
  EXPECT_NEAR(test::toDouble(a.x), 60.2, 0.2);
  EXPECT_NEAR(test::toDouble(a.y), 70.7, 0.2);
  EXPECT_NEAR(test::toDouble(b.x), 140.5, 0.2);
  EXPECT_NEAR(double(a.centreArea) / double(a.centreArea + a.ringArea), 0.25, 0.03);
}

TEST(Pairing, AcceptsSmallAndTiltedCccs) {
  auto c = std::make_unique<test::StageChain>();
  EXPECT_EQ(candidatesFor({test::cccShape(50.3, 50.6, 3, 6, true)}, *c), 1u);
  EXPECT_EQ(candidatesFor({test::cccShape(100.3, 80.6, 10, 20, true, 0.42, 0.7)}, *c), 1u);  // 65 deg
  EXPECT_EQ(candidatesFor({test::cccShape(100.3, 80.6, 10, 20, false, 0.5, 2.0)}, *c), 1u);
}

TEST(Pairing, RejectsFilledDiscsArcsGlyphsAndEccentricRings) {
  auto c = std::make_unique<test::StageChain>();
  // filled disc
  EXPECT_EQ(candidatesFor({test::discShape(100, 80, 20, 0.08)}, *c), 0u);
  // ring with a hole ratio (r1/r2)^2 = 0.6, like an 'O' glyph
  EXPECT_EQ(candidatesFor({test::discShape(100, 80, 20, 0.08, 20 * std::sqrt(0.6))}, *c), 0u);
  EXPECT_GT(c->pairing.rejects.areaRatio, 0u);
  // thin ring (ratio 0.8)
  EXPECT_EQ(candidatesFor({test::discShape(100, 80, 20, 0.08, 18)}, *c), 0u);
  // eccentric: white disc of the right size, offset by 0.3 r2 inside a black ring
  EXPECT_EQ(candidatesFor({[](double x, double y) {
                            if (std::hypot(x - 106, y - 80) < 10) return 0.85;
                            return std::hypot(x - 100, y - 80) < 20 ? 0.08 : -1.0;
                          }},
                          *c),
            0u);
  EXPECT_GT(c->pairing.rejects.centroid, 0u);
  // arc: ring with a 60 degree gap
  EXPECT_EQ(candidatesFor({[](double x, double y) {
                            const double d = std::hypot(x - 100, y - 80);
                            const double a = std::atan2(y - 80, x - 100);
                            return (d > 10 && d < 20 && std::abs(a) > 0.5) ? 0.08 : -1.0;
                          }},
                          *c),
            0u);
  // circular disc in an elliptical ring (inconsistent shapes), area ratio right
  EXPECT_EQ(candidatesFor({[](double x, double y) {
                            if (std::hypot(x - 100, y - 80) < 9) return 0.85;
                            return std::hypot((x - 100) / 1.6, (y - 80) / 0.98) < 14 ? 0.08 : -1.0;
                          }},
                          *c),
            0u);
  EXPECT_GT(c->pairing.rejects.shape, 0u);
  // two holes in one ring
  EXPECT_EQ(candidatesFor({[](double x, double y) {
                            if (std::hypot(x - 92, y - 80) < 5 || std::hypot(x - 108, y - 80) < 5) return 0.85;
                            return std::hypot(x - 100, y - 80) < 20 ? 0.08 : -1.0;
                          }},
                          *c),
            0u);
  // a ring touching the frame edge
  EXPECT_EQ(candidatesFor({test::cccShape(10, 80, 10, 20, true)}, *c), 0u);
}

TEST(Pairing, ToleranceFollowsGeometry) {
  CccGeometry g;
  g.innerRadiusMm = Q32::fromInt(9);
  g.outerRadiusMm = Q32::fromInt(12);
  const auto p = vision::Params::forGeometry(g);
  EXPECT_NEAR(test::toDouble(p.areaRatio), 0.5625, 1e-4);
  EXPECT_NEAR(test::toDouble(p.radiusRatio), 0.75, 1e-4);
  auto c = std::make_unique<test::StageChain>();
  c->params = p;
  EXPECT_EQ(candidatesFor({test::cccShape(100, 80, 15, 20, true)}, *c), 1u);
  EXPECT_EQ(candidatesFor({test::cccShape(100, 80, 10, 20, true)}, *c), 0u);
}

/// A CCC as a small blurred one looks to the threshold: centre and ring short of full contrast, and a sector of
/// the ring (left, 60 deg) lighter still (white CCC) or darker (black), so the mid-level threshold opens the ring
/// there. A white CCC gets a black disc next to it so the tile neighbourhood spans black..white; a black CCC has
/// its black surround. Albedos mirror each other about the middle of 0.08..0.85.
AlbedoFn fadedCcc(double cx, double cy, bool white) {
  const auto mirror = [white](double a) { return white ? a : 0.93 - a; };
  return [=](double x, double y) {
    const double r = std::hypot(x - cx, y - cy);
    const bool gap = std::abs(std::atan2(y - cy, x - cx)) > 2.6;
    if (r < 5) return mirror(0.66);
    if (r < 10) return mirror(gap ? 0.50 : 0.30);
    if (!white && r < 15) return 0.08;
    if (white && std::hypot(x - cx - 20, y - cy) < 6) return 0.08;
    return -1.0;
  };
}

/// Candidates of one kind on a kind-biased mask of chain c (after c.pair).
std::size_t biasedCandidates(test::StageChain& c, bool white, bool acceptWhite, bool acceptBlack) {
  const vision::PackedMask& m = white ? c.threshold.whiteCccMask : c.threshold.blackCccMask;
  EXPECT_TRUE(vision::run(vision::LabellingInput{&m}, c.labelling).isOk());
  EXPECT_TRUE(
      vision::run(vision::PairingInput{&c.labelling, &m, &c.params, acceptWhite, acceptBlack}, c.pairing).isOk());
  return c.pairing.candidates.size();
}

TEST(Pairing, KindBiasedMaskKeepsAFadedRingClosed) {
  for (const bool white : {true, false}) {
    SCOPED_TRACE(white ? "white CCC" : "black CCC");
    auto c = std::make_unique<test::StageChain>();
    EXPECT_EQ(candidatesFor({fadedCcc(60.3, 60.6, white)}, *c), 0u);  // mid-level: the ring is open
    ASSERT_TRUE(c->threshold.kindBiased);
    EXPECT_EQ(biasedCandidates(*c, white, white, !white), 1u);
    EXPECT_EQ(c->pairing.candidates[0].kind, white ? vision::CccKind::kWhite : vision::CccKind::kBlack);
    EXPECT_NEAR(test::toDouble(c->pairing.candidates[0].x), 60.3, 0.5);
    EXPECT_EQ(biasedCandidates(*c, white, !white, white), 0u);  // the other kind is not taken from this mask
    c->params.whiteCccThresholdPercent = c->params.blackCccThresholdPercent = 50;  // no bias: open again
    EXPECT_EQ(candidatesFor({fadedCcc(60.3, 60.6, white)}, *c), 0u);
    EXPECT_EQ(biasedCandidates(*c, white, white, !white), 0u);
  }
}

TEST(Pairing, NoBiasedMasksWhenSwitchedOff) {
  auto c = std::make_unique<test::StageChain>();
  c->params.kindBiasedMasks = false;
  EXPECT_EQ(candidatesFor({fadedCcc(60.3, 60.6, true)}, *c), 0u);
  EXPECT_FALSE(c->threshold.kindBiased);
}

}  // namespace
}  // namespace arreg
