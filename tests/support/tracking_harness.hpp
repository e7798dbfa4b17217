#pragma once
/// The detect part of the frame loop (FrameLoop::trackStep / fullStep) without a platform, for the ROI tracking
/// tests and tracking_bench: full-frame search (front end -> recognition -> pose) or tracking mode (prediction ->
/// windowed front end -> recognition -> pose), with the predictor fed from the poses as the frame loop feeds it.
/// Optionally times each stage with steady_clock. Host test code (heap, chrono): never on the frame path.
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>

#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/static_vector.hpp"
#include "frontend/front_end.hpp"
#include "frontend/roi_front_end.hpp"
#include "frontend/roi_seeds.hpp"
#include "pose/pose_estimator.hpp"
#include "stage_times.hpp"
#include "target/recogniser.hpp"
#include "track/roi_predictor.hpp"
#include "vision/luma.hpp"

namespace arreg::test {

/// std::chrono::steady_clock behind the HAL clock interface (host tests and benchmarks).
class SteadyClock : public hal::Clock {
 public:
  uint64_t nowNs() override {
    return uint64_t(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
            .count());
  }
};

/// Stage times of one detect, ns (0 when not timed).
struct DetectTimes {
  int64_t predict = 0, frontEnd = 0, target = 0, pose = 0;
  int64_t total() const { return predict + frontEnd + target + pose; }
};

class TrackingHarness {
 public:
  /// `warmStart`: PoseParams::warmStart in tracking mode (as the frame loop), off for bit-exact comparisons.
  TrackingHarness(const TargetModel& target, const CameraIntrinsics& camera, const track::RoiPredictorParams& roi = {},
                  bool warmStart = true)
      : target_(&target), camera_(camera), predictor_(roi), estimator_(poseParams(warmStart)) {
    params_ = vision::Params::forGeometry(target.ccc, frontEnd_.params());
  }

  /// Full-frame search. Returns the number of poses.
  std::size_t full(const vision::LumaView& frame, DetectTimes& t) {
    auto t0 = now();
    (void)frontEnd_.run(ConstGreyView{frame.data, frame.width, frame.height, frame.strideBytes}, target_->ccc, cccs_,
                        feStats_);
    t.frontEnd = now() - t0;
    return recogniseAndPose(t);
  }

  /// Tracking mode at captureNs. True when every tracked pattern got a pose (a hit); false also when nothing is
  /// tracked or the prediction failed (attempted() says whether windows were processed).
  bool tracked(const vision::LumaView& frame, uint64_t captureNs, DetectTimes& t) {
    attempted_ = seeded_ = false;
    poseCount_ = 0;
    t = DetectTimes{};
    if (!predictor_.tracking()) return false;
    auto t0 = now();
    const bool predicted =
        bool(predictor_.run(track::RoiPredictInput{captureNs, frame.width, frame.height}, prediction_));
    t.predict = now() - t0;
    if (!predicted) return false;
    attempted_ = true;
    if (seeds) {
      seeded_ = seededAttempt(frame, t);
      if (!seeded_) predictor_.forgetMotion();  // as the frame loop does on a fallback
      return seeded_;
    }
    DetectTimes windowed;
    t0 = now();
    (void)roi_.run(frontend::RoiFrontEndInput{frame, &prediction_.windows, &params_}, cccs_, roiStats_);
    windowed.frontEnd = now() - t0;
    recogniseAndPose(windowed, true);
    t.frontEnd += windowed.frontEnd;
    t.target += windowed.target;
    t.pose += windowed.pose;
    if (allTrackedPosed()) return true;
    predictor_.forgetMotion();  // as the frame loop does on a fallback
    return false;
  }

  /// Feeds this frame's poses to the predictor (call once per frame, after the detect that counts).
  void observe(uint64_t captureNs) {
    for (std::size_t i = 0; i < poseCount_; ++i) {
      const target::TargetMatch& m = matches_[poseMatch_[i]];
      track::PatternObservation o;
      o.patternIndex = m.patternIndex;
      o.captureNs = captureNs;
      o.pointsPx = m.pointsPx;
      o.outerRadiusPx = m.outerRadiusPx;
      predictor_.observe(o);
    }
    predictor_.endFrame(captureNs);
  }

  bool attempted() const { return attempted_; }
  /// The last tracked() hit came from the seeded tier (no windows searched).
  bool seededHit() const { return seeded_; }
  const IVector<vision::CccCandidate>& seedList() const { return seeds_; }
  /// Seeds whose precise pass ran twice, over every seeded attempt so far.
  uint64_t recentred() const { return recentred_; }
  /// tracked() runs the seeded tier (frontend/roi_seeds.hpp, FrameLoopConfig::roiSeeds) instead of the windows, as the
  /// frame loop does by default; off (the default here) for the bit-exact windowed comparisons.
  bool seeds = false;
  const IVector<vision::Ccc>& cccs() const { return cccs_; }
  std::size_t poseCount() const { return poseCount_; }
  const pose::TargetPose& pose(std::size_t i) const { return poses_[i]; }
  const track::RoiPredictOutput& prediction() const { return prediction_; }
  const frontend::RoiFrontEndStats& roiStats() const { return roiStats_; }
  /// The last windowed run's stage times.
  const StageTimes& roiTimes() const { return roiTimes_; }
  track::RoiPredictor& predictor() { return predictor_; }
  bool timed = true;

 private:
  int64_t now() const {
    if (!timed) return 0;
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  static pose::PoseParams poseParams(bool warmStart) {
    pose::PoseParams p;
    p.warmStart = warmStart;
    return p;
  }
  /// The frame loop's seededStep: the predicted CCCs refined from their seeds, recognition and pose.
  bool seededAttempt(const vision::LumaView& frame, DetectTimes& t) {
    auto t0 = now();
    uint32_t recentred = 0;
    const bool confirmed = frontend::refineSeeds(frame, prediction_, *target_, params_, seeds_, cccs_, recentred);
    recentred_ += recentred;
    t.frontEnd = now() - t0;
    if (!confirmed) return false;
    recogniseAndPose(t, true);
    return allTrackedPosed();
  }
  bool allTrackedPosed() const {
    for (const uint8_t p : prediction_.patterns) {
      bool found = false;
      for (std::size_t i = 0; i < poseCount_; ++i) found = found || poses_[i].patternIndex == p;
      if (!found) return false;
    }
    return true;
  }
  /// The last detect's pose of `pattern` (tracking mode's warm start), or nullptr.
  const pose::TargetPose* prior(uint8_t pattern) const {
    for (std::size_t i = 0; i < priorCount_; ++i)
      if (priors_[i].patternIndex == pattern) return &priors_[i];
    return nullptr;
  }
  std::size_t recogniseAndPose(DetectTimes& t, bool warm = false) {
    auto t0 = now();
    (void)recogniser_.run(cccs_, *target_, matches_);
    t.target = now() - t0;
    t0 = now();
    poseCount_ = 0;
    for (std::size_t k = 0; k < matches_.size(); ++k) {
      const pose::TargetPose* p = warm ? prior(matches_[k].patternIndex) : nullptr;
      if (estimator_.run(matches_[k], *target_, camera_, p, poses_[poseCount_])) poseMatch_[poseCount_++] = uint8_t(k);
    }
    t.pose = now() - t0;
    priors_ = poses_;
    priorCount_ = poseCount_;
    return poseCount_;
  }

  const TargetModel* target_;
  CameraIntrinsics camera_;
  vision::Params params_;
  frontend::FrontEnd frontEnd_;
  frontend::FrontEndStats feStats_;
  track::RoiPredictor predictor_;
  track::RoiPredictOutput prediction_;
  SteadyClock clock_;
  StageTimes roiTimes_{clock_};
  frontend::RoiFrontEnd roi_{&roiTimes_};
  frontend::RoiFrontEndStats roiStats_;
  target::Recogniser recogniser_;
  pose::PoseEstimator estimator_;
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs_;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches_;
  std::array<pose::TargetPose, limits::kMaxTargets> poses_{}, priors_{};
  std::size_t priorCount_ = 0;
  std::array<uint8_t, limits::kMaxTargets> poseMatch_{};
  std::size_t poseCount_ = 0;
  bool attempted_ = false, seeded_ = false;
  uint64_t recentred_ = 0;
  StaticVector<vision::CccCandidate, limits::kMaxRoiWindows> seeds_;
};

}  // namespace arreg::test
