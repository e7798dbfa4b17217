#pragma once
/// @file int128.hpp
/// 128-bit integers for the wide intermediates of fixed-point arithmetic: `Int128` and `UInt128`.
///
/// On 64-bit targets (x86-64, aarch64) these are the compiler's `__int128` and `unsigned __int128`, so nothing
/// changes there. 32-bit targets (armhf) have no 128-bit type; there they are `soft::Int128T`, a two's-complement
/// value class with the same semantics as the builtins for every operation the firmware uses: wrap-around + - *,
/// division truncating toward zero, arithmetic >> for signed values, conversions that keep the low bits. The same
/// inputs give the same bits on every target (checked against the builtin by tests/property/int128_property_test.cpp).
/// Define ARREG_SOFT_INT128 to use the class on a 64-bit host too (that test does). All operations are constexpr and
/// allocation free; allowed in the frame loop.
#include <concepts>
#include <cstdint>
#include <type_traits>

namespace arreg {
namespace soft {

template <bool Signed>
class Int128T {
 public:
  constexpr Int128T() = default;
  /// From any integer type, sign-extended when it is signed (implicit, as the builtin).
  template <std::integral T>
  constexpr Int128T(T v)  // NOLINT: implicit like the builtin conversions
      : lo_(uint64_t(v)), hi_(std::is_signed_v<T> && v < 0 ? ~uint64_t(0) : 0) {}
  /// The other signedness, same bits.
  constexpr explicit Int128T(Int128T<!Signed> v) : lo_(v.lo()), hi_(v.hi()) {}
  static constexpr Int128T fromParts(uint64_t hi, uint64_t lo) {
    Int128T r;
    r.hi_ = hi;
    r.lo_ = lo;
    return r;
  }

  /// The low bits, as the builtin conversion does.
  template <std::integral T>
  constexpr explicit operator T() const {
    if constexpr (std::is_same_v<T, bool>) return (lo_ | hi_) != 0;
    return T(lo_);
  }
  constexpr uint64_t lo() const { return lo_; }
  constexpr uint64_t hi() const { return hi_; }
  constexpr bool negative() const { return Signed && (hi_ >> 63) != 0; }

  friend constexpr Int128T operator+(Int128T a, Int128T b) {
    const uint64_t lo = a.lo_ + b.lo_;
    return fromParts(a.hi_ + b.hi_ + (lo < a.lo_ ? 1 : 0), lo);
  }
  friend constexpr Int128T operator-(Int128T a, Int128T b) {
    return fromParts(a.hi_ - b.hi_ - (a.lo_ < b.lo_ ? 1 : 0), a.lo_ - b.lo_);
  }
  friend constexpr Int128T operator~(Int128T a) { return fromParts(~a.hi_, ~a.lo_); }
  friend constexpr Int128T operator-(Int128T a) { return Int128T(0) - a; }
  friend constexpr Int128T operator+(Int128T a) { return a; }
  friend constexpr Int128T operator*(Int128T a, Int128T b) {
    const Int128T low = mul64(a.lo_, b.lo_);  // the cross terms only reach the high word
    return fromParts(low.hi_ + a.lo_ * b.hi_ + a.hi_ * b.lo_, low.lo_);
  }
  friend constexpr Int128T operator/(Int128T a, Int128T b) { return divMod(a, b, false); }
  friend constexpr Int128T operator%(Int128T a, Int128T b) { return divMod(a, b, true); }
  friend constexpr Int128T operator&(Int128T a, Int128T b) { return fromParts(a.hi_ & b.hi_, a.lo_ & b.lo_); }
  friend constexpr Int128T operator|(Int128T a, Int128T b) { return fromParts(a.hi_ | b.hi_, a.lo_ | b.lo_); }
  friend constexpr Int128T operator^(Int128T a, Int128T b) { return fromParts(a.hi_ ^ b.hi_, a.lo_ ^ b.lo_); }
  /// Shifts by 0..127 bits (others are undefined, as for the builtin).
  friend constexpr Int128T operator<<(Int128T a, int s) {
    if (s == 0) return a;
    if (s >= 64) return fromParts(a.lo_ << (s - 64), 0);
    return fromParts((a.hi_ << s) | (a.lo_ >> (64 - s)), a.lo_ << s);
  }
  friend constexpr Int128T operator>>(Int128T a, int s) {
    const uint64_t fill = a.negative() ? ~uint64_t(0) : 0;
    if (s == 0) return a;
    if (s >= 64) return fromParts(fill, s == 64 ? a.hi_ : (a.hi_ >> (s - 64)) | (fill << (128 - s)));
    return fromParts((a.hi_ >> s) | (fill << (64 - s)), (a.lo_ >> s) | (a.hi_ << (64 - s)));
  }
  friend constexpr bool operator==(Int128T a, Int128T b) { return a.hi_ == b.hi_ && a.lo_ == b.lo_; }
  friend constexpr bool operator<(Int128T a, Int128T b) {
    if (a.hi_ != b.hi_) return Signed ? int64_t(a.hi_) < int64_t(b.hi_) : a.hi_ < b.hi_;
    return a.lo_ < b.lo_;
  }
  friend constexpr bool operator>(Int128T a, Int128T b) { return b < a; }
  friend constexpr bool operator<=(Int128T a, Int128T b) { return !(b < a); }
  friend constexpr bool operator>=(Int128T a, Int128T b) { return !(a < b); }

  constexpr Int128T& operator+=(Int128T b) { return *this = *this + b; }
  constexpr Int128T& operator-=(Int128T b) { return *this = *this - b; }
  constexpr Int128T& operator*=(Int128T b) { return *this = *this * b; }
  constexpr Int128T& operator/=(Int128T b) { return *this = *this / b; }
  constexpr Int128T& operator%=(Int128T b) { return *this = *this % b; }
  constexpr Int128T& operator<<=(int s) { return *this = *this << s; }
  constexpr Int128T& operator>>=(int s) { return *this = *this >> s; }
  constexpr Int128T& operator++() { return *this = *this + 1; }
  constexpr Int128T& operator--() { return *this = *this - 1; }

 private:
  /// The full 128-bit product of two 64-bit words, from 32-bit halves.
  static constexpr Int128T mul64(uint64_t a, uint64_t b) {
    const uint64_t a0 = a & 0xFFFFFFFFu, a1 = a >> 32, b0 = b & 0xFFFFFFFFu, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
    return fromParts(p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32), (mid << 32) | (p00 & 0xFFFFFFFFu));
  }
  /// Unsigned long division of magnitudes; the signs as the builtin (quotient toward zero, remainder of the
  /// dividend's sign). Words that fit 64 bits take the native division.
  static constexpr Int128T divMod(Int128T a, Int128T b, bool wantRemainder) {
    const bool na = a.negative(), nb = b.negative();
    using U = Int128T<false>;
    U n(na ? -a : a), d(nb ? -b : b), q(0), r(0);
    if (n.hi() == 0 && d.hi() == 0) {
      q = U(n.lo() / d.lo());
      r = U(n.lo() % d.lo());
    } else {
      for (int i = 127; i >= 0; --i) {
        r = (r << 1) | U((n >> i).lo() & 1u);
        if (!(r < d)) {
          r = r - d;
          q = q | (U(1) << i);
        }
      }
    }
    if (wantRemainder) return na ? -Int128T(r) : Int128T(r);
    return na != nb ? -Int128T(q) : Int128T(q);
  }

  uint64_t lo_ = 0;
  uint64_t hi_ = 0;
};

}  // namespace soft

#if defined(__SIZEOF_INT128__) && !defined(ARREG_SOFT_INT128)
using Int128 = __int128;
using UInt128 = unsigned __int128;
#else
using Int128 = soft::Int128T<true>;
using UInt128 = soft::Int128T<false>;
#endif

}  // namespace arreg
