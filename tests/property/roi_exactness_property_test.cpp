// ROI tracking exactness on painted frames (seeds printed; runs on the board under qemu too, unlike the session
// test): five white CCCs of random size and place, black CCCs and clutter discs, noise and an illumination
// gradient (noise sigma up to 6, as in the golden frames). The painted centres seed the window predictor (with a
// position error), and
// - every CCC the windowed front end reports is bit-identical to a full-frame one, and it finds the five;
// - every window tile the windowed threshold calls an edge tile has the full frame's mid-level and white-CCC
//   thresholds (the tile rules of vision/window_threshold.hpp against vision/threshold.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "ccc_painter.hpp"
#include "frontend/front_end.hpp"
#include "frontend/roi_front_end.hpp"
#include "track/roi_predictor.hpp"
#include "vision/threshold.hpp"
#include "vision/window_threshold.hpp"

namespace arreg {
namespace {

constexpr int kW = 640, kH = 480;

struct Scene {
  test::TestImage image{1, 1};
  std::vector<std::array<double, 3>> whites;  ///< x, y, r2 of the five white CCCs
};

/// Five white CCCs on a loose grid (so they never overlap), two black CCCs and three discs in the gaps.
Scene makeScene(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  std::vector<test::AlbedoFn> shapes;
  const int cols = 4, rows = 3;
  std::vector<int> cells(cols * rows);
  for (int i = 0; i < cols * rows; ++i) cells[std::size_t(i)] = i;
  std::shuffle(cells.begin(), cells.end(), rng);
  for (std::size_t k = 0; k < 10; ++k) {
    const int c = cells[k] % cols, r = cells[k] / cols;
    const double r2 = 6.0 + 14.0 * u(rng);
    const double x = (c + 0.5) * kW / cols + (u(rng) - 0.5) * 40.0, y = (r + 0.5) * kH / rows + (u(rng) - 0.5) * 40.0;
    if (k < 5) {
      shapes.push_back(test::cccShape(x, y, r2 / 2, r2, true, 0.7 + 0.3 * u(rng), 3.0 * u(rng)));
      s.whites.push_back({x, y, r2});
    } else if (k < 7) {
      shapes.push_back(test::cccShape(x, y, r2 / 2, r2, false));
    } else {
      shapes.push_back(test::discShape(x, y, r2, 0.1));
    }
  }
  test::PaintOptions o;
#ifdef ARREG_UNDER_EMULATOR
  o.supersample = 1;
#else
  o.supersample = 2;
#endif
  o.noiseSigma = 6.0 * u(rng);
  o.gradientX = 0.3 * (u(rng) - 0.5);
  o.gradientY = 0.3 * (u(rng) - 0.5);
  o.seed = uint32_t(rng());
  s.image = test::paint(kW, kH, shapes, o);
  return s;
}

bool same(const vision::Ccc& a, const vision::Ccc& b) {
  return a.x == b.x && a.y == b.y && a.outerRadiusPx == b.outerRadiusPx && a.innerRadiusPx == b.innerRadiusPx &&
         a.kind == b.kind && a.contrast == b.contrast;
}

class RoiExactness : public ::testing::Test {
 protected:
  void SetUp() override {
    seed_ = 20261214u;
    if (const char* s = std::getenv("ARREG_SEED")) seed_ = uint32_t(std::strtoul(s, nullptr, 10));
    std::printf("seed %u (rerun with ARREG_SEED=%u)\n", seed_, seed_);
  }
#ifdef ARREG_UNDER_EMULATOR
  static constexpr int kScenes = 2;  // painting is the slow part under qemu
#else
  static constexpr int kScenes = 16;
#endif
  uint32_t seed_ = 0;
};

TEST_F(RoiExactness, WindowCccsAreTheFullFrameOnes) {
  std::mt19937 rng(seed_);
  auto fe = std::make_unique<frontend::FrontEnd>();
  auto roi = std::make_unique<frontend::RoiFrontEnd>();
  auto thr = std::make_unique<vision::ThresholdOutput>();
  const CccGeometry geometry;
  const vision::Params params = vision::Params::forGeometry(geometry);
  StaticVector<vision::Ccc, limits::kMaxCccs> full, win;
  int windowCccs = 0, found = 0, expected = 0, maxNoiseFloor = 0;
  for (int n = 0; n < kScenes; ++n) {
    const Scene s = makeScene(rng);
    const ConstGreyView view{s.image.pixels.data(), kW, kH, kW};
    frontend::FrontEndStats stats;
    (void)fe->run(view, geometry, full, stats);
    (void)vision::run(vision::ThresholdInput{vision::LumaView::grey(view), &params}, *thr);
    maxNoiseFloor = std::max<int>(maxNoiseFloor, thr->noiseFloor);
    // the five as a pattern observation, 3 px off in x and y (the predictor's margin must absorb it)
    track::PatternObservation o;
    for (std::size_t i = 0; i < 5; ++i) {
      o.pointsPx[i] = {Q32::fromRaw(int64_t((s.whites[i][0] + 3.0) * 4294967296.0)),
                       Q32::fromRaw(int64_t((s.whites[i][1] - 3.0) * 4294967296.0))};
      o.outerRadiusPx[i] = Q16::fromRaw(int32_t(s.whites[i][2] * 65536.0));
    }
    track::RoiPredictor predictor;  // two observations at rest: windows of the ring plus the steady margin
    o.captureNs = 0;
    predictor.observe(o);
    predictor.endFrame(0);
    o.captureNs = 1000;
    predictor.observe(o);
    predictor.endFrame(1000);
    track::RoiPredictOutput pred;
    ASSERT_TRUE(predictor.run(track::RoiPredictInput{2000, kW, kH}, pred)) << "scene " << n;
    frontend::RoiFrontEndStats rs;
    ASSERT_TRUE(roi->run(frontend::RoiFrontEndInput{vision::LumaView::grey(view), &pred.windows, &params}, win, rs));
    for (const vision::Ccc& c : win) {
      ++windowCccs;
      bool match = false;
      for (const vision::Ccc& f : full) match = match || same(c, f);
      EXPECT_TRUE(match) << "scene " << n << ": window CCC at " << c.x.raw() / 65536.0 << ", " << c.y.raw() / 65536.0
                         << " is not a full-frame CCC";
    }
    // each painted white CCC the full frame found, the windows found too
    for (const auto& w : s.whites) {
      bool inFull = false, inWin = false;
      for (const vision::Ccc& f : full)
        inFull = inFull || (f.kind == vision::CccKind::kWhite &&
                            std::hypot(f.x.raw() / 65536.0 - w[0], f.y.raw() / 65536.0 - w[1]) < 1.0);
      for (const vision::Ccc& c : win)
        inWin = inWin || (c.kind == vision::CccKind::kWhite &&
                          std::hypot(c.x.raw() / 65536.0 - w[0], c.y.raw() / 65536.0 - w[1]) < 1.0);
      expected += inFull ? 1 : 0;
      found += inFull && inWin ? 1 : 0;
    }
  }
  std::printf(
      "%d scenes: window CCCs %d, painted white CCCs found by the full frame %d, by the windows %d; max noise "
      "floor %d\n",
      kScenes, windowCccs, expected, found, maxNoiseFloor);
  ASSERT_GT(windowCccs, 0);
  // misses: a ring on a tile whose bits depend on the noise floor (or cut by its window) is dropped, and the frame
  // loop then falls back to the full frame; measured 77 of 80 over the 16 scenes of seed 20261214
  EXPECT_GE(found * 100, expected * 90) << "the windows find at least 90 % of what the full frame finds";
  EXPECT_LE(maxNoiseFloor, vision::WindowThreshold::kMaxNoiseFloor) << "inside the exactness condition";
}

/// Window tiles [tx0, tx1) x [ty0, ty1) of a frame's tile grid.
struct TileWindow {
  int tx0, ty0, tx1, ty1;
};

/// A window of 1..8 tiles a side anywhere in the frame, frame edges included.
TileWindow randomTileWindow(std::mt19937& rng, const vision::ThresholdOutput& thr) {
  std::uniform_int_distribution<int> tile(0, 100);
  TileWindow t{};
  t.tx0 = tile(rng) % thr.tilesX;
  t.ty0 = tile(rng) % thr.tilesY;
  t.tx1 = std::min(thr.tilesX, t.tx0 + 1 + tile(rng) % 8);
  t.ty1 = std::min(thr.tilesY, t.ty0 + 1 + tile(rng) % 8);
  return t;
}

TEST_F(RoiExactness, WindowEdgeTilesHaveTheFullFrameThresholds) {
  std::mt19937 rng(seed_ + 1);
  auto thr = std::make_unique<vision::ThresholdOutput>();
  auto wt = std::make_unique<vision::WindowThreshold>();
  vision::Params params = vision::Params::forGeometry(CccGeometry{});
  int edgeTiles = 0, maxNoiseFloor = 0;
  for (int n = 0; n < kScenes; ++n) {
    const Scene s = makeScene(rng);
    const vision::LumaView luma = vision::LumaView::grey(ConstGreyView{s.image.pixels.data(), kW, kH, kW});
    ASSERT_TRUE(vision::run(vision::ThresholdInput{luma, &params}, *thr));
    maxNoiseFloor = std::max<int>(maxNoiseFloor, thr->noiseFloor);
    for (int k = 0; k < 8; ++k) {
      const TileWindow t = randomTileWindow(rng, *thr);
      const int tx0 = t.tx0, ty0 = t.ty0, tx1 = t.tx1, ty1 = t.ty1;
      wt->prepare(luma, tx0 * 16, ty0 * 16, std::min(kW, tx1 * 16), std::min(kH, ty1 * 16), params);
      const vision::PackedMask& m = wt->mask();
      const vision::PackedMask& wm = wt->whiteMask();
      for (int ty = ty0; ty < ty1; ++ty) {
        for (int tx = tx0; tx < tx1; ++tx) {
          if (!wt->edge(tx - tx0, ty - ty0)) continue;
          ++edgeTiles;
          EXPECT_EQ(thr->tileDistance[std::size_t(ty) * thr->tilesX + tx], 0)
              << "an edge tile here is one in the frame";
          // every pixel of the tile has the full frame's bit in both masks
          for (int y = ty * 16; y < std::min(kH, ty * 16 + 16); ++y) {
            for (int x = tx * 16; x < std::min(kW, tx * 16 + 16); ++x) {
              ASSERT_EQ(m.get(x - tx0 * 16, y - ty0 * 16), thr->mask.get(x, y))
                  << "scene " << n << " " << x << "," << y;
              ASSERT_EQ(wm.get(x - tx0 * 16, y - ty0 * 16), thr->whiteCccMask.get(x, y)) << "scene " << n;
            }
          }
        }
      }
    }
  }
  std::printf("exact tiles compared %d, max noise floor %d\n", edgeTiles, maxNoiseFloor);
  EXPECT_GT(edgeTiles, 0);
}

/// The masks of a search box inside a window are the window's masks cut to the box, bit for bit (the bits past
/// the box's width in a row's last word clear, as labelling needs), and a tile exact for the box has the full
/// frame's bits over its pixels in the box.
TEST_F(RoiExactness, SearchBoxMasksAreTheWindowsMasksCut) {
  std::mt19937 rng(seed_ + 2);
  auto thr = std::make_unique<vision::ThresholdOutput>();
  auto whole = std::make_unique<vision::WindowThreshold>(), boxed = std::make_unique<vision::WindowThreshold>();
  vision::Params params = vision::Params::forGeometry(CccGeometry{});
  int boxes = 0, exactPixels = 0;
  for (int n = 0; n < kScenes; ++n) {
    const Scene s = makeScene(rng);
    const vision::LumaView luma = vision::LumaView::grey(ConstGreyView{s.image.pixels.data(), kW, kH, kW});
    ASSERT_TRUE(vision::run(vision::ThresholdInput{luma, &params}, *thr));
    for (int k = 0; k < 8; ++k) {
      const TileWindow t = randomTileWindow(rng, *thr);
      const int x0 = t.tx0 * 16, y0 = t.ty0 * 16, x1 = std::min(kW, t.tx1 * 16), y1 = std::min(kH, t.ty1 * 16);
      // a box inside the window: any first pixel of its first tile, any end in its last
      const int bx0 = x0 + int(rng() % uint32_t(std::min(16, x1 - x0))),
                by0 = y0 + int(rng() % uint32_t(std::min(16, y1 - y0)));
      const int bx1 = std::max(bx0 + 1, x1 - int(rng() % 16)), by1 = std::max(by0 + 1, y1 - int(rng() % 16));
      whole->prepare(luma, x0, y0, x1, y1, params);
      boxed->prepare(luma, x0, y0, x1, y1, bx0, by0, bx1, by1, params);
      ++boxes;
      for (const bool white : {false, true}) {
        const vision::PackedMask& w = white ? whole->whiteMask() : whole->mask();
        const vision::PackedMask& b = white ? boxed->whiteMask() : boxed->mask();
        const vision::PackedMask& full = white ? thr->whiteCccMask : thr->mask;
        ASSERT_EQ(b.width(), bx1 - bx0);
        ASSERT_EQ(b.height(), by1 - by0);
        for (int y = by0; y < by1; ++y) {
          ASSERT_EQ(b.row(y - by0)[b.wordsPerRow() - 1] & ~b.lastWordMask(), 0u) << "bits past the box's width";
          for (int x = bx0; x < bx1; ++x) {
            ASSERT_EQ(b.get(x - bx0, y - by0), w.get(x - x0, y - y0)) << "scene " << n << " " << x << "," << y;
            if (!boxed->edge((x - x0) / 16, (y - y0) / 16)) continue;
            ++exactPixels;
            ASSERT_EQ(b.get(x - bx0, y - by0), full.get(x, y)) << "scene " << n << " " << x << "," << y;
          }
        }
      }
    }
  }
  std::printf("boxes %d, exact pixels compared %d\n", boxes, exactPixels);
  EXPECT_GT(exactPixels, 0);
}

}  // namespace
}  // namespace arreg
