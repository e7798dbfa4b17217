#pragma once
/// @file pose_math.hpp
/// Scalar-generic building blocks of the pose stage, on fixed-size Eigen types. Written once: the firmware
/// instantiates them with Q32 (Fixed<int64_t, 32>), the tests with the floating-point reference scalar, and the two
/// are compared. `S` must support + - * /, comparisons, `S(int)` and `sqrt`/`abs` by ADL (see core/fixed_eigen.hpp).
///
/// Conventions: X_cam = R X_model + t, camera x right, y down, z forward; model points on the plane z = 0, mm.
/// Normalised image coordinates are (x/z, y/z); "ideal" pixels are fx*x/z + cx, fy*y/z + cy (no distortion).
///
/// Ranges (Q32 = Q31.32, |v| < 2.1e9, step 2.3e-10), which the callers keep:
/// - normalised coordinates |x|,|y| < 4 (a 640 px frame at fx = 800 spans 0.4); distortion terms likewise O(1);
/// - rotations and unit vectors entries in [-1, 1]; Cayley parameters |a| < 1 (updates are small);
/// - millimetres: |t| < 20000, model points |X| < 5000; squared sums are formed only of normalised or
///   centroid-relative, size-normalised quantities (see planar_pose.hpp), never of raw millimetres squared
///   beyond 1e8.
/// Every function here is allocation free, bounded in time, and allowed in the frame loop.
#include <array>
#include <cmath>  // std::sqrt/std::abs for the reference scalar; Fixed<> brings its own by ADL

#include "core/fixed_eigen.hpp"  // first: defines eigen_assert before Eigen is seen
#include "core/scalar.hpp"

#include <Eigen/Geometry>  // MatrixBase::cross

namespace arreg::pose {

template <typename S>
using Vec2 = Eigen::Matrix<S, 2, 1>;
template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <typename S, int N>
using VecN = Eigen::Matrix<S, N, 1>;
template <typename S, int N>
using MatN = Eigen::Matrix<S, N, N>;

/// A rigid pose, X_cam = R X_model + t; t in mm.
template <typename S>
struct Pose {
  Mat3<S> R;
  Vec3<S> t;
};

/// Pinhole camera with aspect ratio: focal lengths and principal point in px.
template <typename S>
struct Pinhole {
  S fx, fy, cx, cy;
};

/// OpenCV radial-tangential distortion on normalised coordinates (k1, k2, p1, p2, k3); all zero = none.
template <typename S>
struct Distortion {
  S k1, k2, p1, p2, k3;
};

/// The small constant num/den in S (exact for powers of two in Fixed<>).
template <typename S>
S ratio(int num, int den) {
  return S(num) / S(den);
}

/// A sum of products rounded once: for Fixed<> the products are summed exactly in the wide intermediate
/// (__int128 for Q32) and rounded to nearest at the end, instead of once per product (fewer instructions than
/// `sum += a * b`, and at most 0.5 LSB of error whatever the number of terms); for floating point, `sum += a * b`.
/// Wraps like Fixed<>'s operators if the sum does not fit (the callers' ranges keep it inside: see above).
template <typename S>
struct ProductSum {
  S sum = S(0);
  void add(S a, S b) { sum += a * b; }
  S value() const { return sum; }
};

template <typename Rep, int F>
struct ProductSum<Fixed<Rep, F>> {
  using T = Fixed<Rep, F>;
  typename T::Wide sum = 0;
  void add(T a, T b) { sum += typename T::Wide(a.raw()) * typename T::Wide(b.raw()); }
  T value() const {
    return T::fromRaw(::arreg::detail::wrapTo<Rep>(::arreg::detail::shiftRound<typename T::Wide>(sum, F)));
  }
};

/// [a]x, the cross-product matrix: skew(a) * b == a x b.
template <typename S>
Mat3<S> skew(const Vec3<S>& a) {
  Mat3<S> m;
  m << S(0), -a.z(), a.y(), a.z(), S(0), -a.x(), -a.y(), a.x(), S(0);
  return m;
}

/// The Cayley transform C(a) = (I - [a]x)^-1 (I + [a]x) in closed form:
///   C(a) = ((1 - a.a) I + 2 a a^T + 2 [a]x) / (1 + a.a),
/// a rotation about a by 2 atan|a| (so C(w/2) = I + [w]x + O(|w|^2)); no trigonometry.
template <typename S>
Mat3<S> cayley(const Vec3<S>& a) {
  const S aa = a.squaredNorm();
  const S den = S(1) + aa;
  Mat3<S> m = (a * a.transpose()) * S(2) + skew(a) * S(2);
  m.diagonal().array() += S(1) - aa;
  return m * (S(1) / den);  // den in [1, 2): its reciprocal keeps full precision
}

/// One Bjorck step R <- R (3 I - R^T R) / 2: removes the first-order departure from orthonormality that rounding
/// leaves after a product of rotations (quadratic convergence; R must already be close to a rotation).
template <typename S>
Mat3<S> reorthonormalise(const Mat3<S>& r) {
  Mat3<S> k = -(r.transpose() * r);
  k.diagonal().array() += S(3);
  return (r * k) * ratio<S>(1, 2);
}

/// The rotation whose first two columns are closest (symmetrically) to the directions of a and b: normalise
/// both, then split their sum and difference, which are orthogonal, back into two unit vectors at 90 degrees;
/// third column r1 x r2. a and b must be non-zero and not parallel.
template <typename S>
Mat3<S> rotationFromColumns(const Vec3<S>& a, const Vec3<S>& b) {
  // one reciprocal per vector, multiplied in (a third of the divisions)
  const Vec3<S> ua = a * (S(1) / sqrtOf(a.squaredNorm()));
  const Vec3<S> ub = b * (S(1) / sqrtOf(b.squaredNorm()));
  Vec3<S> s = ua + ub;
  Vec3<S> d = ua - ub;
  s *= S(1) / sqrtOf(s.squaredNorm());
  d *= S(1) / sqrtOf(d.squaredNorm());
  const S invSqrt2 = S(1) / sqrtOf(S(2));
  Mat3<S> r;
  r.col(0) = (s + d) * invSqrt2;
  r.col(1) = (s - d) * invSqrt2;
  r.col(2) = r.col(0).cross(r.col(1));
  return r;
}

/// The smallest rotation taking unit vector n to unit vector m (axis n x m), by Rodrigues without angles:
///   R = I + [w]x + [w]x^2 / (1 + c),  w = n x m, c = n.m.
/// False (and `out` untouched) when n and m are nearly opposite (1 + c < 2^-20): the axis is then undefined.
template <typename S>
bool minimalRotation(const Vec3<S>& n, const Vec3<S>& m, Mat3<S>& out) {
  const S c = n.dot(m);
  if (S(1) + c < ratio<S>(1, 1 << 20)) return false;
  const Mat3<S> w = skew<S>(n.cross(m));
  out = Mat3<S>::Identity() + w + (w * w) * (S(1) / (S(1) + c));  // 1 + c in (0, 2]
  return true;
}

/// Removes OpenCV radial-tangential distortion from a normalised point by the fixed-point iteration
///   x <- (x_d - dx(x)) / (1 + k1 r^2 + k2 r^4 + k3 r^6)
/// (the iteration of OpenCV's undistortPoints), at most `iterations` steps; it stops early once a step moves the
/// point by less than 2^-30 (2.3e-7 px at f = 250 px). Converges when the distortion is a contraction there
/// (|k1| r^2 well below 1), which a calibrated lens satisfies inside its frame.
template <typename S>
Vec2<S> undistortNormalised(const Vec2<S>& xd, const Distortion<S>& k, int iterations) {
  Vec2<S> x = xd;
  const S tiny = ratio<S>(1, 1 << 30);
  for (int i = 0; i < iterations; ++i) {
    const S xx = x.x() * x.x();
    const S yy = x.y() * x.y();
    const S xy = x.x() * x.y();
    const S r2 = xx + yy;
    const S radial = S(1) + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
    const S dx = S(2) * k.p1 * xy + k.p2 * (r2 + S(2) * xx);
    const S dy = k.p1 * (r2 + S(2) * yy) + S(2) * k.p2 * xy;
    const Vec2<S> next((xd.x() - dx) / radial, (xd.y() - dy) / radial);
    const bool settled = absOf<S>(next.x() - x.x()) < tiny && absOf<S>(next.y() - x.y()) < tiny;
    x = next;
    if (settled) break;
  }
  return x;
}

/// Solves A x = b for symmetric positive definite A by LDL^T without square roots. False when a pivot is not
/// positive (A not positive definite at the working precision); `x` is then unspecified. Pivots are inverted
/// once and multiplied (N divisions instead of N(N+1)/2): meant for well-scaled systems (unit diagonal, as the
/// refinement's Jacobi-scaled normal equations), where pivots are <= 1 and their reciprocals keep full precision.
template <typename S, int N>
bool solveLdlt(const MatN<S, N>& a, const VecN<S, N>& b, VecN<S, N>& x) {
  MatN<S, N> l = MatN<S, N>::Zero();
  VecN<S, N> d, dInv;
  for (int j = 0; j < N; ++j) {
    S dj = a(j, j);
    for (int k = 0; k < j; ++k) dj -= l(j, k) * l(j, k) * d(k);
    if (!(dj > S(0))) return false;
    d(j) = dj;
    dInv(j) = S(1) / dj;
    for (int i = j + 1; i < N; ++i) {
      S v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k) * d(k);
      l(i, j) = v * dInv(j);
    }
  }
  for (int i = 0; i < N; ++i) {
    S v = b(i);
    for (int k = 0; k < i; ++k) v -= l(i, k) * x(k);
    x(i) = v;
  }
  for (int i = 0; i < N; ++i) x(i) = x(i) * dInv(i);
  for (int i = N - 1; i >= 0; --i) {
    S v = x(i);
    for (int k = i + 1; k < N; ++k) v -= l(k, i) * x(k);
    x(i) = v;
  }
  return true;
}

}  // namespace arreg::pose
