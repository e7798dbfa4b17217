#include "overlay/trig.hpp"

namespace arreg::overlay {
namespace {

// Horner forms of the Taylor series; |x| <= pi/4 makes the first omitted term below 2e-12 (x^13/13!, x^14/14!).
Q32 sinSmall(Q32 x) {
  const Q32 x2 = x * x;
  const Q32 one = Q32::one();
  Q32 t = one - x2.divInt(110);
  t = one - (x2 * t).divInt(72);
  t = one - (x2 * t).divInt(42);
  t = one - (x2 * t).divInt(20);
  t = one - (x2 * t).divInt(6);
  return x * t;
}

Q32 cosSmall(Q32 x) {
  const Q32 x2 = x * x;
  const Q32 one = Q32::one();
  Q32 t = one - x2.divInt(132);
  t = one - (x2 * t).divInt(90);
  t = one - (x2 * t).divInt(56);
  t = one - (x2 * t).divInt(30);
  t = one - (x2 * t).divInt(12);
  return one - (x2 * t).divInt(2);
}

}  // namespace

SinCos sinCosOfTurnFraction(int64_t k, int64_t n) {
  k %= n;
  if (k < 0) k += n;
  // 4k/n quarter turns: quadrant q and the remainder r/n of a quarter turn, exact in integers.
  const int64_t quarters = 4 * k;
  const int64_t q = quarters / n;
  const int64_t r = quarters - q * n;
  Q32 s, c;
  if (2 * r <= n) {
    const Q32 a = kPiQ32.mulInt(r).divInt(2 * n);
    s = sinSmall(a);
    c = cosSmall(a);
  } else {
    // Beyond pi/4 use the complement, so the series argument stays below pi/4.
    const Q32 b = kPiQ32.mulInt(n - r).divInt(2 * n);
    s = cosSmall(b);
    c = sinSmall(b);
  }
  switch (q) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

}  // namespace arreg::overlay
