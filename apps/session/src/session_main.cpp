// arreg-session: runs a scenario (default sim/scenarios/pc_maintenance.json) through hal/sim and the firmware
// frame loop and writes out/session (see session_runner.hpp). Host tool.
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli_args/cli_args.hpp"
#include "session/session_runner.hpp"
#include "sim/scenario.hpp"

#ifndef ARREG_DEFAULT_SCENARIO
#define ARREG_DEFAULT_SCENARIO "sim/scenarios/pc_maintenance.json"
#endif

namespace {

constexpr const char kProgram[] = "arreg-session";

constexpr const char kUsage[] =
    "usage: arreg-session [--scenario FILE.json] [--out DIR] [--duration S] [--threads N] [--no-gif]\n"
    "                     [--no-images] [--no-filter] [--no-tracking] [--no-seeds] [--record FILE.jsonl]\n"
    "       arreg-session --help\n"
    "  defaults: --scenario " ARREG_DEFAULT_SCENARIO
    " --out out/session --threads 2\n"
    "  --duration: seconds of the scenario to run (> 0; default: the scenario's)\n"
    "  --threads: render threads (1..64)\n"
    "  --record: the camera-IMU calibration recording for arreg calibrate-imu (docs/imu_calibration.md)\n"
    "A progress line goes to stderr when it is a terminal. Exit status: 0 ok, 1 the scenario or the run failed,\n"
    "2 usage error.\n";

enum class Parse : int { kRun, kHelp, kError };

Parse parseArgs(int argc, char** argv, std::string& scenarioPath, arreg::session::SessionOptions& opt,
                double& duration) {
  namespace ca = arreg::cli_args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    const bool takesValue =
        a == "--scenario" || a == "--out" || a == "--duration" || a == "--threads" || a == "--record";
    if (a == "--help" || a == "-h") return Parse::kHelp;
    if (takesValue && !more) {
      ca::missingValue(kProgram, a.c_str());
      return Parse::kError;
    }
    if (a == "--scenario") scenarioPath = argv[++i];
    else if (a == "--out") opt.outDir = argv[++i];
    else if (a == "--duration") {
      if (!ca::parseDouble(kProgram, "--duration", argv[++i], 0.0, true, 1e6, "expected seconds > 0", duration))
        return Parse::kError;
    } else if (a == "--threads") {
      long long n = 0;
      if (!ca::parseInt(kProgram, "--threads", argv[++i], 1, 64, "expected a count in 1..64", n)) return Parse::kError;
      opt.renderThreads = int(n);
    } else if (a == "--no-gif") opt.writeGif = false;
    else if (a == "--no-images") opt.writeImages = false;
    else if (a == "--no-filter") opt.poseFilter = false;
    else if (a == "--no-tracking") opt.roiTracking = false;
    else if (a == "--no-seeds") opt.roiSeeds = false;
    else if (a == "--record") opt.recordPath = argv[++i];
    else {
      std::fprintf(stderr, "%s: unknown option '%s'\n", kProgram, a.c_str());
      return Parse::kError;
    }
  }
  return Parse::kRun;
}

/// The progress line on a terminal's stderr: "\r  frame 240/1200 (20 %)", redrawn at most 5 times a second.
class Progress {
 public:
  explicit Progress(int total) : enabled_(::isatty(2) == 1), total_(total > 0 ? total : 1) {}
  void frame(int done) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    shown_ = true;
    const int pct = std::min(100, int(100LL * done / total_));
    std::fprintf(stderr, "\r  frame %d/%d (%d %%)", done, total_, pct);
    std::fflush(stderr);
  }
  /// Ends the line (the cursor back at the start of an empty line).
  void end() {
    if (!enabled_ || !shown_) return;
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  int total_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

int main(int argc, char** argv) {
  // The renderer allocates and frees several 2.5 MB images per frame; above glibc's default mmap threshold each is
  // a fresh mmap with page faults (~8% of the run). Keep them on the heap so the memory is reused.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  std::string scenarioPath = ARREG_DEFAULT_SCENARIO;
  arreg::session::SessionOptions opt;
  opt.outDir = "out/session";
  double duration = 0.0;
  switch (parseArgs(argc, argv, scenarioPath, opt, duration)) {
    case Parse::kHelp: std::fputs(kUsage, stdout); return 0;
    case Parse::kError: std::fprintf(stderr, "try %s --help\n", kProgram); return arreg::cli_args::kExitUsage;
    case Parse::kRun: break;
  }
  arreg::sim::Scenario scenario;
  std::string error;
  if (!arreg::sim::loadScenario(scenarioPath, scenario, error)) {
    std::fprintf(stderr, "arreg-session: %s\n", error.c_str());
    return 1;
  }
  if (duration > 0.0) scenario.durationS = duration;
  arreg::session::SessionResult result;
  Progress progress(scenario.frameCount());
  opt.onFrame = [&progress](int done) { progress.frame(done); };
  const bool ok = arreg::session::runSession(scenario, opt, result, error);
  progress.end();
  if (!ok) {
    std::fprintf(stderr, "arreg-session: %s\n", error.c_str());
    return 1;
  }
  const auto& s = result.stats;
  std::printf("arreg-session: %s: %d frames in %.1f s\n", scenario.name.c_str(), s.frames, s.wallS);
  std::printf("  registered when fully in view: %d / %d (%.2f %%); correct pattern: %d\n", s.registeredWhenInView,
              s.fullyInViewFrames, s.registeredPct, s.correctPatternWhenInView);
  std::printf("  pattern A drawn: %d frames (%d..%d); pattern B: %d frames (%d..%d)\n", s.framesA, s.firstA, s.lastA,
              s.framesB, s.firstB, s.lastB);
  std::printf("  still frames: %d; still error p95 left %.3f px, right %.3f px (n = %d)\n", s.stillFrames,
              s.stillError[0].p95, s.stillError[1].p95, s.stillError[0].n);
  std::printf("  motion error mean/p95/max left %.2f/%.2f/%.2f px, right %.2f/%.2f/%.2f px (n = %d)\n",
              s.motionError[0].mean, s.motionError[0].p95, s.motionError[0].max, s.motionError[1].mean,
              s.motionError[1].p95, s.motionError[1].max, s.motionError[0].n);
  std::printf("  motion p95 by prediction, both eyes: none %.2f px, vision-only %.2f px, inertial %.2f px (n = %d)\n",
              s.motionPrediction[0].p95, s.motionPrediction[1].p95, s.motionPrediction[2].p95, s.motionPrediction[0].n);
  std::printf("  inertial p95 while turning: up to 110 deg/s %.2f px (n = %d), faster %.2f px (n = %d)\n",
              s.inertialBySpeed[0].p95, s.inertialBySpeed[0].n, s.inertialBySpeed[1].p95, s.inertialBySpeed[1].n);
  std::printf(
      "  ROI tracking: %d frames tracked (%d by the seeded tier), %d fallbacks; detect (front end + target + "
      "pose) median %.0f us tracked, %.0f us full frame (this machine, all threads busy rendering)\n",
      s.trackingHits, s.seededHits, s.trackingFallbacks, s.trackedDetectUs.p50, s.fullDetectUs.p50);
  std::printf(
      "  dead reckoning: %d frames, first second p95 %.2f px (n = %d); returns %d, re-acquired within %d "
      "frames, %d from the gyro's windows, %d full-frame fallbacks; %d tracked frames in the gyro's windows\n",
      s.deadReckoningFrames, s.deadReckoningFirstSecond.p95, s.deadReckoningFirstSecond.n, s.returns,
      s.reacquireMaxFrames, s.reacquiredByWindows, s.reacquireFallbacks, s.inertialWindowFrames);
  std::printf("  frame loop total: mean %.0f us, p95 %.0f us; output in %s\n", s.totalUs.mean, s.totalUs.p95,
              opt.outDir.c_str());
  return 0;
}
