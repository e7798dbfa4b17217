#pragma once
/// @file threshold_tiles.hpp
/// Internal to arreg_vision: the tile-grid passes of the threshold stage (threshold.hpp), between the tile
/// statistics and the masks: the 3x3 neighbourhood extremes, each tile's edge flag and thresholds, and the
/// propagation of edge tiles' thresholds to the no-edge tiles. The first two work on 8 or 16 tiles at a time in
/// GCC's generic vectors (the compiler emits SSE2 on x86-64, NEON on aarch64); integer lanes only, so every
/// target computes the same bits. tests/property/threshold_property_test.cpp checks them against the plain
/// reference. Frame-loop calls; no allocation.
#include <cstdint>

#include "vision/threshold.hpp"

namespace arreg::vision::detail {

/// tileDistance of a tile no edge tile has reached (yet).
inline constexpr uint16_t kFarTile = 0xFFFF;

/// The edge criterion and the biases of one frame, grey levels.
struct TileRule {
  int minRange;                    ///< max(minTileContrast, noiseFloorFactor x noise floor): 0 .. 65025
  int minPercent;                  ///< minTileContrastPercent, 0 .. 255
  int whitePercent, blackPercent;  ///< the biased masks' thresholds, 0 .. 255 % of the neighbourhood range
};

/// rowMin / rowMax (layout in threshold.hpp) from tileMin / tileMax of the out.tilesX x out.tilesY grid.
void rowExtremes(ThresholdOutput& out);

/// Every tile's 3x3 neighbourhood [lo, hi] from rowMin / rowMax and its edge flag (tileDistance 0, or kFarTile
/// for a no-edge tile), tileSource = the tile itself, and an edge tile's three thresholds (a no-edge tile's are
/// left to propagateThresholds or the frame-wide fallback). Returns the number of no-edge tiles.
uint32_t tileThresholds(ThresholdOutput& out, const TileRule& rule);

/// No-edge tiles take one colour by the mid-level threshold of the nearest (city-block) edge tile: the side of it
/// their own middle lies on, minRange past their own extreme, in all three masks. At least one tile must be an edge
/// tile.
void propagateThresholds(ThresholdOutput& out, int minRange);

}  // namespace arreg::vision::detail
