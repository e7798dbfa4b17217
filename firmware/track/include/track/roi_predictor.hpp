#pragma once
/// @file roi_predictor.hpp
/// ROI tracking, prediction stage: from the last one or two observations of each registered pattern (its five CCC
/// centres and ring radii in the image), predict where its CCCs are in the next frame and cut the frame into
/// windows around them.
///
/// Motion model: constant velocity of each CCC centre in the image. With two observations at t0 < t1 the centre
/// at t is p1 + (p1 - p0) (t - t1) / (t1 - t0) (the time ratio clamped to [0, 4], so a dropped or duplicated frame
/// is handled); with one it is p1. The ring radius is extrapolated the same way (never below the last one).
/// Window of one CCC: predicted centre +- half, half = radiusFactor x r2 + marginPx + motionMarginRel x |p - p1|
/// (+ firstMarginPx with a single observation), |.| the larger coordinate difference: that square, rounded
/// outwards to whole pixels and clipped to the frame, is the window's search box (where the front end labels);
/// rounded outwards to the threshold tile grid (limits::kThresholdTilePx), the window (whose tiles set the box's
/// thresholds). Windows that overlap, or touch with a bounding rectangle within kMaxRoiWindowPx, are merged into
/// that rectangle, and their boxes into theirs, until none overlap, so every pixel is searched once.
///
/// Inertial hints (hint()): where the gyro-carried pose of a pattern (fusion/inertial_track.hpp) projects its
/// CCCs in this frame. A hinted pattern's windows are centred on the hint instead of the image-space motion, with
/// half = radiusFactor x r + marginPx + the hint's uncertainty: during a fast turn the gyro knows the image motion
/// better than the last two frames do. The uncertainty is capped at maxHintMarginPx. A hinted pattern no longer tracked in the image (its target left the view
/// or was missed, and dead reckoning kept its pose) is tracked again from the hint alone, so re-acquisition needs
/// no full-frame search; such a pattern whose windows leave the frame is left out instead of failing the frame.
/// Hints hold for the next run() only.
///
/// Capacities (limits.hpp): at most kMaxTrackedPatterns patterns, kMaxRoiWindows windows, each at most
/// kMaxRoiWindowPx on a side. Beyond them the prediction fails with an error (counted); the caller then searches
/// the full frame, so the windows never cost more than the derived worst case.
/// Integer arithmetic only (centres in Q16 px). Lifecycle: construct once; observe() for each pattern registered
/// in a frame, then endFrame(); run() predicts the next frame. All calls are frame-loop calls, no allocation.
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "frontend/roi_windows.hpp"

namespace arreg::track {

using frontend::RoiError;
using frontend::RoiPredictOutput;
using frontend::RoiWindow;

/// One observation of a registered pattern: its five CCC centres (P0..P4) and outer ring radii at capture time.
struct PatternObservation {
  uint8_t patternIndex = 0;            ///< index into TargetModel::patterns
  uint64_t captureNs = 0;              ///< frame clock
  std::array<Point2, 5> pointsPx{};    ///< px, Q32 (the recogniser's match)
  std::array<Q16, 5> outerRadiusPx{};  ///< px
};

/// A pattern's CCCs as its gyro-carried pose projects them into the frame being predicted.
struct PatternHint {
  uint8_t patternIndex = 0;
  std::array<Point2, 5> pointsPx{};    ///< P0..P4, px
  std::array<Q16, 5> outerRadiusPx{};  ///< px
  Q16 uncertaintyPx;                   ///< the carried pose's error bound, camera px, added to each window's half
};

struct RoiPredictorParams {
  Q16 radiusFactor = Q16::fromRatio(5, 4);     ///< ring extent over the reported mean outer radius (tilt, blur)
  Q16 marginPx = Q16::fromInt(4);              ///< prediction error of a steady motion (acceleration ~2 px/frame^2)
  Q16 motionMarginRel = Q16::fromRatio(1, 4);  ///< extra margin per px of predicted displacement
  Q16 firstMarginPx = Q16::fromInt(16);        ///< extra margin with one observation (velocity unknown)
  uint64_t maxAgeNs = 100000000;               ///< an observation older than this (6 frames at 60 Hz) is not used
  /// A hint's uncertainty is added up to this much: dead reckoning's bound is an upper estimate (its error is a
  /// few px when the target comes back), and wider windows would merge past kMaxRoiWindowPx. A hint further off
  /// than this fails its tracking attempt, and the full search that follows finds the target (counted).
  Q16 maxHintMarginPx = Q16::fromInt(8);
};

struct RoiPredictInput {
  uint64_t captureNs = 0;  ///< the frame to predict
  int frameWidth = 0, frameHeight = 0;
};

/// Counters since construction, one per failure reason.
struct RoiPredictorStats {
  uint32_t tooManyPatterns = 0, outOfFrame = 0, windowTooLarge = 0, tooManyWindows = 0;
};

class RoiPredictor {
 public:
  explicit RoiPredictor(const RoiPredictorParams& params = {}) : params_(params) {}

  /// Forgets every pattern (after init, or when tracking is switched off).
  void reset();
  /// Records pattern `o.patternIndex` as registered in the frame of `o.captureNs` (one call per pose).
  void observe(const PatternObservation& o);
  /// After a failed tracking attempt: the next observation of each pattern starts its motion afresh (a velocity
  /// across the jump that defeated the windows would send the next windows further off).
  void forgetMotion();
  /// Ends the frame at `captureNs`: a pattern not observed in it loses its history (its track is lost).
  void endFrame(uint64_t captureNs);
  /// Places pattern `h.patternIndex`'s windows of the next run() on `h` (see the file comment).
  void hint(const PatternHint& h);
  /// True when some pattern has an observation or a hint to predict from.
  bool tracking() const;

  /// Windows for the frame at `in.captureNs`. Errors: see RoiError (`out` then holds no windows).
  Status<RoiError> run(const RoiPredictInput& in, RoiPredictOutput& out);
  const RoiPredictorStats& stats() const { return stats_; }

 private:
  struct History {
    uint8_t count = 0;     ///< 0, 1 or 2 observations
    bool seen = false;     ///< observed in the current frame
    bool restart = false;  ///< the next observation replaces the history (forgetMotion)
    bool hinted = false;   ///< `hint` holds for the next run()
    PatternObservation last, prev;
    PatternHint hint;
  };
  bool predictPattern(const History& h, const RoiPredictInput& in, RoiPredictOutput& out, std::size_t slot);
  bool predictHinted(const PatternHint& h, const RoiPredictInput& in, RoiPredictOutput& out, std::size_t slot);
  /// The window of one predicted CCC appended to out.windows (centre, half side Q16 px); false when the square of
  /// half side `extent` around the centre leaves the frame.
  bool addWindow(int64_t x, int64_t y, int64_t half, int64_t extent, const RoiPredictInput& in, RoiPredictOutput& out);
  /// One pattern's windows (the hint's or the motion model's); a hint-only pattern whose windows leave the frame
  /// is taken back out (true, nothing added).
  Status<RoiError> predictOne(std::size_t p, const RoiPredictInput& in, RoiPredictOutput& out);
  Status<RoiError> predictAll(const RoiPredictInput& in, RoiPredictOutput& out);
  static void mergeWindows(IVector<RoiWindow>& w);

  RoiPredictorParams params_;
  RoiPredictorStats stats_;
  std::array<History, limits::kMaxPatterns> history_{};
};

}  // namespace arreg::track
