// Unit tests of the sim/ scene renderer: camera model, geometry of rendered CCCs, photometry, determinism,
// clutter placement and ground truth. Tolerances are stated where they are asserted.
#include "sim/image_io.hpp"
#include "sim/render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>

namespace arreg::sim {
namespace {

CameraModel distortedCamera() {
  CameraModel cam;
  cam.k1 = -0.28;
  cam.k2 = 0.09;
  cam.p1 = 0.0012;
  cam.p2 = -0.0007;
  cam.k3 = -0.01;
  return cam;
}

/// A plate holding one white CCC at the model origin, fronto-parallel at depth zMm, centre on pixel centrePx.
Plate singleCccPlate(const CameraModel& cam, const Eigen::Vector2d& centrePx, double zMm) {
  Plate plate;
  plate.whiteCccsMm = {Eigen::Vector2d(0, 0)};
  plate.pose.t = {(centrePx.x() - cam.cx) * zMm / cam.fx, (centrePx.y() - cam.cy) * zMm / cam.fy, zMm};
  return plate;
}

Scene clutteredScene(std::uint64_t seed) {
  const CameraModel cam;
  Scene scene;
  Rng rng(seed);
  Plate plate = makePlate(defaultTarget(), 0, Pose{});
  plate.pose = *randomPose(cam, cccOutlineMm(plate, 32), PoseRanges{}, rng);
  scene.plates.push_back(plate);
  ClutterOptions co;
  co.count = 40;
  co.seed = seed + 1;
  scene.clutter = makeClutter(cam.width, cam.height, {plateFootprintPx(cam, plate)}, co);
  return scene;
}

TEST(SimCamera, PinholeProjectionMatchesFormula) {
  const CameraModel cam;
  const Eigen::Vector2d px = cam.project({100.0, -50.0, 1000.0});
  EXPECT_DOUBLE_EQ(px.x(), 600.0 * 0.1 + 319.5);
  EXPECT_DOUBLE_EQ(px.y(), 600.0 * -0.05 + 239.5);
}

TEST(SimCamera, DistortedProjectionMatchesOpenCvFormula) {
  const CameraModel cam = distortedCamera();
  const double x = 0.31;
  const double y = -0.22;
  const double r2 = x * x + y * y;
  const double radial = 1 + cam.k1 * r2 + cam.k2 * r2 * r2 + cam.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * cam.p1 * x * y + cam.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + cam.p1 * (r2 + 2 * y * y) + 2 * cam.p2 * x * y;
  const Eigen::Vector2d px = cam.project({x * 800.0, y * 800.0, 800.0});
  EXPECT_NEAR(px.x(), cam.fx * xd + cam.cx, 1e-9);
  EXPECT_NEAR(px.y(), cam.fy * yd + cam.cy, 1e-9);
}

TEST(SimCamera, UndistortRoundTripsTo1e9) {
  const CameraModel cam = distortedCamera();
  double worst = 0.0;
  for (double x = -0.6; x <= 0.6; x += 0.05) {
    for (double y = -0.45; y <= 0.45; y += 0.05) {
      const Eigen::Vector2d xn(x, y);
      worst = std::max(worst, (cam.undistortPixel(cam.normalizedToPixel(xn)) - xn).norm());
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(SimPose, LookAtFaceOnPutsOriginOnRequestedPixel) {
  const CameraModel cam = distortedCamera();
  ViewSpec view;
  view.distanceMm = 700.0;
  view.centrePx = {101.25, 390.5};
  const Pose pose = lookAt(cam, view);
  EXPECT_LT((pose.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(pose.t.norm(), 700.0, 1e-9);
  EXPECT_LT((cam.project(pose.apply({0, 0})) - view.centrePx).norm(), 1e-9);
}

TEST(SimPose, RandomPoseRespectsRanges) {
  const CameraModel cam;
  const Plate plate = makePlate(defaultTarget(), 1, Pose{});
  const auto outline = cccOutlineMm(plate, 32);
  const PoseRanges ranges;
  Rng rng(2024);
  for (int i = 0; i < 50; ++i) {
    const auto pose = randomPose(cam, outline, ranges, rng);
    ASSERT_TRUE(pose.has_value()) << "seed 2024, draw " << i;
    EXPECT_TRUE(pointsInFrame(cam, *pose, outline, ranges.marginPx));
    EXPECT_GE(pose->t.norm(), ranges.minDistanceMm);
    EXPECT_LE(pose->t.norm(), ranges.maxDistanceMm);
    const double tiltDeg = std::acos(std::clamp(pose->R(2, 2), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    EXPECT_LE(tiltDeg, ranges.maxTiltDeg + 1e-9);
  }
}

/// Ring darkness (white grey minus pixel grey, floored at 0) in a window around c.
struct RingMoments {
  double mass = 0.0;
  Eigen::Vector2d centroid{0.0, 0.0};
};

RingMoments ringMoments(const Image& img, const Eigen::Vector2d& c, double halfPx, double whiteGrey) {
  RingMoments m;
  Eigen::Vector2d first(0.0, 0.0);
  for (int y = static_cast<int>(c.y() - halfPx); y <= static_cast<int>(c.y() + halfPx); ++y) {
    for (int x = static_cast<int>(c.x() - halfPx); x <= static_cast<int>(c.x() + halfPx); ++x) {
      const double w = std::max(0.0, whiteGrey - img.at(x, y));
      m.mass += w;
      first += w * Eigen::Vector2d(x, y);
    }
  }
  m.centroid = first / m.mass;
  return m;
}

/// Renders one face-on white CCC and checks the darkness-weighted ring centroid against the projected centre
/// (tolerance centroidTolPx) and the ring area against f * r / Z.
void checkFaceOnCcc(const Eigen::Vector2d& centre, double zMm, int supersample, double centroidTolPx) {
  const CameraModel cam;
  const Albedos albedos;
  Scene scene;
  scene.plates.push_back(singleCccPlate(cam, centre, zMm));
  RenderOptions options;
  options.supersample = supersample;
  const RenderResult r = render(cam, scene, options);
  ASSERT_EQ(r.cccs.size(), 1u);
  const double expectedR2 = cam.fx * 12.0 / zMm;  // f * r / Z
  EXPECT_LT((r.cccs[0].centrePx - centre).norm(), 1e-9);
  EXPECT_NEAR(r.cccs[0].outerRadiusPx, expectedR2, 1e-9);

  const double whiteGrey = 255.0 * albedos.white;
  const RingMoments m = ringMoments(r.image, centre, 1.4 * expectedR2, whiteGrey);
  EXPECT_LT((m.centroid - centre).norm(), centroidTolPx)
      << "centre " << centre.transpose() << " Z " << zMm << " s " << supersample;
  // Ring area pi (R2^2 - R1^2) with R1 = R2 / 2, from the darkness mass; 0.5 % covers rounding to 8 bits.
  const double area = m.mass / (whiteGrey - 255.0 * albedos.black);
  EXPECT_NEAR(std::sqrt(area / (0.75 * std::numbers::pi)), expectedR2, 0.005 * expectedR2);
}

TEST(SimRender, FaceOnRingCentroidAndRadiusMatchProjection) {
  // 8 x 8 samples: the point-sampling aliasing of the ring centroid measured < 0.007 px over a grid of
  // sub-pixel centres for r2 = 6..24 px; the default 4 x 4 reaches ~0.03 px (checked below).
  for (const double z : {300.0, 500.0}) {
    for (const Eigen::Vector2d& c :
         {Eigen::Vector2d(300.37, 250.81), Eigen::Vector2d(123.5, 77.12), Eigen::Vector2d(480.0, 300.66)}) {
      checkFaceOnCcc(c, z, 8, 0.01);
    }
  }
  checkFaceOnCcc({200.21, 180.93}, 1200.0, 4, 0.04);
}

TEST(SimRender, AdaptiveSamplingEqualsFullSupersampling) {
  // Distorted camera, tilted plates with black CCCs, clutter: the single-sample shortcut must never fire on a
  // pixel that an edge crosses.
  const CameraModel cam = distortedCamera();
  Target target = defaultTarget();
  target.fiducialsMm = defaultBlackFiducialsMm();
  Scene scene;
  ViewSpec view;
  view.distanceMm = 420.0;
  view.tiltDeg = 50.0;
  view.tiltAxisDeg = 30.0;
  view.rollDeg = 17.0;
  view.centrePx = {260.0, 200.0};
  scene.plates.push_back(makePlate(target, 0, lookAt(cam, view)));
  ClutterOptions co;
  co.count = 25;
  co.seed = 77;
  scene.clutter = makeClutter(cam.width, cam.height, {plateFootprintPx(cam, scene.plates[0])}, co);
  const std::vector<double> fast = renderAlbedo(cam, scene, 4, true);
  const std::vector<double> full = renderAlbedo(cam, scene, 4, false);
  double worst = 0.0;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    worst = std::max(worst, std::abs(fast[i] - full[i]));
  }
  // Flat background: a correctly skipped pixel has 16 identical samples, so only summation rounding remains.
  EXPECT_LT(worst, 1e-12);
}

TEST(SimRender, SameSeedSameBytesDifferentSeedDifferentNoise) {
  const CameraModel cam;
  const Scene scene = clutteredScene(11);
  RenderOptions o;
  o.noiseSigma = 3.0;
  o.blurSigmaPx = 0.8;
  o.noiseSeed = 42;
  const Image a = render(cam, scene, o).image;
  const Image b = render(cam, scene, o).image;
  o.noiseSeed = 43;
  const Image c = render(cam, scene, o).image;
  EXPECT_EQ(a.pixels, b.pixels);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    differing += a.pixels[i] != c.pixels[i];
  }
  // With sigma 3 grey levels two independent draws round to the same level ~10 % of the time.
  EXPECT_GT(differing, a.pixels.size() * 7 / 10);
}

TEST(SimRender, BlurPreservesMean) {
  const CameraModel cam;
  const Scene scene = clutteredScene(5);
  std::vector<double> img = renderAlbedo(cam, scene, 4);
  const std::vector<double> before = img;
  gaussianBlur(img, cam.width, cam.height, 1.5);
  const double sumBefore = std::accumulate(before.begin(), before.end(), 0.0);
  const double sumAfter = std::accumulate(img.begin(), img.end(), 0.0);
  EXPECT_NEAR(sumAfter, sumBefore, 1e-9 * sumBefore);
  double maxChange = 0.0;
  for (std::size_t i = 0; i < img.size(); ++i) {
    maxChange = std::max(maxChange, std::abs(img[i] - before[i]));
  }
  EXPECT_GT(maxChange, 0.1);  // the blur did something
}

TEST(SimRender, NoiseSigmaOnFlatRegionWithin10Percent) {
  const CameraModel cam;
  const Scene flat;  // no plates, no clutter, untextured background
  for (const double sigma : {2.0, 6.0}) {
    RenderOptions o;
    o.noiseSigma = sigma;
    o.noiseSeed = 99;
    const Image img = render(cam, flat, o).image;
    double sum = 0.0;
    double sumSq = 0.0;
    for (auto p : img.pixels) {
      sum += p;
      sumSq += static_cast<double>(p) * p;
    }
    const double n = static_cast<double>(img.pixels.size());
    const double mean = sum / n;
    const double measured = std::sqrt(sumSq / n - mean * mean);
    EXPECT_NEAR(mean, 255.0 * Albedos{}.background, 0.05);
    EXPECT_NEAR(measured, sigma, 0.1 * sigma);
  }
}

TEST(SimRender, ExposureAndIlluminationFollowTheirFormulas) {
  std::vector<double> img(8 * 4, 0.5);
  applyIllumination(img, 8, 4, Illumination{0.2, 0.0, 0.0});
  EXPECT_NEAR(img[0 * 8 + 0], 0.5 * (1.0 + 0.2 * (0.0 - 4.0) / 4.0), 1e-12);
  EXPECT_NEAR(img[1 * 8 + 6], 0.5 * (1.0 + 0.2 * (6.0 - 4.0) / 4.0), 1e-12);
  const Image out = expose({0.85, 0.08, 0.5}, 3, 1, Exposure{1.5, 10.0}, 0.0, 1);
  EXPECT_EQ(out.pixels[0], 255);  // over-exposed white clips
  EXPECT_EQ(out.pixels[1], static_cast<int>(std::lround(1.5 * 255 * 0.08 + 10.0)));
  EXPECT_EQ(out.pixels[2], 201);  // 1.5 * 127.5 + 10 = 201.25
}

TEST(SimClutter, NeverOverlapsPlates) {
  const CameraModel cam;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Scene scene = clutteredScene(seed);
    ASSERT_GE(scene.clutter.size(), 5u) << "seed " << seed;
    const BoxPx box = plateFootprintPx(cam, scene.plates[0]);
    for (const auto& s : scene.clutter) {
      const Eigen::Vector2d nearest = s.centrePx.cwiseMax(box.min).cwiseMin(box.max);
      EXPECT_GT((s.centrePx - nearest).norm(), s.radiusPx) << "seed " << seed;
    }
    const Image with = render(cam, scene, RenderOptions{}).image;
    scene.clutter.clear();
    const Image without = render(cam, scene, RenderOptions{}).image;
    std::size_t changedOutside = 0;
    for (int y = 0; y < cam.height; ++y) {
      for (int x = 0; x < cam.width; ++x) {
        const bool inBox = x >= box.min.x() - 1 && x <= box.max.x() + 1 && y >= box.min.y() - 1 && y <= box.max.y() + 1;
        if (inBox) {
          ASSERT_EQ(with.at(x, y), without.at(x, y)) << "seed " << seed << " at " << x << "," << y;
        } else {
          changedOutside += with.at(x, y) != without.at(x, y);
        }
      }
    }
    EXPECT_GT(changedOutside, 500u) << "seed " << seed;
  }
}

TEST(SimClutter, ShapesHoldNoConcentricRing) {
  const Scene scene = clutteredScene(3);
  int eccentric = 0;
  int arcs = 0;
  for (const auto& s : scene.clutter) {
    if (s.kind == ClutterKind::EccentricRing) {
      ++eccentric;
      EXPECT_GE(s.discOffsetPx.norm(), 0.4 * s.ratio * s.radiusPx);
      EXPECT_LT(s.discOffsetPx.norm() + s.discRadiusPx, s.ratio * s.radiusPx);
    }
    if (s.kind == ClutterKind::Arc) {
      ++arcs;
      EXPECT_GE(s.spanRad, 200.0 * std::numbers::pi / 180.0);
      EXPECT_LE(s.spanRad, 300.0 * std::numbers::pi / 180.0);
    }
  }
  EXPECT_GT(eccentric + arcs, 0);
}

TEST(SimTruth, FullyInFrameIsExactAtTheBorder) {
  const CameraModel cam;
  const double r2 = cam.fx * 12.0 / 500.0;
  struct Case {
    Eigen::Vector2d centre;
    bool inFrame;
  };
  const Case cases[] = {
      {{-0.5 + r2 + 0.05, 200.0}, true},
      {{-0.5 + r2 - 0.05, 200.0}, false},
      {{cam.width - 0.5 - r2 - 0.05, 100.0}, true},
      {{cam.width - 0.5 - r2 + 0.05, 100.0}, false},
      {{300.0, cam.height - 0.5 - r2 - 0.05}, true},
      {{300.0, cam.height - 0.5 - r2 + 0.05}, false},
      {{300.0, -0.5 + r2 - 0.05}, false},
  };
  for (const auto& c : cases) {
    Scene scene;
    scene.plates.push_back(singleCccPlate(cam, c.centre, 500.0));
    const auto truth = computeTruth(cam, scene);
    ASSERT_EQ(truth.size(), 1u);
    EXPECT_EQ(truth[0].fullyInFrame, c.inFrame) << c.centre.transpose();
  }
}

TEST(SimTruth, ListsWhiteThenBlackCccsPerPlate) {
  Target target = defaultTarget();
  target.fiducialsMm = defaultBlackFiducialsMm();
  ViewSpec view;
  view.distanceMm = 900.0;
  Scene scene;
  scene.plates.push_back(makePlate(target, 0, lookAt(CameraModel{}, view)));
  const auto truth = computeTruth(CameraModel{}, scene);
  ASSERT_EQ(truth.size(), 8u);
  EXPECT_TRUE(truth[4].white);
  EXPECT_EQ(truth[4].pointIndex, 4);
  EXPECT_FALSE(truth[5].white);
  EXPECT_EQ(truth[5].pointIndex, 0);
  // Pattern A's P4 at (20, -50) mm, face-on at 900 mm: (319.5 + 600 * 20 / 900, 239.5 - 600 * 50 / 900).
  EXPECT_NEAR(truth[4].centrePx.x(), 319.5 + 600.0 * 20.0 / 900.0, 1e-9);
  EXPECT_NEAR(truth[4].centrePx.y(), 239.5 - 600.0 * 50.0 / 900.0, 1e-9);
}

TEST(SimImageIo, PgmRoundTripAndPngSignature) {
  Image img;
  img.width = 5;
  img.height = 3;
  for (int i = 0; i < 15; ++i) {
    img.pixels.push_back(static_cast<std::uint8_t>(i * 17));
  }
  const auto dir = std::filesystem::temp_directory_path();
  const std::string pgm = (dir / "sim_render_test.pgm").string();
  const std::string png = (dir / "sim_render_test.png").string();
  ASSERT_TRUE(writePgm(pgm, img));
  const auto back = readPgm(pgm);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->width, 5);
  EXPECT_EQ(back->height, 3);
  EXPECT_EQ(back->pixels, img.pixels);
  ASSERT_TRUE(writePng(png, img));
  std::ifstream in(png, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  EXPECT_FALSE(writePngRgb(png, 2, 2, std::vector<std::uint8_t>(5)));
  std::ofstream(pgm, std::ios::binary) << "P2\n5 3\n255\n";
  EXPECT_FALSE(readPgm(pgm).has_value());
  std::remove(pgm.c_str());
  std::remove(png.c_str());
}

}  // namespace
}  // namespace arreg::sim
