#include "vision/labelling.hpp"

#include <algorithm>
#include <array>
#include <bit>

namespace arreg::vision {
namespace {

/// Prefix sums over the columns, so a run's x moments are two table reads instead of a cubic with a division:
/// sum of x over [a, b) = x[b] - x[a], of x^2 = xx[b] - xx[a]. 2 x 1281 int64 (20 KB), built at compile time.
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

/// Adds run [x0, x1) of row y to provisional label c. Runs reach a label in raster order, so its minY (set when it
/// opened) is final and its maxY is the current row. While labelling, maxX is exclusive (the largest x1; compact()
/// makes it inclusive). touchesBorder is left to compact(): it follows from the box.
[[gnu::always_inline]] inline void addRun(Component& c, uint32_t x0, uint32_t x1, int16_t y) {
  c.area += int32_t(x1 - x0);
  // branch-free: a blob's edge moves on about every other row; in int32, so no register copies for the 16-bit cmov
  c.minX = int16_t(std::min(int32_t(c.minX), int32_t(x0)));
  c.maxX = int16_t(std::max(int32_t(c.maxX), int32_t(x1)));
  c.maxY = y;
}

void mergeInto(Component& dst, const Component& src) {
  dst.area += src.area;
  dst.minX = std::min(dst.minX, src.minX);
  dst.maxX = std::max(dst.maxX, src.maxX);
  dst.minY = std::min(dst.minY, src.minY);
  dst.maxY = std::max(dst.maxY, src.maxY);
}

/// Where the runs of one row start: edge[0] = 0, edge[j] = the j-th colour change, edge[m] = width for a row of
/// m runs; then two entries past any column (kNoEdge) so that the row, as the row above of the next one, needs no
/// bounds check: kMaxFrameWidth + 3 entries a row.
constexpr uint32_t kNoEdge = 0xFFFFFFFFu;
constexpr std::size_t kRowEdges = limits::kMaxFrameWidth + 3;
static_assert(2 * kRowEdges <= std::tuple_size_v<decltype(LabellingOutput::rowEdges)>);

/// Appends base + i for every set bit i of t (the colour changes of one mask word).
[[gnu::always_inline]] inline uint32_t* appendEdges(uint64_t t, uint32_t base, uint32_t* p) {
  for (; t != 0; t &= t - 1) *p++ = base + uint32_t(__builtin_ctzll(t));
  return p;
}

/// Fills `e` for one mask row of `words` words (the last one masked by lastMask); returns its number of runs m.
/// Two words in three hold no colour change on typical frames: a word equal to `fill` (64 copies of the pixel
/// before it) is skipped with one compare.
[[gnu::always_inline]] inline uint32_t findEdges(const uint64_t* w, int words, uint64_t lastMask, int width,
                                                 uint32_t* e) {
  e[0] = 0;
  uint32_t* p = e + 1;
  uint64_t fill = 0 - (w[0] & 1u);  // the pixel "left of x = 0" equals pixel 0: no change there
  const std::size_t last = std::size_t(words) - 1;
  for (std::size_t i = 0; i < last; ++i) {
    const uint64_t v = w[i];
    if (v == fill) continue;
    // (v << 1) - fill shifts in the previous pixel: fill is 0 or ~0
    p = appendEdges(v ^ ((v << 1) - fill), uint32_t(i * 64), p);
    fill = uint64_t(int64_t(v) >> 63);
  }
  p = appendEdges((w[last] ^ ((w[last] << 1) - fill)) & lastMask, uint32_t(last * 64), p);
  *p = uint32_t(width);
  return uint32_t(p - e);
}

/// The labelling of one mask over raw pointers into the output's storage (the IVector bookkeeping, re-read after
/// every store through a uint8_t member, cost a third of the stage); sizes are committed once at the end. The
/// per-run state lives in locals of labelRuns() so that stores into the runs and components cannot alias it.
class Labeller {
 public:
  Labeller(LabellingOutput& out, const PackedMask& m, uint32_t maxRuns)
      : runs_(out.runs.data()),
        comps_(out.components.data()),
        parent_(out.labelComponent.data()),
        edges_(out.rowEdges.data()),
        joins_(out.rowJoins.data()),
        runCap_(std::min(uint32_t(out.runs.capacity()), maxRuns)),
        compCap_(uint32_t(std::min(out.components.capacity(), out.labelComponent.capacity()))),
        mask_(m),
        lastMask_(m.lastWordMask()) {
    // the "row above" row 0: no run, only kNoEdge, wide enough for the search index to count down from width + 1
    std::fill(edges_ + kRowEdges, edges_ + 2 * kRowEdges, kNoEdge);
  }

  /// Labels row y against the row above (its runs start at prevBegin); false on an overflow.
  bool row(int y, uint32_t prevBegin);
  uint32_t runCount() const { return nRuns_; }
  VisionError overflow() const { return overflow_; }
  /// Sets the output's sizes (and, after an overflow, counts the refused element in its IVector).
  void commit(LabellingOutput& out) const {
    out.runs.commitSize(nRuns_);
    out.components.commitSize(nComps_);
    out.labelComponent.commitSize(nComps_);
    if (overflow_ == VisionError::kRunOverflow) out.runs.countOverflow();  // kMaxRuns or the caller's budget
    if (overflow_ == VisionError::kComponentOverflow) (void)out.components.emplaceDefault();
  }

 private:
  /// Where one row's runs are read and written.
  struct RowRefs {
    const uint32_t* edges;  ///< this row's edges
    const uint32_t* above;  ///< the row above's edges (x0 of its runs, then kNoEdge)
    const Run* up;          ///< the row above's runs
    Run* out;               ///< this row's runs
    int y;
    uint8_t white0;  ///< colour of the row's first run
  };
  uint32_t labelRuns(const RowRefs& r, uint32_t count, std::size_t k);
  uint32_t scanRow(const RowRefs& r, uint32_t* e, const uint64_t* w, std::size_t k);
  /// Unites the label pairs labelRuns() left in joins_ .. end.
  void uniteJoins(const uint32_t* end) {
    if (end != joins_) uniteJoinsOf(end);  // most rows of small windows join nothing: no call
  }
  [[gnu::noinline]] void uniteJoinsOf(const uint32_t* end) {
    for (const uint32_t* j = joins_; j != end; j += 2) (void)unite(j[0], j[1]);
  }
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
  /// A new label for run [x0, x1) of the row, which touches no run of its colour above; its sums start from this
  /// run. `left` is the label of the run left of it (kNoComponent at x0 = 0): the region around the new one, its
  /// `enclosing` (resolved to a component at the end). The caller checked the capacity (nComps_ < compCap_).
  [[gnu::always_inline]] uint32_t open(uint32_t x0, uint32_t x1, int16_t y, uint32_t left, uint32_t white) {
    const uint32_t label = nComps_++;
    parent_[label] = label;
    comps_[label] = Component{int32_t(x1 - x0), int16_t(x0), y, int16_t(x1), y,  // x1: exclusive until compact()
                              left, uint8_t(white), 0};
    return label;
  }

  Run* runs_;
  Component* comps_;
  uint32_t* parent_;
  uint32_t* edges_;  ///< rows y (even) and y (odd) at offsets 0 and kRowEdges
  uint32_t* joins_;  ///< this row's label pairs to unite, two entries a pair
  uint32_t runCap_, compCap_;
  uint32_t nRuns_ = 0, nComps_ = 0;
  const PackedMask& mask_;
  uint64_t lastMask_;
  uint8_t prevWhite_ = 0;  ///< colour of the first run of the row above
  VisionError overflow_ = VisionError::kBadInput;
};

/// Runs 0 .. count-1 of a row; returns how many were labelled (< count after a component overflow). For a run
/// [x0, x1) of colour c the same-colour runs above that touch it under 6-connectivity are those overlapping columns
/// [x0, x1] (one to the right included). Colours alternate along both rows, so they are every other run above from
/// the first one (k) that ends right of x0, up to the first that starts right of x1. The run of the other colour
/// just before that one is where the next run's search starts (it ends right of x1, and the earlier ones of that
/// colour end at or before x1): one pass over the row above in all, no rescan.
uint32_t Labeller::labelRuns(const RowRefs& r, uint32_t count, std::size_t k) {
  const int16_t y = int16_t(r.y);
  const uint32_t* const above = r.above;
  const Run* const up = r.up;
  Component* const comps = comps_;
  Run* o = r.out;
  uint32_t* join = joins_;
  // carried along the row: x0 is the previous run's x1, `left` its label
  uint32_t x0 = 0, left = kNoComponent;
  for (const uint32_t *ep = r.edges + 1, *const end = ep + count; ep != end; ++ep) {
    const uint32_t x1 = *ep;
    uint32_t label;
    if (above[k] > x1) {  // no run of this colour above: a new label
      if (nComps_ == compCap_) [[unlikely]] {
        overflow_ = VisionError::kComponentOverflow;
        uniteJoins(join);
        return uint32_t(o - r.out);
      }
      label = open(x0, x1, y, left, r.white0 ^ uint32_t((o - r.out) & 1));
    } else {
      // the run keeps the first label above; the others it touches are joined to it after the row (no call in
      // this loop: a third of the runs touch two runs above). Its sums go to that label's, merged in compact().
      label = up[k].label;
      for (k += 2; above[k] <= x1; k += 2) {
        const uint32_t other = up[k].label;
        join[0] = label;
        join[1] = other;
        join += other != label ? 2 : 0;
      }
      addRun(comps[label], x0, x1, y);
    }
    --k;
    *o++ = Run{uint16_t(x0), uint16_t(x1), label};
    left = label;
    x0 = x1;
  }
  uniteJoins(join);
  return count;
}

/// row() takes the fused scanRow() when the row above has at least kFusedRunsPerWord runs a mask word plus
/// kFusedRuns (measured on the timing frames: it pays on noise, stripes and dots, ~3 x86 instructions a run; on
/// typical rows of ~10 runs over 10 words, and on the small bias windows, its word passes cost more than it saves).
constexpr uint32_t kFusedRunsPerWord = 4, kFusedRuns = 16;

/// findEdges() and labelRuns() fused, for a row with room for all its runs: each colour change found is at once
/// the end of a run, labelled as in labelRuns() and stored once, in e (the next row's `above`). Saves reading the
/// edges back and a loop (~10 x86 instructions a run). Returns the runs labelled (fewer after a component
/// overflow). Its per-run body repeats labelRuns()'s on purpose: one always-inline function with the carried state
/// in a local struct, called from both loops, measured 1.4-2.3 % more instructions on every timing frame (session 5).
uint32_t Labeller::scanRow(const RowRefs& r, uint32_t* e, const uint64_t* w, std::size_t k) {
  const int16_t y = int16_t(r.y);
  const uint32_t* const above = r.above;
  const Run* const up = r.up;
  Component* const comps = comps_;
  Run* o = r.out;
  uint32_t* join = joins_;
  uint32_t x0 = 0, left = kNoComponent;
  *e = 0;
  // first the colour changes of every word (bit i of word j: a run ends at x = 64 j + i), the row's end at x = width
  // included, in one branch-free pass: the loop below then keeps only its cursor across words
  std::array<uint64_t, limits::kMaskWordsPerRow + 1> changes;
  const std::size_t words = std::size_t(mask_.wordsPerRow());
  uint64_t before = w[0] & 1u;  // the pixel "left of x = 0" equals pixel 0: no change there
  for (std::size_t i = 0; i < words; ++i) {
    changes[i] = w[i] ^ ((w[i] << 1) | before);
    before = w[i] >> 63;
  }
  const uint32_t width = uint32_t(mask_.width());
  changes[words - 1] &= lastMask_;
  changes[words] = 0;
  changes[width / 64] |= uint64_t(1) << (width % 64);
  for (std::size_t i = 0; i <= width / 64; ++i) {
    uint64_t t = changes[i];
    const uint32_t base = uint32_t(i * 64);
    for (; t != 0; t &= t - 1) {
      const uint32_t x1 = base + uint32_t(__builtin_ctzll(t));
      uint32_t label;
      if (above[k] > x1) {
        if (nComps_ == compCap_) [[unlikely]] {
          overflow_ = VisionError::kComponentOverflow;
          uniteJoins(join);
          return uint32_t(o - r.out);
        }
        label = open(x0, x1, y, left, r.white0 ^ uint32_t((o - r.out) & 1));
      } else {
        label = up[k].label;
        for (k += 2; above[k] <= x1; k += 2) {
          const uint32_t other = up[k].label;
          join[0] = label;
          join[1] = other;
          join += other != label ? 2 : 0;
        }
        addRun(comps[label], x0, x1, y);
      }
      --k;
      *o++ = Run{uint16_t(x0), uint16_t(x1), label};
      *++e = x1;
      left = label;
      x0 = x1;
    }
  }
  uniteJoins(join);
  return uint32_t(o - r.out);
}

/// One row: its edges, then its runs. A row adds at most width runs: the run capacity is checked once per row;
/// with room for them, the fused scanRow(), else findEdges() and labelRuns() up to the capacity.
bool Labeller::row(int y, uint32_t prevBegin) {
  uint32_t* const e = edges_ + (y & 1 ? kRowEdges : 0);
  const uint64_t* const w = mask_.row(y);
  const RowRefs refs{e, edges_ + (y & 1 ? 0 : kRowEdges), runs_ + prevBegin, runs_ + nRuns_, y, uint8_t(w[0] & 1u)};
  // row 0 has no runs above: its search index starts at width + 1 and counts down, over kNoEdge entries only
  const std::size_t k = y == 0 ? std::size_t(mask_.width()) + 1 : std::size_t(prevWhite_ ^ refs.white0);
  prevWhite_ = refs.white0;
  uint32_t m = 0, count = 0;
  // the row above's run count chooses the form (both give the same output; see kFusedRunsPerWord)
  const uint32_t runsAbove = nRuns_ - prevBegin;
  if (runsAbove >= kFusedRunsPerWord * uint32_t(mask_.wordsPerRow()) + kFusedRuns &&
      runCap_ - nRuns_ >= uint32_t(mask_.width())) {
    m = count = scanRow(refs, e, w, k);
  } else {
    m = findEdges(w, mask_.wordsPerRow(), lastMask_, mask_.width(), e);
    count = labelRuns(refs, std::min(m, runCap_ - nRuns_), k);
  }
  nRuns_ += count;
  if (overflow_ == VisionError::kComponentOverflow) return false;
  e[m] = e[m + 1] = kNoEdge;
  if (count < m) overflow_ = VisionError::kRunOverflow;
  return count == m;
}

/// Folds every provisional label into its root and numbers the roots 0..n-1; afterwards labelComponent[label] is
/// the label's component index. parent[i] < i for non-roots, so one increasing pass suffices. Then the enclosing
/// labels become component indices and the border flags follow from the bounding boxes.
void compact(LabellingOutput& out, int width, int height) {
  IVector<uint32_t>& parent = out.labelComponent;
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
  for (Component& c : comps) {
    if (c.enclosing != kNoComponent) c.enclosing = parent[c.enclosing];
    --c.maxX;  // inclusive from here
    c.touchesBorder = uint8_t(c.minX == 0 || c.minY == 0 || c.maxX == width - 1 || c.maxY == height - 1);
  }
}

}  // namespace

Status<VisionError> run(const LabellingInput& in, LabellingOutput& out) {
  if (in.mask == nullptr || in.mask->width() <= 0 || in.mask->height() <= 0) return VisionError::kBadInput;
  const PackedMask& m = *in.mask;
  out.runs.clear();
  out.rowStart.clear();
  out.components.clear();
  out.labelComponent.clear();
  Labeller labeller(out, m, in.maxRuns);
  uint32_t* rowStart = out.rowStart.data();  // capacity kMaxFrameHeight + 1 >= height + 1
  uint32_t prevBegin = 0;
  for (int y = 0; y < m.height(); ++y) {
    rowStart[y] = labeller.runCount();
    if (!labeller.row(y, prevBegin)) {
      // the output after an overflow in row y: what was labelled, the overflow counted; unusable for pairing
      out.rowStart.commitSize(std::size_t(y) + 1);
      labeller.commit(out);
      return labeller.overflow();
    }
    prevBegin = rowStart[y];
  }
  rowStart[m.height()] = labeller.runCount();
  out.rowStart.commitSize(std::size_t(m.height()) + 1);
  labeller.commit(out);
  compact(out, m.width(), m.height());
  return Status<VisionError>::ok();
}

namespace {

/// Sums of one row's runs of a region: pixels, x, x^2 (the y moments follow from the row).
struct RowSums {
  int64_t n = 0, sx = 0, sxx = 0;
  [[gnu::always_inline]] void add(uint32_t x0, uint32_t x1) {
    n += int64_t(x1) - int64_t(x0);
    sx += kColumnSums.x[x1] - kColumnSums.x[x0];
    sxx += kColumnSums.xx[x1] - kColumnSums.xx[x0];
  }
  [[gnu::always_inline]] void addTo(Moments& m, int64_t y) const {
    m.area += n;
    m.sumX += sx;
    m.sumY += n * y;
    m.sumXX += sxx;
    m.sumXY += sx * y;
    m.sumYY += n * y * y;
  }
};

/// The run of row [begin, end) that holds column x (runs tile the row in order), searched from begin + hint (the
/// previous row's answer: neighbouring rows have similar runs; kNoHint: a binary search). `steps` counts the runs
/// stepped over.
constexpr std::size_t kNoHint = ~std::size_t(0);
const Run* runAt(const Run* begin, const Run* end, std::size_t hint, uint32_t x, uint32_t& steps) {
  if (hint == kNoHint) {
    steps += uint32_t(std::bit_width(std::size_t(end - begin)));
    return std::partition_point(begin, end, [x](const Run& q) { return q.x1 <= x; });
  }
  const Run* r = begin + std::min(hint, std::size_t(end - begin) - 1);
  const Run* const start = r;
  while (r->x0 > x) --r;  // the row's first run starts at 0 <= x
  while (r->x1 <= x) ++r;  // its last one ends at width > x
  steps += uint32_t(r > start ? r - start : start - r);
  return r;
}

}  // namespace

uint32_t componentMoments(const LabellingOutput& out, uint32_t a, uint32_t b, Moments& ma, Moments& mb) {
  const Component& ca = out.components[a];
  const Component& cb = out.components[b];
  const uint32_t boxX0 = uint32_t(std::min(ca.minX, cb.minX)), boxX1 = uint32_t(std::max(ca.maxX, cb.maxX));
  const int y1 = std::max(ca.maxY, cb.maxY);
  const Run* const runs = out.runs.data();
  const uint32_t* const rowStart = out.rowStart.data();
  const uint32_t* const comp = out.labelComponent.data();
  Moments sa, sb;
  uint32_t work = 0;
  std::size_t hint = kNoHint;
  for (int y = std::min(ca.minY, cb.minY); y <= y1; ++y) {
    const Run* const begin = runs + rowStart[y];
    const Run* const end = runs + rowStart[y + 1];
    const Run* r = runAt(begin, end, hint, boxX0, work);
    hint = std::size_t(r - begin);
    const Run* const first = r;
    RowSums ra, rb;
    // the runs up to the one that holds boxX1 (< width: the row's last run ends at width, so no end test)
    bool more = true;
    while (more) {
      const uint32_t c = comp[r->label];
      if (c == a) ra.add(r->x0, r->x1);
      else if (c == b) rb.add(r->x0, r->x1);
      more = r->x1 <= boxX1;
      ++r;
    }
    ra.addTo(sa, y);
    rb.addTo(sb, y);
    work += 1 + uint32_t(r - first);
  }
  ma = sa;
  mb = sb;  // zero when a == b: every run of a went to sa
  return work;
}

}  // namespace arreg::vision
