// ROI tracking mode against the full-frame search on the simulated session's frames (default
// sim/scenarios/pc_maintenance.json: 1200 frames of 640x480, pattern A then B, head motion), per frame and per stage:
// detect = front end (in windows) + recognition + pose, plus the window prediction in tracking mode. The frames are
// rendered first (two threads), then timed on this thread: each frame's detect is repeated `reps` times and the
// fastest kept (the machine is shared; the fastest run is the one least disturbed). The predictor is fed as the
// frame loop feeds it: from the tracked result on a hit, else from the full-frame search (a fallback). Last, a second
// pass runs each frame once with nothing between frames (frameLoopPass): the frame's pixels come from memory, as a
// frame from the grabber does.
//
//   build/host/bin/tracking_bench [--scenario FILE.json] [--frames N] [--reps R]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "session/firmware_setup.hpp"
#include "sim/render_pool.hpp"
#include "sim/scenario.hpp"
#include "sim/session_model.hpp"
#include "tracking_harness.hpp"

namespace {

using arreg::test::DetectTimes;

struct Dist {
  double p50 = 0, p95 = 0, mean = 0;
  std::size_t n = 0;
};

Dist dist(std::vector<double> v) {
  Dist d;
  d.n = v.size();
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  auto rank = [&](double p) { return v[std::min(v.size() - 1, std::size_t(p * double(v.size())))]; };
  d.p50 = rank(0.5);
  d.p95 = rank(0.95);
  for (double x : v) d.mean += x;
  d.mean /= double(v.size());
  return d;
}

/// The fastest of `reps` runs (by total), in us per stage.
template <typename F>
DetectTimes fastest(int reps, F&& run) {
  DetectTimes best;
  for (int r = 0; r < reps; ++r) {
    DetectTimes t;
    run(t);
    if (r == 0 || t.total() < best.total()) best = t;
  }
  return best;
}

struct Series {
  std::vector<double> predict, frontEnd, target, pose, total;
  void add(const DetectTimes& t) {
    predict.push_back(double(t.predict) * 1e-3);
    frontEnd.push_back(double(t.frontEnd) * 1e-3);
    target.push_back(double(t.target) * 1e-3);
    pose.push_back(double(t.pose) * 1e-3);
    total.push_back(double(t.total()) * 1e-3);
  }
  void print(const char* name) const {
    const Dist p = dist(predict), f = dist(frontEnd), t = dist(target), q = dist(pose), a = dist(total);
    std::printf("%-26s %5zu  %7.2f %7.2f  %7.2f %7.2f  %6.2f  %6.2f  %6.2f\n", name, a.n, a.p50, a.p95, f.p50, f.p95,
                t.p50, q.p50, p.p50);
  }
};

/// Each frame once, as the frame loop runs it: the windows when tracking, the full frame when not or when they
/// failed, and nothing else between frames (the measurement above also searches every frame in full, which leaves
/// the caches and branch history of the full-frame search to the next tracked frame).
void frameLoopPass(const std::vector<arreg::sim::Image>& images, double periodNs, arreg::test::TrackingHarness& h) {
  std::vector<double> hits, seeded, full, all, thr, lab, pair, ref;
  for (std::size_t k = 0; k < images.size(); ++k) {
    const arreg::sim::Image& im = images[k];
    const arreg::vision::LumaView luma{im.pixels.data(), im.width, im.height, im.width, 1};
    const uint64_t ns = uint64_t(double(k) * periodNs);
    DetectTimes t;
    const bool hit = h.tracked(luma, ns, t);
    double us = double(t.total()) * 1e-3;
    if (hit && h.seededHit()) {
      hits.push_back(us);
      seeded.push_back(us);
    } else if (hit) {
      hits.push_back(us);
      using arreg::frontend::FrontEndStage;
      const arreg::test::StageTimes& rt = h.roiTimes();
      thr.push_back(double(rt.ns(FrontEndStage::kThreshold)) * 1e-3);
      lab.push_back(double(rt.ns(FrontEndStage::kLabelling)) * 1e-3);
      pair.push_back(double(rt.ns(FrontEndStage::kPairing)) * 1e-3);
      ref.push_back(double(rt.ns(FrontEndStage::kRefinement)) * 1e-3);
    } else {
      DetectTimes f;
      (void)h.full(luma, f);
      us += double(f.total()) * 1e-3;
      full.push_back(us);
    }
    all.push_back(us);
    h.observe(ns);
  }
  const Dist a = dist(hits), b = dist(full), c = dist(all), d = dist(seeded);
  std::printf(
      "each frame once, nothing between frames: tracking hits %zu median %.2f p95 %.2f us (seeded tier %zu "
      "median %.2f; windowed hits' threshold %.2f, labelling %.2f, pairing+merge %.2f, refinement %.2f); "
      "other frames %zu median %.2f us; mean per frame %.1f us\n",
      a.n, a.p50, a.p95, d.n, d.p50, dist(thr).p50, dist(lab).p50, dist(pair).p50, dist(ref).p50, b.n, b.p50, c.mean);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenarioPath = ARREG_DEFAULT_SCENARIO;
  int frames = 0, reps = 5;
  bool seeds = true;  // the frame loop's default (FrameLoopConfig::roiSeeds); --windows-only: the windowed tier
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--windows-only") {
      seeds = false;
      continue;
    }
    if (i + 1 >= argc) break;
    if (a == "--scenario") scenarioPath = argv[i + 1];
    else if (a == "--frames") frames = std::atoi(argv[i + 1]);
    else if (a == "--reps") reps = std::max(1, std::atoi(argv[i + 1]));
    ++i;
  }
  arreg::sim::Scenario scenario;
  std::string error;
  if (!arreg::sim::loadScenario(scenarioPath, scenario, error)) {
    std::fprintf(stderr, "tracking_bench: %s\n", error.c_str());
    return 1;
  }
  const arreg::sim::SessionModel world(scenario);
  auto setup = std::make_unique<arreg::session::FirmwareSetup>();
  if (!arreg::session::buildFirmwareSetup(world.scenario(), *setup, error)) {
    std::fprintf(stderr, "tracking_bench: %s\n", error.c_str());
    return 1;
  }
  std::vector<arreg::sim::Image> images;
  {
    arreg::sim::RenderPool pool(world, 2, 8);
    const int n = frames > 0 ? std::min(frames, pool.frameCount()) : pool.frameCount();
    for (int k = 0; k < n; ++k) {
      images.push_back(*pool.acquire(k));
      pool.release(k);
    }
  }
  const double periodNs = 1e9 / scenario.frameRateHz;
  auto harness = std::make_unique<arreg::test::TrackingHarness>(setup->target, setup->loop.camera, setup->loop.roi);
  harness->seeds = seeds;
  Series full, tracked, fallback, seededTier;
  std::vector<double> seededOne, seededTwo;  // seeded hits tracking one pattern, two
  std::vector<double> perFrame, roiPixels, windows, masks, roiThr, roiLab, roiPair, roiRef;
  int hits = 0, fallbacks = 0;
  for (std::size_t k = 0; k < images.size(); ++k) {
    const arreg::sim::Image& im = images[k];
    const arreg::vision::LumaView luma{im.pixels.data(), im.width, im.height, im.width, 1};
    const uint64_t ns = uint64_t(double(k) * periodNs);
    bool hit = false;
    DetectTimes tt;
    if (harness->predictor().tracking()) {
      arreg::frontend::RoiFrontEndStats rs;  // of the fastest run
      std::array<uint64_t, arreg::frontend::kFrontEndStageCount> stageNs{};
      uint64_t fastestNs = 0;
      tt = fastest(reps, [&](DetectTimes& t) {
        hit = harness->tracked(luma, ns, t);
        const arreg::test::StageTimes& rt = harness->roiTimes();
        if (fastestNs != 0 && rt.totalNs() >= fastestNs) return;
        fastestNs = rt.totalNs();
        rs = harness->roiStats();
        for (std::size_t i = 0; i < stageNs.size(); ++i) stageNs[i] = rt.ns(arreg::frontend::FrontEndStage(i));
      });
      if (harness->attempted() && !harness->seededHit()) {
        roiPixels.push_back(rs.pixels);
        windows.push_back(rs.windows);
        masks.push_back(rs.masksLabelled);
        using arreg::frontend::FrontEndStage;
        roiThr.push_back(double(stageNs[std::size_t(FrontEndStage::kThreshold)]) * 1e-3);
        roiLab.push_back(double(stageNs[std::size_t(FrontEndStage::kLabelling)]) * 1e-3);
        roiPair.push_back(double(stageNs[std::size_t(FrontEndStage::kPairing)]) * 1e-3);
        roiRef.push_back(double(stageNs[std::size_t(FrontEndStage::kRefinement)]) * 1e-3);
      }
    }
    const DetectTimes ft = fastest(reps, [&](DetectTimes& t) { (void)harness->full(luma, t); });
    full.add(ft);
    if (hit) {
      ++hits;
      tracked.add(tt);
      if (harness->seededHit()) {
        seededTier.add(tt);
        (harness->seedList().size() > 5 ? seededTwo : seededOne).push_back(double(tt.total()) * 1e-3);
      }
      perFrame.push_back(double(tt.total()) * 1e-3);
      (void)harness->tracked(luma, ns, tt);  // leave the tracked result for observe()
    } else {
      if (harness->attempted()) {
        ++fallbacks;
        DetectTimes sum = ft;
        sum.predict += tt.predict;
        sum.frontEnd += tt.frontEnd;
        sum.target += tt.target;
        sum.pose += tt.pose;
        fallback.add(sum);
      }
      perFrame.push_back(double(ft.total() + (harness->attempted() ? tt.total() : 0)) * 1e-3);
    }
    harness->observe(ns);
  }
  std::printf("tracking_bench: %s, %zu frames of %dx%d, fastest of %d runs per frame, one core\n",
              scenario.name.c_str(), images.size(), images.empty() ? 0 : images[0].width,
              images.empty() ? 0 : images[0].height, reps);
  std::printf("%-26s %5s  %7s %7s  %7s %7s  %6s  %6s  %6s   (us)\n", "", "n", "p50", "p95", "fe p50", "fe p95",
              "target", "pose", "pred");
  full.print("full frame (every frame)");
  tracked.print("tracking mode (hits)");
  fallback.print("fallback (attempt + full)");
  if (seeds) {
    seededTier.print("  of the hits: seeded tier");
    const Dist one = dist(seededOne), two = dist(seededTwo);
    std::printf(
        "seeded hits tracking one pattern: %zu, p50 %.2f p95 %.2f us; two patterns: %zu, p50 %.2f p95 %.2f "
        "us; seeds re-centred %llu\n",
        one.n, one.p50, one.p95, two.n, two.p50, two.p95, (unsigned long long)harness->recentred());
  }
  const Dist f = dist(full.total), t = dist(tracked.total), s = dist(perFrame);
  std::printf("tracking hits %d (seeded tier %zu, windows %zu), fallbacks %d, full-frame only %zu\n", hits,
              seededTier.total.size(), std::size_t(hits) - seededTier.total.size(), fallbacks,
              images.size() - std::size_t(hits) - std::size_t(fallbacks));
  const arreg::track::RoiPredictorStats& ps = harness->predictor().stats();
  std::printf(
      "predictions refused (those frames searched in full): out of frame %u, window too large %u, too many "
      "patterns %u, too many windows %u\n",
      ps.outOfFrame, ps.windowTooLarge, ps.tooManyPatterns, ps.tooManyWindows);
  std::printf("windowed attempts (the windows tier, hit or not):\n");
  std::printf("windows per tracked frame p50 %.0f (masks labelled p50 %.0f), window pixels p50 %.0f (p95 %.0f) of %d\n",
              dist(windows).p50, dist(masks).p50, dist(roiPixels).p50, dist(roiPixels).p95,
              images.empty() ? 0 : images[0].width * images[0].height);
  std::printf(
      "windowed front end p50 per stage (fastest run): threshold %.2f, labelling %.2f, pairing+merge "
      "%.2f, refinement %.2f us\n",
      dist(roiThr).p50, dist(roiLab).p50, dist(roiPair).p50, dist(roiRef).p50);
  std::printf("speed-up, median full frame / median tracking mode: %.1fx\n", t.p50 > 0 ? f.p50 / t.p50 : 0.0);
  std::printf("session detect per frame as the frame loop runs it: mean %.1f us (full frame: mean %.1f us), %.1fx\n",
              s.mean, f.mean, s.mean > 0 ? f.mean / s.mean : 0.0);
  auto loopHarness = std::make_unique<arreg::test::TrackingHarness>(setup->target, setup->loop.camera, setup->loop.roi);
  loopHarness->seeds = seeds;
  frameLoopPass(images, periodNs, *loopHarness);
  return 0;
}
