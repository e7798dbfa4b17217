#pragma once
/// @file refine.hpp
/// Levenberg-Marquardt refinement of a pose over N points, minimising the squared reprojection error in ideal
/// (undistorted) pixels; the rotation is updated by the Cayley transform (no trigonometry) and re-orthonormalised.
/// Scalar-generic; see pose_math.hpp for conventions and ranges.
///
/// Unknowns: delta = (w, dt), w a small rotation applied on the left (R <- C(w/2) R = (I + [w]x + ...) R), dt in
/// mm. For a point q = R X, p = q + t, u = fx p.x/p.z + cx: du/dp = g = (fx/z, 0, -fx x/z^2), du/dw = q x g,
/// du/dt = g (likewise for v). The normal equations J^T J delta = -J^T e are scaled by powers of two to a
/// diagonal in [1/4, 1] (Jacobi-like, exact) before the damped solve, so every entry of the system is in [-1, 1]
/// whatever the units: this is what keeps the fixed-point solve accurate. Magnitudes: |g| ~ fx/z <= 10, |q x g| <= fx |X| / z <= 2e4,
/// so J^T J <= 5 * 2 * 4e8 = 4e9 would only be reached for a 5 m target at arm's length; for the 160 x 100 mm
/// target at >= 300 mm it stays below 1e6.
#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>

#include "pose/pose_math.hpp"

namespace arreg::pose {

/// Limits of one refinement.
struct RefineLimits {
  int maxIterations = 10;  ///< LM iterations (each one residual and Jacobian evaluation)
};

/// What a refinement did: final cost (sum of squared 2-D errors, px^2) and iterations used; ok false when the
/// starting pose put a point behind the camera (or the system was singular from the start).
template <typename S>
struct RefineReport {
  S costPx2 = S(0);
  int iterations = 0;
  bool ok = false;
};

namespace detail {

/// The upper triangle of a 6x6 matrix, row by row: entry e is (kTriRow[e], kTriCol[e]).
inline constexpr std::array<int, 21> kTriRow = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 4, 4, 5};
inline constexpr std::array<int, 21> kTriCol = {0, 1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 2, 3, 4, 5, 3, 4, 5, 4, 5, 5};

/// One point's share of the normal equations, unrolled at compile time: a += ju ju^T + jv jv^T (upper triangle),
/// b += ju eu + jv ev. ju's entry 4 (du/dty) and jv's entry 3 (dv/dtx) are structurally zero and left out: exact,
/// since a zero product adds nothing to an exact sum.
template <typename S, std::size_t... E>
void addPoint(std::array<ProductSum<S>, 21>& a, std::array<ProductSum<S>, 6>& b, const std::array<S, 6>& ju,
              const std::array<S, 6>& jv, S eu, S ev, std::index_sequence<E...>) {
  const auto entry = [&]<std::size_t I>(std::integral_constant<std::size_t, I>) {
    constexpr int r = kTriRow[I], c = kTriCol[I];
    if constexpr (r != 4 && c != 4) a[I].add(ju[r], ju[c]);
    if constexpr (r != 3 && c != 3) a[I].add(jv[r], jv[c]);
  };
  (entry(std::integral_constant<std::size_t, E>{}), ...);
  for (int r = 0; r < 6; ++r) {
    if (r != 4) b[std::size_t(r)].add(ju[std::size_t(r)], eu);
    if (r != 3) b[std::size_t(r)].add(jv[std::size_t(r)], ev);
  }
}

/// Normal equations of the reprojection error at `pose`: J^T J (6x6), J^T e, and the cost. False when a point
/// is not at least 1 mm in front of the camera. Every entry is one ProductSum over the points (rounded once).
/// For a point q = R X, p = q + t: ju = (q x gu, gu), gu = (fx/z, 0, -fx x/z^2); jv = (q x gv, gv),
/// gv = (0, fy/z, -fy y/z^2); the cross products are written out without their zero terms.
template <typename S, int N>
bool normalEquations(const std::array<Vec2<S>, N>& modelMm, const std::array<Vec2<S>, N>& idealPx,
                     const Pinhole<S>& cam, const Pose<S>& pose, MatN<S, 6>& jtj, VecN<S, 6>& jte, S& cost) {
  // 1/z is formed as (K/z)/K with K = 2^12 so that it keeps ~30 significant bits in fixed point for z <= 2e4 mm.
  const S k = S(4096);
  const S invK = ratio<S>(1, 4096);
  std::array<ProductSum<S>, 21> a;  // upper triangle of J^T J, row by row
  std::array<ProductSum<S>, 6> b;
  ProductSum<S> c;
  for (int i = 0; i < N; ++i) {
    const Vec3<S> q = pose.R.template leftCols<2>() * modelMm[i];
    const S pz = q.z() + pose.t.z();
    if (!(pz > S(1))) return false;
    const S kz = k / pz;
    const S xn = ((q.x() + pose.t.x()) * kz) * invK;
    const S yn = ((q.y() + pose.t.y()) * kz) * invK;
    const S fxz = (cam.fx * kz) * invK;
    const S fyz = (cam.fy * kz) * invK;
    const S eu = cam.fx * xn + cam.cx - idealPx[i].x();
    const S ev = cam.fy * yn + cam.cy - idealPx[i].y();
    const S guz = -fxz * xn, gvz = -fyz * yn;
    const std::array<S, 6> ju = {q.y() * guz, q.z() * fxz - q.x() * guz, -(q.y() * fxz), fxz, S(0), guz};
    const std::array<S, 6> jv = {q.y() * gvz - q.z() * fyz, -(q.x() * gvz), q.x() * fyz, S(0), fyz, gvz};
    addPoint<S>(a, b, ju, jv, eu, ev, std::make_index_sequence<21>{});
    c.add(eu, eu);
    c.add(ev, ev);
  }
  for (std::size_t e = 0; e < 21; ++e) jtj(kTriRow[e], kTriCol[e]) = jtj(kTriCol[e], kTriRow[e]) = a[e].value();
  for (int r = 0; r < 6; ++r) jte(r) = b[std::size_t(r)].value();
  cost = c.value();
  return true;
}

/// Applies delta = (w, dt): R <- C(w/2) R, t <- t + dt. C is a rotation up to rounding (~1e-10 per entry in Q32),
/// so R stays orthonormal to ~1e-9 over the iteration budget; refinePose re-orthonormalises once at the end.
template <typename S>
Pose<S> applyUpdate(const Pose<S>& pose, const VecN<S, 6>& delta) {
  Pose<S> next;
  const Vec3<S> halfW = delta.template head<3>() * ratio<S>(1, 2);
  next.R = cayley<S>(halfW) * pose.R;
  next.t = pose.t + delta.template tail<3>();
  return next;
}

/// The normal equations scaled to a diagonal in [1/4, 1]: a = D J^T J D, b = -D J^T e, D a diagonal of powers
/// of two (exact in fixed point: no square root, no division, no rounding in the scaling itself). Formed once per
/// accepted evaluation; each damping level then only changes the diagonal.
template <typename S>
struct ScaledSystem {
  MatN<S, 6> a;
  VecN<S, 6> b;
  VecN<S, 6> scale;  ///< D
  bool ok = false;
};

/// The power of two 2^-k that brings a positive diagonal v into [1/4, 1] once squared (v 4^-k in [1/4, 1]), at
/// most 32 steps either way (diagonals in [2^-64, 2^64]; Q32 holds [2^-32, 2^31]): by halving and doubling for
/// floating point, from the position of the highest set bit for Fixed<> (exact: no rounding).
template <typename S>
S diagonalScale(S v) {
  S sc = S(1);
  for (int k = 0; k < 32 && v > S(1); ++k) v *= ratio<S>(1, 4), sc *= ratio<S>(1, 2);
  for (int k = 0; k < 32 && v < ratio<S>(1, 4); ++k) v *= S(4), sc *= S(2);
  return sc;
}

template <typename Rep, int F>
Fixed<Rep, F> diagonalScale(Fixed<Rep, F> v) {
  // raw in [2^m, 2^(m+1)); raw 4^-k in [2^(F-2), 2^F] for m - 2k in {F - 2, F - 1}
  const int m = 63 - __builtin_clzll(uint64_t(v.raw()));
  const int k = std::clamp((m - F + 2) >> 1, -(int(sizeof(Rep)) * 8 - 2 - F), F);  // 2^-k must fit Rep
  return Fixed<Rep, F>::fromRaw(Rep(1) << (F - k));
}

template <typename S>
ScaledSystem<S> scaleSystem(const MatN<S, 6>& jtj, const VecN<S, 6>& jte) {
  ScaledSystem<S> sys;
  for (int i = 0; i < 6; ++i) {
    if (!(jtj(i, i) > S(0))) return sys;
    sys.scale(i) = diagonalScale(jtj(i, i));
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) sys.a(i, j) = sys.a(j, i) = (sys.scale(i) * jtj(i, j)) * sys.scale(j);
    sys.b(i) = -(sys.scale(i) * jte(i));
  }
  sys.ok = true;
  return sys;
}

/// The damped step: (a + lambda diag(a)) y = b, delta = D y (Marquardt's scaling of the damping).
template <typename S>
bool dampedStep(const ScaledSystem<S>& sys, S lambda, VecN<S, 6>& delta) {
  if (!sys.ok) return false;
  MatN<S, 6> a = sys.a;
  for (int i = 0; i < 6; ++i) a(i, i) += lambda * a(i, i);
  VecN<S, 6> y;
  if (!solveLdlt<S, 6>(a, sys.b, y)) return false;
  delta = sys.scale.cwiseProduct(y);
  return true;
}

/// True when the step no longer moves the pose: rotation below 2^-20 rad (5.5e-5 degree) and translation below
/// 2^-10 mm (1e-3 mm) in every component, 1000x below the accuracy asked for (0.05 degree, 0.05 % of 300 mm).
/// In fixed point, rounding noise in J^T e, amplified along the weak direction of a face-on target, keeps
/// steps of ~1e-7 rad alive: a finer threshold would only spend the iteration budget on noise.
template <typename S>
bool negligible(const VecN<S, 6>& delta) {
  const S rotTiny = ratio<S>(1, 1 << 20);
  const S mmTiny = ratio<S>(1, 1 << 10);
  for (int i = 0; i < 3; ++i)
    if (!(absOf<S>(delta(i)) < rotTiny) || !(absOf<S>(delta(i + 3)) < mmTiny)) return false;
  return true;
}

}  // namespace detail

/// Refines `pose` in place over N model points (plane z = 0, mm) observed at ideal pixels `idealPx`.
/// Levenberg-Marquardt: damping starts at 2^-10, shrinks 8x after a step that lowers the cost (floor 2^-20) and
/// grows 8x after one that does not (the pose is kept); stops at a negligible step, when damping exceeds 2^10, or
/// after limits.maxIterations steps. The negligible step is applied without evaluating it (an evaluation costs as
/// much as an iteration; the step moves the pose by less than `negligible`'s thresholds, which changes the cost by
/// a second-order amount: costPx2 is the cost before it). Otherwise the cost never increases.
template <typename S, int N>
RefineReport<S> refinePose(const std::array<Vec2<S>, N>& modelMm, const std::array<Vec2<S>, N>& idealPx,
                           const Pinhole<S>& cam, const RefineLimits& limits, Pose<S>& pose) {
  RefineReport<S> report;
  MatN<S, 6> jtj;
  VecN<S, 6> jte;
  if (!detail::normalEquations<S, N>(modelMm, idealPx, cam, pose, jtj, jte, report.costPx2)) return report;
  report.ok = true;
  detail::ScaledSystem<S> sys = detail::scaleSystem<S>(jtj, jte);
  S lambda = ratio<S>(1, 1 << 10);
  const S lambdaMin = ratio<S>(1, 1 << 20);
  const S lambdaMax = S(1 << 10);
  const S shrink = ratio<S>(1, 8);
  while (report.iterations < limits.maxIterations && lambda <= lambdaMax) {
    ++report.iterations;
    VecN<S, 6> delta;
    if (!detail::dampedStep<S>(sys, lambda, delta)) {
      lambda *= S(8);
      continue;
    }
    if (detail::negligible<S>(delta)) {  // converged: the step is taken without its evaluation (see above)
      pose = detail::applyUpdate<S>(pose, delta);
      break;
    }
    const Pose<S> next = detail::applyUpdate<S>(pose, delta);
    S nextCost;
    const bool valid = detail::normalEquations<S, N>(modelMm, idealPx, cam, next, jtj, jte, nextCost);
    if (valid && !(nextCost > report.costPx2)) {
      pose = next;
      report.costPx2 = nextCost;
      sys = detail::scaleSystem<S>(jtj, jte);
      lambda = lambda * shrink < lambdaMin ? lambdaMin : lambda * shrink;
    } else {
      lambda *= S(8);
    }
  }
  if (report.iterations > 0) pose.R = reorthonormalise<S>(pose.R);  // the steps' rounding drift, once
  return report;
}

}  // namespace arreg::pose
