#include "sim/clutter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace arreg::sim {
namespace {

/// p expressed in the shape's rotated frame (origin at the centre), pixels.
Eigen::Vector2d toLocal(const ClutterShape& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - s.centrePx;
  const double c = std::cos(s.angleRad);
  const double sn = std::sin(s.angleRad);
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y()};
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double f = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + f * ab)).norm();
}

double minStrokeDistance(const ClutterShape& s, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& seg : s.strokesPx) {
    best = std::min(best, segmentDistance(p, seg[0], seg[1]));
  }
  return best;
}

/// Angle of q in [0, 2 pi).
double angle0To2Pi(const Eigen::Vector2d& q) {
  const double a = std::atan2(q.y(), q.x());
  return a < 0.0 ? a + 2.0 * std::numbers::pi : a;
}

bool inArc(const ClutterShape& s, const Eigen::Vector2d& q) {
  const double d = q.norm();
  return d >= s.ratio * s.radiusPx && d < s.radiusPx && angle0To2Pi(q) < s.spanRad;
}

std::optional<double> checkerAt(const ClutterShape& s, const Eigen::Vector2d& q) {
  const double half = s.radiusPx / std::numbers::sqrt2;
  if (std::abs(q.x()) >= half || std::abs(q.y()) >= half) {
    return std::nullopt;
  }
  const double cell = 2.0 * half / s.cells;
  const int i = static_cast<int>((q.x() + half) / cell);
  const int j = static_cast<int>((q.y() + half) / cell);
  return ((i + j) % 2 == 0) ? s.inkAlbedo : s.altAlbedo;
}

/// Distance from v to the nearest grid line k * cell, k = 0..cells.
double gridLineDistance(double v, double cell, int cells) {
  const double k = std::clamp(std::round(v / cell), 0.0, static_cast<double>(cells));
  return std::abs(v - k * cell);
}

bool checkerEdgeNear(const ClutterShape& s, const Eigen::Vector2d& q, double rho) {
  const double half = s.radiusPx / std::numbers::sqrt2;
  if (std::abs(q.x()) > half + rho || std::abs(q.y()) > half + rho) {
    return false;
  }
  const double cell = 2.0 * half / s.cells;
  return gridLineDistance(q.x() + half, cell, s.cells) <= rho || gridLineDistance(q.y() + half, cell, s.cells) <= rho;
}

bool arcEdgeNear(const ClutterShape& s, const Eigen::Vector2d& q, double rho) {
  const double d = q.norm();
  const double rIn = s.ratio * s.radiusPx;
  if (std::abs(d - rIn) <= rho || std::abs(d - s.radiusPx) <= rho) {
    return true;
  }
  const Eigen::Vector2d e0(1.0, 0.0);
  const Eigen::Vector2d e1(std::cos(s.spanRad), std::sin(s.spanRad));
  return segmentDistance(q, rIn * e0, s.radiusPx * e0) <= rho || segmentDistance(q, rIn * e1, s.radiusPx * e1) <= rho;
}

}  // namespace

std::optional<double> clutterAlbedoAt(const ClutterShape& s, const Eigen::Vector2d& p) {
  if ((p - s.centrePx).squaredNorm() >= s.radiusPx * s.radiusPx) {
    return std::nullopt;
  }
  const Eigen::Vector2d q = toLocal(s, p);
  bool ink = false;
  switch (s.kind) {
    case ClutterKind::Disc:
      ink = true;  // inside the bounding radius
      break;
    case ClutterKind::Ellipse: {
      const double b = s.ratio * s.radiusPx;
      ink = std::hypot(q.x() / s.radiusPx, q.y() / b) < 1.0;
      break;
    }
    case ClutterKind::Arc: ink = inArc(s, q); break;
    case ClutterKind::EccentricRing:
      ink = q.norm() >= s.ratio * s.radiusPx || (q - s.discOffsetPx).norm() < s.discRadiusPx;
      break;
    case ClutterKind::Text: ink = minStrokeDistance(s, p) < s.strokeHalfWidthPx; break;
    case ClutterKind::Checker: return checkerAt(s, q);
  }
  return ink ? std::optional<double>(s.inkAlbedo) : std::nullopt;
}

bool clutterEdgeNear(const ClutterShape& s, const Eigen::Vector2d& p, double rho) {
  const double dc = (p - s.centrePx).norm();
  if (dc > s.radiusPx + rho) {
    return false;
  }
  const Eigen::Vector2d q = toLocal(s, p);
  switch (s.kind) {
    case ClutterKind::Disc: return std::abs(dc - s.radiusPx) <= rho;
    case ClutterKind::Ellipse: {
      // |grad f| <= 1 / b for f = |diag(1/a, 1/b) q|, so f changes by at most rho / b over the disc.
      const double b = s.ratio * s.radiusPx;
      return std::abs(std::hypot(q.x() / s.radiusPx, q.y() / b) - 1.0) <= rho / b;
    }
    case ClutterKind::Arc: return arcEdgeNear(s, q, rho);
    case ClutterKind::EccentricRing:
      return std::abs(dc - s.radiusPx) <= rho || std::abs(dc - s.ratio * s.radiusPx) <= rho ||
             std::abs((q - s.discOffsetPx).norm() - s.discRadiusPx) <= rho;
    case ClutterKind::Text: {
      const double d = minStrokeDistance(s, p);  // 1-Lipschitz
      return std::abs(d - s.strokeHalfWidthPx) <= rho;
    }
    case ClutterKind::Checker: return checkerEdgeNear(s, q, rho);
  }
  return true;
}

}  // namespace arreg::sim
