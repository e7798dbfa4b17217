#pragma once
// Numbers from the command line for the host programs (arreg calibrate-imu, arreg-session, arreg-render): the whole
// text must be the number and it must lie in the option's range; otherwise one line on stderr names the program, the
// option and the text ("arreg-session: --duration: expected a number > 0, got 'abc'") and the caller exits with 2,
// the usage status. No heap, no exceptions.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace arreg::cli_args {

/// The usage exit status of the host programs and arreg-fw.
constexpr int kExitUsage = 2;

/// Prints "<program>: <option>: <problem>, got '<text>'" on stderr; returns false.
inline bool reject(const char* program, const char* option, const char* problem, const char* text) {
  std::fprintf(stderr, "%s: %s: %s, got '%s'\n", program, option, problem, text);
  return false;
}

/// A real number in [min, max] (a strict `min` when minExclusive); `problem` says which ("expected a number > 0").
inline bool parseDouble(const char* program, const char* option, const char* text, double min, bool minExclusive,
                        double max, const char* problem, double& out) {
  if (text == nullptr) return reject(program, option, problem, "");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  const bool whole = end != text && *end == '\0' && errno == 0 && std::isfinite(v);
  if (!whole || v < min || (minExclusive && v == min) || v > max) return reject(program, option, problem, text);
  out = v;
  return true;
}

/// A whole number in [min, max], decimal digits with an optional leading '-'.
inline bool parseInt(const char* program, const char* option, const char* text, long long min, long long max,
                     const char* problem, long long& out) {
  if (text == nullptr) return reject(program, option, problem, "");
  const char* digits = text[0] == '-' ? text + 1 : text;
  if (*digits < '0' || *digits > '9') return reject(program, option, problem, text);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text, &end, 10);
  if (*end != '\0' || errno != 0 || v < min || v > max) return reject(program, option, problem, text);
  out = v;
  return true;
}

/// An unsigned 64-bit number (seeds): decimal digits only.
inline bool parseU64(const char* program, const char* option, const char* text, const char* problem,
                     std::uint64_t& out) {
  if (text == nullptr || *text < '0' || *text > '9') return reject(program, option, problem, text ? text : "");
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (*end != '\0' || errno != 0) return reject(program, option, problem, text);
  out = v;
  return true;
}

/// "<program>: <option>: needs a value" for an option given last on the line; returns false.
inline bool missingValue(const char* program, const char* option) {
  std::fprintf(stderr, "%s: %s: needs a value\n", program, option);
  return false;
}

}  // namespace arreg::cli_args
