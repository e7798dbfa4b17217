#pragma once
/// @file roi_windows.hpp
/// What the front end's tracking modes search: the windows (roi_front_end.hpp) and the predicted CCCs (the seeds,
/// roi_seeds.hpp) of the tracked patterns. track::RoiPredictor fills them in; the front end only reads them.
#include <array>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/geometry.hpp"
#include "core/limits.hpp"
#include "core/static_vector.hpp"

namespace arreg::frontend {

enum class RoiError : uint8_t {
  kNothingTracked,   ///< no pattern registered in the last frame: search the full frame
  kTooManyPatterns,  ///< more registered patterns than kMaxTrackedPatterns (counted)
  kOutOfFrame,       ///< a predicted CCC window lies outside the frame: the target is leaving the view
  kWindowTooLarge,   ///< a (merged) window exceeds kMaxRoiWindowPx
  kTooManyWindows,   ///< more than kMaxRoiWindows windows (cannot happen with the limits as derived)
  kBadInput,         ///< frame size outside the limits, a window not on the tile grid
  kUnsupported,      ///< the front end's parameters are not supported in windows (morphology on)
};

/// A frame rectangle [x0, x1) x [y0, y1), px; its edges on the threshold tile grid or on the frame edge. The CCCs
/// are searched in its box [bx0, bx1) x [by0, by1) inside it (tile rounding makes a window up to twice the area of
/// its box); an empty box (bx1 <= bx0 or by1 <= by0) means the whole window.
struct RoiWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  uint8_t expectedCccs = 0;  ///< predicted CCCs inside (merged windows add up)
  int bx0 = 0, by0 = 0, bx1 = 0, by1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool hasBox() const { return bx1 > bx0 && by1 > by0; }
  /// The search box, the whole window when none is set.
  RoiWindow searchBox() const {
    return hasBox() ? RoiWindow{bx0, by0, bx1, by1, expectedCccs} : RoiWindow{x0, y0, x1, y1, expectedCccs};
  }
};

struct RoiPredictOutput {
  StaticVector<RoiWindow, limits::kMaxRoiWindows> windows;
  StaticVector<uint8_t, limits::kMaxTrackedPatterns> patterns;  ///< pattern indices the windows should show
  /// Predicted centres (Q16 px) per tracked pattern, in the order of `patterns` (the seeds of roi_seeds.hpp, tests).
  std::array<std::array<Point2, 5>, limits::kMaxTrackedPatterns> predictedPx{};
  /// Predicted ring radii (px), the same order (the seeds of roi_seeds.hpp).
  std::array<std::array<Q16, 5>, limits::kMaxTrackedPatterns> predictedRadiusPx{};
  /// Some pattern is tracked from its inertial hint alone (track/roi_predictor.hpp): a re-acquisition.
  bool reacquiring = false;
  /// Patterns whose windows the inertial hints placed.
  uint8_t hinted = 0;
};

}  // namespace arreg::frontend
