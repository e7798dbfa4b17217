// Fixed<> against long double references, with the tolerance stated in LSBs (STYLE.md: fpm/CNL/libfixmath).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "core/fixed.hpp"
#include "fixed_double.hpp"

namespace arreg {
namespace {

constexpr uint64_t kSeed = 0x5EED2026u;

template <typename F>
long double lsbError(F got, long double want) {
  return std::fabs(std::ldexp((long double)got.raw(), 0) - std::ldexp(want, F::kFracBits));
}

template <typename F>
F randomFixed(std::mt19937_64& rng, long double maxAbs) {
  std::uniform_real_distribution<double> d(-double(maxAbs), double(maxAbs));
  return test::fromDouble<F>(d(rng));
}

template <typename F>
long double value(F f) {
  return std::ldexp((long double)f.raw(), -F::kFracBits);
}

template <typename F>
void sweepArithmetic(long double maxAbs) {
  std::printf("seed %llu\n", (unsigned long long)kSeed);
  std::mt19937_64 rng(kSeed);
  long double worstMul = 0, worstDiv = 0, worstSqrt = 0;
  for (int i = 0; i < 200000; ++i) {
    const F a = randomFixed<F>(rng, maxAbs), b = randomFixed<F>(rng, maxAbs);
    EXPECT_EQ((a + b).raw(), a.raw() + b.raw());
    EXPECT_EQ((a - b).raw(), a.raw() - b.raw());
    worstMul = std::max(worstMul, lsbError(a * b, value(a) * value(b)));
    if (b.raw() != 0 && std::fabs(value(a) / value(b)) < maxAbs) {
      worstDiv = std::max(worstDiv, lsbError(a / b, value(a) / value(b)));
    }
    worstSqrt = std::max(worstSqrt, lsbError(sqrt(abs(a)), std::sqrt(std::fabs(value(a)))));
  }
  // Exactly rounded results are at most 0.5 LSB away; the long double reference adds a little of its own.
  EXPECT_LE(worstMul, 0.5L + 1e-3L);
  EXPECT_LE(worstDiv, 0.5L + 1e-3L);
  EXPECT_LE(worstSqrt, 0.5L + 1e-3L);
}

TEST(Fixed, Q16ArithmeticWithinHalfLsbOfReference) { sweepArithmetic<Q16>(180.0L); }
TEST(Fixed, Q32ArithmeticWithinHalfLsbOfReference) { sweepArithmetic<Q32>(30000.0L); }

TEST(Fixed, ExplicitConstructionAndRounding) {
  EXPECT_EQ(Q16::fromInt(3).raw(), 3 << 16);
  EXPECT_EQ(Q16::fromRatio(1, 3).raw(), 21845);  // 65536/3 = 21845.33
  EXPECT_EQ(Q16::fromRatio(2, 3).raw(), 43691);  // 43690.67
  EXPECT_EQ(Q16::fromRatio(-1, 3).raw(), -21845);
  EXPECT_EQ(Q16::fromRatio(1, 131072).raw(), 1);  // exactly half an LSB: ties away from zero
  EXPECT_EQ(Q16::fromRatio(-1, 131072).raw(), -1);
  EXPECT_EQ(Q16::fromRaw(0x18000).roundToInt(), 2);    // 1.5 -> 2
  EXPECT_EQ(Q16::fromRaw(-0x18000).roundToInt(), -1);  // -1.5 -> -1 (ties toward +infinity)
  EXPECT_EQ(Q16::fromRaw(-0x18000).floorToInt(), -2);
}

TEST(Fixed, MultiplyRoundsTiesTowardPlusInfinity) {
  const Q16 half = Q16::fromRatio(1, 2), lsb = Q16::epsilon();
  EXPECT_EQ((half * lsb).raw(), 1);   // 0.5 LSB -> 1
  EXPECT_EQ((-half * lsb).raw(), 0);  // -0.5 LSB -> 0
}

TEST(Fixed, OverflowWrapsAndSaturatesOnlyWhenAsked) {
  const Q16 big = Q16::max();
  EXPECT_EQ((big + Q16::epsilon()).raw(), INT32_MIN);  // wraps, defined behaviour
  EXPECT_EQ(Q16::saturatingAdd(big, Q16::epsilon()), Q16::max());
  EXPECT_EQ(Q16::saturatingSub(Q16::min(), Q16::epsilon()), Q16::min());
  EXPECT_EQ(Q16::saturatingMul(Q16::fromInt(300), Q16::fromInt(300)), Q16::max());
  EXPECT_FALSE(Q16::mulFits(Q16::fromInt(300), Q16::fromInt(300)));
  EXPECT_TRUE(Q16::mulFits(Q16::fromInt(100), Q16::fromInt(300)));
}

TEST(Fixed, DivisionByZeroSaturatesWithTheSignOfTheDividend) {
  EXPECT_EQ(Q16::fromInt(2) / Q16(), Q16::max());
  EXPECT_EQ(Q16::fromInt(-2) / Q16(), Q16::min());
}

TEST(Fixed, ConvertChangesFractionBitsWithRounding) {
  const Q32 third = Q32::fromRatio(1, 3);
  EXPECT_EQ((third.convert<16, int32_t>()).raw(), 21845);
  EXPECT_EQ((Q16::fromRatio(1, 3).convert<32, int64_t>()).raw(), int64_t(21845) << 16);
  EXPECT_EQ((Q16::fromRaw(3).convert<14>()).raw(), 1);  // 0.75 -> 1
}

TEST(Fixed, SqrtOfPerfectSquaresIsExact) {
  for (int k = 0; k < 180; ++k) {
    EXPECT_EQ(sqrt(Q16::fromInt(k * k)), Q16::fromInt(k));
  }
  EXPECT_EQ(sqrt(Q16::fromInt(-4)), Q16());
  EXPECT_EQ(sqrt(Q32::fromInt(1 << 20)), Q32::fromInt(1 << 10));
}

/// The integer square root rounded to nearest, against its definition: r = round(sqrt(v)) means
/// (r - 1/2)^2 <= v < (r + 1/2)^2, i.e. r^2 - r < v + 1 and v < r^2 + r + 1 (the clz start must not change it).
TEST(Fixed, IntegerSqrtRoundsToNearest) {
  std::mt19937_64 rng(99);
  std::printf("seed 99\n");
  auto check = [](uint64_t v) {
    const unsigned __int128 r = arreg::detail::isqrtRound<uint64_t>(v);
    ASSERT_LE(r * r - r, (unsigned __int128)v) << v;  // r^2 - r <= v
    ASSERT_LT((unsigned __int128)v, r * r + r + 1) << v;
    const uint32_t v32 = uint32_t(v);
    const uint64_t r32 = arreg::detail::isqrtRound<uint32_t>(v32);
    ASSERT_LE(r32 * r32 - r32, uint64_t(v32)) << v32;
    ASSERT_LT(uint64_t(v32), r32 * r32 + r32 + 1) << v32;
  };
  for (uint64_t v = 0; v < 70000; ++v) check(v);
  for (int b = 0; b < 64; ++b) {
    for (int64_t d = -2; d <= 2; ++d) check((uint64_t(1) << b) + uint64_t(d));
  }
  check(~uint64_t(0) >> 2);  // the largest value whose rounded root still fits the search's top bit
  check(~uint64_t(0));       // the root's guess and Newton steps at the top of the range
  for (uint64_t r : {uint64_t(0xFFFFFFFF), uint64_t(0xFFFF), uint64_t(0xB504F333)}) {
    for (int64_t d = -3; d <= 3; ++d) {  // around squares and the rounding midpoints r^2 + r
      check(r * r + uint64_t(d));
      check(r * r + r + uint64_t(d));
    }
  }
  for (int i = 0; i < 200000; ++i) check(rng() >> (rng() % 3));
}

/// The 128-bit root (Q32's square roots) against the bitwise loop, which follows the definition bit by bit, from
/// 2^64 (where the 64-bit root stops) to the top of the range, around squares and rounding midpoints.
TEST(Fixed, IntegerSqrt128MatchesTheBitwiseRoot) {
  using U = arreg::UInt128;
  std::mt19937_64 rng(7);
  std::printf("seed 7\n");
  auto check = [](U v) {
    ASSERT_TRUE(arreg::detail::isqrtRound<U>(v) == arreg::detail::isqrtRoundBitwise<U>(v))
        << uint64_t(v >> 64) << ":" << uint64_t(v);
  };
  const U one = U(1);
  for (int b = 60; b < 128; ++b) {
    for (int64_t d = -3; d <= 3; ++d) check((one << b) + U(uint64_t(d)) - (d < 0 ? one << 64 : U(0)));
  }
  check(~U(0));
  for (uint64_t r :
       {uint64_t(1) << 32, uint64_t(0xFFFFFFFFFFFFFFFF), uint64_t(0xB504F333F9DE6484), uint64_t(3) << 40}) {
    const U sq = U(r) * U(r), mid = sq + U(r);
    for (uint64_t d = 0; d < 3; ++d) {
      check(sq + U(d));
      check(sq - U(d + 1));
      check(mid + U(d));
      check(mid - U(d + 1));
    }
  }
  for (int i = 0; i < 200000; ++i) {
    const U v = (U(rng()) << 64) | U(rng());
    check(v >> (rng() % 64));
  }
}

TEST(Fixed, IsConstexpr) {
  constexpr Q16 x = Q16::fromInt(3) * Q16::fromRatio(1, 2);
  static_assert(x.raw() == (3 << 15));
  static_assert(sqrt(Q16::fromInt(9)) == Q16::fromInt(3));
  EXPECT_EQ(x.raw(), 3 << 15);
}

}  // namespace
}  // namespace arreg
