#include "vision/threshold.hpp"

#include <algorithm>

#include "threshold_tiles.hpp"
#include "vision/pixel_kernels.hpp"

namespace arreg::vision {
namespace {

constexpr int kTile = limits::kThresholdTilePx;
static_assert(kTile == 16, "the vector tile statistics reduce one tile per 16-byte lane");

bool validInput(const ThresholdInput& in) {
  return in.params != nullptr && !in.image.empty() && in.image.width <= limits::kMaxFrameWidth &&
         in.image.height <= limits::kMaxFrameHeight && (in.image.stepBytes == 1 || in.image.stepBytes == 2);
}

/// Min and max of the 2x2 means of every tile (see threshold.hpp), one kernel call per tile row.
void tileStats(const LumaView& img, ThresholdOutput& out) {
  const TileStatsBandFn stats = pixelKernels().tileStatsBand;
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  std::fill_n(out.tileMin.begin(), n, uint8_t(255));
  std::fill_n(out.tileMax.begin(), n, uint8_t(0));
  for (int ty = 0; ty < out.tilesY; ++ty) {
    const int y0 = ty * kTile;
    const std::size_t r = std::size_t(ty) * std::size_t(out.tilesX);
    stats(img.row(y0), img.strideBytes, std::min(kTile, img.height - y0), img.stepBytes, img.width,
          out.tileMin.data() + r, out.tileMax.data() + r);
  }
}

/// Lower quartile of the single tiles' ranges (grey levels): the range noise and illumination slope give a
/// uniform tile, as long as a quarter of the frame is uniform.
uint16_t noiseFloor(ThresholdOutput& out) {
  out.rangeHistogram.fill(0);
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  for (std::size_t k = 0; k < n; ++k) ++out.rangeHistogram[out.tileMax[k] - out.tileMin[k]];
  std::size_t seen = 0;
  for (std::size_t b = 0; b < out.rangeHistogram.size(); ++b) {
    seen += out.rangeHistogram[b];
    if (4 * seen >= n) return uint16_t(b);
  }
  return 255;
}

void setAll(ThresholdOutput& out, std::size_t n, int threshold) {
  std::fill_n(out.tileThreshold.begin(), n, uint8_t(threshold));
  std::fill_n(out.tileThresholdWhiteCcc.begin(), n, uint8_t(threshold));
  std::fill_n(out.tileThresholdBlackCcc.begin(), n, uint8_t(threshold));
}

void localTileThresholds(const LumaView& img, const Params& p, ThresholdOutput& out) {
  tileStats(img, out);
  out.noiseFloor = noiseFloor(out);
  const detail::TileRule rule{std::max<int>(p.minTileContrast, p.noiseFloorFactor * out.noiseFloor),
                              p.minTileContrastPercent, p.whiteCccThresholdPercent, p.blackCccThresholdPercent};
  detail::rowExtremes(out);
  const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
  out.noEdgeTiles = detail::tileThresholds(out, rule);
  if (out.noEdgeTiles == 0) return;
  if (out.noEdgeTiles < n) {
    detail::propagateThresholds(out, rule.minRange);
    return;
  }
  // no tile has contrast (a blank view, or one so busy that its noise floor is above every tile's range): the
  // mid-range of the frame's extremes, the paper's global threshold
  const int lo = *std::min_element(out.tileMin.begin(), out.tileMin.begin() + std::ptrdiff_t(n));
  const int hi = *std::max_element(out.tileMax.begin(), out.tileMax.begin() + std::ptrdiff_t(n));
  setAll(out, n, (lo + hi) / 2);
}

/// The comparison pass, one kernel call per tile row: the mid-level mask, and the two kind-biased masks when asked
/// for (one read of each pixel for all three).
void compareRows(const LumaView& img, bool biased, ThresholdOutput& out) {
  const CompareBandFn compare = pixelKernels().compareBand;
  CompareBand band;
  band.strideBytes = img.strideBytes;
  band.stepBytes = img.stepBytes;
  band.width = img.width;
  band.masks = biased ? 3 : 1;
  band.dstStrideWords = out.mask.wordsPerRow();
  for (int ty = 0; ty < out.tilesY; ++ty) {
    const int y0 = ty * kTile;
    const std::size_t t = std::size_t(ty) * std::size_t(out.tilesX);
    band.top = img.row(y0);
    band.rows = std::min(kTile, img.height - y0);
    band.tileThreshold[0] = out.tileThreshold.data() + t;
    band.tileThreshold[1] = out.tileThresholdWhiteCcc.data() + t;
    band.tileThreshold[2] = out.tileThresholdBlackCcc.data() + t;
    band.dst[0] = out.mask.row(y0);
    band.dst[1] = biased ? out.whiteCccMask.row(y0) : nullptr;
    band.dst[2] = biased ? out.blackCccMask.row(y0) : nullptr;
    compare(band, out.compareScratch.data());
  }
}

}  // namespace

Status<VisionError> run(const ThresholdInput& in, ThresholdOutput& out) {
  if (!validInput(in) || !out.mask.reshape(in.image.width, in.image.height)) return VisionError::kBadInput;
  const LumaView& img = in.image;
  out.tilesX = (img.width + kTile - 1) / kTile;
  out.tilesY = (img.height + kTile - 1) / kTile;
  const bool local = in.params->thresholdMode == ThresholdMode::kLocalTiles;
  out.kindBiased = local && in.params->kindBiasedMasks;
  out.biasedMasksWritten = out.kindBiased && in.writeBiasedMasks;
  if (out.biasedMasksWritten &&
      (!out.whiteCccMask.reshape(img.width, img.height) || !out.blackCccMask.reshape(img.width, img.height))) {
    return VisionError::kBadInput;
  }
  if (local) {
    localTileThresholds(img, *in.params, out);
  } else {
    const std::size_t n = std::size_t(out.tilesX) * out.tilesY;
    setAll(out, n, in.params->globalThreshold);
    out.noEdgeTiles = 0;
  }
  compareRows(img, out.biasedMasksWritten, out);
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
