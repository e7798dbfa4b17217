#include "target/projective.hpp"

namespace arreg::target {

// Derivation: with (u,v) = (0,0) -> q0 the denominator is 1, so c = x0 and f = y0. (1,0) -> q1 gives
// (a + c) / (g + 1) = x1, i.e. a = x1 - x0 + g x1; (0,1) -> q3 gives b = x3 - x0 + h x3. (1,1) -> q2 gives
// a + b + c = x2 (g + h + 1); substituting a, b, c leaves g (x1 - x2) + h (x3 - x2) = x0 - x1 + x2 - x3, and the same
// with y: a 2x2 system for g, h (zero right side for a parallelogram, hence g = h = 0: affine).
bool squareToQuad(const std::array<Point2, 4>& q, SquareHomography& out) {
  const Q32 dx1 = q[1].x - q[2].x, dx2 = q[3].x - q[2].x, dx3 = q[0].x - q[1].x + q[2].x - q[3].x;
  const Q32 dy1 = q[1].y - q[2].y, dy2 = q[3].y - q[2].y, dy3 = q[0].y - q[1].y + q[2].y - q[3].y;
  const Q32 den = dx1 * dy2 - dx2 * dy1;
  // q1, q2, q3 (nearly) colinear: g and h would not fit Q32. 2^-20 units^2 is 0.004 px^2 for 64 px units.
  if (abs(den) < Q32::fromRaw(int64_t(1) << 12)) return false;
  out.g = (dx3 * dy2 - dx2 * dy3) / den;
  out.h = (dx1 * dy3 - dx3 * dy1) / den;
  out.a = q[1].x - q[0].x + out.g * q[1].x;
  out.b = q[3].x - q[0].x + out.h * q[3].x;
  out.c = q[0].x;
  out.d = q[1].y - q[0].y + out.g * q[1].y;
  out.e = q[3].y - q[0].y + out.h * q[3].y;
  out.f = q[0].y;
  return true;
}

// H^-1 is proportional to the adjugate of [[a b c] [d e f] [g h 1]]; the common factor cancels in u'/w', v'/w'.
// With c = f = 0 (q0 at the origin, as the recogniser passes its quads) the terms with c or f vanish and the
// products by one are exact, so the short form gives the same bits with 12 products instead of 18.
bool projectToSquare(const SquareHomography& m, const Point2& p, SquarePoint& out) {
  if (m.c.raw() == 0 && m.f.raw() == 0) {
    out.u = m.e * p.x + (-m.b) * p.y;
    out.v = (-m.d) * p.x + m.a * p.y;
    out.w = (m.d * m.h - m.e * m.g) * p.x + (m.b * m.g - m.a * m.h) * p.y + (m.a * m.e - m.b * m.d);
    return out.w.raw() != 0;
  }
  const Q32 one = Q32(1);
  out.u = (m.e * one - m.f * m.h) * p.x + (m.c * m.h - m.b * one) * p.y + (m.b * m.f - m.c * m.e);
  out.v = (m.f * m.g - m.d * one) * p.x + (m.a * one - m.c * m.g) * p.y + (m.c * m.d - m.a * m.f);
  out.w = (m.d * m.h - m.e * m.g) * p.x + (m.b * m.g - m.a * m.h) * p.y + (m.a * m.e - m.b * m.d);
  return out.w.raw() != 0;
}

bool quadToSquare(const SquareHomography& m, const Point2& p, Point2& uv) {
  SquarePoint h;
  if (!projectToSquare(m, p, h)) return false;
  uv = Point2{h.u / h.w, h.v / h.w};
  return true;
}

}  // namespace arreg::target
