#include "track/roi_predictor.hpp"

#include <algorithm>

namespace arreg::track {
namespace {

constexpr int kTile = limits::kThresholdTilePx;

/// Q32 px to Q16 px (raw int64), rounded to nearest.
int64_t toQ16(Q32 v) { return int64_t(v.convert<16, int32_t>().raw()); }

int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/// The window of centre (cx, cy) +- half (Q16 px): its search box the pixels that square reaches, the window the
/// tiles the box reaches, both clipped to the frame; false when the square +- `extent` (<= half) leaves the frame.
bool windowAround(int64_t cx, int64_t cy, int64_t half, int64_t extent, int width, int height, RoiWindow& w) {
  w.bx0 = int(std::max<int64_t>(0, floorDiv(cx - half, 65536)));
  w.by0 = int(std::max<int64_t>(0, floorDiv(cy - half, 65536)));
  w.bx1 = int(std::min<int64_t>(width, floorDiv(cx + half, 65536) + 1));
  w.by1 = int(std::min<int64_t>(height, floorDiv(cy + half, 65536) + 1));
  w.x0 = w.bx0 / kTile * kTile;
  w.y0 = w.by0 / kTile * kTile;
  w.x1 = std::min(width, (w.bx1 + kTile - 1) / kTile * kTile);
  w.y1 = std::min(height, (w.by1 + kTile - 1) / kTile * kTile);
  w.expectedCccs = 1;
  // the whole predicted extent must be inside the frame: a ring cut by the frame edge is never found
  return cx - extent >= 0 && cy - extent >= 0 && cx + extent < (int64_t(width - 1) << 16) &&
         cy + extent < (int64_t(height - 1) << 16);
}

bool overlapsOrTouches(const RoiWindow& a, const RoiWindow& b) {
  return a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1;
}

bool overlaps(const RoiWindow& a, const RoiWindow& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

/// Two windows become one when they share pixels, or when they touch and their bounding rectangle stays within
/// kMaxRoiWindowPx (windows that only touch are disjoint: kept apart, neither is too large).
bool shouldMerge(const RoiWindow& a, const RoiWindow& b) {
  if (!overlapsOrTouches(a, b)) return false;
  if (overlaps(a, b)) return true;
  const int w = std::max(a.x1, b.x1) - std::min(a.x0, b.x0), h = std::max(a.y1, b.y1) - std::min(a.y0, b.y0);
  return w <= limits::kMaxRoiWindowPx && h <= limits::kMaxRoiWindowPx;
}

}  // namespace

void RoiPredictor::reset() { history_ = {}; }

void RoiPredictor::observe(const PatternObservation& o) {
  if (o.patternIndex >= history_.size()) return;
  History& h = history_[o.patternIndex];
  if (h.seen) return;  // one observation per pattern and frame (the recogniser reports each pattern once)
  if (h.count > 0 && !h.restart && o.captureNs > h.last.captureNs) {
    h.prev = h.last;
    h.count = 2;
  } else {
    h.count = 1;
  }
  h.last = o;
  h.seen = true;
  h.restart = false;
}

void RoiPredictor::forgetMotion() {
  for (History& h : history_) h.restart = true;
}

void RoiPredictor::endFrame(uint64_t /*captureNs*/) {
  for (History& h : history_) {
    if (!h.seen) h.count = 0;
    h.seen = false;
  }
}

void RoiPredictor::hint(const PatternHint& h) {
  if (h.patternIndex >= history_.size()) return;
  history_[h.patternIndex].hint = h;
  history_[h.patternIndex].hinted = true;
}

bool RoiPredictor::tracking() const {
  return std::any_of(history_.begin(), history_.end(), [](const History& h) { return h.count > 0 || h.hinted; });
}

bool RoiPredictor::addWindow(int64_t x, int64_t y, int64_t half, int64_t extent, const RoiPredictInput& in,
                             RoiPredictOutput& out) {
  RoiWindow w;
  if (!windowAround(x, y, half, extent, in.frameWidth, in.frameHeight, w)) {
    ++stats_.outOfFrame;
    return false;
  }
  if (!out.windows.push_back(w)) {
    ++stats_.tooManyWindows;
    return false;
  }
  return true;
}

/// Windows of one pattern's five CCCs appended to out.windows; its predicted centres into out.predictedPx[slot].
bool RoiPredictor::predictPattern(const History& h, const RoiPredictInput& in, RoiPredictOutput& out,
                                  std::size_t slot) {
  const PatternObservation& a = h.last;
  const bool two = h.count == 2 && a.captureNs > h.prev.captureNs;
  // time ratio (t - t1) / (t1 - t0), Q16, clamped to [0, 4]
  int64_t ratio = 0;
  if (two && in.captureNs > a.captureNs) {
    const uint64_t num = in.captureNs - a.captureNs, den = a.captureNs - h.prev.captureNs;
    ratio = num >= 4 * den ? int64_t(4) << 16 : int64_t((num << 16) / den);
  }
  for (std::size_t i = 0; i < 5; ++i) {
    const int64_t x1 = toQ16(a.pointsPx[i].x), y1 = toQ16(a.pointsPx[i].y);
    int64_t dx = 0, dy = 0, dr = 0;
    if (two) {
      dx = ((x1 - toQ16(h.prev.pointsPx[i].x)) * ratio) >> 16;
      dy = ((y1 - toQ16(h.prev.pointsPx[i].y)) * ratio) >> 16;
      dr = std::max<int64_t>(0, ((int64_t(a.outerRadiusPx[i].raw()) - h.prev.outerRadiusPx[i].raw()) * ratio) >> 16);
    }
    const int64_t r2 = int64_t(a.outerRadiusPx[i].raw()) + dr;
    int64_t half = ((r2 * params_.radiusFactor.raw()) >> 16) + params_.marginPx.raw() +
                   ((std::max(std::abs(dx), std::abs(dy)) * params_.motionMarginRel.raw()) >> 16);
    if (!two) half += params_.firstMarginPx.raw();
    out.predictedPx[slot][i] = {Q32::fromRaw((x1 + dx) * 65536), Q32::fromRaw((y1 + dy) * 65536)};
    out.predictedRadiusPx[slot][i] = Q16::fromRaw(int32_t(r2));
    if (!addWindow(x1 + dx, y1 + dy, half, half, in, out)) return false;
  }
  return true;
}

/// The hint's windows: centred on its points, half = radiusFactor x r + marginPx + its (capped) uncertainty; in
/// the frame when the ring's extent (radiusFactor x r) is: the margins say where to look, not how large it is.
bool RoiPredictor::predictHinted(const PatternHint& h, const RoiPredictInput& in, RoiPredictOutput& out,
                                 std::size_t slot) {
  for (std::size_t i = 0; i < 5; ++i) {
    const int64_t x = toQ16(h.pointsPx[i].x), y = toQ16(h.pointsPx[i].y);
    const int64_t r = h.outerRadiusPx[i].raw();
    const int64_t extent = (r * params_.radiusFactor.raw()) >> 16;
    const int64_t half =
        extent + params_.marginPx.raw() + std::min(h.uncertaintyPx.raw(), params_.maxHintMarginPx.raw());
    out.predictedPx[slot][i] = h.pointsPx[i];
    out.predictedRadiusPx[slot][i] = h.outerRadiusPx[i];
    if (!addWindow(x, y, half, extent, in, out)) return false;
  }
  return true;
}

/// Merges overlapping (or touching, see shouldMerge) windows into their bounding rectangles until no two overlap.
void RoiPredictor::mergeWindows(IVector<RoiWindow>& w) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < w.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < w.size() && !merged; ++j) {
        if (!shouldMerge(w[i], w[j])) continue;
        const RoiWindow a = w[i].searchBox(), b = w[j].searchBox();
        w[i] = RoiWindow{std::min(w[i].x0, w[j].x0),
                         std::min(w[i].y0, w[j].y0),
                         std::max(w[i].x1, w[j].x1),
                         std::max(w[i].y1, w[j].y1),
                         uint8_t(w[i].expectedCccs + w[j].expectedCccs),
                         std::min(a.x0, b.x0),
                         std::min(a.y0, b.y0),
                         std::max(a.x1, b.x1),
                         std::max(a.y1, b.y1)};
        w[j] = w[w.size() - 1];
        w.pop_back();
        merged = true;
      }
    }
  }
}

Status<RoiError> RoiPredictor::predictOne(std::size_t p, const RoiPredictInput& in, RoiPredictOutput& out) {
  const History& h = history_[p];
  const bool observed = h.count > 0 && in.captureNs - h.last.captureNs <= params_.maxAgeNs;
  if (!observed && !h.hinted) return Status<RoiError>::ok();
  if (!out.patterns.push_back(uint8_t(p))) {
    ++stats_.tooManyPatterns;
    return RoiError::kTooManyPatterns;
  }
  const std::size_t slot = out.patterns.size() - 1, windowsBefore = out.windows.size();
  if (h.hinted ? predictHinted(h.hint, in, out, slot) : predictPattern(h, in, out, slot)) {
    out.hinted = uint8_t(out.hinted + (h.hinted ? 1 : 0));
    out.reacquiring = out.reacquiring || !observed;
    return Status<RoiError>::ok();
  }
  if (out.windows.overflowCount() != 0) return RoiError::kTooManyWindows;
  if (observed) return RoiError::kOutOfFrame;
  // a pattern held by its hint alone, not (wholly) in view: not tracked this frame
  while (out.windows.size() > windowsBefore) out.windows.pop_back();
  out.patterns.pop_back();
  return Status<RoiError>::ok();
}

Status<RoiError> RoiPredictor::run(const RoiPredictInput& in, RoiPredictOutput& out) {
  out.windows.clear();
  out.windows.resetOverflow();
  out.patterns.clear();
  out.reacquiring = false;
  out.hinted = 0;
  const Status<RoiError> s = predictAll(in, out);
  for (History& h : history_) h.hinted = false;
  if (!s) out.windows.clear();
  return s;
}

Status<RoiError> RoiPredictor::predictAll(const RoiPredictInput& in, RoiPredictOutput& out) {
  if (in.frameWidth <= 0 || in.frameHeight <= 0 || in.frameWidth > limits::kMaxFrameWidth ||
      in.frameHeight > limits::kMaxFrameHeight)
    return RoiError::kBadInput;
  for (std::size_t p = 0; p < history_.size(); ++p) {
    const Status<RoiError> s = predictOne(p, in, out);
    if (!s) return s;
  }
  if (out.patterns.empty()) return RoiError::kNothingTracked;
  mergeWindows(out.windows);
  for (const RoiWindow& w : out.windows) {
    if (w.width() > limits::kMaxRoiWindowPx || w.height() > limits::kMaxRoiWindowPx) {
      ++stats_.windowTooLarge;
      return RoiError::kWindowTooLarge;
    }
  }
  return Status<RoiError>::ok();
}

}  // namespace arreg::track
