#pragma once
/// The timing probe's typical frames: rendered golden scenes (sim/). The worst-case inputs are in worst_frames.hpp.
/// Host test code; deterministic (fixed seeds), so the instruction counts are too.
#include "golden_scenes.hpp"
#include "worst_frames.hpp"

namespace arreg::timing {

/// The camera of tests/data/camera_default.json (the golden frames' camera), as the sim and as test::DCamera.
inline sim::CameraModel probeCamera() {
  sim::CameraModel c;
  c.fx = 800;
  c.fy = 780;
  c.cx = 320.5;
  c.cy = 240.5;
  return c;
}

/// Golden-scene frame `index` of seed 7 (target A or B, black fiducials, clutter, blur, noise): a typical frame.
inline test::TestImage typicalFrame(int index) {
  for (int i = index;; i += 97) {
    auto f = test::renderGoldenFrame(7, i, true, probeCamera());
    if (!f) continue;
    test::TestImage img(kWidth, kHeight);
    img.pixels = f->render.image.pixels;
    return img;
  }
}

/// Golden frame `i` of the CCC accuracy test's seed (ccc_miss_report's frames), named "golden<i>"; false when the
/// sampler skips it.
inline bool addGoldenFrame(int i, std::vector<std::pair<std::string, test::TestImage>>& frames) {
  auto f = test::renderGoldenFrame(20261214, i, true);
  if (!f) return false;
  test::TestImage img(f->render.image.width, f->render.image.height);
  img.pixels = f->render.image.pixels;
  frames.emplace_back("golden" + std::to_string(i), std::move(img));
  return true;
}

/// The calibration set of the frame budget's bounds (core/limits.hpp): golden frames GOLDEN_FIRST.. (default 0)
/// for GOLDEN_COUNT frames (default 420).
inline void goldenFrames(std::vector<std::pair<std::string, test::TestImage>>& frames) {
  const char* first = std::getenv("GOLDEN_FIRST");
  const char* count = std::getenv("GOLDEN_COUNT");
  const int i0 = first != nullptr ? std::atoi(first) : 0, n = count != nullptr ? std::atoi(count) : 420;
  for (int i = i0; i < i0 + n; ++i) (void)addGoldenFrame(i, frames);
}

/// The golden frames with the most labelling and refinement work (the calibration run over all 420: the largest
/// labelling and refinement counts, their sum, and the refinement's and the coarse tier's highest count per bound).
inline void busiestGoldenFrames(std::vector<std::pair<std::string, test::TestImage>>& frames) {
  for (const int i : {285, 118, 148, 65, 366, 18, 72, 233}) (void)addGoldenFrame(i, frames);
}

}  // namespace arreg::timing
