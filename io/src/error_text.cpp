#include "io/error_text.hpp"

#include <cstdarg>
#include <cstdio>

namespace arreg::io {

void ErrorText::set(const char* format, ...) {
  va_list args;
  va_start(args, format);
  // vsnprintf always NUL-terminates and truncates; a negative return (encoding error) leaves an empty message.
  if (std::vsnprintf(text_.data(), text_.size(), format, args) < 0) text_[0] = '\0';
  va_end(args);
}

}  // namespace arreg::io
