#include "session/session_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include "hal/sim/sim_platform.hpp"
#include "session/firmware_setup.hpp"
#include "session/outputs.hpp"
#include "session/recording.hpp"
#include "session/registration.hpp"
#include "sim/imu_stream.hpp"
#include "sim/render_pool.hpp"
#include "sim/session_model.hpp"

namespace arreg::session {
namespace {

/// The object a drawn pattern belongs to: the first visible object carrying it (-1 when none).
int objectFor(const sim::SessionModel& world, const std::string& id, double tS) {
  const auto& objs = world.scenario().objects;
  for (std::size_t i = 0; i < objs.size(); ++i)
    if (objs[i].patternId == id && world.visible(i, tS)) return int(i);
  for (std::size_t i = 0; i < objs.size(); ++i)
    if (objs[i].patternId == id) return int(i);
  return -1;
}

std::string patternId(const TargetModel& t, uint8_t index) { return std::string(t.patterns[index].id.data()); }

/// Head speed, deg/s, that splits SessionStats::inertialBySpeed.
constexpr double kSpeedSplitDps = 110.0;

/// The last two capture-time poses of each pattern, for the vision-only prediction.
struct VisionTrack {
  struct Entry {
    int count = 0;
    double prevS = 0, lastS = 0;
    sim::Pose prev, last;
  };
  std::array<Entry, limits::kMaxPatterns> patterns;

  /// Records the pose of `pattern` at tS and returns it continued to displayS at the last two poses' velocity
  /// (the pose itself when the one before is missing or more than kMaxGapS older).
  sim::Pose predict(std::size_t pattern, double tS, const sim::Pose& pose, double displayS) {
    static constexpr double kMaxGapS = 0.1;
    Entry& e = patterns[pattern];
    e.prev = e.last;
    e.prevS = e.lastS;
    e.last = pose;
    e.lastS = tS;
    e.count = std::min(e.count + 1, 2);
    if (e.count < 2 || tS - e.prevS > kMaxGapS) return pose;
    return extrapolatePose(e.prev, e.prevS, e.last, e.lastS, displayS);
  }
};

/// The three predictions' errors of one drawn target, added to acc (Prediction order, both eyes).
void scorePredictions(const app::DrawnTarget& d, const FirmwareSetup& setup, const sim::Pose& truePose,
                      const sim::Pose& vision, std::array<EyeError, kPredictionCount>& acc) {
  const std::array<sim::Pose, kPredictionCount> shown = {toSimPose(d.filtered.pose), vision, toSimPose(d.drawn)};
  for (std::size_t k = 0; k < kPredictionCount; ++k) {
    accumulatePoseError(*d.model, d.eyes[0], setup.loop.stereo.left, shown[k], truePose, acc[k]);
    accumulatePoseError(*d.model, d.eyes[1], setup.loop.stereo.right, shown[k], truePose, acc[k]);
  }
}

/// The dead-reckoned targets' error against the truth at display time (FrameOutcome::deadReckoning*).
void scoreDeadReckoning(const app::FrameRecord& r, const sim::SessionModel& world, const FirmwareSetup& setup,
                        double displayS, FrameOutcome& fo) {
  EyeError acc;
  for (std::size_t i = r.targetCount; i < r.drawnCount(); ++i) {
    const app::DrawnTarget& d = r.targets[i];
    fo.deadReckoned = true;
    fo.deadReckoningBoundPx = std::max(fo.deadReckoningBoundPx, toDouble(d.boundPx));
    fo.deadReckoningS = std::max(fo.deadReckoningS, double(r.captureNs - d.visionNs) * 1e-9);
    if (i == r.targetCount && fo.pattern.empty()) fo.pattern = patternId(setup.target, d.measured.patternIndex);
    const int obj = objectFor(world, patternId(setup.target, d.measured.patternIndex), displayS);
    if (d.model == nullptr || obj < 0) continue;
    const sim::Pose truePose = world.cameraFromObject(std::size_t(obj), displayS);
    accumulateEyeError(*d.model, d.eyes[0], setup.loop.stereo.left, truePose, acc);
    accumulateEyeError(*d.model, d.eyes[1], setup.loop.stereo.right, truePose, acc);
  }
  fo.deadReckoningErrorPx = acc.vertices > 0 ? acc.meanPx() : std::nan("");
}

FrameOutcome score(const app::FrameRecord& r, const sim::SessionModel& world, const FirmwareSetup& setup,
                   const sim::FrameTruth& truth, VisionTrack& visionTrack) {
  FrameOutcome fo;
  fo.frame = int(r.sequence);
  fo.tS = double(r.captureNs) * 1e-9;
  fo.status = r.status;
  fo.still = truth.still;
  fo.headSpeedDps = world.scenario().head.angularVelocityBody(fo.tS).norm() * 180.0 / M_PI;
  fo.ledHigh = r.ledHigh;
  fo.stageUs = r.stageUs;
  fo.totalUs = r.totalUs;
  fo.trackingAttempted = r.trackingAttempted;
  fo.seeded = r.seeded;
  fo.tracked = r.tracked;
  fo.roiPixels = r.roiPixels;
  fo.detectUs = r.stageUs[std::size_t(app::Stage::kFrontEnd)] + r.stageUs[std::size_t(app::Stage::kTarget)] +
                r.stageUs[std::size_t(app::Stage::kPose)];
  for (std::size_t i = 0; i < truth.objects.size(); ++i)
    if (truth.objects[i].fullyInView) fo.inView.push_back(world.scenario().objects[i].patternId);
  const double displayS = double(r.displayNs) * 1e-9;
  std::array<EyeError, 2> acc{};
  std::array<EyeError, kPredictionCount> predicted{};
  for (std::size_t i = 0; i < r.targetCount; ++i) {
    const app::DrawnTarget& d = r.targets[i];
    const std::string id = patternId(setup.target, d.measured.patternIndex);
    if (i == 0) {
      fo.pattern = id;
      fo.filterSamples = d.filtered.samples;
    }
    const int obj = objectFor(world, id, displayS);
    if (d.model == nullptr || obj < 0) {
      visionTrack.predict(d.measured.patternIndex, fo.tS, toSimPose(d.filtered.pose), displayS);  // history only
      continue;
    }
    const sim::Pose truePose = world.cameraFromObject(std::size_t(obj), displayS);
    accumulateEyeError(*d.model, d.eyes[0], setup.loop.stereo.left, truePose, acc[0]);
    accumulateEyeError(*d.model, d.eyes[1], setup.loop.stereo.right, truePose, acc[1]);
    const sim::Pose vision = visionTrack.predict(d.measured.patternIndex, fo.tS, toSimPose(d.filtered.pose), displayS);
    scorePredictions(d, setup, truePose, vision, predicted);
  }
  scoreDeadReckoning(r, world, setup, displayS, fo);
  fo.reacquired = r.tracked && r.reacquiring;
  fo.inertialWindows = r.tracked && r.inertialWindowPatterns > 0;
  fo.havePredictionError = predicted[0].vertices > 0;
  fo.inertialDrawn = r.drawnCount() > 0;
  for (std::size_t i = 0; i < r.drawnCount(); ++i) fo.inertialDrawn = fo.inertialDrawn && r.targets[i].inertial;
  for (std::size_t k = 0; k < kPredictionCount; ++k)
    fo.predictionErrorPx[k] = predicted[k].vertices > 0 ? predicted[k].meanPx() : std::nan("");
  fo.haveError = acc[0].vertices > 0 || acc[1].vertices > 0;
  for (int e = 0; e < 2; ++e) {
    fo.errorPx[std::size_t(e)] = acc[std::size_t(e)].vertices > 0 ? acc[std::size_t(e)].meanPx() : std::nan("");
    fo.errorMaxPx[std::size_t(e)] = acc[std::size_t(e)].vertices > 0 ? acc[std::size_t(e)].maxPx : std::nan("");
  }
  return fo;
}

}  // namespace

Distribution distribution(std::vector<double> v) {
  Distribution d;
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  d.n = int(v.size());
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  d.mean = sum / double(v.size());
  // Nearest-rank percentiles.
  auto rank = [&](double p) {
    const std::size_t r = std::size_t(std::ceil(p * double(v.size())));
    return v[std::min(v.size() - 1, r == 0 ? 0 : r - 1)];
  };
  d.p50 = rank(0.50);
  d.p95 = rank(0.95);
  d.max = v.back();
  return d;
}

namespace {

/// From frame k, where pattern `id` came back into view, to its registration.
void countReacquisition(const std::vector<FrameOutcome>& frames, std::size_t k, const std::string& id,
                        SessionStats& s) {
  for (std::size_t j = k; j < frames.size(); ++j) {
    if (frames[j].trackingAttempted && !frames[j].tracked) ++s.reacquireFallbacks;
    if (frames[j].status != app::TrackStatus::kRegistered || frames[j].pattern != id) continue;
    s.reacquireMaxFrames = std::max(s.reacquireMaxFrames, int(j - k + 1));
    if (frames[j].reacquired) ++s.reacquiredByWindows;
    return;
  }
}

/// SessionStats' dead-reckoning and re-acquisition figures.
void summariseDeadReckoning(const std::vector<FrameOutcome>& frames, SessionStats& s) {
  std::vector<double> firstSecond;
  for (const FrameOutcome& f : frames) {
    if (f.inertialWindows) ++s.inertialWindowFrames;
    if (!f.deadReckoned) continue;
    ++s.deadReckoningFrames;
    if (f.deadReckoningS <= 1.0) firstSecond.push_back(f.deadReckoningErrorPx);
  }
  s.deadReckoningFirstSecond = distribution(firstSecond);
  std::vector<std::string> registered;  // patterns registered so far
  auto has = [](const std::vector<std::string>& v, const std::string& id) {
    return std::find(v.begin(), v.end(), id) != v.end();
  };
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const FrameOutcome& before = frames[k - 1];
    if (before.status == app::TrackStatus::kRegistered && !has(registered, before.pattern))
      registered.push_back(before.pattern);
    for (const std::string& id : frames[k].inView) {
      if (has(before.inView, id) || !has(registered, id)) continue;
      ++s.returns;
      countReacquisition(frames, k, id, s);
    }
  }
}

}  // namespace

SessionStats summarise(const std::vector<FrameOutcome>& frames) {
  SessionStats s;
  s.frames = int(frames.size());
  std::array<std::vector<double>, 2> still, motion;
  std::array<std::vector<double>, kPredictionCount> stillPrediction, motionPrediction;
  std::array<std::vector<double>, 2> inertialBySpeed;
  std::array<std::vector<double>, app::kStageCount> stage;
  std::vector<double> total, trackedDetect, fullDetect;
  for (const FrameOutcome& f : frames) {
    if (f.tracked) ++s.trackingHits;
    if (f.seeded) ++s.seededHits;
    if (f.trackingAttempted && !f.tracked) ++s.trackingFallbacks;
    (f.tracked ? trackedDetect : fullDetect).push_back(f.detectUs);
    if (!f.inView.empty()) {
      ++s.fullyInViewFrames;
      if (f.status == app::TrackStatus::kRegistered) ++s.registeredWhenInView;
      if (std::find(f.inView.begin(), f.inView.end(), f.pattern) != f.inView.end()) ++s.correctPatternWhenInView;
    }
    if (f.still) ++s.stillFrames;
    for (int e = 0; e < 2; ++e)
      if (f.haveError) (f.still ? still : motion)[std::size_t(e)].push_back(f.errorPx[std::size_t(e)]);
    for (std::size_t k = 0; k < kPredictionCount; ++k)
      if (f.havePredictionError) (f.still ? stillPrediction : motionPrediction)[k].push_back(f.predictionErrorPx[k]);
    if (f.havePredictionError && !f.still && f.headSpeedDps >= 1.0)
      inertialBySpeed[f.headSpeedDps <= kSpeedSplitDps ? 0 : 1].push_back(
          f.predictionErrorPx[std::size_t(Prediction::kInertial)]);
    for (std::size_t k = 0; k < app::kStageCount; ++k) stage[k].push_back(f.stageUs[k]);
    total.push_back(f.totalUs);
    if (f.pattern == "A") {
      if (s.firstA < 0) s.firstA = f.frame;
      s.lastA = f.frame;
      ++s.framesA;
    } else if (f.pattern == "B") {
      if (s.firstB < 0) s.firstB = f.frame;
      s.lastB = f.frame;
      ++s.framesB;
    }
  }
  summariseDeadReckoning(frames, s);
  s.registeredPct = s.fullyInViewFrames > 0 ? 100.0 * s.registeredWhenInView / s.fullyInViewFrames : 0.0;
  for (int e = 0; e < 2; ++e) {
    s.stillError[std::size_t(e)] = distribution(still[std::size_t(e)]);
    s.motionError[std::size_t(e)] = distribution(motion[std::size_t(e)]);
  }
  for (std::size_t k = 0; k < kPredictionCount; ++k) {
    s.stillPrediction[k] = distribution(stillPrediction[k]);
    s.motionPrediction[k] = distribution(motionPrediction[k]);
  }
  for (std::size_t k = 0; k < 2; ++k) s.inertialBySpeed[k] = distribution(inertialBySpeed[k]);
  for (std::size_t k = 0; k < app::kStageCount; ++k) s.stageUs[k] = distribution(stage[k]);
  s.totalUs = distribution(total);
  s.trackedDetectUs = distribution(trackedDetect);
  s.fullDetectUs = distribution(fullDetect);
  return s;
}

bool runSession(const sim::Scenario& scenario, const SessionOptions& options, SessionResult& result,
                std::string& error) {
  const auto wall0 = std::chrono::steady_clock::now();
  const sim::SessionModel world(scenario);
  auto setup = std::make_unique<FirmwareSetup>();
  if (!buildFirmwareSetup(world.scenario(), *setup, error)) return false;
  if (!options.poseFilter) setup->loop.filter.gatePx = Q32();  // every measurement restarts the mean
  setup->loop.roiTracking = options.roiTracking;
  setup->loop.roiSeeds = options.roiSeeds;
  if (options.fullSearchPeriodFrames >= 0)
    setup->loop.fullSearchPeriodFrames = uint32_t(options.fullSearchPeriodFrames);
  sim::RenderPool pool(world, options.renderThreads, options.renderSlots);
  sim::ImuStreamGenerator imu(world.scenario().head, world.scenario().imu, world.scenario().seed + 17,
                              world.scenario().durationS + 1.0);
  hal::sim::SimWiring wiring;
  wiring.frames = &pool;
  wiring.scenario = &world.scenario();
  wiring.imu = &imu;
  wiring.format = world.scenario().cameraFormat == "yuyv" ? hal::PixelFormat::kYuyv : hal::PixelFormat::kGrey8;
  hal::Platform& platform = hal::sim::simPlatform(wiring);
  static app::FrameLoop loop;  // ~5 MB of buffers: static, as on the board
  if (!loop.init(platform, setup->loop)) {
    error = "frame loop init failed (devices or configuration)";
    return false;
  }
  OutputWriter out(options, world, *setup);
  if (!out.open(error)) return false;
  RecordingWriter recording;
  if (!options.recordPath.empty() && !recording.open(options.recordPath, setup->loop, error)) return false;
  result.frames.clear();
  VisionTrack visionTrack;
  for (;;) {
    if (options.beforeStep) options.beforeStep();
    const Status<app::FrameLoopError> s = loop.step();
    if (options.afterStep) options.afterStep();
    if (!s && s.error() == app::FrameLoopError::kEndOfStream) break;
    if (!s && s.error() != app::FrameLoopError::kDisplay) {
      error = "frame loop step failed";
      return false;
    }
    recording.step(loop);
    const app::FrameRecord& r = loop.last();
    const sim::FrameTruth truth = world.truthAt(double(r.captureNs) * 1e-9, double(r.displayNs) * 1e-9);
    result.frames.push_back(score(r, world, *setup, truth, visionTrack));
    if (!out.frame(r, result.frames.back(), truth, error)) return false;
    if (options.onFrame) options.onFrame(int(result.frames.size()));
  }
  loop.shutdown();
  if (!recording.close(error)) return false;
  result.stats = summarise(result.frames);
  const hal::sim::SimDevices dev = hal::sim::simDevices();
  result.stats.ledChanges = uint32_t(dev.statusLed.historySize());
  result.stats.triggerChanges = uint32_t(dev.cameraTrigger.historySize());
  result.stats.imuBytes = dev.imu.stats().bytesRead;
  result.stats.wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!out.finish(result, error)) return false;
  result.files = out.files();
  return true;
}

}  // namespace arreg::session
