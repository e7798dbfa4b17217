#include "cli/debug_panels.hpp"

namespace arreg::cli {

void greyToRgb(ConstGreyView in, RgbView out) {
  for (int y = 0; y < in.height && y < out.height; ++y)
    for (int x = 0; x < in.width && x < out.width; ++x) {
      const uint8_t v = in.at(x, y);
      out.set(x, y, Rgb{v, v, v});
    }
}

void drawCrosshair(RgbView image, int cx, int cy, int halfLength, CrosshairShape shape, Rgb colour) {
  for (int d = -halfLength; d <= halfLength; ++d) {
    // Plus: the arms are (d, 0) and (0, d); cross: (d, d) and (d, -d).
    const int ax = d, ay = shape == CrosshairShape::kPlus ? 0 : d;
    const int bx = shape == CrosshairShape::kPlus ? 0 : d, by = shape == CrosshairShape::kPlus ? d : -d;
    if (image.contains(cx + ax, cy + ay)) image.set(cx + ax, cy + ay, colour);
    if (image.contains(cx + bx, cy + by)) image.set(cx + bx, cy + by, colour);
  }
}

int crosshairHalfLength(Q16 outerRadiusPx) {
  const int64_t h = (outerRadiusPx.mulInt(3)).divInt(2).roundToInt();
  // Clamp: a radius is at most a frame wide; 4 px keeps tiny CCCs visible.
  if (h < 4) return 4;
  return h > limits::kMaxFrameWidth ? limits::kMaxFrameWidth : int(h);
}

void drawDetections(RgbView image, const IVector<vision::Ccc>& cccs) {
  for (const vision::Ccc& c : cccs) {
    const bool black = c.kind == vision::CccKind::kBlack;
    drawCrosshair(image, int(c.x.roundToInt()), int(c.y.roundToInt()), crosshairHalfLength(c.outerRadiusPx),
                  black ? CrosshairShape::kPlus : CrosshairShape::kCross, black ? kBlackCccColour : kWhiteCccColour);
  }
}

}  // namespace arreg::cli
