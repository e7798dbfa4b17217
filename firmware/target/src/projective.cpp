#include "target/projective.hpp"

#include <algorithm>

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

namespace {
using I128 = Int128;
int64_t crossL(LocalQ16 a, LocalQ16 b) { return a.x * b.y - a.y * b.x; }
LocalQ16 minus(LocalQ16 a, LocalQ16 b) { return {a.x - b.x, a.y - b.y}; }
LocalQ16 toQ8(LocalQ16 a) { return {a.x >> 8, a.y >> 8}; }
int64_t abs64(int64_t v) { return v < 0 ? -v : v; }
/// a and b (|a|, |b| < 2^88) shifted right alike to fit 19 bits: their ratio kept to 2^-18.
void fit19(I128& a, I128& b) {
  const I128 m = (a < 0 ? -a : a) | (b < 0 ? -b : b);
  const uint64_t hi = uint64_t(m >> 64), lo = uint64_t(m);
  const int bits = hi != 0 ? 64 + int(std::bit_width(hi)) : int(std::bit_width(lo));
  if (bits > 19) a >>= bits - 19, b >>= bits - 19;
}

// Coordinates at 1/256 px (|x| < 2^21 for the +-4096 px the recogniser allows): crosses < 2^43, A and B < 2^88
// cut to 19 bits, so N = A l03 and D = B l12 + N stay below 2^63 and N 2^32, lo D (|lo| < 2^36) fit 2^127.
/// The estimate from the cross products of the truncated q1, q2, q3, p that sideUMayLieIn needs (see there).
bool uEstimateIn(int64_t sn, int64_t sd, int64_t c21, int64_t c31, int64_t c3p, int64_t c2p1, const Q32* lo,
                 const Q32* hi, int windows) {
  I128 a = I128(sd - sn) * c21, b = I128(sn) * c31;
  fit19(a, b);
  int64_t n = int64_t(a) * c3p;
  const int64_t t = int64_t(b) * c2p1;
  int64_t d = t + n;
  if (abs64(d) <= ((abs64(t) + abs64(n)) >> 16)) return true;  // near u = infinity (or degenerate): no estimate
  if (d < 0) n = -n, d = -d;
  const I128 n32 = I128(n) << 32;
  for (int w = 0; w < windows; ++w)
    if (n32 >= I128(lo[w].raw()) * d && n32 <= I128(hi[w].raw()) * d) return true;
  return false;
}

}  // namespace

bool sideUMayLieIn(const std::array<LocalQ16, 3>& q123, LocalQ16 p, const Q32* lo, const Q32* hi, int windows) {
  const LocalQ16 q1 = toQ8(q123[0]), q2 = toQ8(q123[1]), q3 = toQ8(q123[2]), pp = toQ8(p);
  const LocalQ16 d32 = minus(q2, q3), d21 = minus(q2, q1);
  return uEstimateIn(crossL(d32, q3), crossL(d32, q1), crossL(d21, q1), crossL(q3, q1), crossL(q3, pp),
                     crossL(d21, minus(pp, q1)), lo, hi, windows);
}

UCornerTerms uCornerTerms(LocalQ16 q, LocalQ16 q1, LocalQ16 p) {
  const LocalQ16 q8 = toQ8(q), q18 = toQ8(q1), p8 = toQ8(p);
  return UCornerTerms{q8, crossL(q8, q18), crossL(q8, p8), crossL(minus(q8, q18), minus(p8, q18))};
}

bool sideUMayLieIn(const UCornerTerms& q2, const UCornerTerms& q3, const Q32* lo, const Q32* hi, int windows) {
  // (q2 - q3) x q3 = q2 x q3, (q2 - q3) x q1 = q2 x q1 - q3 x q1 and (q2 - q1) x q1 = q2 x q1: integer identities
  // (every product below 2^43), so the same values as sideUMayLieIn's
  return uEstimateIn(crossL(q2.q8, q3.q8), q2.crossQ1 - q3.crossQ1, q2.crossQ1, q3.crossQ1, q3.crossP, q2.crossPFromQ1,
                     lo, hi, windows);
}

}  // namespace arreg::target
