#pragma once
/// Seeded scenes for the golden accuracy test and the benchmark: the default target (pattern A or B, five white
/// CCCs) plus three black CCC fiducials on the plate, at 300..1500 mm, tilt up to 65 deg, any roll, seen by the
/// sim's 640x480 camera, with blur, noise, illumination gradient, vignetting, exposure variation and clutter.
/// Host test code (double, heap): never on the frame path.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/render.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"

namespace arreg::test {

struct SceneKnobs {
  bool target = true;  ///< false: clutter-only frame
  int clutterCount = 0;
  double blurSigmaPx = 0.0;
  double noiseSigma = 0.0;
  double gradient = 0.0;  ///< relative illumination change centre -> side
  double vignette = 0.0;
  double gain = 1.0;  ///< exposure gain (under/over exposure)
  double offset = 0.0;
};

/// Draws the knobs of frame `index` from its seed: blur 0..1.5 px, noise 0..6, gradient 0..0.5, vignette 0..0.3,
/// gain 0.45..1.25 with offset -5..25, clutter in two thirds of the target frames.
inline SceneKnobs drawKnobs(sim::Rng& rng, bool target) {
  SceneKnobs k;
  k.target = target;
  k.clutterCount = (!target || rng.uniform() < 0.67) ? rng.uniformInt(8, 20) : 0;
  k.blurSigmaPx = rng.uniform(0.0, 1.5);
  k.noiseSigma = rng.uniform(0.0, 6.0);
  k.gradient = rng.uniform(0.0, 0.5);
  k.vignette = rng.uniform(0.0, 0.3);
  k.gain = rng.uniform(0.45, 1.25);
  k.offset = rng.uniform(-5.0, 25.0);
  return k;
}

/// Adds seeded clutter (clear of the `avoid` footprints) and a background texture to `scene`, then renders it
/// with the photometry of `knobs`. Draws from `rng` in a fixed order, so a seed always gives the same frame.
inline sim::RenderResult renderWithKnobs(const sim::CameraModel& cam, sim::Scene& scene,
                                         const std::vector<sim::BoxPx>& avoid, const SceneKnobs& knobs, sim::Rng& rng) {
  sim::ClutterOptions co;
  co.count = knobs.clutterCount;
  co.seed = rng.next();
  scene.clutter = sim::makeClutter(cam.width, cam.height, avoid, co);
  scene.texture.amplitude = 0.1;
  scene.texture.seed = rng.next();
  sim::RenderOptions ro;
  ro.supersample = 4;
  ro.blurSigmaPx = knobs.blurSigmaPx;
  ro.noiseSigma = knobs.noiseSigma;
  ro.noiseSeed = rng.next();
  ro.illumination.gradient = knobs.gradient;
  ro.illumination.directionDeg = rng.uniform(0.0, 360.0);
  ro.illumination.vignette = knobs.vignette;
  ro.exposure.gain = knobs.gain;
  ro.exposure.offset = knobs.offset;
  return sim::render(cam, scene, ro);
}

struct GoldenFrame {
  sim::RenderResult render;
  SceneKnobs knobs;
};

/// Renders frame `index` of the sequence `seed`; nullopt if the pose sampler gave up. A positive `gradient` /
/// `gain` overrides the drawn one (harsh-light variants of the same scene).
inline std::optional<GoldenFrame> renderGoldenFrame(uint64_t seed, int index, bool target,
                                                    const sim::CameraModel& cam = sim::CameraModel{},
                                                    double gradient = -1.0, double gain = -1.0) {
  sim::Rng rng(seed * 1000003ULL + uint64_t(index));
  GoldenFrame f;
  f.knobs = drawKnobs(rng, target);
  if (gradient >= 0.0) f.knobs.gradient = gradient;
  if (gain >= 0.0) f.knobs.gain = gain;
  sim::Target tgt = sim::defaultTarget();
  tgt.fiducialsMm = sim::defaultBlackFiducialsMm();
  sim::Scene scene;
  std::vector<sim::BoxPx> avoid;
  if (target) {
    sim::Plate plate = sim::makePlate(tgt, std::size_t(index % 2), sim::Pose{});
    const auto pose = sim::randomPose(cam, sim::cccOutlineMm(plate, 32), sim::PoseRanges{}, rng);
    if (!pose) return std::nullopt;
    plate.pose = *pose;
    avoid.push_back(sim::plateFootprintPx(cam, plate));
    scene.plates.push_back(plate);
  }
  f.render = renderWithKnobs(cam, scene, avoid, f.knobs, rng);
  return f;
}

}  // namespace arreg::test
