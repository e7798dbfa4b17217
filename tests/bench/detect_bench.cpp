// Detect plus pose per 640x480 frame, the way `arreg detect` runs it (cli::DetectPipelineImpl: front end,
// recognition, pose), over a set of typical rendered frames: the golden accuracy scenes (tests/support/
// golden_scenes.hpp, seed 20261214: the default target plus three black fiducials, blur, noise, gradient, clutter
// in two thirds) and clutter-only frames. Each frame runs `--repeat` times (the per-frame median of each stage is
// kept: the machine is shared), then the median and p95 over the frames are printed per stage, in us.
//
//   detect_bench [--frames N] [--clutter-only M] [--repeat R] [--digest]
//
// --digest also prints one FNV-1a hash over every frame's raw outputs (CCC centres, radii, kind, contrast; target
// points, R, t, RMS, ambiguity in their fixed-point bits): two builds that print the same digest gave the same
// bits on every frame (used to check that a speed-up changed no output).
#include "core/fixed_eigen.hpp"  // before any Eigen header (it defines eigen_assert)

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "cli/detect_pipeline_impl.hpp"
#include "golden_scenes.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "stage_times.hpp"
#include "synth_target.hpp"

namespace arreg {
namespace {

constexpr uint64_t kSeed = 20261214;

struct Options {
  int frames = 60;
  int clutterOnly = 10;
  int repeat = 15;
  bool digest = false;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (std::strcmp(argv[i], "--frames") == 0 && more) o.frames = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--clutter-only") == 0 && more) o.clutterOnly = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--repeat") == 0 && more) o.repeat = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--digest") == 0) o.digest = true;
    else {
      std::fprintf(stderr, "usage: detect_bench [--frames N] [--clutter-only M] [--repeat R] [--digest]\n");
      std::exit(2);
    }
  }
  return o;
}

/// The stages timed; "target + pose" is the pipeline's run() minus the front end.
enum Stage { kThreshold, kMorphology, kLabelling, kPairing, kRefinement, kFrontEnd, kTargetPose, kDetect, kStages };
const char* const kStageNames[kStages] = {"threshold",  "morphology", "labelling (3 masks)", "pairing + merge",
                                          "refinement", "front end",  "recognition + pose",  "detect + pose"};

struct Fnv {
  uint64_t h = 1469598103934665603ULL;
  void add(int64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= uint64_t(v >> (8 * b)) & 0xFF;
      h *= 1099511628211ULL;
    }
  }
};

void digestFrame(Fnv& d, const IVector<vision::Ccc>& cccs, const IVector<cli::TargetJson>& targets) {
  d.add(int64_t(cccs.size()));
  for (const vision::Ccc& c : cccs) {
    d.add(c.x.raw());
    d.add(c.y.raw());
    d.add(c.innerRadiusPx.raw());
    d.add(c.outerRadiusPx.raw());
    d.add(int64_t(c.kind));
    d.add(c.contrast);
  }
  d.add(int64_t(targets.size()));
  for (const cli::TargetJson& t : targets) {
    for (const Point2& p : t.pointsPx) {
      d.add(p.x.raw());
      d.add(p.y.raw());
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) d.add(t.rotation[std::size_t(i)][std::size_t(j)].raw());
      d.add(t.translationMm[std::size_t(i)].raw());
    }
    d.add(t.reprojRmsPx.raw());
    d.add(t.ambiguity.raw());
  }
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5));
  return v[k];
}

struct Bench {
  hal::linux_backend::MonotonicClock clock;
  test::StageTimes times{clock};
  std::unique_ptr<cli::DetectPipelineImpl> pipeline = std::make_unique<cli::DetectPipelineImpl>(&times);
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs;
  StaticVector<cli::TargetJson, limits::kMaxTargetPoses> targets;
  std::vector<double> perStage[kStages];  ///< per-frame medians, us
  std::vector<double> firstRun[kStages];  ///< per frame, its first run (cold caches and branch history), us
  Fnv digest;
  uint64_t cccTotal = 0, targetTotal = 0;
  std::vector<double> runs, windows, windowPixels;  ///< per frame: runs labelled, bias windows and their pixels
  std::vector<double> nsPerRun;                     ///< per-frame median labelling ns / runs labelled (all masks)

  /// Runs one frame `repeat` times; keeps each stage's median over the repeats.
  void frame(const sim::Image& img, int repeat) {
    const ConstGreyView v{img.pixels.data(), img.width, img.height, img.width};
    std::vector<double> t[kStages], perRun;
    for (int r = 0; r < repeat; ++r) {
      const uint64_t t0 = clock.nowNs();
      const auto s = pipeline->run(v, cccs, targets);
      const uint64_t t1 = clock.nowNs();
      if (!s) std::fprintf(stderr, "detect_bench: pipeline error %d\n", int(s.error()));
      const frontend::FrontEndStats& fs = pipeline->frontEndStats();
      using frontend::FrontEndStage;
      const uint64_t ns[kStages] = {times.ns(FrontEndStage::kThreshold),  times.ns(FrontEndStage::kMorphology),
                                    times.ns(FrontEndStage::kLabelling),  times.ns(FrontEndStage::kPairing),
                                    times.ns(FrontEndStage::kRefinement), times.totalNs(),
                                    (t1 - t0) - times.totalNs(),          t1 - t0};
      for (int k = 0; k < kStages; ++k) t[k].push_back(double(ns[k]) / 1000.0);
      if (r == 0) {
        for (int k = 0; k < kStages; ++k) firstRun[k].push_back(double(ns[k]) / 1000.0);
      }
      perRun.push_back(double(times.ns(frontend::FrontEndStage::kLabelling)) / double(std::max<uint32_t>(fs.runs, 1)));
    }
    nsPerRun.push_back(percentile(perRun, 0.5));
    for (int k = 0; k < kStages; ++k) perStage[k].push_back(percentile(t[k], 0.5));
    digestFrame(digest, cccs, targets);
    const frontend::FrontEndStats& fs = pipeline->frontEndStats();
    runs.push_back(double(fs.runs));
    windows.push_back(double(fs.biasWindows));
    windowPixels.push_back(double(fs.biasWindowPixels));
    cccTotal += cccs.size();
    targetTotal += targets.size();
  }
};

}  // namespace
}  // namespace arreg

int main(int argc, char** argv) {
  using namespace arreg;
  const Options o = parse(argc, argv);
  std::vector<sim::Image> frames;
  for (int i = 0; int(frames.size()) < o.frames && i < 4 * o.frames; ++i) {
    if (auto f = test::renderGoldenFrame(kSeed, i, true)) frames.push_back(f->render.image);
  }
  for (int i = 0; i < o.clutterOnly; ++i) frames.push_back(test::renderGoldenFrame(kSeed + 1, i, false)->render.image);
  TargetModel model;
  test::fillDefaultModel(model);
  // the intrinsics of the camera the frames were rendered with (sim::CameraModel's defaults)
  const sim::CameraModel cam;
  test::DCamera dc;
  dc.fx = cam.fx, dc.fy = cam.fy, dc.cx = cam.cx, dc.cy = cam.cy;
  const CameraIntrinsics camera = dc.toFixed();
  Bench b;
  if (!b.pipeline->init(camera, model)) {
    std::fprintf(stderr, "detect_bench: pipeline init failed\n");
    return 1;
  }
  for (const sim::Image& img : frames) b.frame(img, o.repeat);
  std::printf(
      "detect + pose per 640x480 frame: %zu frames (%d with the target, %d clutter-only), %d runs each, "
      "%llu CCCs and %llu targets found\n",
      frames.size(), int(frames.size()) - o.clutterOnly, o.clutterOnly, o.repeat,
      static_cast<unsigned long long>(b.cccTotal), static_cast<unsigned long long>(b.targetTotal));
  // the median of a frame's runs: its caches and branch history warm from the runs before. A frame loop sees each
  // frame once, fresh from the camera: the first run's column is that case (the frames were rendered up front)
  std::printf("%-22s %10s %10s %12s\n", "stage", "median us", "p95 us", "first run us");
  for (int k = 0; k < kStages; ++k) {
    std::printf("%-22s %10.1f %10.1f %12.1f\n", kStageNames[k], percentile(b.perStage[k], 0.5),
                percentile(b.perStage[k], 0.95), percentile(b.firstRun[k], 0.5));
  }
  std::printf("%-22s %10s %10s\n", "work per frame", "median", "p95");
  std::printf("%-22s %10.0f %10.0f\n", "runs labelled", percentile(b.runs, 0.5), percentile(b.runs, 0.95));
  std::printf("%-22s %10.0f %10.0f\n", "bias windows", percentile(b.windows, 0.5), percentile(b.windows, 0.95));
  std::printf("%-22s %10.0f %10.0f\n", "bias window pixels", percentile(b.windowPixels, 0.5),
              percentile(b.windowPixels, 0.95));
  std::printf("%-22s %10.2f\n", "labelling ns per run", percentile(b.nsPerRun, 0.5));
  if (o.digest) std::printf("digest %016llx\n", static_cast<unsigned long long>(b.digest.h));
  return 0;
}
