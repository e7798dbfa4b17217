#include "app/text_writer.hpp"

#include <cstring>

#include "core/int128.hpp"

namespace arreg::app {

namespace {

using U128 = UInt128;

constexpr std::array<uint64_t, 10> kPow10 = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};

/// Length of the valid UTF-8 sequence at s (1..4), or 0 when the bytes there are not valid UTF-8.
int utf8Length(const unsigned char* s) {
  const unsigned char b0 = s[0];
  const int len = b0 >= 0xC2 && b0 <= 0xDF ? 2 : b0 >= 0xE0 && b0 <= 0xEF ? 3 : b0 >= 0xF0 && b0 <= 0xF4 ? 4 : 0;
  if (len == 0) return 0;
  uint32_t cp = b0 & (0x7F >> len);
  for (int i = 1; i < len; ++i) {
    if ((s[i] & 0xC0) != 0x80) return 0;  // also stops at the NUL terminator
    cp = (cp << 6) | (s[i] & 0x3F);
  }
  const uint32_t minCp = len == 2 ? 0x80 : len == 3 ? 0x800 : 0x10000;
  if (cp < minCp || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return len;
}

}  // namespace

std::size_t formatFixed(int64_t raw, int fracBits, int decimals, char* out, std::size_t capacity) {
  if (decimals < 0 || decimals > 9 || fracBits < 0 || fracBits > 62 || capacity == 0) return 0;
  const bool negative = raw < 0;
  const U128 magnitude = negative ? U128(0 - uint64_t(raw)) : U128(uint64_t(raw));
  // Round |raw| * 10^d / 2^f to nearest, ties away from zero (on the magnitude). |raw| * 10^9 < 2^94: no overflow.
  const U128 half = fracBits > 0 ? U128(1) << (fracBits - 1) : 0;
  const U128 scaled = (magnitude * kPow10[std::size_t(decimals)] + half) >> fracBits;
  const uint64_t whole = uint64_t(scaled / kPow10[std::size_t(decimals)]);
  const uint64_t frac = uint64_t(scaled % kPow10[std::size_t(decimals)]);
  std::array<char, 48> tmp{};
  std::size_t n = 0;
  // Digits are produced backwards: fraction, point, whole part, sign.
  for (int i = 0; i < decimals; ++i) tmp[n++] = char('0' + (frac / kPow10[std::size_t(i)]) % 10);
  if (decimals > 0) tmp[n++] = '.';
  uint64_t w = whole;
  do {
    tmp[n++] = char('0' + w % 10);
    w /= 10;
  } while (w != 0);
  if (negative && scaled != 0) tmp[n++] = '-';  // no "-0.0000"
  if (n + 1 > capacity) return 0;
  for (std::size_t i = 0; i < n; ++i) out[i] = tmp[n - 1 - i];
  out[n] = '\0';
  return n;
}

TextWriter::TextWriter(char* buf, std::size_t capacity) : buf_(buf), capacity_(capacity) {
  if (capacity_ > 0) buf_[0] = '\0';
}

void TextWriter::put(char c) {
  if (full_ || size_ + 1 >= capacity_) {
    full_ = true;
    return;
  }
  buf_[size_++] = c;
  buf_[size_] = '\0';
}

void TextWriter::put(const char* s) {
  for (; *s != '\0' && !full_; ++s) put(*s);
}

void TextWriter::putUint(uint64_t v) {
  std::array<char, 24> tmp{};
  std::size_t n = 0;
  do {
    tmp[n++] = char('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) put(tmp[--n]);
}

void TextWriter::putInt(int64_t v) {
  if (v < 0) put('-');
  putUint(v < 0 ? 0 - uint64_t(v) : uint64_t(v));
}

void TextWriter::putFixed(int64_t raw, int fracBits, int decimals) {
  std::array<char, 48> tmp{};
  if (formatFixed(raw, fracBits, decimals, tmp.data(), tmp.size()) == 0) {
    full_ = true;  // only with out-of-range arguments, a programmer error: mark the line unusable
    return;
  }
  put(tmp.data());
}

void TextWriter::putJsonString(const char* s) {
  static constexpr char kHex[] = "0123456789abcdef";
  put('"');
  const auto* p = reinterpret_cast<const unsigned char*>(s);
  while (*p != '\0' && !full_) {
    const unsigned char c = *p;
    if (c == '"' || c == '\\') {
      put('\\');
      put(char(c));
      ++p;
    } else if (c < 0x20 || c == 0x7F) {
      put("\\u00");
      put(kHex[c >> 4]);
      put(kHex[c & 15]);
      ++p;
    } else if (c < 0x80) {
      put(char(c));
      ++p;
    } else if (const int len = utf8Length(p); len > 0) {
      for (int i = 0; i < len; ++i) put(char(p[i]));
      p += len;
    } else {
      put("\\ufffd");  // not UTF-8 (a Latin-1 file name, say): replaced so the line stays valid JSON
      ++p;
    }
  }
  put('"');
}

void TextWriter::putQ32Array(const Q32* v, std::size_t n, int decimals, const char* separator) {
  put('[');
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) put(separator);
    putQ32(v[i], decimals);
  }
  put(']');
}

void TextWriter::putRotation(const std::array<std::array<Q32, 3>, 3>& r, const char* separator) {
  put('[');
  for (std::size_t i = 0; i < 3; ++i) {
    if (i > 0) put(separator);
    putQ32Array(r[i].data(), 3, kRotationDecimals, separator);
  }
  put(']');
}

}  // namespace arreg::app
