#pragma once
/// An independent double-precision reference of the overlay projection (tests only). It follows the textbook
/// order (model -> camera -> eye, no composed transform), derives the focal length with std::tan, clips to the near
/// plane by the parametric form and to the viewport with Liang-Barsky, so it shares no code path with the fixed-point
/// ProjectStage beyond the input numbers.
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "fixed_double.hpp"
#include "overlay/eye.hpp"
#include "overlay/types.hpp"

namespace arreg::test {

struct RefVec3 {
  double x, y, z;
};

struct RefTransform {
  std::array<double, 9> r{};
  RefVec3 t{};
};

inline RefVec3 toRef(const overlay::Vec3& v) { return {toDouble(v.x), toDouble(v.y), toDouble(v.z)}; }

inline RefTransform toRef(const overlay::RigidTransform& t) {
  RefTransform out;
  for (int i = 0; i < 9; ++i) out.r[std::size_t(i)] = toDouble(t.r.m[std::size_t(i)]);
  out.t = toRef(t.tMm);
  return out;
}

inline RefVec3 apply(const RefTransform& t, const RefVec3& v) {
  const auto& r = t.r;
  return {r[0] * v.x + r[1] * v.y + r[2] * v.z + t.t.x, r[3] * v.x + r[4] * v.y + r[5] * v.z + t.t.y,
          r[6] * v.x + r[7] * v.y + r[8] * v.z + t.t.z};
}

/// The eye's pinhole from first principles: f = (w / 2) / tan(fov / 2), centre at ((w - 1) / 2, (h - 1) / 2).
struct RefDisplay {
  double f, cx, cy, nearMm;
  int width, height;
  static RefDisplay fromFov(int width, int height, double fovXDeg, double nearMm) {
    const double f = 0.5 * width / std::tan(0.5 * fovXDeg * std::numbers::pi / 180.0);
    return {f, 0.5 * (width - 1), 0.5 * (height - 1), nearMm, width, height};
  }
};

struct RefPoint2 {
  double x, y;
};

inline RefPoint2 project(const RefDisplay& d, const RefVec3& e) {
  return {d.cx + d.f * e.x / e.z, d.cy + d.f * e.y / e.z};
}

/// Model point -> eye, the long way round.
inline RefVec3 toEye(const RefTransform& eyeFromCam, const RefTransform& camFromModel, const RefVec3& m) {
  return apply(eyeFromCam, apply(camFromModel, m));
}

/// Near-plane (z >= near) then Liang-Barsky viewport clip of an eye-space segment; nullopt when nothing is visible.
inline std::optional<std::array<RefPoint2, 2>> clipSegment(const RefDisplay& d, RefVec3 a, RefVec3 b) {
  if (a.z < d.nearMm && b.z < d.nearMm) return std::nullopt;
  const auto lerp = [](const RefVec3& p, const RefVec3& q, double t) {
    return RefVec3{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.z + t * (q.z - p.z)};
  };
  if (a.z < d.nearMm) a = lerp(a, b, (d.nearMm - a.z) / (b.z - a.z));
  if (b.z < d.nearMm) b = lerp(b, a, (d.nearMm - b.z) / (a.z - b.z));
  const RefPoint2 p = project(d, a);
  const RefPoint2 q = project(d, b);
  const double dx = q.x - p.x, dy = q.y - p.y;
  const double pk[4] = {-dx, dx, -dy, dy};
  const double qk[4] = {p.x + 0.5, d.width - 0.5 - p.x, p.y + 0.5, d.height - 0.5 - p.y};
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (pk[i] == 0.0) {
      if (qk[i] < 0.0) return std::nullopt;
      continue;
    }
    const double t = qk[i] / pk[i];
    if (pk[i] < 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
  }
  if (t0 > t1) return std::nullopt;
  return std::array<RefPoint2, 2>{RefPoint2{p.x + t0 * dx, p.y + t0 * dy}, RefPoint2{p.x + t1 * dx, p.y + t1 * dy}};
}

}  // namespace arreg::test
