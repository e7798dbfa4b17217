#pragma once
/// @file types.hpp
/// Plain 3-D fixed-point types of the overlay module: vectors, 3x3 matrices, rigid transforms, and the module's
/// error enum. Everything is Q31.32 (`Q32`): millimetres for positions (range +-2.1e9 mm, step 2.3e-10 mm) and
/// dimensionless for rotation entries. All functions are integer-only, allocation free and allowed in the frame loop.
#include <array>
#include <cstdint>

#include "core/fixed.hpp"

namespace arreg::overlay {

/// Errors of the overlay module.
enum class OverlayError : uint8_t {
  kModelFull,       ///< a builder ran out of vertices, edges or primitives (limits.hpp); the model is unchanged
  kUnknownGlyph,    ///< a label uses a character the stroke font does not define; the model is unchanged
  kLabelTooLong,    ///< a label is longer than limits::kMaxLabelChars
  kDegenerate,      ///< zero-length arrow, arrow parallel to its plane normal, outline of < 2 points, bad height
  kBadDisplay,      ///< display size outside 1..limits::kMaxDisplay*, or non-positive field of view / near plane
  kOutputFull,      ///< the caller's output buffer was too small; output holds what fitted
  kBadView,         ///< the eye framebuffer view is empty or its size differs from the calibration's display
  kSegmentOutside,  ///< the rasteriser got a segment outside the viewport (not from ProjectStage); it was skipped
};

/// A 3-D point or vector, Q31.32. Millimetres unless the owner says otherwise.
struct Vec3 {
  Q32 x, y, z;
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

constexpr Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator*(Q32 s, const Vec3& v) { return {s * v.x, s * v.y, s * v.z}; }
constexpr Q32 dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// Vec3 from integer millimetres (init-time convenience).
constexpr Vec3 vec3Mm(int64_t x, int64_t y, int64_t z) { return {Q32::fromInt(x), Q32::fromInt(y), Q32::fromInt(z)}; }

/// A 3x3 matrix, row-major, Q31.32 entries.
struct Mat3 {
  std::array<Q32, 9> m{};
  constexpr Q32 at(int r, int c) const { return m[std::size_t(r * 3 + c)]; }
  constexpr Q32& at(int r, int c) { return m[std::size_t(r * 3 + c)]; }
  static constexpr Mat3 identity() {
    Mat3 i;
    i.at(0, 0) = i.at(1, 1) = i.at(2, 2) = Q32::one();
    return i;
  }
};

constexpr Vec3 operator*(const Mat3& a, const Vec3& v) {
  return {a.at(0, 0) * v.x + a.at(0, 1) * v.y + a.at(0, 2) * v.z,
          a.at(1, 0) * v.x + a.at(1, 1) * v.y + a.at(1, 2) * v.z,
          a.at(2, 0) * v.x + a.at(2, 1) * v.y + a.at(2, 2) * v.z};
}
constexpr Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      p.at(r, c) = a.at(r, 0) * b.at(0, c) + a.at(r, 1) * b.at(1, c) + a.at(r, 2) * b.at(2, c);
  return p;
}

/// A rigid transform `to_T_from`: X_to = r * X_from + tMm. `r` is a rotation (orthonormal, det +1; not checked),
/// `tMm` in millimetres.
struct RigidTransform {
  Mat3 r = Mat3::identity();
  Vec3 tMm{};
};

/// a_T_c = a_T_b * b_T_c.
constexpr RigidTransform compose(const RigidTransform& aFromB, const RigidTransform& bFromC) {
  return {aFromB.r * bFromC.r, aFromB.r * bFromC.tMm + aFromB.tMm};
}
constexpr Vec3 apply(const RigidTransform& t, const Vec3& x) { return t.r * x + t.tMm; }

/// The object's pose from the pose stage, camera_T_model: X_cam = R X_model + t (camera x right, y down, z forward;
/// t in mm). Rotation entries Q32; translations up to +-5000 mm are the designed range.
using ObjectPose = RigidTransform;

/// a * b / c with one rounding (to nearest, ties away from zero) via a 128-bit intermediate, so a product that would
/// overflow Q32 (e.g. 1e5 px * 1e5 px) does not. Requires c != 0 (programmer error), |a * b| < 2^62 (the product of
/// the raws then fits __int128) and a quotient that fits Q32.
constexpr Q32 mulDiv(Q32 a, Q32 b, Q32 c) {
  const Int128 num = Int128(a.raw()) * Int128(b.raw());
  return Q32::fromRaw(int64_t(detail::divRound<Int128>(num, Int128(c.raw()))));
}

}  // namespace arreg::overlay
