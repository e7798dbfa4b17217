// Unit tests of firmware/track's seeded tier (roi_seeds.hpp): the seeds' covariances against the closed form
// r^2 / 4 A A^T / |det A| of an affine image of the pattern (computed here in double), their centres and areas, the
// degenerate and full-output refusals, and the check of the refined CCCs' radii.
#include <gtest/gtest.h>

#include <cmath>

#include "frontend/roi_seeds.hpp"

namespace arreg::frontend {
namespace {

Q32 q32(double v) { return Q32::fromRaw(int64_t(std::llround(v * 4294967296.0))); }

/// A 200 x 100 mm rectangle with P4 on side P0 -> P1 (pattern 0 of the model).
void rectangleModel(TargetModel& t) {
  PatternModel p;
  p.id = {'A', 0};
  const double mm[5][2] = {{0, 0}, {200, 0}, {200, 100}, {0, 100}, {60, 0}};
  for (std::size_t i = 0; i < 5; ++i) p.pointsMm[i] = {q32(mm[i][0]), q32(mm[i][1])};
  (void)t.patterns.push_back(p);  // ccc: inner 6 mm, outer 12 mm (area ratio 1/4)
}

/// The prediction of pattern 0 as the image of the model under x = A m + t, ring radii r0 + i px.
void affineImage(const TargetModel& t, const double a[2][2], double tx, double ty, double r0, RoiPredictOutput& out) {
  (void)out.patterns.push_back(0);
  for (std::size_t i = 0; i < 5; ++i) {
    const double mx = double(t.patterns[0].pointsMm[i].x.raw()) / 4294967296.0;
    const double my = double(t.patterns[0].pointsMm[i].y.raw()) / 4294967296.0;
    // the predictor's centres are whole Q16 values
    out.predictedPx[0][i] = {Q32::fromRaw(std::llround((a[0][0] * mx + a[0][1] * my + tx) * 65536.0) * 65536),
                             Q32::fromRaw(std::llround((a[1][0] * mx + a[1][1] * my + ty) * 65536.0) * 65536)};
    out.predictedRadiusPx[0][i] = Q16::fromRaw(int32_t((r0 + double(i)) * 65536.0));
  }
}

void expectShape(const double a[2][2]) {
  TargetModel t;
  rectangleModel(t);
  RoiPredictOutput pred;
  affineImage(t, a, 150.5, 120.25, 10.0, pred);
  StaticVector<vision::CccCandidate, limits::kMaxRoiWindows> seeds;
  ASSERT_TRUE(seedCandidates(pred, t, seeds));
  ASSERT_EQ(seeds.size(), 5u);
  const double det = std::abs(a[0][0] * a[1][1] - a[0][1] * a[1][0]);
  const double sxx = (a[0][0] * a[0][0] + a[0][1] * a[0][1]) / det;
  const double sxy = (a[0][0] * a[1][0] + a[0][1] * a[1][1]) / det;
  const double syy = (a[1][0] * a[1][0] + a[1][1] * a[1][1]) / det;
  for (std::size_t i = 0; i < 5; ++i) {
    const vision::CccCandidate& c = seeds[i];
    const double r = 10.0 + double(i), q = r * r / 4 * 256;  // r^2 / 4 in px^2 Q8
    EXPECT_NEAR(double(c.covXXQ8), q * sxx, 0.002 * q + 2) << i;
    EXPECT_NEAR(double(c.covXYQ8), q * sxy, 0.002 * q + 2) << i;
    EXPECT_NEAR(double(c.covYYQ8), q * syy, 0.002 * q + 2) << i;
    EXPECT_EQ(c.x.raw(), int32_t(pred.predictedPx[0][i].x.raw() >> 16)) << i;
    EXPECT_EQ(c.y.raw(), int32_t(pred.predictedPx[0][i].y.raw() >> 16)) << i;
    EXPECT_EQ(c.kind, vision::CccKind::kWhite);
    EXPECT_NEAR(double(c.centreArea + c.ringArea), 3.14159265 * r * r, 1.0) << i;
    EXPECT_NEAR(double(c.centreArea), 3.14159265 * r * r / 4, 1.0) << i;
  }
}

TEST(RoiSeeds, FaceOnPatternGivesDiscs) {
  const double a[2][2] = {{2.0, 0.0}, {0.0, 2.0}};
  expectShape(a);
}

TEST(RoiSeeds, AffineImageGivesItsShape) {
  const double sheared[2][2] = {{1.6, 0.5}, {0.3, 1.1}};
  expectShape(sheared);
  const double mirrored[2][2] = {{0.2, -1.4}, {1.3, 0.1}};  // rotated and mirrored: det < 0
  expectShape(mirrored);
}

TEST(RoiSeeds, DegenerateRectangleGivesNoSeeds) {
  TargetModel t;
  rectangleModel(t);
  const double flat[2][2] = {{2.0, 1.0}, {1.0, 0.5}};  // rank 1: every point on a line
  RoiPredictOutput pred;
  affineImage(t, flat, 100, 100, 10, pred);
  StaticVector<vision::CccCandidate, limits::kMaxRoiWindows> seeds;
  (void)seeds.push_back(vision::CccCandidate{});
  EXPECT_FALSE(seedCandidates(pred, t, seeds));
  EXPECT_TRUE(seeds.empty());
}

/// The model and a face-on image of it at 2 px/mm, ring radii 10..14 px.
void faceOn(TargetModel& t, RoiPredictOutput& pred) {
  rectangleModel(t);
  const double a[2][2] = {{2.0, 0.0}, {0.0, 2.0}};
  affineImage(t, a, 100, 100, 10, pred);
}

TEST(RoiSeeds, FullOutputGivesNoSeeds) {
  TargetModel t;
  RoiPredictOutput pred;
  faceOn(t, pred);
  StaticVector<vision::CccCandidate, 4> seeds;
  EXPECT_FALSE(seedCandidates(pred, t, seeds));
  EXPECT_TRUE(seeds.empty());
}

TEST(RoiSeeds, UnknownPatternGivesNoSeeds) {
  TargetModel t;
  RoiPredictOutput pred;
  faceOn(t, pred);
  pred.patterns[0] = 1;
  StaticVector<vision::CccCandidate, limits::kMaxRoiWindows> seeds;
  EXPECT_FALSE(seedCandidates(pred, t, seeds));
}

TEST(RoiSeeds, RefinedRadiiMustBeWithinAQuarterOfThePrediction) {
  TargetModel t;
  rectangleModel(t);
  const double a[2][2] = {{2.0, 0.0}, {0.0, 2.0}};
  RoiPredictOutput pred;
  affineImage(t, a, 100, 100, 12, pred);  // radii 12..16 px
  StaticVector<vision::Ccc, 8> cccs;
  for (std::size_t i = 0; i < 5; ++i) {
    vision::Ccc c;
    c.outerRadiusPx = pred.predictedRadiusPx[0][i];
    (void)cccs.push_back(c);
  }
  EXPECT_TRUE(seedsConfirmed(pred, cccs));
  cccs[2].outerRadiusPx = Q16::fromRaw(pred.predictedRadiusPx[0][2].raw() * 5 / 4);  // 14 -> 17.5: a quarter more
  EXPECT_TRUE(seedsConfirmed(pred, cccs));
  cccs[2].outerRadiusPx = Q16::fromRaw(pred.predictedRadiusPx[0][2].raw() * 5 / 4 + 1);
  EXPECT_FALSE(seedsConfirmed(pred, cccs));
  cccs[2].outerRadiusPx = Q16::fromRaw(pred.predictedRadiusPx[0][2].raw() * 3 / 4 - 1);
  EXPECT_FALSE(seedsConfirmed(pred, cccs));
  cccs[2].outerRadiusPx = pred.predictedRadiusPx[0][2];
  cccs.pop_back();
  EXPECT_FALSE(seedsConfirmed(pred, cccs)) << "a seed the refinement rejected";
}

}  // namespace
}  // namespace arreg::frontend
