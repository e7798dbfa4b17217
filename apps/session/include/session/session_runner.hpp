#pragma once
/// @file session_runner.hpp
/// Runs a scenario through hal/sim and the firmware's FrameLoop, scores every frame against the ground truth and
/// writes out/session: session.jsonl (one JSON object per frame), PNG snapshots, session.gif, report.html and
/// summary.json. Host side; the frame loop itself is the unchanged firmware code.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/frame_loop.hpp"
#include "sim/scenario.hpp"

namespace arreg::session {

struct SessionOptions {
  std::string outDir;       ///< empty: write nothing (tests)
  bool writeImages = true;  ///< PNG snapshots
  bool writeGif = true;
  bool writeReport = true;
  int renderThreads = 2;
  int renderSlots = 8;
  bool poseFilter = true;           ///< false: the still-frame averaging is off (gate 0), for comparison
  bool roiTracking = true;          ///< false: FrameLoopConfig::roiTracking off, every frame searched in full
  bool roiSeeds = true;             ///< false: FrameLoopConfig::roiSeeds off, tracked frames searched in windows
  int fullSearchPeriodFrames = -1;  ///< FrameLoopConfig::fullSearchPeriodFrames; -1 keeps the firmware default
  std::string recordPath;           ///< non-empty: write the calibration recording here (session/recording.hpp)
  /// Called on the loop's thread right before and after each FrameLoop::step() (allocation counting in tests).
  std::function<void()> beforeStep;
  std::function<void()> afterStep;
  /// Called after each scored frame with the number of frames done (the program's progress line).
  std::function<void(int)> onFrame;
};

/// The scored outcome of one frame.
struct FrameOutcome {
  int frame = 0;
  double tS = 0.0;
  app::TrackStatus status = app::TrackStatus::kSearching;
  std::string pattern;              ///< first drawn target's pattern id, "" when none
  std::vector<std::string> inView;  ///< patterns of the objects fully in view (capture time)
  bool still = false;
  bool haveError = false;           ///< registration error computed (something drawn on a display)
  std::array<double, 2> errorPx{};  ///< mean over drawn vertices, [left, right]
  std::array<double, 2> errorMaxPx{};
  /// The three predictions' errors (registration.hpp, Prediction order), mean over both eyes' drawn vertices.
  bool havePredictionError = false;
  bool inertialDrawn = false;  ///< every drawn target was drawn with the gyro's prediction
  double headSpeedDps = 0.0;   ///< the head's true angular speed at capture, deg/s
  std::array<double, 3> predictionErrorPx{};
  std::array<uint32_t, app::kStageCount> stageUs{};
  uint32_t totalUs = 0;
  uint32_t filterSamples = 0;
  bool ledHigh = false;
  bool trackingAttempted = false;  ///< processed in ROI windows first (FrameRecord::trackingAttempted)
  bool tracked = false;            ///< ... and its targets came from them (a tracking hit)
  bool seeded = false;             ///< ... by the seeded tier, no window searched (FrameRecord::seeded)
  uint32_t roiPixels = 0;
  /// Detection time: front end + target + pose stages, us (of the tracking attempt and any fallback).
  uint32_t detectUs = 0;
  /// Dead reckoning: a target drawn from the gyro alone, its registration error (mean over both eyes' vertices on
  /// the displays, NaN when none is), its error bound (display px) and the time since its vision pose.
  bool deadReckoned = false;
  double deadReckoningErrorPx = 0.0;
  double deadReckoningBoundPx = 0.0;
  double deadReckoningS = 0.0;
  bool reacquired = false;       ///< a tracking hit on a pattern tracked from its gyro-carried pose alone
  bool inertialWindows = false;  ///< some pattern's windows were placed by its gyro-carried pose
};

struct Distribution {
  int n = 0;
  double mean = 0, p50 = 0, p95 = 0, max = 0;
};
Distribution distribution(std::vector<double> v);

struct SessionStats {
  int frames = 0;
  double wallS = 0.0;
  int fullyInViewFrames = 0;
  int registeredWhenInView = 0;
  int correctPatternWhenInView = 0;
  double registeredPct = 0.0;  ///< of the fully-in-view frames
  int stillFrames = 0;
  std::array<Distribution, 2> stillError;   ///< per eye, frames with still && haveError
  std::array<Distribution, 2> motionError;  ///< per eye, frames with !still && haveError
  /// Per prediction (registration.hpp), both eyes: still and moving frames.
  std::array<Distribution, 3> stillPrediction, motionPrediction;
  /// The inertial prediction's error on moving frames by the head's speed at capture: up to and over 110 deg/s
  /// (turns peaking at 100 and at 200 deg/s).
  std::array<Distribution, 2> inertialBySpeed;
  std::array<Distribution, app::kStageCount> stageUs;
  Distribution totalUs;
  int firstA = -1, lastA = -1, firstB = -1, lastB = -1;  ///< frames where pattern A / B was drawn
  int framesA = 0, framesB = 0;
  uint32_t ledChanges = 0, triggerChanges = 0;
  uint64_t imuBytes = 0;
  int trackingHits = 0, trackingFallbacks = 0;  ///< frames tracked (seeded or windows) / attempts that fell back
  int seededHits = 0;                           ///< of trackingHits, by the seeded tier
  Distribution trackedDetectUs, fullDetectUs;   ///< detectUs of tracked frames / of fully searched frames
  /// Dead reckoning: frames drawn from the gyro alone, and their error within the first second after the vision
  /// pose (both eyes, vertices on the displays).
  int deadReckoningFrames = 0;
  Distribution deadReckoningFirstSecond;
  /// Returns of a target to the view (fully in view after at least one frame out): how many, the most frames from
  /// the return to its registration (1: the first frame back), how many of them registered from the gyro-carried
  /// windows, and the full-frame fallbacks between return and registration.
  int returns = 0, reacquireMaxFrames = 0, reacquiredByWindows = 0, reacquireFallbacks = 0;
  int inertialWindowFrames = 0;  ///< tracked frames whose windows the gyro placed
};

struct SessionResult {
  std::vector<FrameOutcome> frames;
  SessionStats stats;
  std::vector<std::string> files;  ///< written, relative to outDir
};

/// Runs the whole scenario. False with a message on a configuration or I/O failure.
bool runSession(const sim::Scenario& scenario, const SessionOptions& options, SessionResult& result,
                std::string& error);

/// Summary statistics of the outcomes (runSession fills result.stats with it).
SessionStats summarise(const std::vector<FrameOutcome>& frames);

}  // namespace arreg::session
