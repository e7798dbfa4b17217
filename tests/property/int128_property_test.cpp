// The portable 128-bit integer (core/int128.hpp) used on 32-bit targets computes the same bits as the compiler's
// __int128 for every operation, over edge values and seeded random operands of every magnitude.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "core/int128.hpp"

namespace arreg {
namespace {

using S = soft::Int128T<true>;
using U = soft::Int128T<false>;
using B = __int128;
using BU = unsigned __int128;

S toSoft(B v) { return S::fromParts(uint64_t(BU(v) >> 64), uint64_t(BU(v))); }
B toBuiltin(S v) { return B((BU(v.hi()) << 64) | v.lo()); }
BU toBuiltin(U v) { return (BU(v.hi()) << 64) | v.lo(); }

std::vector<B> operands(std::mt19937_64& rng) {
  const B one = 1;
  std::vector<B> v = {0,
                      1,
                      -1,
                      2,
                      -2,
                      3,
                      7,
                      -7,
                      1000000007,
                      INT64_MAX,
                      INT64_MIN,
                      B(UINT64_MAX),
                      -B(UINT64_MAX),
                      one << 63,
                      -(one << 63),
                      one << 64,
                      -(one << 64),
                      (one << 126),
                      -(one << 126),
                      B(~BU(0) >> 1),
                      -B(~BU(0) >> 1)};
  for (int i = 0; i < 300; ++i) {
    const int bits = int(rng() % 127) + 1;  // magnitudes of every size
    BU x = (BU(rng()) << 64) | rng();
    x >>= (128 - bits);
    v.push_back(rng() % 2 ? B(x) : -B(x));
  }
  return v;
}

TEST(Int128Property, SoftwareIntegerMatchesTheBuiltin) {
  const uint64_t seed = 20261214;
  std::printf("seed %llu\n", (unsigned long long)seed);
  std::mt19937_64 rng(seed);
  const std::vector<B> vals = operands(rng);
  const B minValue = B(BU(1) << 127);
  for (B a : vals) {
    const S sa = toSoft(a);
    ASSERT_EQ(toBuiltin(-sa), B(0 - BU(a)));
    ASSERT_EQ(toBuiltin(~sa), ~a);
    ASSERT_EQ(int64_t(sa), int64_t(a));
    ASSERT_EQ(uint32_t(sa), uint32_t(a));
    ASSERT_EQ(bool(sa), a != 0);
    ASSERT_EQ(toBuiltin(U(sa)), BU(a));
    for (int s : {0, 1, 13, 31, 32, 33, 63, 64, 65, 100, 127}) {
      ASSERT_EQ(toBuiltin(sa << s), B(BU(a) << s)) << s;
      ASSERT_EQ(toBuiltin(sa >> s), a >> s) << s;
      ASSERT_EQ(toBuiltin(U(sa) >> s), BU(a) >> s) << s;
    }
    for (B b : vals) {
      const S sb = toSoft(b);
      ASSERT_EQ(toBuiltin(sa + sb), B(BU(a) + BU(b)));
      ASSERT_EQ(toBuiltin(sa - sb), B(BU(a) - BU(b)));
      ASSERT_EQ(toBuiltin(sa * sb), B(BU(a) * BU(b)));
      ASSERT_EQ(toBuiltin(sa & sb), a & b);
      ASSERT_EQ(toBuiltin(sa | sb), a | b);
      ASSERT_EQ(toBuiltin(sa ^ sb), a ^ b);
      ASSERT_EQ(sa < sb, a < b);
      ASSERT_EQ(sa <= sb, a <= b);
      ASSERT_EQ(sa == sb, a == b);
      ASSERT_EQ(U(sa) < U(sb), BU(a) < BU(b));
      if (b != 0 && !(a == minValue && b == -1)) {
        ASSERT_EQ(toBuiltin(sa / sb), a / b);
        ASSERT_EQ(toBuiltin(sa % sb), a % b);
        ASSERT_EQ(toBuiltin(U(sa) / U(sb)), BU(a) / BU(b));
        ASSERT_EQ(toBuiltin(U(sa) % U(sb)), BU(a) % BU(b));
      }
    }
  }
  // Mixed with 64-bit operands, as the fixed-point code writes it.
  const int64_t k = -123456789;
  EXPECT_EQ(toBuiltin(S(k) * int64_t(987654321) >> 7), (B(k) * 987654321) >> 7);
  static_assert((S(INT64_MAX) * 4 >> 2) == S(INT64_MAX));  // constexpr, as Fixed's constants need
}

}  // namespace
}  // namespace arreg
