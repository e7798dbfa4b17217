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

}  // namespace arreg::timing
