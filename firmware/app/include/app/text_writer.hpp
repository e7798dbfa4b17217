#pragma once
/// @file text_writer.hpp
/// Text output into a caller-owned buffer, no heap: fixed-point numbers printed from their raw value by integer
/// arithmetic (rounded to nearest, ties away from zero, never "-0"), JSON strings escaped. The pose line of
/// `arreg-fw` and the JSON lines of `arreg detect` both print through it, so host and board print identical bytes.
/// Allowed in the frame loop.
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/fixed.hpp"

namespace arreg::app {

/// Decimals per quantity (see the file comment).
inline constexpr int kPixelDecimals = 4;
inline constexpr int kRotationDecimals = 6;
inline constexpr int kMillimetreDecimals = 3;
inline constexpr int kRatioDecimals = 4;

enum class FormatError : uint8_t { kBufferFull };

/// Appends text to a fixed buffer; once full it stops writing and remembers it (the text stays NUL-terminated).
class TextWriter {
 public:
  /// `capacity` >= 1 bytes at `buf`, owned by the caller.
  TextWriter(char* buf, std::size_t capacity);
  void put(char c);
  void put(const char* s);
  void putInt(int64_t v);
  void putUint(uint64_t v);
  /// raw / 2^fracBits with `decimals` (0..9) decimals; fracBits 0..62.
  void putFixed(int64_t raw, int fracBits, int decimals);
  void putQ16(Q16 v, int decimals) { putFixed(v.raw(), Q16::kFracBits, decimals); }
  void putQ32(Q32 v, int decimals) { putFixed(v.raw(), Q32::kFracBits, decimals); }
  /// A JSON string with quotes: '"', '\\' and control characters escaped; bytes that are not valid UTF-8 become
  /// U+FFFD, so the line is always valid JSON.
  void putJsonString(const char* s);
  /// `[v0<sep>v1...]` with `decimals` decimals each.
  void putQ32Array(const Q32* v, std::size_t n, int decimals, const char* separator);
  /// A rotation, row-major, as `[[r00<sep>r01<sep>r02]<sep>[..]<sep>[..]]` with kRotationDecimals.
  void putRotation(const std::array<std::array<Q32, 3>, 3>& r, const char* separator);
  bool full() const { return full_; }
  std::size_t size() const { return size_; }
  const char* c_str() const { return buf_; }

 private:
  char* buf_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool full_ = false;
};

/// Writes raw / 2^fracBits with `decimals` decimals into out (NUL-terminated); returns the length, 0 if it does not
/// fit. Rounded to nearest, ties away from zero; a value that rounds to zero prints without a sign.
std::size_t formatFixed(int64_t raw, int fracBits, int decimals, char* out, std::size_t capacity);

}  // namespace arreg::app
