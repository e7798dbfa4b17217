#pragma once
/// @file frame_loop.hpp
/// The frame loop the board runs (and the simulation runs unchanged through hal/sim): per frame
///   capture -> front end -> target recognition -> pose -> track (still-frame averaging) -> overlay (project and
///   rasterise both eyes) -> present,
/// with a profiling-clock timestamp per stage (the stages read no clock), the IMU link drained, and the registration status on the status LED.
/// ROI tracking (FrameLoopConfig::roiTracking, on by default): while a pattern is registered, trackStep() refines
/// its predicted CCCs straight from the prediction (the seeded tier, frontend/roi_seeds.hpp: no masks) or, with
/// roiSeeds off, runs the front end only in windows around them (track/roi_predictor.hpp, roi_front_end.hpp), then
/// recognition and pose; when that does not give every tracked pattern a pose, fullStep() searches the whole frame
/// (a fallback; FrameRecord counts both). The window CCCs are bit-identical to the full frame's (see
/// roi_front_end.hpp for the one condition); the seeded ones are as precise but not bit-identical, so byte-exact
/// comparisons turn roiSeeds (and the pose's warm start) off.
/// It talks only to hal/include (hal::Platform); it does not know which backend is linked.
///
/// Status (per frame; LED levels are what statusLed is set to):
/// - kRegistered: at least one target's pose this frame; overlays drawn. LED on.
/// - kLost: no pose this frame, but one within the last lostTimeoutNs (1 s): the target just left the view or was
///   missed; nothing drawn (the paper draws no overlay without a pose). LED off.
/// - kDeadReckoning: no vision pose this frame, but a target's last one carried by the gyro (fusion/inertial_track.hpp)
///   is drawn while its error bound stays within FrameLoopConfig::deadReckoning.drawBoundPx. LED on.
/// - kSearching: no pose for longer (or never). LED blinks: high while (captureNs / blinkHalfPeriodNs) is even
///   (2 Hz with the default 250 ms), so the blink is tied to frame time and deterministic.
/// Camera trigger line: high from the request of a frame until it arrives (a scope shows capture wait per frame).
///
/// Display time = captureNs + displayLatencyNs (default one 60 Hz frame period, 16.67 ms: the image is presented
/// at the next refresh after processing; the latency is a configuration value per display, and includes the
/// processing). With inertialPrediction on (the default) each pose is drawn where the gyro says it will be then
/// (fusion/gyro_predictor.hpp), so head rotation no longer shows up as registration error of head speed x latency.
///
/// Lifecycle: the object holds every buffer (front-end workspace ~4.5 MB, projected overlays): make it static.
/// init() opens the devices and starts the camera; then step() once per frame; shutdown() stops the devices.
/// step() never allocates (checked by tests/golden/session_golden_test.cpp, which counts allocations).
#include <array>
#include <cstdint>

#include "app/target_pipeline.hpp"
#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "frontend/front_end.hpp"
#include "frontend/roi_front_end.hpp"
#include "fusion/gyro_predictor.hpp"
#include "fusion/imu_clock.hpp"
#include "fusion/inertial_track.hpp"
#include "hal/platform.hpp"
#include "imu/imu_parser.hpp"
#include "overlay/eye.hpp"
#include "overlay/pc_models.hpp"
#include "overlay/project_stage.hpp"
#include "overlay/raster_stage.hpp"
#include "pose/pose_estimator.hpp"
#include "target/recogniser.hpp"
#include "track/pose_filter.hpp"
#include "track/roi_predictor.hpp"

namespace arreg::app {

enum class TrackStatus : uint8_t { kSearching, kRegistered, kLost, kDeadReckoning };
/// "searching", "registered", "lost", "dead_reckoning".
const char* statusName(TrackStatus s);

/// Where a drawn pose comes from: this frame's vision pose as measured (no gyro for the span, or inertial
/// prediction off), that pose predicted to display time by the gyro, or the gyro alone since the last vision pose.
enum class PoseSource : uint8_t { kMeasured, kPredicted, kDeadReckoning };
/// "measured", "predicted", "dead_reckoning".
const char* sourceName(PoseSource s);

enum class FrameLoopError : uint8_t {
  kNotInitialised,
  kBadConfig,    ///< missing model/overlays, or a camera/display size the buffers do not hold
  kDeviceOpen,   ///< a device failed to open or start at init
  kCamera,       ///< nextFrame failed (other than end of stream); the frame is skipped
  kEndOfStream,  ///< the camera has no more frames (simulation, replay)
  kDisplay,      ///< present failed
};

/// Stages timed per frame, in order.
enum class Stage : uint8_t { kCapture, kFrontEnd, kTarget, kPose, kTrack, kOverlay, kPresent };
inline constexpr std::size_t kStageCount = 7;
/// "capture", "front_end", "target", "pose", "track", "overlay", "present".
const char* stageName(Stage s);

/// Faults the frame loop counts and goes on (FrameRecord::faults), since init.
struct FrameFaults {
  uint32_t gpio = 0;
  uint32_t frontEnd = 0;
  uint32_t windows = 0;
  uint32_t raster = 0;
  uint32_t imuOutputFull = 0;
};

/// One target shown this frame.
struct DrawnTarget {
  PoseSource source = PoseSource::kMeasured;
  /// The pose stage's output; a dead-reckoned target carries only its patternIndex (and its last reprojection).
  pose::TargetPose measured;
  track::PoseFilterOutput filtered;  ///< the pose at capture time (still-frame averaged)
  /// What is drawn: `filtered.pose` carried to display time by the gyro (FrameLoopConfig::inertialPrediction),
  /// or `filtered.pose` itself when the gyro cannot say (then `inertial` is false). Dead-reckoned: `filtered.pose`
  /// is the gyro-carried pose at capture.
  track::PoseQ32 drawn;
  bool inertial = false;
  Q32 boundPx;                                    ///< dead reckoning's error bound, display px (0 for a vision pose)
  uint64_t visionNs = 0;                          ///< capture time of the vision pose it comes from
  const overlay::OverlayModel* model = nullptr;   ///< nullptr: no overlay for this pattern (nothing drawn)
  std::array<overlay::ProjectedOverlay, 2> eyes;  ///< [hal::Eye] projected segments and vertex positions
};

/// What one step() did; valid until the next step().
struct FrameRecord {
  uint32_t sequence = 0;
  uint64_t captureNs = 0;  ///< frame clock
  uint64_t displayNs = 0;  ///< captureNs + displayLatencyNs
  TrackStatus status = TrackStatus::kSearching;
  bool ledHigh = false;
  uint32_t cccs = 0;
  uint32_t matches = 0;
  uint32_t poseFailures = 0;
  uint32_t targetsDropped = 0;         ///< recognised beyond limits::kMaxDrawnTargets: not posed nor drawn this frame
  uint32_t alternatesUsed = 0;         ///< recogniser runners-up posed in place of a match whose pose failed
  uint32_t overlayCappedSegments = 0;  ///< segments not drawn: limits::kMaxRasterColumnsPerEye spent (both eyes)
  uint32_t imuBytes = 0;
  uint32_t imuSamples = 0;  ///< Xbus MTData2 samples decoded this frame (FrameLoop::imuSamples())
  /// Targets drawn this frame without the inertial prediction although it is on, and why the gyro could not say
  /// (the last reason seen); gyro samples refused as out of order, since init.
  uint32_t predictionGaps = 0;
  fusion::GyroGap lastGap = fusion::GyroGap::kNone;
  uint32_t gyroRejected = 0;
  uint64_t frameHash = 0;  ///< FNV-1a 64 of the frame's luma (app/pose_line.hpp), when FrameLoopConfig::hashFrames
  /// targets[0 .. targetCount): this frame's vision poses; then targets[targetCount .. drawnCount()) the
  /// dead-reckoned ones. DrawnTarget holds fixed-capacity vectors and is not copied, so a plain array.
  std::array<DrawnTarget, limits::kMaxDrawnTargets> targets;
  std::size_t targetCount = 0;
  std::size_t deadReckonedCount = 0;
  std::size_t drawnCount() const { return targetCount + deadReckonedCount; }
  /// Dead reckoning: tracks the gyro stopped carrying since init, by reason (fusion::TrackStop); patterns whose
  /// windows this frame came from their gyro-carried pose, and whether one of them was tracked from it alone (a
  /// re-acquisition); hits that were re-acquisitions, since init.
  std::array<uint32_t, 4> trackStops{};
  uint32_t inertialWindowPatterns = 0;
  bool reacquiring = false;
  uint32_t reacquisitions = 0;
  std::array<uint32_t, kStageCount> stageUs{};  ///< profiling clock, microseconds per stage (a fallback frame
                                                ///< adds the tracking attempt's and the full search's times)
  /// ROI tracking: the frame was first processed in windows (trackingAttempted); its targets came from them
  /// (tracked, a hit) or from the full-frame search that followed (a fallback).
  bool trackingAttempted = false;
  bool tracked = false;
  uint32_t roiWindows = 0;  ///< windows of the attempt
  uint32_t roiPixels = 0;   ///< pixels thresholded in them
  bool seeded = false;      ///< a hit of the seeded tier (FrameLoopConfig::roiSeeds): no windows searched
  uint32_t trackingHits = 0, trackingFallbacks = 0;  ///< since init
  uint32_t seededHits = 0;                           ///< of trackingHits, those of the seeded tier, since init
  uint32_t totalUs = 0;
  frontend::FrontEndStats frontEnd;
  /// Recognition and pose as `arreg detect` counts them (target_pipeline.hpp).
  TargetPipelineReport targetReport;
  bool matchesCut = false;  ///< the recogniser's output was full: the best matches were kept
  bool posesCut = false;    ///< matches left unposed: the pose output or the frame budget's attempts were full
  /// Faults that did not stop the frame, counted since init: a status LED or trigger line that could not be set,
  /// a front end that failed (run/component overflow: no CCCs that frame) or was cut short (candidate or output
  /// overflow), tracking windows the windowed front end refused, overlay segments the rasteriser refused, IMU
  /// samples beyond the per-read capacity.
  FrameFaults faults;
};

struct FrameLoopConfig {
  CameraIntrinsics camera;
  const TargetModel* target = nullptr;                ///< not owned; alive while the loop runs
  const overlay::OverlayLibrary* overlays = nullptr;  ///< not owned; models looked up by pattern id
  overlay::StereoCalibration stereo;
  uint64_t displayLatencyNs = 16666667;
  uint64_t lostTimeoutNs = 1000000000;
  uint64_t blinkHalfPeriodNs = 250000000;
  uint32_t cameraTimeoutMs = 200;
  track::PoseFilterParams filter;
  /// ROI tracking mode (track/roi_predictor.hpp, roi_front_end.hpp): once a pattern is registered, the next frame
  /// is searched only in windows around its predicted CCCs, and in full when that does not give every tracked
  /// pattern a pose. The CCCs found in windows are bit-identical to the full-frame ones (under the condition in
  /// roi_front_end.hpp); off: every frame is searched in full.
  bool roiTracking = true;
  /// ROI tracking by seeds (frontend/roi_seeds.hpp): a tracked frame refines each predicted CCC straight from its
  /// prediction (no masks, labelling or pairing) instead of searching the windows; when that does not give every
  /// tracked pattern a pose the full frame is searched (the windows are not tried as well: a fallback then costs
  /// less than the windows' did). The seeded CCCs are as precise as the full frame's, not bit-identical: off (the
  /// windows, bit-exact) for byte-exact comparisons.
  bool roiSeeds = true;
  /// While tracking, every this many frames the full frame is searched anyway, so that a pattern coming into
  /// view next to a tracked one is found (0: never).
  uint32_t fullSearchPeriodFrames = 30;
  track::RoiPredictorParams roi;
  /// What the IMU sends (Xsens MTData2 items); the parser's length table is built from it at init.
  imu::XbusOutputConfig imu;
  /// Draw each pose predicted to display time by the gyro (fusion/gyro_predictor.hpp); off: the pose measured at
  /// capture is drawn, and nothing is dead-reckoned.
  bool inertialPrediction = true;
  /// Dead reckoning's error model and bounds (fusion/inertial_track.hpp).
  fusion::DeadReckoningParams deadReckoning;
  /// Place the tracking windows on each pattern's gyro-carried pose (track/roi_predictor.hpp, PatternHint) rather
  /// than the image-space motion of its last two observations; needs inertialPrediction.
  bool inertialWindows = true;
  /// The gyro's mounting and bias learning (camera-IMU rotation, still threshold).
  fusion::GyroParams<Q32> gyro;
  /// Transfer delay of one IMU message from the sensor to the driver, ns (fusion/imu_clock.hpp).
  uint64_t imuLinkDelayNs = 0;
  /// The frame's time is its exposure's middle: the camera's timestamp less this (a driver that stamps the end of
  /// the frame: half the exposure plus the readout; one that stamps its start: minus half the exposure), ns.
  int64_t exposureMidOffsetNs = 0;
  /// Hash each frame's luma into FrameRecord::frameHash (the board program's pose line; ~1 ns per pixel).
  bool hashFrames = false;
};

/// Parameters of the stage objects, fixed at construction (the stages are built once and not reassigned).
struct StageParams {
  pose::PoseParams pose;
  target::RecogniserParams recogniser;
  overlay::RasterParams raster;
};

class FrameLoop {
 public:
  explicit FrameLoop(const StageParams& params = {});
  FrameLoop(const FrameLoop&) = delete;
  FrameLoop& operator=(const FrameLoop&) = delete;

  /// Init time: validates the configuration, opens every device of `platform`, starts the camera.
  Status<FrameLoopError> init(hal::Platform& platform, const FrameLoopConfig& config);
  /// One frame. kEndOfStream when the camera is exhausted; kCamera / kDisplay are per-frame faults (the loop
  /// can continue). Frame-loop call: no allocation.
  Status<FrameLoopError> step();
  const FrameRecord& last() const { return record_; }
  /// The IMU parser's counters since init (packets accepted, rejections per reason).
  const imu::ImuParserStats& imuStats() const { return imuParser_.stats(); }
  /// The samples decoded during the last step().
  const IVector<imu::ImuSample>& imuSamples() const { return imuSamples_; }
  /// Stops the camera and closes the devices.
  void shutdown();

 private:
  uint64_t profNow() { return platform_->profilingClock.nowNs(); }
  void mark(Stage s, uint64_t& t);
  void setLine(hal::GpioOutput& line, bool high);
  void detect(const hal::CameraFrame& frame);
  /// One frame in tracking mode: prediction from the last poses -> the seeded tier (seededStep), or with roiSeeds
  /// off the windowed front end -> recognition -> pose. True (a hit) when every tracked pattern got a pose; false
  /// leaves no targets (the caller searches the full frame).
  bool trackStep(const hal::CameraFrame& frame, uint64_t& t);
  /// The seeded tier of a tracking attempt: the predicted CCCs refined from their seeds, recognition, pose. True
  /// when every tracked pattern got a pose.
  bool seededStep(const hal::CameraFrame& frame, const vision::Params& params, uint64_t& t);
  /// Counts a tracking attempt's hit or fallback; a fallback leaves no targets and restarts the motion model.
  bool trackOutcome(bool hit);
  /// Every pattern the prediction tracks has a pose this frame.
  bool allTrackedPosed() const;
  void fullStep(const hal::CameraFrame& frame, uint64_t& t);
  void recognise();
  void observeTargets();
  void estimate(bool warm);
  void track();
  void draw();
  void updateStatus();
  void drainImu();
  void predict();
  void addGyroSample(const imu::ImuSample& s);
  /// Every pattern's gyro-carried pose brought to this capture; the windows hinted from it.
  void carryTracks();
  fusion::GyroGap motionToCapture(uint64_t fromNs, fusion::Mat3<Q32>& M);
  void hintWindows(std::size_t pattern, const fusion::InertialTrack& track);
  /// After the vision poses: their tracks restart from them; the others, still carried, become dead-reckoned
  /// targets while their bound allows drawing.
  void followTracks();
  void addDeadReckoned(std::size_t pattern);
  /// A vision pose's own travel to display time, from the last two poses (predict()).
  void predictTravel(DrawnTarget& d);

  hal::Platform* platform_ = nullptr;
  FrameLoopConfig config_;
  frontend::FrontEnd frontEnd_;
  target::Recogniser recogniser_;
  pose::PoseEstimator estimator_;
  overlay::ProjectStage project_;
  overlay::RasterStage raster_;
  std::array<track::PoseFilter, limits::kMaxPatterns> filters_;
  track::RoiPredictor predictor_;
  track::RoiPredictOutput prediction_;
  frontend::RoiFrontEnd roiFrontEnd_;
  frontend::RoiFrontEndStats roiStats_;
  StaticVector<vision::CccCandidate, limits::kMaxRoiWindows> seeds_;  ///< the seeded tier's candidates
  uint32_t framesSinceFullSearch_ = 0;
  uint32_t frontEndWork_ = 0;  ///< this frame's labelling and refinement bounds (the frame budget's pose attempts)
  StaticVector<pose::TargetPose, limits::kMaxDrawnTargets> poses_;
  StaticVector<target::TargetMatch, limits::kMaxDrawnTargets> posedMatches_;  ///< the match of each of poses_
  /// The last detect's poses: a tracked frame's warm starts (PoseParams::warmStart)
  StaticVector<pose::TargetPose, limits::kMaxDrawnTargets> priors_;
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs_;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches_;
  FrameRecord record_;
  bool everRegistered_ = false;
  uint64_t lastRegisteredNs_ = 0;
  std::array<uint8_t, limits::kImuReadChunkBytes> imuBuffer_{};
  imu::ImuParser imuParser_;
  fusion::ImuClock imuClock_;
  fusion::GyroPredictor<Q32> gyro_;
  std::array<fusion::InertialTrack, limits::kMaxPatterns> inertial_{};
  /// The last motionToCapture() span this frame (reset by each drain).
  struct SpanMotion {
    bool valid = false;
    uint64_t fromNs = 0, toNs = 0;
    fusion::Mat3<Q32> M;
    fusion::GyroGap gap = fusion::GyroGap::kNone;
  };
  SpanMotion spanMotion_;
  /// The last drawn capture-time pose of each pattern: the vision track the camera's travel is taken from.
  struct PoseHistory {
    bool valid = false;
    uint64_t captureNs = 0;
    track::PoseQ32 pose;
  };
  std::array<PoseHistory, limits::kMaxPatterns> history_{};
  /// An older pose than this (6 frames at 60 Hz) says nothing about the camera's travel now.
  static constexpr uint64_t kMaxTravelIntervalNs = 100000000;
  StaticVector<imu::ImuSample, limits::kMaxImuSamplesPerRead> imuSamples_;
  uint32_t imuOverruns_ = 0;  ///< the link's overrun count at the last drain: a change means bytes were lost
};

}  // namespace arreg::app
