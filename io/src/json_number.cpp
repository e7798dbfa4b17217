// JSON number text -> Q31.32, exactly (json_reader.hpp: parseJsonNumber).
#include "io/json_reader.hpp"

namespace arreg::io {

namespace {

using U128 = UInt128;

bool isDigit(char c) { return c >= '0' && c <= '9'; }

U128 pow10(int k) {
  U128 p = 1;
  for (int i = 0; i < k; ++i) p *= 10;
  return p;
}

/// The digits of a JSON number that passed the grammar: mantissa * 10^exp10, trailing zeros folded into exp10.
struct Decimal {
  U128 mantissa = 0;
  int64_t exp10 = 0;
  int significant = 0;
  bool negative = false;
};

/// Checks the RFC 8259 number grammar over exactly text[0..n) and collects the digits.
bool scanNumber(const char* t, std::size_t n, Decimal& d, bool& tooPrecise) {
  std::size_t i = 0;
  int pendingZeros = 0;  // zeros after the last non-zero digit, not yet multiplied in
  int64_t fracDigits = 0;
  tooPrecise = false;
  auto digit = [&](char c) {
    if (c == '0') {
      if (d.mantissa != 0) ++pendingZeros;
      return;
    }
    for (; pendingZeros > 0; --pendingZeros) {
      d.mantissa *= 10;
      ++d.significant;
    }
    d.mantissa = d.mantissa * 10 + U128(c - '0');
    if (++d.significant > kMaxSignificantDigits) tooPrecise = true;
    if (tooPrecise) d.mantissa = 0;  // keep the arithmetic in range; the number is rejected anyway
  };
  if (i < n && t[i] == '-') {
    d.negative = true;
    ++i;
  }
  if (i >= n || !isDigit(t[i])) return false;
  if (t[i] == '0') {
    ++i;  // a leading zero is the whole integer part
  } else {
    for (; i < n && isDigit(t[i]); ++i) digit(t[i]);
  }
  if (i < n && t[i] == '.') {
    ++i;
    if (i >= n || !isDigit(t[i])) return false;
    for (; i < n && isDigit(t[i]); ++i, ++fracDigits) digit(t[i]);
  }
  int64_t exp = 0;
  if (i < n && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool expNegative = false;
    if (i < n && (t[i] == '+' || t[i] == '-')) expNegative = t[i++] == '-';
    if (i >= n || !isDigit(t[i])) return false;
    // Saturate: any exponent beyond 10^6 already means "out of range" or "rounds to zero".
    for (; i < n && isDigit(t[i]); ++i) exp = exp < 1000000 ? exp * 10 + (t[i] - '0') : exp;
    if (expNegative) exp = -exp;
  }
  if (i != n) return false;
  d.exp10 = exp - fracDigits + pendingZeros;
  return true;
}

}  // namespace

Result<Q32, JsonError> parseJsonNumber(const char* text, std::size_t length) {
  Decimal d;
  bool tooPrecise = false;
  if (!scanNumber(text, length, d, tooPrecise)) return JsonError::kBadNumber;
  if (tooPrecise) return JsonError::kNumberPrecision;
  if (d.mantissa == 0) return Q32();  // also "-0": no negative zero in two's complement
  // Largest magnitude of raw: 2^63 - 1, or 2^63 for a negative value (Q32::min() = -2^31 exactly).
  const U128 maxRaw = (U128(1) << 63) - (d.negative ? 0 : 1);
  U128 raw = 0;
  if (d.exp10 >= 0) {
    // mantissa >= 1, so 10^11 or more is out of range; mantissa < 10^28 keeps the product below 10^38 < 2^127.
    if (d.exp10 > 10) return JsonError::kNumberRange;
    const U128 whole = d.mantissa * pow10(int(d.exp10));
    if (whole > (U128(1) << 31)) return JsonError::kNumberRange;
    raw = whole << 32;
  } else {
    // mantissa * 2^32 < 10^28 * 2^32 < 5 * 10^37: with 10^k for k > 38 it rounds to zero.
    const int64_t k = -d.exp10;
    if (k > 38) return Q32();
    const U128 num = d.mantissa << 32;  // < 2^126
    const U128 den = pow10(int(k));     // <= 10^38 < 2^127
    raw = (num + den / 2) / den;        // round half away from zero (on the magnitude); sum < 2^127
  }
  if (raw > maxRaw) return JsonError::kNumberRange;
  const int64_t signedRaw = d.negative ? int64_t(0 - uint64_t(raw)) : int64_t(uint64_t(raw));
  return Q32::fromRaw(signedRaw);
}

}  // namespace arreg::io
