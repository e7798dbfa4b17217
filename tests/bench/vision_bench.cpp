// Per-stage and total time of the CCC front end on one rendered 640x480 frame (target + black fiducials +
// clutter, blur 0.8 px, noise 3; rendered once at start-up).
#include <benchmark/benchmark.h>

#include <memory>

#include "frontend/front_end.hpp"
#include "golden_scenes.hpp"

namespace arreg {
namespace {

struct Fixture {
  sim::Image image;
  std::vector<uint8_t> yuyv;
  vision::Params params = vision::Params::forGeometry(CccGeometry{});
  vision::ThresholdOutput threshold;
  vision::MorphologyOutput morphology;
  vision::LabellingOutput labelling;
  vision::PairingOutput pairing;
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs;
  frontend::FrontEnd frontEnd;

  Fixture() {
    for (int i = 0;; ++i) {
      auto f = test::renderGoldenFrame(7, i, true);
      if (!f || f->knobs.clutterCount == 0) continue;
      image = f->render.image;
      break;
    }
    yuyv.assign(image.pixels.size() * 2, 128);
    for (std::size_t k = 0; k < image.pixels.size(); ++k) yuyv[2 * k] = image.pixels[k];
    // run every stage once so each benchmark's input is ready
    (void)vision::run(vision::ThresholdInput{luma(), &params}, threshold);
    (void)vision::run(vision::MorphologyInput{&threshold.mask, &params}, morphology);
    (void)vision::run(vision::LabellingInput{&morphology.mask}, labelling);
    (void)vision::run(vision::PairingInput{&labelling, &morphology.mask, &params}, pairing);
  }
  vision::LumaView luma() const {
    return vision::LumaView::grey(ConstGreyView{image.pixels.data(), image.width, image.height, image.width});
  }
};

Fixture& fixture() {
  static auto* f = new Fixture();  // several MB of buffers: heap, once
  return *f;
}

/// Arg: Params::kindBiasedMasks (1: the mid-level and the two kind-biased masks; 0: the mid-level mask only).
void BM_Threshold(benchmark::State& s) {
  Fixture& f = fixture();
  vision::Params p = f.params;
  p.kindBiasedMasks = s.range(0) != 0;
  for (auto _ : s) benchmark::DoNotOptimize(vision::run(vision::ThresholdInput{f.luma(), &p}, f.threshold));
  (void)vision::run(vision::ThresholdInput{f.luma(), &f.params}, f.threshold);
}
BENCHMARK(BM_Threshold)->Arg(1)->Arg(0);

void BM_Morphology(benchmark::State& s) {
  Fixture& f = fixture();
  vision::Params p = f.params;
  p.openSize = uint8_t(s.range(0));
  p.closeSize = uint8_t(s.range(0));
  auto out = std::make_unique<vision::MorphologyOutput>();
  for (auto _ : s) benchmark::DoNotOptimize(vision::run(vision::MorphologyInput{&f.threshold.mask, &p}, *out));
}
BENCHMARK(BM_Morphology)->Arg(0)->Arg(2)->Arg(3);  // default off, 2x2, the paper's 3x3

void BM_Labelling(benchmark::State& s) {
  Fixture& f = fixture();
  auto out = std::make_unique<vision::LabellingOutput>();
  for (auto _ : s) benchmark::DoNotOptimize(vision::run(vision::LabellingInput{&f.morphology.mask}, *out));
  s.counters["runs"] = double(out->runs.size());
  s.counters["components"] = double(out->components.size());
}
BENCHMARK(BM_Labelling);

void BM_Pairing(benchmark::State& s) {
  Fixture& f = fixture();
  auto out = std::make_unique<vision::PairingOutput>();
  for (auto _ : s) {
    benchmark::DoNotOptimize(vision::run(vision::PairingInput{&f.labelling, &f.morphology.mask, &f.params}, *out));
  }
  s.counters["candidates"] = double(out->candidates.size());
}
BENCHMARK(BM_Pairing);

void BM_Refinement(benchmark::State& s) {
  Fixture& f = fixture();
  for (auto _ : s) {
    vision::RefinementOutput out{&f.cccs, 0};
    benchmark::DoNotOptimize(vision::run(vision::RefinementInput{f.luma(), &f.pairing.candidates, &f.params}, out));
  }
  s.counters["cccs"] = double(f.cccs.size());
}
BENCHMARK(BM_Refinement);

/// Arg: Params::kindBiasedMasks (1, the default: three masks labelled and paired; 0: the mid-level mask only).
void BM_FrontEndGrey(benchmark::State& s) {
  Fixture& f = fixture();
  const ConstGreyView v{f.image.pixels.data(), f.image.width, f.image.height, f.image.width};
  vision::Params p;
  p.kindBiasedMasks = s.range(0) != 0;
  f.frontEnd.setParams(p);
  frontend::FrontEndStats stats;
  for (auto _ : s) benchmark::DoNotOptimize(f.frontEnd.run(v, CccGeometry{}, f.cccs, stats));
  f.frontEnd.setParams(vision::Params{});
  s.counters["cccs"] = double(stats.cccs);
  s.counters["runs"] = double(stats.runs);
}
BENCHMARK(BM_FrontEndGrey)->Arg(1)->Arg(0);

void BM_FrontEndYuyv(benchmark::State& s) {
  Fixture& f = fixture();
  const vision::ConstYuyvView v{f.yuyv.data(), f.image.width, f.image.height, std::ptrdiff_t(f.image.width) * 2};
  frontend::FrontEndStats stats;
  for (auto _ : s) benchmark::DoNotOptimize(f.frontEnd.run(v, CccGeometry{}, f.cccs, stats));
  s.counters["cccs"] = double(stats.cccs);
}
BENCHMARK(BM_FrontEndYuyv);

}  // namespace
}  // namespace arreg

BENCHMARK_MAIN();
