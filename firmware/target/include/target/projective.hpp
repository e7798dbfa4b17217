#pragma once
/// @file projective.hpp
/// The homography from the unit square to a quadrilateral, in Q32, and its inverse mapping: the
/// perspective-invariant frame in which the recogniser locates the fifth point. Allocation free, frame-loop safe.
///
/// H maps (u, v) to (x, y) = ((a u + b v + c) / w, (d u + e v + f) / w), w = g u + h v + 1, with
/// (0,0) -> q0, (1,0) -> q1, (1,1) -> q2, (0,1) -> q3. Solving the four correspondences (derivation in the .cpp)
/// gives c = x0, a = x1 - x0 + g x1, b = x3 - x0 + h x3 (likewise d, e, f for y), and g, h from the 2x2 system
///   g (x1 - x2) + h (x3 - x2) = x0 - x1 + x2 - x3,   g (y1 - y2) + h (y3 - y2) = y0 - y1 + y2 - y3.
/// When the quadrilateral is the image of a planar parallelogram, w is proportional to the depth of (u, v).
/// Range: corner coordinates |q| < 1000 units (callers pass pixels or mm divided by 64 and centred), so that
/// the adjugate's products (units^3) stay below 1e9.
#include <array>
#include <bit>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/geometry.hpp"

namespace arreg::target {

struct SquareHomography {
  Q32 a, b, c, d, e, f, g, h;  // the ninth entry is 1
};

/// The homography of the unit square onto quad q0..q3; false when q1, q2, q3 are (nearly) colinear.
bool squareToQuad(const std::array<Point2, 4>& quad, SquareHomography& out);

/// Homogeneous square coordinates of an image point under H^-1 (adjugate rows): (u, v) = (u / w, v / w).
struct SquarePoint {
  Q32 u, v, w;
};

/// The homogeneous (u, v, w) of image point p under H^-1; false when w = 0 (p maps to infinity). Callers that can
/// reject on u alone divide v only for the survivors; the bits are those of quadToSquare.
bool projectToSquare(const SquareHomography& hom, const Point2& p, SquarePoint& out);

/// Projective coordinates (u, v) of image point p under H^-1; false when p maps to infinity.
bool quadToSquare(const SquareHomography& hom, const Point2& p, Point2& uv);

/// An integer point: Q16 raw pixel coordinates relative to a quadrilateral's q0 (|x|, |y| < 2^29).
struct LocalQ16 {
  int64_t x, y;
};

/// A division-free estimate of p's u in the frame of q0 (the origin), q1, q2, q3, for rejecting a quadrilateral
/// before its homography: u = A l03(p) / (B l12(p) + A l03(p)), where l03, l12 are the lines u = 0 (q0 q3) and
/// u = 1 (q1 q2) and A : B puts u = infinity through the vanishing point of q0 q1 and q3 q2. Inputs are truncated
/// to 1/256 px and the products renormalised, so the estimate is not the Q32 homography's u to the bit: callers
/// widen their windows by a margin (tests/property/recogniser_property_test.cpp checks the margin never rejects a
/// quadrilateral whose Q32 u is inside). True when u may lie in [lo, hi] (also when the estimate is
/// ill-conditioned: p near the line u = infinity).
bool sideUMayLieIn(const std::array<LocalQ16, 3>& q123, LocalQ16 p, const Q32* lo, const Q32* hi, int windows);

/// The terms of sideUMayLieIn that depend on one of q2, q3 only, for a side (q0, q1, p fixed) searched against
/// many corner pairs: once per corner instead of once per pair. Integers in 1/256 px (as sideUMayLieIn truncates).
struct UCornerTerms {
  LocalQ16 q8;               ///< the corner, 1/256 px
  int64_t crossQ1 = 0;       ///< q x q1
  int64_t crossP = 0;        ///< q x p
  int64_t crossPFromQ1 = 0;  ///< (q - q1) x (p - q1)
};
/// `q`, `q1`, `p` as sideUMayLieIn takes them (relative to q0, Q16 raw).
UCornerTerms uCornerTerms(LocalQ16 q, LocalQ16 q1, LocalQ16 p);
/// sideUMayLieIn({q1, q2, q3}, p, ...) from the terms of q2 and q3 (of the same q1, p): the same verdict, to the
/// bit (the cross products it takes of differences are these terms' differences, exactly in integers).
bool sideUMayLieIn(const UCornerTerms& q2, const UCornerTerms& q3, const Q32* lo, const Q32* hi, int windows);

/// The denominator w = g u + h v + 1 at (u, v): proportional to depth for the image of a parallelogram.
inline Q32 depthFactor(const SquareHomography& hom, const Point2& uv) { return hom.g * uv.x + hom.h * uv.y + Q32(1); }

}  // namespace arreg::target
