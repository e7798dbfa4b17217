#pragma once
/// @file labelling.hpp
/// Stage 3: packed mask -> runs and connected components of BOTH colours, with their areas and boxes (moments on
/// demand).
///
/// Every row is cut into runs (maximal stretches of one colour; they alternate and tile the row). A run joins the
/// same-colour runs of the row above that touch it under 6-connectivity: pixel (x, y) neighbours (x-1, y),
/// (x+1, y), (x, y-1), (x+1, y-1), (x-1, y+1), (x, y+1). That is the hexagonal-grid topology, which, unlike 4 or 8
/// connectivity, is its own dual: a closed ring of either colour separates its inside from its outside for the
/// other colour too, so white and black CCCs are labelled alike. Labels are merged by union-find (the lower label
/// wins, so a component's root is its first run in raster order): a run takes the label of the first run above it
/// touches, and its joins with the further ones are united after its row; the area and the bounding box are summed
/// per run into the run's provisional label (the moments are not: componentMoments() sums them from the runs for
/// the few components pairing tests); a final pass folds labels into their roots, numbers the components 0..n-1 in
/// raster order of their first run and sets touchesBorder from the boxes. Runs keep their provisional labels:
/// labelComponent (componentOf) maps them to components.
///
/// Each component also records `enclosing`: the component of the run just left of its first run. Nothing lies
/// above that run's row in the component, so that neighbour is the region around it, not one of its holes: for a
/// CCC's centre disc it is the ring. Cost: linear in the number of runs plus the words of the mask, and at most
/// in.maxRuns runs. A row's run ends are found without a branch on the data (the words holding a colour change are
/// listed, then walked by a select; busy rows by a branch per word; masks under 64 px in one word), which trades
/// instructions for mispredicted branches.
#include <algorithm>
#include <array>
#include <cstdint>

#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "vision/error.hpp"
#include "vision/mask.hpp"

namespace arreg::vision {

/// Pixels x0 .. x1-1 of one row, one colour (8 bytes). The row is implicit (runs of row y are
/// [rowStart[y], rowStart[y+1])), and so is the colour (the component's `white`; colours alternate along a row).
struct Run {
  uint16_t x0 = 0;
  uint16_t x1 = 0;     ///< exclusive
  uint32_t label = 0;  ///< provisional label; its component is labelComponent[label] (see componentOf)
};
static_assert(sizeof(Run) == 8);

inline constexpr uint32_t kNoComponent = 0xFFFFFFFFu;

/// Labelling workspace: where one run starts and its provisional label, read as the row above by the next row
/// (8 bytes, one load for both).
struct RunStart {
  uint32_t x0 = 0;
  uint32_t label = 0;
};

/// One connected region: its area and bounding box. Its moments are not summed while labelling (pairing needs
/// them for a few components a frame): componentMoments() sums them from the runs on demand. 20 bytes.
struct Component {
  int32_t area = 0;                                ///< px (at most kMaxFramePixels = 1.3 M < 2^31)
  int16_t minX = 0, minY = 0, maxX = 0, maxY = 0;  ///< inclusive bounding box
  uint32_t enclosing = kNoComponent;  ///< the region around it (see file comment); kNoComponent at the frame edge
  uint8_t white = 0;
  uint8_t touchesBorder = 0;  ///< has a pixel in the first/last row or column
};
static_assert(sizeof(Component) == 20);

/// Exact sums over one region's pixels (pixel centres at integer coordinates): px, px^2, px^3. Below 1280 x 1024
/// every sum fits int64 (sumXX < 2^31 px x 2^21 px^2).
struct Moments {
  int64_t area = 0, sumX = 0, sumY = 0, sumXX = 0, sumXY = 0, sumYY = 0;
};

struct LabellingInput {
  const PackedMask* mask = nullptr;
  /// Runs this call may produce (at most limits::kMaxRuns): the caller's share of its frame's run budget
  /// (limits::labellingRunBudget). A mask with more runs fails with kRunOverflow.
  uint32_t maxRuns = uint32_t(limits::kMaxRuns);
};

/// Caller-owned output and workspace (~1.4 MB: keep it static).
struct LabellingOutput {
  StaticVector<Run, limits::kMaxRuns> runs;                      ///< raster order
  StaticVector<uint32_t, limits::kMaxFrameHeight + 1> rowStart;  ///< runs of row y: [rowStart[y], rowStart[y+1])
  StaticVector<Component, limits::kMaxComponents> components;
  /// Per provisional label: the union-find parent while the stage runs, afterwards the label's component index.
  StaticVector<uint32_t, limits::kMaxComponents> labelComponent;
  /// Workspace: where the runs of this row and of the row above start, with their labels (two rows of
  /// kMaxFrameWidth + 3 entries: up to kMaxFrameWidth runs, then two past any column).
  std::array<RunStart, 2 * (limits::kMaxFrameWidth + 3)> rowRuns{};
  /// Workspace: the label pairs one row joins, united after the row. A run above is the second or later run of
  /// the runs it joins at most once, so a row has at most one pair per run above: kMaxFrameWidth + 1 pairs.
  std::array<uint32_t, 2 * (limits::kMaxFrameWidth + 1)> rowJoins{};
};

/// Index into `components` of the component run `r` (one of out.runs) belongs to; valid after a successful run.
inline uint32_t componentOf(const LabellingOutput& out, const Run& r) { return out.labelComponent[r.label]; }

/// The moments of components `a` and `b` (indices into out.components; a == b is allowed, mb then stays zero) of a
/// successful run, summed from the runs: one walk over the rows of the two components' joint bounding box, a binary
/// search per row for the first run reaching into the box, then every run overlapping the box whose component is
/// a or b, in closed form. For a CCC (b the ring around the centre a) that box is the ring's. Returns the work done,
/// rows walked plus runs read (~10-15 x86 instructions each): callers bound it (pairing.hpp). Allowed in the frame
/// loop; no allocation.
uint32_t componentMoments(const LabellingOutput& out, uint32_t a, uint32_t b, Moments& ma, Moments& mb);

/// Errors: kBadInput (null/empty mask); kRunOverflow when the mask has more than in.maxRuns runs (or kMaxRuns),
/// kComponentOverflow when the component capacity is exceeded (the IVector overflow counters of `runs` /
/// `components` count the refused element; the output is then unusable).
/// Allowed in the frame loop; no allocation.
Status<VisionError> run(const LabellingInput& in, LabellingOutput& out);

/// One frame's run budget (limits::labellingRunBudget), shared by every mask labelled in that frame (the mid-level
/// mask and the bias windows of frontend::FrontEnd, the ROI windows of frontend::RoiFrontEnd): each labelling may produce
/// what is left and is charged what it produced. Allowed in the frame loop.
class FrameRunBudget {
 public:
  /// A new frame of width x height px.
  void reset(int width, int height) {
    left_ = limits::labellingRunBudget(width, height);
    rows_ = masks_ = 0;
  }
  /// run(LabellingInput{&mask, left()}, out), then charges the runs it produced (after an overflow: what it
  /// labelled, which spends the budget).
  Status<VisionError> label(const PackedMask& mask, LabellingOutput& out) {
    const Status<VisionError> s = run(LabellingInput{&mask, left_}, out);
    left_ -= std::min(left_, uint32_t(out.runs.size()));
    rows_ += uint32_t(mask.height());
    ++masks_;
    return s;
  }
  uint32_t left() const { return left_; }
  bool spent() const { return left_ == 0; }
  /// Rows of the masks labelled this frame, and the masks (the labelling's work besides its runs).
  uint32_t rows() const { return rows_; }
  uint32_t masks() const { return masks_; }

 private:
  uint32_t left_ = 0, rows_ = 0, masks_ = 0;
};

}  // namespace arreg::vision
