#include "vision/labelling.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <utility>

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

/// A row's colour changes, listed by the mask words that hold any: bit i of bits[j] is the end of a run at
/// x = base[j] + i, the row's end at x = width included; bits[n] = 0 closes the list of n words, so the walk reads
/// one entry ahead without a check.
struct ChangeWords {
  std::array<uint64_t, limits::kMaskWordsPerRow + 2> bits;
  std::array<uint32_t, limits::kMaskWordsPerRow + 2> base;
};

/// Fills `c` for mask row w (`words` words, the last one masked by lastMask) of `width` px, with no branch on the
/// data: on typical frames two words in three hold no change, in no order a predictor learns.
[[gnu::always_inline]] inline void changeWords(const uint64_t* w, std::size_t words, uint64_t lastMask, uint32_t width,
                                               ChangeWords& c) {
  std::size_t n = 0;
  uint64_t before = w[0] & 1u;  // the pixel "left of x = 0" equals pixel 0: no change there
  const std::size_t last = words - 1;
  for (std::size_t i = 0; i < last; ++i) {
    const uint64_t t = w[i] ^ ((w[i] << 1) | before);
    before = w[i] >> 63;
    c.bits[n] = t;
    c.base[n] = uint32_t(i * 64);
    n += t != 0;
  }
  // the last word, and the row's end: in that word, or bit 0 of one past it when the width is a multiple of 64
  const uint32_t endBit = width % 64;
  const uint64_t t = ((w[last] ^ ((w[last] << 1) | before)) & lastMask) | (uint64_t(endBit != 0) << endBit);
  c.bits[n] = t;
  c.base[n] = uint32_t(last * 64);
  n += t != 0;
  c.bits[n] = 1;  // kept when endBit is 0 (the list then closes one further)
  c.base[n] = width;
  n += endBit == 0;
  c.bits[n] = 0;
}

/// Walks the changes of one ChangeWords in order, one a call while more(): the next word is or-ed in, not
/// branched to, when the current one is spent (a third of the runs end a word).
struct ChangeCursor {
  const ChangeWords& c;
  uint64_t t;
  std::size_t j = 0;
  [[gnu::always_inline]] uint32_t next() {
    const uint32_t x = c.base[j] + uint32_t(__builtin_ctzll(t));
    t &= t - 1;
    const uint64_t spent = t == 0;
    t |= c.bits[j + 1] & (0 - spent);  // t is 0 when spent
    j += spent;
    return x;
  }
  bool more() const { return t != 0; }
};

/// ChangeCursor's walk with a branch to the next word: for busy rows (see kBusyRunsPerWord), where a word holds
/// many changes and the branch is taken once for them all, it saves ~5 x86 instructions a run.
struct BusyCursor {
  const ChangeWords& c;
  uint64_t t;
  std::size_t j = 0;
  [[gnu::always_inline]] uint32_t next() {
    const uint32_t x = c.base[j] + uint32_t(__builtin_ctzll(t));
    t &= t - 1;
    if (t == 0) t = c.bits[++j];
    return x;
  }
  bool more() const { return t != 0; }
};

/// The walk for a mask narrower than one word (most bias and ROI windows): its changes and its end in one word.
struct WordCursor {
  uint64_t t;
  [[gnu::always_inline]] uint32_t next() {
    const uint32_t x = uint32_t(__builtin_ctzll(t));
    t &= t - 1;
    return x;
  }
  bool more() const { return t != 0; }
};

/// row() takes BusyCursor when the row above has at least kBusyRunsPerWord runs a mask word plus kBusyRuns (noise,
/// stripes and dots, not typical rows of ~10 runs over 10 words).
constexpr uint32_t kBusyRunsPerWord = 4, kBusyRuns = 16;

/// A row's RunStart entries: up to width runs, then kNoEdge twice (past any column), so that the row, as the row
/// above of the next one, needs no bounds check: kMaxFrameWidth + 3 entries a row (row 0's row above: width + 3).
constexpr uint32_t kNoEdge = 0xFFFFFFFFu;
constexpr std::size_t kRowStarts = limits::kMaxFrameWidth + 3;
static_assert(2 * kRowStarts <= std::tuple_size_v<decltype(LabellingOutput::rowRuns)>);

/// The labelling of one mask over raw pointers into the output's storage (the IVector bookkeeping, re-read after
/// every store through a uint8_t member, cost a third of the stage); sizes are committed once at the end. The
/// per-run state lives in locals of labelRow() so that stores into the runs and components cannot alias it.
class Labeller {
 public:
  Labeller(LabellingOutput& out, const PackedMask& m, uint32_t maxRuns)
      : runs_(out.runs.data()),
        comps_(out.components.data()),
        parent_(out.labelComponent.data()),
        cur_(out.rowRuns.data()),
        above_(out.rowRuns.data() + kRowStarts),
        joins_(out.rowJoins.data()),
        runCap_(std::min(uint32_t(out.runs.capacity()), maxRuns)),
        compCap_(uint32_t(std::min(out.components.capacity(), out.labelComponent.capacity()))),
        mask_(m),
        lastMask_(m.lastWordMask()),
        width_(uint32_t(m.width())),
        words_(uint32_t(m.wordsPerRow())),
        busyRuns_(kBusyRunsPerWord * words_ + kBusyRuns),
        roomRuns_(runCap_ >= width_ ? runCap_ - width_ + 1 : 0),
        roomComps_(compCap_ >= width_ ? compCap_ - width_ + 1 : 0),
        rowZeroK_(width_ + 1) {
    // the "row above" row 0: no run, only kNoEdge, wide enough for the search index to count down from width + 2
    std::fill(above_, above_ + width_ + 3, RunStart{kNoEdge, 0});
  }

  /// Labels row y against the row above; false on an overflow.
  bool row(int y);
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
    const RunStart* above;  ///< the row above's runs (x0 and label), then kNoEdge
    RunStart* starts;       ///< this row's, for the next row
    Run* out;               ///< this row's runs
    int y;
    uint8_t white0;  ///< colour of the row's first run
  };
  template <bool kChecked, class Cursor>
  uint32_t labelRow(const RowRefs& r, Cursor edges, std::size_t k);
  /// Labels the row unchecked if `room`, else checked, and counts its runs.
  template <class Cursor>
  void labelRow(const RowRefs& r, Cursor edges, std::size_t k, bool room) {
    runsAbove_ = room ? labelRow<false>(r, edges, k) : labelRow<true>(r, edges, k);
    nRuns_ += runsAbove_;
  }
  /// Unites the label pairs labelRow() left in joins_ .. end.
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

  Run* runs_;
  Component* comps_;
  uint32_t* parent_;
  RunStart* cur_;    ///< this row's RunStart entries (rowRuns at offset 0 or kRowStarts)
  RunStart* above_;  ///< the row above's (the other half)
  uint32_t* joins_;  ///< this row's label pairs to unite, two entries a pair
  uint32_t runCap_, compCap_;
  uint32_t nRuns_ = 0, nComps_ = 0;
  const PackedMask& mask_;
  uint64_t lastMask_;
  uint32_t width_, words_;
  uint32_t busyRuns_;                              ///< a row above with this many runs makes a busy row (BusyCursor)
  uint32_t roomRuns_, roomComps_;                  ///< below these counts a row cannot overflow (width more fit)
  uint32_t runsAbove_ = 0;                         ///< runs of the row above (labelled)
  std::size_t rowZeroK_;                           ///< width + 1 for row 0 (see row()), then 0
  uint8_t prevWhite_ = 0;                          ///< colour of the first run of the row above
  VisionError overflow_ = VisionError::kBadInput;  ///< kBadInput: no overflow yet
};

/// The runs of one row; returns how many were labelled. For a run [x0, x1) of colour c the same-colour runs above
/// that touch it under 6-connectivity are those overlapping columns [x0, x1] (one to the right included). Colours
/// alternate along both rows, so they are every other run above from the first one (k) that ends right of x0, up
/// to the first that starts right of x1. The run of the other colour just before that one is where the next run's
/// search starts: one pass over the row above in all. A run keeps the first label above it touches; the others
/// are joined to it after the row (no call in this loop: a third of the runs touch two runs above), and its sums
/// go to that label's, merged in compact(). Unchecked (kChecked false), the caller has made room for width runs
/// and width labels; checked, the row stops at either capacity and says so in overflow_.
template <bool kChecked, class Cursor>
uint32_t Labeller::labelRow(const RowRefs& r, Cursor edges, std::size_t k) {
  const int16_t y = int16_t(r.y);
  const RunStart* a = r.above + k;  // the search position
  Component* const comps = comps_;
  RunStart* starts = r.starts;
  Run* o = r.out;
  uint32_t* join = joins_;
  uint32_t nComps = nComps_, x0 = 0, colour = r.white0;
  uint32_t left = kNoComponent;
  do {
    if (kChecked && o == r.out + (runCap_ - nRuns_)) {  // a run more than the budget allows
      overflow_ = VisionError::kRunOverflow;
      break;
    }
    const uint32_t x1 = edges.next();
    uint32_t label;
    if (a->x0 > x1) {
      if (kChecked && nComps == compCap_) [[unlikely]] {
        overflow_ = VisionError::kComponentOverflow;
        break;
      }
      label = nComps++;
      parent_[label] = label;
      comps[label] = Component{int32_t(x1 - x0), int16_t(x0), y, int16_t(x1), y, left, uint8_t(colour), 0};
    } else {
      label = a->label;
      for (a += 2; a->x0 <= x1; a += 2) {  // a second run above or more
        join[0] = label;
        join[1] = a->label;
        join += a->label != label ? 2 : 0;
      }
      addRun(comps[label], x0, x1, y);
    }
    --a;
    colour ^= 1u;
    left = label;
    *starts++ = RunStart{x0, label};
    *o++ = Run{uint16_t(x0), uint16_t(x1), label};
    x0 = x1;
  } while (edges.more());
  nComps_ = nComps;
  starts[0] = starts[1] = RunStart{kNoEdge, 0};
  uniteJoins(join);
  return uint32_t(o - r.out);
}

/// One row: its colour changes, then its runs, unchecked when the row cannot reach a capacity (width runs and
/// width labels left: every row but the last ones of a frame near its budget), else checked.
bool Labeller::row(int y) {
  const uint64_t* const w = mask_.row(y);
  const RowRefs refs{above_, cur_, runs_ + nRuns_, y, uint8_t(w[0] & 1u)};
  std::swap(cur_, above_);  // for the next row
  // row 0 has no runs above: its search index starts at width + 1 or 2 and counts down, over kNoEdge entries only
  const std::size_t k = rowZeroK_ + (prevWhite_ ^ refs.white0);
  prevWhite_ = refs.white0;
  rowZeroK_ = 0;
  const bool room = nRuns_ < roomRuns_ && nComps_ < roomComps_;
  if (width_ < 64) {  // one word, and the row's end in it
    labelRow(refs, WordCursor{((w[0] ^ ((w[0] << 1) | (w[0] & 1u))) & lastMask_) | uint64_t(1) << width_}, k, room);
    return overflow_ == VisionError::kBadInput;
  }
  ChangeWords cw;
  changeWords(w, words_, lastMask_, width_, cw);
  if (runsAbove_ >= busyRuns_) {
    labelRow(refs, BusyCursor{cw, cw.bits[0]}, k, room);
  } else {
    labelRow(refs, ChangeCursor{cw, cw.bits[0]}, k, room);
  }
  return overflow_ == VisionError::kBadInput;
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
  for (int y = 0; y < m.height(); ++y) {
    rowStart[y] = labeller.runCount();
    if (!labeller.row(y)) {
      // the output after an overflow in row y: what was labelled, the overflow counted; unusable for pairing
      out.rowStart.commitSize(std::size_t(y) + 1);
      labeller.commit(out);
      return labeller.overflow();
    }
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
  while (r->x0 > x) --r;   // the row's first run starts at 0 <= x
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
