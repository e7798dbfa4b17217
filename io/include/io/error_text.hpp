#pragma once
/// @file error_text.hpp
/// A fixed-size, NUL-terminated message buffer that a failing call fills with "<file>: <problem>". The callee
/// formats; the caller decides whether and where to print it (libcamera style: the wrapper does not log).
#include <array>
#include <cstddef>

namespace arreg::io {

class ErrorText {
 public:
  /// Long enough for a full path (PATH_MAX is 4096, but messages truncate safely) and a sentence.
  static constexpr std::size_t kCapacity = 1024;

  /// Replaces the text with the printf-formatted message, truncated to kCapacity - 1 characters.
  void set(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void clear() { text_[0] = '\0'; }
  bool empty() const { return text_[0] == '\0'; }
  const char* c_str() const { return text_.data(); }

 private:
  std::array<char, kCapacity> text_{};
};

}  // namespace arreg::io
