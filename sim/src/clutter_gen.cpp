// Seeded placement of clutter shapes (see clutter.hpp). Kept apart from the shape evaluation so the glyph table
// and the sampling rules do not crowd the per-pixel code.
#include "sim/clutter.hpp"
#include "sim/rng.hpp"

#include <cmath>
#include <numbers>

namespace arreg::sim {
namespace {

using Stroke = std::array<Eigen::Vector2d, 2>;
using Glyph = std::vector<Stroke>;

Stroke seg(double x0, double y0, double x1, double y1) { return {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)}; }

/// Letters with no closed loop (no O/0/D/B/P/Q/R/A/4/6/8/9), drawn in a 0.6 x 1 cell, y down.
const std::vector<Glyph>& glyphs() {
  static const std::vector<Glyph> table = {
      {seg(0, 0, 0, 1), seg(0, 0, .6, 0), seg(0, .5, .45, .5), seg(0, 1, .6, 1)},         // E
      {seg(0, 0, 0, 1), seg(0, 0, .6, 0), seg(0, .5, .45, .5)},                           // F
      {seg(0, 0, 0, 1), seg(.6, 0, .6, 1), seg(0, .5, .6, .5)},                           // H
      {seg(.3, 0, .3, 1), seg(.1, 0, .5, 0), seg(.1, 1, .5, 1)},                          // I
      {seg(0, 0, 0, 1), seg(0, .55, .6, 0), seg(.2, .4, .6, 1)},                          // K
      {seg(0, 0, 0, 1), seg(0, 1, .6, 1)},                                                // L
      {seg(0, 1, 0, 0), seg(0, 0, .3, .6), seg(.3, .6, .6, 0), seg(.6, 0, .6, 1)},        // M
      {seg(0, 1, 0, 0), seg(0, 0, .6, 1), seg(.6, 1, .6, 0)},                             // N
      {seg(0, 0, .6, 0), seg(.3, 0, .3, 1)},                                              // T
      {seg(0, 0, .3, 1), seg(.3, 1, .6, 0)},                                              // V
      {seg(0, 0, .15, 1), seg(.15, 1, .3, .4), seg(.3, .4, .45, 1), seg(.45, 1, .6, 0)},  // W
      {seg(0, 0, .6, 1), seg(.6, 0, 0, 1)},                                               // X
      {seg(0, 0, .3, .5), seg(.6, 0, .3, .5), seg(.3, .5, .3, 1)},                        // Y
      {seg(0, 0, .6, 0), seg(.6, 0, 0, 1), seg(0, 1, .6, 1)},                             // Z
      {seg(.15, .2, .35, 0), seg(.35, 0, .35, 1)},                                        // 1
      {seg(0, 0, .6, 0), seg(.6, 0, .2, 1)},                                              // 7
  };
  return table;
}

/// Writes 2..5 random glyphs, centred on the shape, rotated by angleRad, into s.strokesPx.
void makeText(ClutterShape& s, Rng& rng) {
  const int n = rng.uniformInt(2, 5);
  const double advance = 0.85;                                          // glyph pitch in cell heights
  const double width = n * advance - 0.25;                              // text box, cell heights
  const double h = 2.0 * (s.radiusPx * 0.92) / std::hypot(width, 1.0);  // box diagonal fits the bound
  s.strokeHalfWidthPx = std::max(0.8, 0.07 * h);
  const double c = std::cos(s.angleRad);
  const double sn = std::sin(s.angleRad);
  auto place = [&](const Eigen::Vector2d& cellPt, double x0) {
    const Eigen::Vector2d local((x0 + cellPt.x() - width / 2.0) * h, (cellPt.y() - 0.5) * h);
    return Eigen::Vector2d(s.centrePx.x() + c * local.x() - sn * local.y(),
                           s.centrePx.y() + sn * local.x() + c * local.y());
  };
  for (int i = 0; i < n; ++i) {
    const Glyph& g = glyphs()[rng.uniformInt(0, static_cast<int>(glyphs().size()) - 1)];
    for (const auto& st : g) {
      s.strokesPx.push_back({place(st[0], i * advance), place(st[1], i * advance)});
    }
  }
  s.radiusPx = s.radiusPx * 0.92 + s.strokeHalfWidthPx + 0.5;  // still a strict bound of every inked point
}

void setKindParameters(ClutterShape& s, Rng& rng) {
  switch (s.kind) {
    case ClutterKind::Disc: break;
    case ClutterKind::Ellipse:
      s.ratio = rng.uniform(0.3, 0.7);  // clearly non-circular
      break;
    case ClutterKind::Arc:
      s.ratio = rng.uniform(0.4, 0.75);
      s.spanRad = rng.uniform(200.0, 300.0) * std::numbers::pi / 180.0;
      break;
    case ClutterKind::EccentricRing: {
      s.ratio = rng.uniform(0.55, 0.75);
      const double rIn = s.ratio * s.radiusPx;
      const double e = rng.uniform(0.4, 0.5) * rIn;  // brief: offset >= 40 % of the inner radius
      s.discOffsetPx = {e, 0.0};                     // along the rotated x axis
      s.discRadiusPx = rIn - e - 0.08 * rIn;         // disc stays inside the hole with a gap
      break;
    }
    case ClutterKind::Text: makeText(s, rng); break;
    case ClutterKind::Checker: s.cells = rng.uniformInt(3, 6); break;
  }
}

bool clear(const ClutterShape& s, const std::vector<BoxPx>& avoid, const std::vector<ClutterShape>& placed,
           double margin) {
  for (const auto& b : avoid) {
    const Eigen::Vector2d nearest = s.centrePx.cwiseMax(b.min).cwiseMin(b.max);
    if ((s.centrePx - nearest).norm() < s.radiusPx + margin) {
      return false;
    }
  }
  for (const auto& o : placed) {
    if ((s.centrePx - o.centrePx).norm() < s.radiusPx + o.radiusPx + margin) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<ClutterShape> makeClutter(int width, int height, const std::vector<BoxPx>& avoid,
                                      const ClutterOptions& options) {
  Rng rng(options.seed);
  std::vector<ClutterShape> placed;
  for (int n = 0; n < options.count; ++n) {
    for (int attempt = 0; attempt < options.maxAttemptsPerShape; ++attempt) {
      ClutterShape s;
      s.kind = static_cast<ClutterKind>(rng.uniformInt(0, 5));
      s.radiusPx = rng.uniform(options.minSizePx, options.maxSizePx);
      s.angleRad = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const bool dark = rng.uniform() < 0.5;
      s.inkAlbedo = dark ? rng.uniform(0.04, 0.2) : rng.uniform(0.75, 0.95);
      s.altAlbedo = dark ? rng.uniform(0.75, 0.95) : rng.uniform(0.04, 0.2);
      const double m = s.radiusPx + options.marginPx;
      if (2.0 * m >= width || 2.0 * m >= height) {
        continue;
      }
      s.centrePx = {rng.uniform(m, width - m), rng.uniform(m, height - m)};
      setKindParameters(s, rng);
      if (clear(s, avoid, placed, options.marginPx)) {
        placed.push_back(std::move(s));
        break;
      }
    }
  }
  return placed;
}

}  // namespace arreg::sim
