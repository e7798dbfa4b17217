#pragma once
/// @file threshold.hpp
/// Stage 1: luma -> packed binary mask (1 = white).
///
/// kLocalTiles (default), AprilTag style: the frame is cut into 16x16 tiles; each tile's min and max of its 2x2
/// pixel means (means, so that sensor noise does not widen the range) are taken over the 3x3 tile neighbourhood;
/// a pixel is white when grey > (min + max) / 2 of its tile. A neighbourhood with max - min below
/// `Params::minTileContrast`, below `minTileContrastPercent` of its max, or below `noiseFloorFactor` times the
/// frame's noise floor (lower quartile of the single tiles' ranges) is 'no-edge': it takes the threshold of the
/// nearest tile that has contrast (two raster passes over the tile grid) and is then one colour, the side of that
/// threshold its own middle lies on, so large uniform areas keep the colour of their surroundings instead of
/// turning into noise (a smooth background whose level the borrowed threshold crosses would turn into dither). If
/// no tile has contrast the frame gets the mid-range of its extremes. Cost: one pass over the
/// pixels for the tile statistics and one for the comparison, linear in pixel count, plus a fixed amount per tile
/// (the tile passes take no per-tile branch on the image); about 0.3 M x86-64 instructions for a 640x480 frame
/// with the three masks, whatever its content. The pixel work is done by the kernels of pixel_kernels.hpp (scalar
/// reference, SSE2/AVX2, NEON: identical bits), the tile-grid passes by threshold_tiles.cpp.
/// Kind-biased masks (kLocalTiles with Params::kindBiasedMasks): the same pass also writes two more masks with the
/// edge tiles' thresholds at lo + whiteCccThresholdPercent % and lo + blackCccThresholdPercent % of the
/// neighbourhood range instead of halfway. A small blurred white CCC's thin dark ring only darkens to ~40-60% of
/// the contrast, so the mid-level threshold breaks it open and the centre disc merges with the outside; the
/// white-biased mask (60%) keeps the ring closed while the centre's peak (~75%) stays white. The black-biased mask
/// (40%) does the same for a black CCC's thin white ring. Pairing takes only white CCCs from the first and only
/// black ones from the second. Uniform tiles keep their one-colour threshold in all three masks. Cost: the three
/// comparisons share one read of each pixel, and a 64-pixel word whose tiles have one threshold in all three masks
/// (no-edge and uniform tiles) is compared once for the three; labelling the two extra masks costs more (~+90 us,
/// FrontEnd).
/// kGlobalFixed: the paper's baseline, grey > Params::globalThreshold (no biased masks).
#include <array>
#include <cstdint>

#include "core/limits.hpp"
#include "core/result.hpp"
#include "vision/error.hpp"
#include "vision/luma.hpp"
#include "vision/mask.hpp"
#include "vision/params.hpp"
#include "vision/pixel_kernels.hpp"

namespace arreg::vision {

struct ThresholdInput {
  LumaView image;
  const Params* params = nullptr;
  /// With kindBiased: write the whole biased masks too. frontend::FrontEnd passes !Params::biasWindows: with bias windows
  /// it thresholds only the windows of the biased masks (bias_windows.hpp, biasWindowMask).
  bool writeBiasedMasks = true;
};

/// Caller-owned output and workspace (~530 KB: keep it static). The tile arrays past tilesX x tilesY hold no result.
struct ThresholdOutput {
  PackedMask mask;          ///< the thresholded frame (mid-level)
  PackedMask whiteCccMask;  ///< white-CCC biased mask; valid when biasedMasksWritten
  PackedMask blackCccMask;  ///< black-CCC biased mask; valid when biasedMasksWritten
  bool kindBiased = false;  ///< the biased tile thresholds were set this frame
  /// ... and the whole biased masks written (ThresholdInput::writeBiasedMasks; without them bias_windows.hpp's
  /// biasWindowMask thresholds windows of them from the same tile thresholds)
  bool biasedMasksWritten = false;
  /// Per-tile threshold (grey > it is white), row-major tilesX x tilesY; for debug and tests.
  std::array<uint8_t, std::size_t(limits::kMaxTilesX) * limits::kMaxTilesY> tileThreshold{};
  std::array<uint8_t, std::size_t(limits::kMaxTilesX) * limits::kMaxTilesY> tileThresholdWhiteCcc{};
  std::array<uint8_t, std::size_t(limits::kMaxTilesX) * limits::kMaxTilesY> tileThresholdBlackCcc{};
  int tilesX = 0;
  int tilesY = 0;
  uint32_t noEdgeTiles = 0;  ///< tiles that took a neighbour's threshold this frame

  // workspace
  static constexpr std::size_t kTiles = std::size_t(limits::kMaxTilesX) * limits::kMaxTilesY;
  static constexpr std::size_t kGridSlack = 32;  ///< bytes after a tile grid for vector reads past its last tile
  /// Min / max of each tile's 2x2 means, grey levels.
  std::array<uint8_t, kTiles + kGridSlack> tileMin{}, tileMax{};
  /// Min / max of each tile and its row neighbours (the first pass of the 3x3 neighbourhood), grey levels, from
  /// index tilesX: the first and last tile rows are repeated above and below, so the column pass needs no clipping.
  std::array<uint8_t, kTiles + 2 * limits::kMaxTilesX + kGridSlack> rowMin{}, rowMax{};
  /// City-block distance to the nearest edge tile (0: an edge tile), and that tile's index.
  std::array<uint16_t, std::size_t(limits::kMaxTilesX) * limits::kMaxTilesY> tileDistance{}, tileSource{};
  std::array<uint16_t, 256> rangeHistogram{};                  ///< single-tile max - min, grey levels
  std::array<uint8_t, kCompareScratchBytes> compareScratch{};  ///< the mask kernel's workspace (pixel_kernels.hpp)
  uint16_t noiseFloor = 0;  ///< lower quartile of the single-tile ranges, grey levels
};

/// Thresholds `in.image` into `out.mask`. Errors: kBadInput (empty image, too large, null params).
/// Allowed in the frame loop; no allocation.
Status<VisionError> run(const ThresholdInput& in, ThresholdOutput& out);

}  // namespace arreg::vision
