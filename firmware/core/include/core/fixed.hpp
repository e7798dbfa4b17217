#pragma once
/// @file fixed.hpp
/// The one fixed-point value type of arreg: `Fixed<Rep, FracBits>`.
///
/// A value is `raw / 2^FracBits`, stored in the signed integer `Rep` (int32_t or int64_t).
/// Every operation is integer arithmetic, so the host and the board compute the same bits.
///
/// Behaviour, by operation (all of it is tested in tests/unit/fixed_test.cpp against a floating-point reference, in LSBs):
/// - construction: only explicit (`fromRaw`, `fromInt`, `fromRatio`, `convert<>`, `Fixed(int)`); no implicit
///   conversions.
/// - `+`, `-`, unary `-`: exact while the result fits; on overflow they wrap modulo 2^bits (two's complement,
///   well-defined: computed in the unsigned type). Use `saturatingAdd`/`saturatingSub` where saturation is asked for.
/// - `*`: computed exactly in the wider intermediate (int64_t for int32_t, __int128 for int64_t), then rounded to
///   nearest (ties toward +infinity), error at most 0.5 LSB. If the rounded result does not fit `Rep` it wraps.
/// - `/`: `(a << FracBits) / b` in the wider intermediate, rounded to nearest (ties away from zero), error at most
///   0.5 LSB. Division by zero is a programmer error; it returns the saturated value with the sign of `a` (max for 0).
/// - `sqrt`: exact integer square root of the widened raw value, rounded to nearest; negative input returns zero.
/// - `convert<F2>()`: changes the number of fraction bits, rounding to nearest when bits are dropped.
/// All of it is constexpr, allocation free, and allowed in the frame loop.
#include <array>
#include <compare>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "core/int128.hpp"

namespace arreg {

namespace detail {
template <typename Rep>
struct FixedWide;
template <>
struct FixedWide<int32_t> {
  using type = int64_t;
  using utype = uint64_t;
};
template <>
struct FixedWide<int64_t> {
  using type = Int128;
  using utype = UInt128;
};

/// Narrow a wide value to Rep modulo 2^bits (well-defined conversion since C++20).
/// The unsigned type of the same width (std::make_unsigned does not know __int128 in strict C++20).
template <typename T>
struct MakeUnsigned {
  using type = std::make_unsigned_t<T>;
};
template <>
struct MakeUnsigned<Int128> {
  using type = UInt128;
};

template <typename Rep, typename Wide>
constexpr Rep wrapTo(Wide v) {
  using U = typename MakeUnsigned<Rep>::type;
  return static_cast<Rep>(static_cast<U>(v));
}

/// Arithmetic shift right by `bits`, rounding to nearest, ties toward +infinity.
template <typename Wide>
constexpr Wide shiftRound(Wide v, int bits) {
  if (bits <= 0) return v;
  return (v + (Wide(1) << (bits - 1))) >> bits;
}

/// Division rounded to nearest, ties away from zero; `den` != 0.
template <typename Wide>
constexpr Wide divRound(Wide num, Wide den) {
  const bool negative = (num < 0) != (den < 0);
  using U = typename MakeUnsigned<Wide>::type;
  const U n = num < 0 ? U(0) - U(num) : U(num);
  const U d = den < 0 ? U(0) - U(den) : U(den);
  const U q = (n + d / 2) / d;
  return negative ? Wide(U(0) - q) : Wide(q);
}

/// round(32 sqrt(m)) for m < 1024: the first guess of isqrtFloor64 (sqrt(m) to 5 fractional bits).
inline constexpr std::array<uint16_t, 1024> kSqrtGuess = [] {
  std::array<uint16_t, 1024> t{};
  uint32_t r = 0;
  for (uint32_t m = 0; m < 1024; ++m) {
    while ((2 * r + 1) * (2 * r + 1) <= 4096 * m) ++r;  // the smallest r with (r + 1/2)^2 > 1024 m
    t[m] = uint16_t(r);
  }
  return t;
}();

/// floor(sqrt(v)) for 64-bit v: a guess from v's top nine or ten bits (kSqrtGuess, within ~0.3 %), two integer
/// Newton steps (the first lands at or above the root; each squares the relative error, to ~1e-11), then down to
/// the last r with r^2 <= v. Two divisions and no branch on the root's bits, where the bitwise loop takes a
/// compare per bit pair and mispredicts about half of them (a refined CCC takes ~18 roots).
constexpr uint64_t isqrtFloor64(uint64_t v) {
  if (v == 0) return 0;
  const int bits = 64 - __builtin_clzll(v);
  const int s = bits <= 10 ? 0 : (bits - 9) & ~1;  // even; v >> s has nine or ten bits
  uint64_t r = ((uint64_t(kSqrtGuess[std::size_t(v >> s)]) << (s / 2)) + 16) >> 5;
  r = r == 0 ? 1 : r;
  r = (r + v / r) >> 1;  // >= floor(sqrt(v)) from any r > 0
  r = (r + v / r) >> 1;
  constexpr uint64_t kMaxRoot = 0xFFFFFFFFu;  // floor(sqrt(2^64 - 1)): r^2 fits 64 bits from here on
  r = r < kMaxRoot ? r : kMaxRoot;
  while (r * r > v) --r;
  while (r < kMaxRoot && (r + 1) * (r + 1) <= v) ++r;  // not reached (Newton stays at or above the root)
  return r;
}

/// isqrtRound bit by bit (128-bit v: Q32's square roots).
template <typename U>
constexpr U isqrtRoundBitwise(U v) {
  U result = 0;
  // the highest power of 4 <= v from the high or the low 64 bits' leading-zero count
  const uint64_t hi = uint64_t(v >> 64), lo = uint64_t(v);
  U bit = 0;
  if (hi != 0) bit = U(1) << ((127 - __builtin_clzll(hi)) & ~1);
  else bit = lo == 0 ? U(0) : U(1) << ((63 - __builtin_clzll(lo)) & ~1);
  while (bit > v) bit >>= 2;
  while (bit != 0) {
    if (v >= result + bit) {
      v -= result + bit;
      result = (result >> 1) + bit;
    } else {
      result >>= 1;
    }
    bit >>= 2;
  }
  // v is now the remainder n - r^2; round up when n >= (r + 1/2)^2, i.e. remainder > r.
  if (v > result) ++result;
  return result;
}

/// round(sqrt(v)) from floor(sqrt(v)) = r: up when v >= (r + 1/2)^2, i.e. v - r^2 > r.
template <typename U>
constexpr U roundRoot(U v, U r) {
  return v - r * r > r ? r + U(1) : r;
}

/// floor(sqrt(v)) for 128-bit v >= 2^64 (Q32's square roots): the 64-bit root of v's top 61 or 62 bits, plus
/// one, is above the root by a relative 2^-30 at most; one Newton step takes that to 2^-61, and comparing squares
/// finishes. Where the bitwise loop takes ~50 steps and mispredicts about half of them.
template <typename U>
constexpr U isqrtFloor128(U v) {
  const int bits = 128 - __builtin_clzll(uint64_t(v >> 64));  // 65..128
  const int k = (bits - 61) / 2;                              // v >> 2k has 61 or 62 bits
  const U maxRoot = U(~uint64_t(0));                          // floor(sqrt(2^128 - 1)): its square fits
  U r = U(isqrtFloor64(uint64_t(v >> (2 * k))) + 1) << k;     // > sqrt(v), at most 2^64
  r = (r + v / r) >> 1;                                       // still >= floor(sqrt(v)), at most 2^64
  r = r < maxRoot ? r : maxRoot;
  while (r * r > v) --r;
  while (r < maxRoot && (r + U(1)) * (r + U(1)) <= v) ++r;  // not reached (Newton stays at or above the root)
  return r;
}

/// floor(sqrt(v)) rounded to nearest integer, for unsigned v; no floating point.
template <typename U>
constexpr U isqrtRound(U v) {
  if constexpr (sizeof(U) <= 8) {
    return U(roundRoot<uint64_t>(uint64_t(v), isqrtFloor64(uint64_t(v))));
  } else {
    if (uint64_t(v >> 64) == 0) return U(roundRoot<uint64_t>(uint64_t(v), isqrtFloor64(uint64_t(v))));
    return roundRoot(v, isqrtFloor128(v));
  }
}

}  // namespace detail

template <typename Rep, int FracBits>
class Fixed {
  static_assert(std::is_same_v<Rep, int32_t> || std::is_same_v<Rep, int64_t>, "Rep is int32_t or int64_t");
  static_assert(FracBits >= 0 && FracBits < int(sizeof(Rep) * 8) - 1, "FracBits leaves a sign and an integer bit");

 public:
  using rep = Rep;
  using Wide = typename detail::FixedWide<Rep>::type;
  static constexpr int kFracBits = FracBits;
  static constexpr Rep kOneRaw = Rep(1) << FracBits;

  constexpr Fixed() = default;
  /// The integer `v`, explicitly only (`Q32(2)`, never `Q32 x = 2`): the scalar-generic math and Eigen build their
  /// small constants as `Scalar(0)`, `Scalar(1)`, `Scalar(2)`. Same value as fromInt; wraps if it does not fit.
  template <std::integral I>
  explicit constexpr Fixed(I v) : raw_(detail::wrapTo<Rep>(Wide(v) << FracBits)) {}

  static constexpr Fixed fromRaw(Rep raw) {
    Fixed f;
    f.raw_ = raw;
    return f;
  }
  /// The integer `v`; wraps if it does not fit.
  static constexpr Fixed fromInt(int64_t v) { return fromRaw(detail::wrapTo<Rep>(Wide(v) << FracBits)); }
  /// num / den rounded to nearest (ties away from zero); den != 0.
  static constexpr Fixed fromRatio(int64_t num, int64_t den) {
    return fromRaw(detail::wrapTo<Rep>(detail::divRound<Wide>(Wide(num) << FracBits, Wide(den))));
  }
  static constexpr Fixed one() { return fromRaw(kOneRaw); }
  static constexpr Fixed max() { return fromRaw(std::numeric_limits<Rep>::max()); }
  static constexpr Fixed min() { return fromRaw(std::numeric_limits<Rep>::min()); }
  /// The smallest positive step, one LSB.
  static constexpr Fixed epsilon() { return fromRaw(1); }

  constexpr Rep raw() const { return raw_; }
  /// Round to the nearest integer (ties toward +infinity).
  constexpr int64_t roundToInt() const { return int64_t(detail::shiftRound<Wide>(Wide(raw_), FracBits)); }
  /// Largest integer not above the value.
  constexpr int64_t floorToInt() const { return int64_t(raw_ >> FracBits); }

  /// The same value with `F2` fraction bits in `Rep2`, rounded to nearest when bits are dropped; wraps if too big.
  template <int F2, typename Rep2 = Rep>
  constexpr Fixed<Rep2, F2> convert() const {
    using W = std::conditional_t<(sizeof(Rep2) > sizeof(Rep)), typename Fixed<Rep2, F2>::Wide, Wide>;
    const W v = W(raw_);
    const W out = F2 >= FracBits ? (v << (F2 - FracBits)) : detail::shiftRound<W>(v, FracBits - F2);
    return Fixed<Rep2, F2>::fromRaw(detail::wrapTo<Rep2>(out));
  }

  friend constexpr Fixed operator+(Fixed a, Fixed b) { return fromRaw(detail::wrapTo<Rep>(Wide(a.raw_) + b.raw_)); }
  friend constexpr Fixed operator-(Fixed a, Fixed b) { return fromRaw(detail::wrapTo<Rep>(Wide(a.raw_) - b.raw_)); }
  friend constexpr Fixed operator-(Fixed a) { return fromRaw(detail::wrapTo<Rep>(-Wide(a.raw_))); }
  friend constexpr Fixed operator+(Fixed a) { return a; }
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    return fromRaw(detail::wrapTo<Rep>(detail::shiftRound<Wide>(Wide(a.raw_) * Wide(b.raw_), FracBits)));
  }
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    if (b.raw_ == 0) return a.raw_ < 0 ? min() : max();
    return fromRaw(detail::wrapTo<Rep>(detail::divRound<Wide>(Wide(a.raw_) << FracBits, Wide(b.raw_))));
  }
  /// Multiply by an integer, exact unless it overflows (then wraps).
  constexpr Fixed mulInt(int64_t k) const { return fromRaw(detail::wrapTo<Rep>(Wide(raw_) * Wide(k))); }
  /// Divide by an integer, rounded to nearest (ties away from zero); k != 0.
  constexpr Fixed divInt(int64_t k) const { return fromRaw(detail::wrapTo<Rep>(detail::divRound<Wide>(raw_, k))); }

  constexpr Fixed& operator+=(Fixed b) { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) = default;
  friend constexpr auto operator<=>(Fixed a, Fixed b) = default;

  /// a + b clamped to [min(), max()].
  static constexpr Fixed saturatingAdd(Fixed a, Fixed b) { return saturate(Wide(a.raw_) + b.raw_); }
  /// a - b clamped to [min(), max()].
  static constexpr Fixed saturatingSub(Fixed a, Fixed b) { return saturate(Wide(a.raw_) - b.raw_); }
  /// a * b rounded to nearest, clamped to [min(), max()].
  static constexpr Fixed saturatingMul(Fixed a, Fixed b) {
    return saturate(detail::shiftRound<Wide>(Wide(a.raw_) * Wide(b.raw_), FracBits));
  }
  /// True when a * b fits `Rep` (after rounding), i.e. operator* does not wrap.
  static constexpr bool mulFits(Fixed a, Fixed b) {
    const Wide p = detail::shiftRound<Wide>(Wide(a.raw_) * Wide(b.raw_), FracBits);
    return p >= Wide(std::numeric_limits<Rep>::min()) && p <= Wide(std::numeric_limits<Rep>::max());
  }

 private:
  static constexpr Fixed saturate(Wide v) {
    if (v > Wide(std::numeric_limits<Rep>::max())) return max();
    if (v < Wide(std::numeric_limits<Rep>::min())) return min();
    return fromRaw(Rep(v));
  }

  Rep raw_ = 0;
};

/// |a|; wraps for min() like integer negation does.
template <typename Rep, int F>
constexpr Fixed<Rep, F> abs(Fixed<Rep, F> a) {
  return a.raw() < 0 ? -a : a;
}

/// sqrt(a) rounded to nearest LSB; zero for a <= 0.
template <typename Rep, int F>
constexpr Fixed<Rep, F> sqrt(Fixed<Rep, F> a) {
  using U = typename detail::FixedWide<Rep>::utype;
  if (a.raw() <= 0) return Fixed<Rep, F>();
  // sqrt(raw / 2^F) * 2^F = sqrt(raw * 2^F)
  const U widened = U(a.raw()) << F;
  return Fixed<Rep, F>::fromRaw(Rep(detail::isqrtRound<U>(widened)));
}

template <typename Rep, int F>
constexpr Fixed<Rep, F> min(Fixed<Rep, F> a, Fixed<Rep, F> b) {
  return b < a ? b : a;
}
template <typename Rep, int F>
constexpr Fixed<Rep, F> max(Fixed<Rep, F> a, Fixed<Rep, F> b) {
  return a < b ? b : a;
}

/// Q15.16 in 32 bits: pixel coordinates and radii (range +-32768 px, step 1.5e-5 px).
using Q16 = Fixed<int32_t, 16>;
/// Q31.32 in 64 bits: pose, geometry, calibration (range +-2.1e9, step 2.3e-10).
using Q32 = Fixed<int64_t, 32>;

}  // namespace arreg
