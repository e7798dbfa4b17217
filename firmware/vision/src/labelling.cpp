#include "vision/labelling.hpp"

#include <algorithm>
#include <array>

namespace arreg::vision {
namespace {

/// Prefix sums over the columns, so a run's x moments are two table reads instead of a cubic with a division:
/// sum of x over [a, b) = kSumX[b] - kSumX[a], of x^2 = kSumXX[b] - kSumXX[a]. 2 x 1281 int64 (20 KB), built at
/// compile time.
struct ColumnSums {
  std::array<int64_t, limits::kMaxFrameWidth + 1> x{}, xx{};
  constexpr ColumnSums() {
    for (int64_t t = 1; t <= limits::kMaxFrameWidth; ++t) {
      x[std::size_t(t)] = x[std::size_t(t - 1)] + (t - 1);
      xx[std::size_t(t)] = xx[std::size_t(t - 1)] + (t - 1) * (t - 1);
    }
  }
};
constexpr ColumnSums kColumnSums{};

/// Adds run r to its provisional component. Runs reach a label in raster order, so the label's minY is its
/// first run's (set when it opened) and its maxY is the current row.
inline void addRun(Component& c, const Run& r, int width, uint8_t edgeRow) {
  const int64_t a = r.x0, b = r.x1, y = r.y, n = b - a;
  const int64_t sx = kColumnSums.x[r.x1] - kColumnSums.x[r.x0];
  c.area += n;
  c.sumX += sx;
  c.sumY += n * y;
  c.sumXX += kColumnSums.xx[r.x1] - kColumnSums.xx[r.x0];
  c.sumXY += sx * y;
  c.sumYY += n * y * y;
  c.minX = std::min<int16_t>(c.minX, int16_t(a));
  c.maxX = std::max<int16_t>(c.maxX, int16_t(b - 1));
  c.maxY = int16_t(y);
  // bitwise, not ||: one unpredictable branch per run less
  c.touchesBorder |= uint8_t((a == 0) | (b == width) | edgeRow);
}

void mergeInto(Component& dst, const Component& src) {
  dst.area += src.area;
  dst.sumX += src.sumX;
  dst.sumY += src.sumY;
  dst.sumXX += src.sumXX;
  dst.sumXY += src.sumXY;
  dst.sumYY += src.sumYY;
  dst.minX = std::min(dst.minX, src.minX);
  dst.maxX = std::max(dst.maxX, src.maxX);
  dst.minY = std::min(dst.minY, src.minY);
  dst.maxY = std::max(dst.maxY, src.maxY);
  dst.touchesBorder = uint8_t(dst.touchesBorder | src.touchesBorder);
}

/// The labelling of one mask over raw pointers into the output's storage (the IVector bookkeeping, re-read after
/// every store through a uint8_t member, cost a third of the stage); sizes are committed once at the end.
class RowLabeller {
 public:
  RowLabeller(LabellingOutput& out, int width, int height)
      : runs_(out.runs.data()),
        comps_(out.components.data()),
        parent_(out.parent.data()),
        runCap_(uint32_t(out.runs.capacity())),
        compCap_(uint32_t(std::min(out.components.capacity(), out.parent.capacity()))),
        width_(width),
        height_(height) {}

  /// Appends run [x0, x1) of row y and links it to the row above ([prevBegin, prevEnd) of the runs).
  [[gnu::always_inline]] bool emit(int x0, int x1, int y, uint8_t white, uint32_t prevEnd, uint32_t rowBegin) {
    if (nRuns_ == runCap_) {
      overflow_ = VisionError::kRunOverflow;
      return false;
    }
    uint32_t label = kNoComponent;
    // 6-connectivity: the row above touches [x0, x1] (one pixel to the right included)
    // the row above (if any) ends with a run whose x1 is the width > x0, so this scan stops inside it
    if (j_ < prevEnd) {
      while (runs_[j_].x1 <= x0) ++j_;
    }
    // colours alternate along a row, so the same-colour runs above are every other one from the first: no
    // per-run colour test (a branch the predictor missed on one run in three)
    uint32_t k = j_ < prevEnd ? j_ + uint32_t(runs_[j_].white ^ white) : prevEnd;
    for (; k < prevEnd && runs_[k].x0 <= x1; k += 2) {
      label = label == kNoComponent ? findRoot(runs_[k].label) : unite(label, runs_[k].label);
    }
    if (label == kNoComponent && !open(x0, y, white, rowBegin, label)) return false;
    Run& r = runs_[nRuns_++];
    r.x0 = uint16_t(x0);
    r.x1 = uint16_t(x1);
    r.y = uint16_t(y);
    r.white = white;
    r.reserved = 0;
    r.label = label;
    addRun(comps_[label], r, width_, edgeRow_);
    return true;
  }
  void startRow(uint32_t prevBegin, int y) {
    j_ = prevBegin;
    edgeRow_ = uint8_t(y == 0 || y == height_ - 1);
  }
  uint32_t runCount() const { return nRuns_; }
  VisionError overflow() const { return overflow_; }
  /// Sets the output's sizes (and, after an overflow, counts the refused element in its IVector).
  void commit(LabellingOutput& out) const {
    out.runs.commitSize(nRuns_);
    out.components.commitSize(nComps_);
    out.parent.commitSize(nComps_);
    if (overflow_ == VisionError::kRunOverflow) (void)out.runs.push_back(Run{});
    if (overflow_ == VisionError::kComponentOverflow) (void)out.components.emplaceDefault();
  }

 private:
  uint32_t findRoot(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving keeps parent[x] < x
      x = parent_[x];
    }
    return x;
  }
  /// Joins the sets of a and b; the lower root wins so roots stay the first label in raster order.
  uint32_t unite(uint32_t a, uint32_t b) {
    const uint32_t ra = findRoot(a), rb = findRoot(b);
    if (ra < rb) parent_[rb] = ra;
    if (rb < ra) parent_[ra] = rb;
    return std::min(ra, rb);
  }
  bool open(int x0, int y, uint8_t white, uint32_t rowBegin, uint32_t& label) {
    if (nComps_ == compCap_) {
      overflow_ = VisionError::kComponentOverflow;
      return false;
    }
    label = nComps_++;
    parent_[label] = label;
    Component& c = comps_[label];
    c = Component{};
    c.white = white;
    c.minX = c.maxX = int16_t(x0);
    c.minY = c.maxY = int16_t(y);
    // the run left of this one (same row) surrounds the new region; provisional label, resolved at the end
    c.enclosing = nRuns_ > rowBegin ? runs_[nRuns_ - 1].label : kNoComponent;
    return true;
  }

  Run* runs_;
  Component* comps_;
  uint32_t* parent_;
  uint32_t runCap_, compCap_;
  uint32_t nRuns_ = 0, nComps_ = 0;
  int width_, height_;
  uint32_t j_ = 0;
  uint8_t edgeRow_ = 0;  ///< the current row is the first or the last
  VisionError overflow_ = VisionError::kBadInput;
};

/// Folds every provisional label into its root and numbers the roots 0..n-1; afterwards parent[label] is the
/// label's component index. parent[i] < i for non-roots, so one increasing pass suffices.
void compact(LabellingOutput& out) {
  IVector<uint32_t>& parent = out.parent;
  IVector<Component>& comps = out.components;
  const std::size_t n = comps.size();
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (parent[i] == i) {
      comps[k] = comps[i];
      parent[i] = uint32_t(k++);
    } else {
      const uint32_t ci = parent[parent[i]];
      parent[i] = ci;
      mergeInto(comps[ci], comps[i]);
    }
  }
  comps.truncate(k);
  for (std::size_t c = 0; c < k; ++c) {
    if (comps[c].enclosing != kNoComponent) comps[c].enclosing = parent[comps[c].enclosing];
  }
  for (Run& r : out.runs) r.label = parent[r.label];
}

/// The output after an overflow in row y: what was labelled, the overflow counted; unusable for pairing.
VisionError finish(const RowLabeller& labeller, LabellingOutput& out, int y) {
  out.rowStart.commitSize(std::size_t(y) + 1);
  labeller.commit(out);
  return labeller.overflow();
}

}  // namespace

Status<VisionError> run(const LabellingInput& in, LabellingOutput& out) {
  if (in.mask == nullptr || in.mask->width() <= 0 || in.mask->height() <= 0) return VisionError::kBadInput;
  const PackedMask& m = *in.mask;
  out.runs.clear();
  out.rowStart.clear();
  out.components.clear();
  out.parent.clear();
  RowLabeller labeller(out, m.width(), m.height());
  const int words = m.wordsPerRow();
  const uint64_t lastMask = m.lastWordMask();
  uint32_t prevEnd = 0;
  uint32_t* rowStart = out.rowStart.data();  // capacity kMaxFrameHeight + 1 >= height + 1
  for (int y = 0; y < m.height(); ++y) {
    const uint64_t* w = m.row(y);
    const uint32_t rowBegin = labeller.runCount();
    rowStart[y] = rowBegin;
    labeller.startRow(y > 0 ? rowStart[y - 1] : 0, y);
    uint8_t white = uint8_t(w[0] & 1u);
    int start = 0;
    uint64_t carry = w[0] & 1u;  // pixel "left of x = 0" equals pixel 0: no transition there
    for (int k = 0; k < words; ++k) {
      uint64_t t = w[k] ^ ((w[k] << 1) | carry);
      carry = w[k] >> 63;
      if (k + 1 == words) t &= lastMask;
      while (t != 0) {
        const int x = k * 64 + __builtin_ctzll(t);
        t &= t - 1;
        if (!labeller.emit(start, x, y, white, prevEnd, rowBegin)) return finish(labeller, out, y);
        white ^= 1u;
        start = x;
      }
    }
    if (!labeller.emit(start, m.width(), y, white, prevEnd, rowBegin)) return finish(labeller, out, y);
    prevEnd = labeller.runCount();
  }
  rowStart[m.height()] = labeller.runCount();
  out.rowStart.commitSize(std::size_t(m.height()) + 1);
  labeller.commit(out);
  compact(out);
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
