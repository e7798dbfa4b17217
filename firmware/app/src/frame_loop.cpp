#include "app/frame_loop.hpp"

#include "app/pose_line.hpp"
#include "app/target_pipeline.hpp"
#include "core/work_model.hpp"
#include "frontend/roi_seeds.hpp"
#include "track/pattern_projection.hpp"

namespace arreg::app {
namespace {

constexpr std::size_t idx(Stage s) { return std::size_t(s); }

track::PoseQ32 toTrack(const pose::TargetPose& p) {
  track::PoseQ32 q;
  q.R = p.R;
  q.tMm = p.tMm;
  return q;
}

overlay::ObjectPose toOverlay(const track::PoseQ32& p) {
  overlay::ObjectPose o;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o.r.at(r, c) = p.R[std::size_t(r)][std::size_t(c)];
  o.tMm = {p.tMm[0], p.tMm[1], p.tMm[2]};
  return o;
}

/// The frame's luma as the vision stages read it (grey, or the even bytes of YUYV).
vision::LumaView lumaOf(const hal::CameraFrame& frame) {
  if (frame.format == hal::PixelFormat::kYuyv)
    return vision::LumaView{frame.pixels.data, frame.pixels.width, frame.pixels.height, frame.pixels.stride, 2};
  return vision::LumaView::grey(frame.pixels);
}

}  // namespace

const char* statusName(TrackStatus s) {
  switch (s) {
    case TrackStatus::kRegistered: return "registered";
    case TrackStatus::kLost: return "lost";
    case TrackStatus::kDeadReckoning: return "dead_reckoning";
    case TrackStatus::kSearching: break;
  }
  return "searching";
}

const char* sourceName(PoseSource s) {
  switch (s) {
    case PoseSource::kPredicted: return "predicted";
    case PoseSource::kDeadReckoning: return "dead_reckoning";
    case PoseSource::kMeasured: break;
  }
  return "measured";
}

const char* stageName(Stage s) {
  static constexpr const char* kNames[kStageCount] = {"capture", "front_end", "target", "pose",
                                                      "track",   "overlay",   "present"};
  return kNames[idx(s)];
}

FrameLoop::FrameLoop(const StageParams& params)
    : frontEnd_(nullptr), recogniser_(params.recogniser), estimator_(params.pose), raster_(params.raster) {}

Status<FrameLoopError> FrameLoop::init(hal::Platform& platform, const FrameLoopConfig& config) {
  if (config.target == nullptr || config.overlays == nullptr || config.target->patterns.empty())
    return FrameLoopError::kBadConfig;
  if (config.camera.width > limits::kMaxFrameWidth || config.camera.height > limits::kMaxFrameHeight)
    return FrameLoopError::kBadConfig;
  platform_ = &platform;
  config_ = config;
  for (std::size_t i = 0; i < config.target->patterns.size(); ++i) {
    const auto& pts = config.target->patterns[i].pointsMm;
    filters_[i].configure(config.filter, config.camera.fx, config.camera.fy, {pts[0], pts[1], pts[2], pts[3]});
  }
  everRegistered_ = false;
  lastRegisteredNs_ = 0;
  predictor_ = track::RoiPredictor(config.roi);
  framesSinceFullSearch_ = 0;
  record_.trackingHits = record_.trackingFallbacks = 0;
  if (!imuParser_.init(config.imu)) return FrameLoopError::kBadConfig;
  imuClock_.configure(config.imuLinkDelayNs);
  gyro_.configure(config.gyro);
  history_ = {};
  for (fusion::InertialTrack& t : inertial_) t.stop();
  record_.trackStops = {};
  record_.reacquisitions = 0;
  record_.predictionGaps = 0;
  record_.lastGap = fusion::GyroGap::kNone;
  imuOverruns_ = 0;
  if (!platform.display.open() || !platform.statusLed.open() || !platform.cameraTrigger.open() ||
      !platform.imu.open() || !platform.camera.start())
    return FrameLoopError::kDeviceOpen;
  const hal::DisplayInfo d = platform.display.info();
  if (d.eyeWidth != config.stereo.left.display.width || d.eyeHeight != config.stereo.left.display.height)
    return FrameLoopError::kBadConfig;
  return Status<FrameLoopError>::ok();
}

/// A line that cannot be set is counted; the frame goes on (the lines are indicators, not part of the result).
void FrameLoop::setLine(hal::GpioOutput& line, bool high) {
  if (!line.set(high)) ++record_.faults.gpio;
}

void FrameLoop::mark(Stage s, uint64_t& t) {
  const uint64_t now = profNow();
  record_.stageUs[idx(s)] += uint32_t((now - t + 500) / 1000);
  t = now;
}

Status<FrameLoopError> FrameLoop::step() {
  if (platform_ == nullptr) return FrameLoopError::kNotInitialised;
  hal::Platform& p = *platform_;
  const uint64_t start = profNow();
  uint64_t t = start;
  record_.targetCount = record_.deadReckonedCount = 0;
  record_.inertialWindowPatterns = 0;
  record_.reacquiring = false;
  record_.stageUs = {};
  record_.trackingAttempted = record_.tracked = record_.seeded = false;
  record_.roiWindows = record_.roiPixels = 0;
  setLine(p.cameraTrigger, true);
  Result<hal::CameraFrame, hal::CameraError> frame = p.camera.nextFrame(config_.cameraTimeoutMs);
  setLine(p.cameraTrigger, false);
  if (!frame)
    return frame.error() == hal::CameraError::kEndOfStream ? FrameLoopError::kEndOfStream : FrameLoopError::kCamera;
  record_.sequence = frame.value().sequence;
  const int64_t exposed = int64_t(frame.value().captureNs) - config_.exposureMidOffsetNs;
  record_.captureNs = exposed > 0 ? uint64_t(exposed) : 0;
  record_.displayNs = record_.captureNs + config_.displayLatencyNs;
  drainImu();  // the gyro up to this capture, for the prediction to display time
  spanMotion_.valid = false;
  carryTracks();  // each pattern's pose at this capture, for the windows and dead reckoning
  mark(Stage::kCapture, t);
  const bool hit = config_.roiTracking && trackStep(frame.value(), t);
  if (!hit) fullStep(frame.value(), t);
  if (config_.hashFrames)
    record_.frameHash = lumaHash(frame.value().pixels, frame.value().format == hal::PixelFormat::kYuyv ? 2 : 1);
  p.camera.release(frame.value());  // the pixels are not needed past the front end
  observeTargets();
  track();
  followTracks();
  predict();
  updateStatus();
  mark(Stage::kTrack, t);
  draw();
  mark(Stage::kOverlay, t);
  const Status<hal::DisplayError> shown = p.display.present();
  setLine(p.statusLed, record_.ledHigh);
  mark(Stage::kPresent, t);
  record_.totalUs = uint32_t((t - start + 500) / 1000);
  if (!shown) return FrameLoopError::kDisplay;
  return Status<FrameLoopError>::ok();
}

void FrameLoop::detect(const hal::CameraFrame& frame) {
  const CccGeometry& geometry = config_.target->ccc;
  Status<frontend::FrontEndError> s = Status<frontend::FrontEndError>::ok();
  if (frame.format == hal::PixelFormat::kYuyv) {
    const vision::ConstYuyvView yuyv{frame.pixels.data, frame.pixels.width, frame.pixels.height, frame.pixels.stride};
    s = frontEnd_.run(yuyv, geometry, cccs_, record_.frontEnd);
  } else {
    s = frontEnd_.run(frame.pixels, geometry, cccs_, record_.frontEnd);
  }
  // the overflows are also counted per capacity in record_.frontEnd; whatever CCCs were found are used
  if (!s) ++record_.faults.frontEnd;
  record_.cccs = uint32_t(cccs_.size());
  frontEndWork_ = record_.frontEnd.labellingWork + record_.frontEnd.refinementWork;
}

bool FrameLoop::trackStep(const hal::CameraFrame& frame, uint64_t& t) {
  if (!predictor_.tracking()) return false;
  if (config_.fullSearchPeriodFrames != 0 && ++framesSinceFullSearch_ >= config_.fullSearchPeriodFrames) return false;
  const track::RoiPredictInput pin{record_.captureNs, frame.pixels.width, frame.pixels.height};
  if (!predictor_.run(pin, prediction_)) return false;  // nothing to track, or the windows would not be bounded
  record_.trackingAttempted = true;
  record_.inertialWindowPatterns = prediction_.hinted;
  record_.reacquiring = prediction_.reacquiring;
  const vision::Params params = vision::Params::forGeometry(config_.target->ccc, frontEnd_.params());
  // a pattern coming back from dead reckoning is searched in its windows: its seeds are not a measured position
  if (config_.roiSeeds && !prediction_.reacquiring) {
    record_.tracked = record_.seeded = seededStep(frame, params, t);
    return trackOutcome(record_.seeded);
  }
  const Status<frontend::RoiError> searched =
      roiFrontEnd_.run(frontend::RoiFrontEndInput{lumaOf(frame), &prediction_.windows, &params}, cccs_, roiStats_);
  if (!searched) {  // windows the front end cannot search (morphology on, a window off the grid): search in full
    ++record_.faults.windows;
    return trackOutcome(false);
  }
  record_.cccs = uint32_t(cccs_.size());
  frontEndWork_ = roiStats_.labellingWork + roiStats_.refinementWork;
  record_.roiWindows = roiStats_.windows;
  record_.roiPixels = roiStats_.pixels;
  mark(Stage::kFrontEnd, t);
  recognise();
  mark(Stage::kTarget, t);
  estimate(true);
  mark(Stage::kPose, t);
  record_.tracked = allTrackedPosed();
  return trackOutcome(record_.tracked);
}

bool FrameLoop::trackOutcome(bool hit) {
  if (hit) {
    ++record_.trackingHits;
    if (record_.seeded) ++record_.seededHits;
    if (record_.reacquiring) ++record_.reacquisitions;
    return true;
  }
  ++record_.trackingFallbacks;
  record_.targetCount = 0;
  predictor_.forgetMotion();
  return false;
}

bool FrameLoop::seededStep(const hal::CameraFrame& frame, const vision::Params& params, uint64_t& t) {
  uint32_t recentred = 0;
  const bool confirmed = frontend::refineSeeds(lumaOf(frame), prediction_, *config_.target, params, seeds_, cccs_,
                                               recentred, &frontEndWork_);
  record_.cccs = uint32_t(cccs_.size());
  mark(Stage::kFrontEnd, t);
  if (!confirmed) return false;  // a seed not refined, or not the CCC predicted
  recognise();
  mark(Stage::kTarget, t);
  estimate(true);
  mark(Stage::kPose, t);
  return allTrackedPosed();
}

bool FrameLoop::allTrackedPosed() const {
  for (const uint8_t pattern : prediction_.patterns) {
    bool found = false;
    for (std::size_t i = 0; i < record_.targetCount; ++i)
      found = found || record_.targets[i].measured.patternIndex == pattern;
    if (!found) return false;
  }
  return true;
}

void FrameLoop::fullStep(const hal::CameraFrame& frame, uint64_t& t) {
  framesSinceFullSearch_ = 0;
  detect(frame);
  mark(Stage::kFrontEnd, t);
  recognise();
  mark(Stage::kTarget, t);
  estimate(false);
  mark(Stage::kPose, t);
}

/// The first half of the target pipeline `arreg detect` runs (target_pipeline.hpp). Its outcomes need no action
/// here: kNoTarget is the normal "nothing in view", kOutputFull still leaves the best matches (counted in the
/// report), and kBadModel cannot happen with a model that init() accepted.
void FrameLoop::recognise() {
  const Status<TargetPipelineError> recognised =
      recogniseTargets(cccs_, *config_.target, recogniser_, matches_, record_.targetReport);
  record_.matchesCut = !recognised && recognised.error() == TargetPipelineError::kOutputFull;
  record_.matches = uint32_t(matches_.size());
}

/// The predictor learns this frame's registered patterns (their five centres and radii from the matches).
void FrameLoop::observeTargets() {
  for (std::size_t i = 0; i < record_.targetCount; ++i) {
    const target::TargetMatch& m = posedMatches_[i];
    track::PatternObservation o;
    o.patternIndex = m.patternIndex;
    o.captureNs = record_.captureNs;
    o.pointsPx = m.pointsPx;
    o.outerRadiusPx = m.outerRadiusPx;
    predictor_.observe(o);
  }
  predictor_.endFrame(record_.captureNs);
}

/// The poses, as `arreg poses` takes them (target_pipeline.hpp: overlap check, runners-up for failed matches); a
/// tracked frame (`warm`) starts each pattern's refinement from its pose in the last detect. The frame budget
/// allows as many pose attempts as the front end's bounds left room for (work::poseAttemptsWithin).
void FrameLoop::estimate(bool warm) {
  TargetPipelineReport& report = record_.targetReport;
  // kNoPose is counted in the report (poseFailures); kOutputFull in notPosed and posesCut
  const Status<TargetPipelineError> posed =
      poseTargets(matches_, recogniser_.alternates(), *config_.target, config_.camera, estimator_, poses_,
                  &posedMatches_, report, warm ? &priors_ : nullptr, work::poseAttemptsWithin(frontEndWork_));
  record_.posesCut = !posed && posed.error() == TargetPipelineError::kOutputFull;
  priors_.clear();
  for (const pose::TargetPose& p : poses_) (void)priors_.push_back(p);  // equal capacities
  record_.poseFailures = report.poseFailures;
  record_.targetsDropped = report.notPosed;
  record_.alternatesUsed = report.alternatesUsed;
  record_.targetCount = poses_.size();
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    record_.targets[i].model = nullptr;
    record_.targets[i].measured = poses_[i];
  }
}

void FrameLoop::track() {
  for (std::size_t i = 0; i < record_.targetCount; ++i) {
    DrawnTarget& d = record_.targets[i];
    filters_[d.measured.patternIndex].update(toTrack(d.measured), d.filtered);
    d.source = PoseSource::kMeasured;
    d.boundPx = Q32();
    d.visionNs = record_.captureNs;
    d.model = config_.overlays->find(config_.target->patterns[d.measured.patternIndex].id.data());
  }
}

void FrameLoop::updateStatus() {
  if (record_.targetCount > 0) {
    record_.status = TrackStatus::kRegistered;
    everRegistered_ = true;
    lastRegisteredNs_ = record_.captureNs;
  } else if (record_.deadReckonedCount > 0) {
    record_.status = TrackStatus::kDeadReckoning;
  } else if (everRegistered_ && record_.captureNs - lastRegisteredNs_ < config_.lostTimeoutNs) {
    record_.status = TrackStatus::kLost;
  } else {
    record_.status = TrackStatus::kSearching;
  }
  switch (record_.status) {
    case TrackStatus::kRegistered:
    case TrackStatus::kDeadReckoning: record_.ledHigh = true; break;
    case TrackStatus::kLost: record_.ledHigh = false; break;
    case TrackStatus::kSearching: record_.ledHigh = (record_.captureNs / config_.blinkHalfPeriodNs) % 2 == 0; break;
  }
}

void FrameLoop::draw() {
  const uint32_t cappedBefore = raster_.cappedSegments();
  for (int e = 0; e < 2; ++e) {
    const hal::Eye eye = hal::Eye(e);
    const overlay::EyeCalibration& cal = e == 0 ? config_.stereo.left : config_.stereo.right;
    const GreyView back = platform_->display.backBuffer(eye);
    overlay::clearEye(back);
    raster_.beginEye(limits::kMaxRasterColumnsPerEye);  // bounds the rasteriser's time; overflow counted
    for (std::size_t i = 0; i < record_.drawnCount(); ++i) {
      DrawnTarget& d = record_.targets[i];
      overlay::ProjectedOverlay& out = d.eyes[std::size_t(e)];
      out.clear();
      if (d.model == nullptr) continue;
      if (!project_.run(*d.model, toOverlay(d.drawn), cal, out)) continue;
      if (!raster_.run(out, back)) ++record_.faults.raster;  // ProjectStage clips: a refusal is a fault, counted
    }
  }
  record_.overlayCappedSegments = raster_.cappedSegments() - cappedBefore;
}

void FrameLoop::drainImu() {
  record_.imuBytes = 0;
  imuSamples_.clear();
  for (;;) {
    uint64_t arrivalNs = 0;
    const Result<std::size_t, hal::ImuLinkError> n =
        platform_->imu.read(imuBuffer_.data(), imuBuffer_.size(), arrivalNs);
    if (n && n.value() > 0) {
      record_.imuBytes += uint32_t(n.value());
      // kOutputFull: samples past kMaxImuSamplesPerRead are dropped (the parser counts them in samplesDropped)
      const std::size_t before = imuSamples_.size();
      if (!imuParser_.feed(imuBuffer_.data(), n.value(), arrivalNs, imuSamples_)) ++record_.faults.imuOutputFull;
      for (std::size_t i = before; i < imuSamples_.size(); ++i) addGyroSample(imuSamples_[i]);
    }
    // The link counts lost bytes once it has handed out everything before them (hal/imu_link.hpp): the message in
    // progress cannot be completed.
    const uint32_t overruns = platform_->imu.stats().overruns;
    if (overruns != imuOverruns_) imuParser_.notifyGap();
    imuOverruns_ = overruns;
    if (!n || n.value() == 0) break;
  }
  record_.imuSamples = uint32_t(imuSamples_.size());
  record_.gyroRejected = gyro_.rejected();
}

void FrameLoop::addGyroSample(const imu::ImuSample& s) { gyro_.add(imuClock_.sampleTimeNs(s), s.rateRadPerS); }

/// Each drawn pose carried from capture to display time. The object is still in the world and the camera turns as
/// the gyro says; the camera's own travel comes from the vision track: the last two poses, the older one turned
/// by the gyro's rotation between their captures, differ by the travel of one frame interval, continued to the
/// display time. Without gyro data for a span the pose measured at capture is drawn, and counted. A dead-reckoned
/// pose is turned the same way, without travel.
void FrameLoop::predict() {
  // one rotation to display time for the frame: every target is seen by the same camera
  fusion::Mat3<Q32> ahead;
  const fusion::GyroGap gap = config_.inertialPrediction && record_.drawnCount() > 0
                                  ? gyro_.motion(record_.captureNs, record_.displayNs, ahead)
                                  : fusion::GyroGap::kNone;
  for (std::size_t i = 0; i < record_.drawnCount(); ++i) {
    DrawnTarget& d = record_.targets[i];
    d.drawn = d.filtered.pose;
    d.inertial = false;
    if (!config_.inertialPrediction) continue;
    if (gap != fusion::GyroGap::kNone) {
      ++record_.predictionGaps;
      record_.lastGap = gap;
      if (i < record_.targetCount) history_[d.measured.patternIndex] = {true, record_.captureNs, d.filtered.pose};
      continue;
    }
    if (i < record_.targetCount) predictTravel(d);
    d.drawn.R = fusion::times(ahead, d.drawn.R);
    d.drawn.tMm = fusion::times(ahead, d.drawn.tMm);
    d.inertial = true;
  }
}

/// A vision pose's travel to display time (see predict()); records it as the pattern's last pose.
void FrameLoop::predictTravel(DrawnTarget& d) {
  d.source = PoseSource::kPredicted;
  PoseHistory& h = history_[d.measured.patternIndex];
  const PoseHistory before = h;
  h = PoseHistory{true, record_.captureNs, d.filtered.pose};
  fusion::Mat3<Q32> since;
  const uint64_t intervalNs = record_.captureNs - before.captureNs;
  if (!before.valid || intervalNs == 0 || intervalNs > kMaxTravelIntervalNs ||
      motionToCapture(before.captureNs, since) != fusion::GyroGap::kNone)
    return;
  const fusion::Vec3<Q32> carried = fusion::times(since, before.pose.tMm);  // the old position, seen now
  const Q32 k = Q32(int(record_.displayNs - record_.captureNs)) / Q32(int(intervalNs));
  for (std::size_t j = 0; j < 3; ++j) d.drawn.tMm[j] = d.drawn.tMm[j] + (d.drawn.tMm[j] - carried[j]) * k;
}

/// The gyro's motion from `fromNs` to this capture, asked once per span and frame: the tracks' carry and the
/// vision poses' travel want the same span from the last capture (the gyro gets no sample between them).
fusion::GyroGap FrameLoop::motionToCapture(uint64_t fromNs, fusion::Mat3<Q32>& M) {
  SpanMotion& c = spanMotion_;
  if (!c.valid || c.fromNs != fromNs || c.toNs != record_.captureNs) {
    c.gap = gyro_.motion(fromNs, record_.captureNs, c.M);
    c.fromNs = fromNs;
    c.toNs = record_.captureNs;
    c.valid = true;
  }
  M = c.M;
  return c.gap;
}

void FrameLoop::carryTracks() {
  if (!config_.inertialPrediction) return;
  // every active track stands at the last capture (carried to it or restarted there): one motion serves them all
  for (std::size_t p = 0; p < config_.target->patterns.size(); ++p) {
    fusion::InertialTrack& tr = inertial_[p];
    if (!tr.active()) continue;
    fusion::Mat3<Q32> M;
    const fusion::GyroGap gap = motionToCapture(tr.poseNs(), M);
    const fusion::TrackStop stop = tr.carry(record_.captureNs, M, gap, config_.deadReckoning, config_.camera.fx);
    if (stop != fusion::TrackStop::kNone) {
      ++record_.trackStops[std::size_t(stop)];
      continue;
    }
    if (config_.inertialWindows && config_.roiTracking) hintWindows(p, tr);
  }
}

void FrameLoop::hintWindows(std::size_t pattern, const fusion::InertialTrack& tr) {
  track::PoseQ32 pose;
  pose.R = tr.R();
  pose.tMm = tr.tMm();
  track::PatternHint h;
  h.patternIndex = uint8_t(pattern);
  if (!track::projectPattern(pose, config_.target->patterns[pattern].pointsMm, config_.target->ccc.outerRadiusMm,
                             config_.camera, h))
    return;  // behind the camera: nothing to search for
  h.uncertaintyPx = (tr.boundRad(config_.deadReckoning) * config_.camera.fx).convert<16, int32_t>();
  predictor_.hint(h);
}

void FrameLoop::followTracks() {
  if (!config_.inertialPrediction) return;
  std::array<bool, limits::kMaxPatterns> posed{};
  for (std::size_t i = 0; i < record_.targetCount; ++i) {
    const DrawnTarget& d = record_.targets[i];
    posed[d.measured.patternIndex] = true;
    inertial_[d.measured.patternIndex].restart(record_.captureNs, d.filtered.pose.R, d.filtered.pose.tMm);
  }
  for (std::size_t p = 0; p < config_.target->patterns.size(); ++p)
    if (!posed[p] && inertial_[p].carried()) addDeadReckoned(p);
}

void FrameLoop::addDeadReckoned(std::size_t pattern) {
  const fusion::InertialTrack& tr = inertial_[pattern];
  const Q32 boundPx =
      tr.boundRad(config_.deadReckoning, config_.displayLatencyNs) * config_.stereo.left.display.focalPx;
  if (boundPx > config_.deadReckoning.drawBoundPx || record_.drawnCount() >= record_.targets.size()) return;
  DrawnTarget& d = record_.targets[record_.drawnCount()];
  d.source = PoseSource::kDeadReckoning;
  d.measured = pose::TargetPose{};
  d.measured.patternIndex = uint8_t(pattern);
  d.filtered = track::PoseFilterOutput{};
  d.filtered.pose.R = tr.R();
  d.filtered.pose.tMm = tr.tMm();
  d.boundPx = boundPx;
  d.visionNs = tr.visionNs();
  d.model = config_.overlays->find(config_.target->patterns[pattern].id.data());
  ++record_.deadReckonedCount;
}

void FrameLoop::shutdown() {
  if (platform_ == nullptr) return;
  platform_->camera.stop();
  platform_->imu.close();
  platform_->display.close();
  platform_->statusLed.close();
  platform_->cameraTrigger.close();
  platform_ = nullptr;
}

}  // namespace arreg::app
