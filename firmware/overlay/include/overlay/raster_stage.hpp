#pragma once
/// @file raster_stage.hpp
/// Anti-aliased line rasteriser into one eye's 8-bit framebuffer. A see-through display adds light, so 0 is
/// transparent, 255 full brightness, and lines blend by saturating addition.
///
/// Coverage model: a segment is a line one pixel thick (measured perpendicular to it). Along the major axis each
/// pixel column (row, for steep lines) receives the fraction of the column the segment spans (box filter, so the
/// ends fade over half a pixel and polylines join without a seam); across it the exact overlap of the column's cross
/// section [c - w/2, c + w/2] (w = length / major extent, 1..sqrt 2) with each pixel. The intensity of a segment
/// therefore sums to length * intensity exactly before per-pixel rounding (measured within 0.3 % after it), and each
/// column's light is centred on the ideal line up to the binning of its cross section into whole pixels (a segment's
/// intensity centroid measured within 0.05 px of the line, tests/unit/overlay_raster_test.cpp). Peak brightness is
/// the full intensity, so lines stay bright on the dim see-through display. Integer arithmetic only (Q16 positions,
/// 64-bit products), so host and board draw identical bits.
#include <cstdint>

#include "core/image_view.hpp"
#include "core/result.hpp"
#include "overlay/project_stage.hpp"
#include "overlay/types.hpp"

namespace arreg::overlay {

struct RasterParams {
  uint8_t intensity = 255;  ///< brightness of a fully covered pixel
};

/// Draws ProjectedOverlay segments. Stateless apart from its parameters and a rejection counter; allocation free;
/// allowed in the frame loop. Does not clear the framebuffer (see clearEye).
class RasterStage {
 public:
  explicit RasterStage(RasterParams p = {}) : params_(p) {}

  /// Adds every segment of `in` into `eye`. kBadView when `eye` is empty or its size differs from in.width x
  /// in.height. Segments with an endpoint more than one pixel outside the viewport (which ProjectStage never emits)
  /// are skipped and counted; the rest are drawn and kSegmentOutside returned. Never writes outside `eye`.
  [[nodiscard]] Status<OverlayError> run(const ProjectedOverlay& in, GreyView eye);

  /// Segments skipped for lying outside the viewport, since construction.
  uint32_t rejectedSegments() const { return rejected_; }

  /// Starts one eye's frame: at most `columns` major-axis columns (each <= 3 pixels of one line's cross section)
  /// are drawn until the next call, over every run(). The first segment that does not fit, and every later one,
  /// is skipped and counted (cappedSegments): the frame shows the overlays drawn first, the rest missing. The
  /// rasteriser's cost is then bounded by the budget, not by the models. Until the first call: no limit.
  void beginEye(uint32_t columns) { columnsLeft_ = columns; }
  /// Columns the current eye may still draw.
  uint32_t columnsLeft() const { return columnsLeft_; }
  /// Segments skipped because the column budget was spent, since construction.
  uint32_t cappedSegments() const { return capped_; }

 private:
  RasterParams params_;
  uint32_t rejected_ = 0;
  uint32_t capped_ = 0;
  uint32_t columnsLeft_ = UINT32_MAX;
};

/// Draws one segment (endpoints in display px, Q16, within one pixel of the viewport) with saturating addition.
/// Pixels outside `eye` are not touched. Exposed for tests.
void drawSegment(GreyView eye, const Segment2& s, uint8_t intensity);

/// Major-axis columns drawSegment steps through for `s` in a width x height view (its cost: <= 3 pixels each).
uint32_t segmentColumns(const Segment2& s, int width, int height);

/// Sets every pixel of `eye` to 0 (transparent).
void clearEye(GreyView eye);

}  // namespace arreg::overlay
