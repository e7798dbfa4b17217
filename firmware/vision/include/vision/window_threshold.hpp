#pragma once
/// @file window_threshold.hpp
/// The threshold stage (vision/threshold.hpp, kLocalTiles) for one tile-aligned window W of a frame, writing
/// W-sized masks: tile statistics over W grown by one tile (the 3x3 neighbourhoods of W's tiles, clipped to the
/// frame as the full frame clips them), the mid-level and white-CCC thresholds of W's tiles by the same rules, and
/// each mask only when asked for. Built on the threshold stage's pixel kernels (vision/pixel_kernels.hpp:
/// tileStatsBand, compareBand), so a pixel of an edge tile gets the full frame's bit.
///
/// What is not the full frame's, flagged (`edge(t) == false`): a no-edge tile (its threshold comes from the nearest
/// edge tile anywhere in the frame), and any tile whose decision depends on the edge criterion's noise-floor term
/// (noiseFloorFactor x the frame's noise floor, which needs every tile of the frame): a tile is exact when it is an
/// edge tile and has the same bits for every noise floor up to kMaxNoiseFloor.
/// kGlobalFixed: every tile is an edge tile with the global threshold (exact), no white-CCC mask.
/// The masks may cover only a box B inside W (the ROI search box, roi_predictor.hpp): W's tiles then set B's
/// thresholds, the masks are B-sized, and a tile's exactness looks only at its pixels in B.
/// Cost: the statistics of (W + 2 tiles)^2 pixels, one comparison pass over B per mask. Frame-loop call, no
/// allocation; workspace ~330 KB (two masks): keep it static.
#include <array>
#include <cstdint>

#include "core/limits.hpp"
#include "vision/luma.hpp"
#include "vision/mask.hpp"
#include "vision/params.hpp"
#include "vision/pixel_kernels.hpp"

namespace arreg::vision {

class WindowThreshold {
 public:
  /// Tiles per side of the largest window (kMaxRoiWindowPx) and of its grown statistics region.
  static constexpr int kMaxTiles = limits::kMaxRoiWindowPx / limits::kThresholdTilePx;
  static constexpr int kMaxStatTiles = kMaxTiles + 2;
  /// Largest frame noise floor (grey levels, vision/threshold.hpp) under which the window thresholds are the full
  /// frame's: the range of a uniform tile's 64 2x2 means is ~4.9 x sigma / 2, so 12 is sensor noise of sigma ~5
  /// (the golden frames' noise of sigma <= 6 gave at most 12; the session's sigma 2 gives 5). With the default
  /// factor 3 the full frame's edge criterion then lies between 24 and 36 grey levels. A larger bound widens the
  /// band of tiles whose bits depend on it and drops more CCCs: 20 lost two thirds of the short session's hits.
  static constexpr int kMaxNoiseFloor = 12;

  /// Statistics and thresholds of window [x0, x1) x [y0, y1) of `frame` (x0, y0 multiples of kThresholdTilePx,
  /// at most kMaxRoiWindowPx on a side; checked by the caller). Then mask() / whiteMask() write the masks.
  void prepare(const vision::LumaView& frame, int x0, int y0, int x1, int y1, const vision::Params& params);
  /// prepare() with the masks over box [bx0, bx1) x [by0, by1) of the frame only (inside the window, not empty;
  /// checked by the caller).
  void prepare(const vision::LumaView& frame, int x0, int y0, int x1, int y1, int bx0, int by0, int bx1, int by1,
               const vision::Params& params);
  /// The mid-level mask of the box (box-sized, box coordinates; the box is the window unless prepare() set one).
  const vision::PackedMask& mask();
  /// The white-CCC biased mask; valid when kindBiased().
  const vision::PackedMask& whiteMask();
  bool kindBiased() const { return kindBiased_; }
  /// Tile (tx, ty) of the window (window tile coordinates) is an edge tile: its threshold is the full frame's.
  /// (Named for the common case; false also for an edge tile whose bits depend on the frame's noise floor.)
  bool edge(int tx, int ty) const { return edge_[std::size_t(ty) * kMaxTiles + tx] != 0; }

 private:
  void tileStats(int sx0, int sy0, int sx1, int sy1);
  void tileThresholds(const vision::Params& p);
  void rowRanges();
  bool sameBits(int tx, int ty, int a, int b) const;
  void compare(const std::array<uint8_t, kMaxTiles * kMaxTiles>& thr, vision::PackedMask& out);

  vision::LumaView frame_{};
  int x0_ = 0, y0_ = 0, w_ = 0, h_ = 0, tilesX_ = 0, tilesY_ = 0;
  int bx0_ = 0, by0_ = 0, bw_ = 0, bh_ = 0;                      ///< the masks' box, frame coordinates
  int statX_ = 0, statY_ = 0, statTilesX_ = 0, statTilesY_ = 0;  ///< window tile (0, 0) in the statistics grid
  bool kindBiased_ = false;
  bool maskDone_ = false, whiteDone_ = false;
  std::array<uint16_t, kMaxStatTiles * kMaxStatTiles> min4_{}, max4_{};    ///< 4x grey, statistics grid
  std::array<uint16_t, kMaxStatTiles * kMaxStatTiles> rowLo_{}, rowHi_{};  ///< min4_, max4_ over 3 along a row
  std::array<uint8_t, kMaxTiles * kMaxTiles> mid_{}, white_{}, edge_{};    ///< window grid, row stride kMaxTiles
  vision::PackedMask mask_, whiteMask_;
  std::array<uint8_t, vision::kCompareScratchBytes> scratch_{};  ///< the mask kernel's workspace
};

}  // namespace arreg::vision
