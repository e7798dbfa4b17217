#pragma once
/// @file json_reader.hpp
/// A small strict JSON (RFC 8259) reader for the camera and target files, with no heap: the document is a flat,
/// pre-order array of values over the caller's text, in a fixed-capacity vector.
///
/// Strict: no comments, no trailing commas, no leading zeros, no NaN/Infinity, no raw control characters in strings,
/// valid UTF-8 only, nothing but whitespace after the top-level value, no duplicate keys in an object.
/// Numbers go from their decimal text straight to Q31.32 (`parseJsonNumber`): exact integer arithmetic, rounded to
/// nearest (ties away from zero), no double anywhere, so host and board read the same bits.
/// Errors carry the byte offset where the problem is. Init-time only (not for the frame loop).
#include <cstddef>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"

namespace arreg::io {

enum class JsonError : uint8_t {
  kUnexpectedEnd,    ///< the text ends inside a value
  kUnexpectedChar,   ///< a character that cannot start or continue a value here
  kBadNumber,        ///< not the JSON number grammar (leading zero, "1.", "-", "+1", ".5")
  kNumberRange,      ///< |value| >= 2^31: does not fit Q31.32
  kNumberPrecision,  ///< more than kMaxSignificantDigits significant digits
  kBadString,        ///< bad escape, bad \u, raw control character or invalid UTF-8
  kDuplicateKey,     ///< the same key twice in one object
  kTooDeep,          ///< nesting deeper than limits::kMaxJsonDepth
  kTooManyValues,    ///< more than limits::kMaxJsonValues values
  kTrailingData,     ///< something after the top-level value
};

/// Significant decimal digits a number may carry (trailing zeros of the fraction do not count). 28 keeps
/// digits * 2^32 inside 128-bit arithmetic; config files carry at most ~17 (a printed double).
inline constexpr int kMaxSignificantDigits = 28;

/// Parses exactly `text[0..length)` as one JSON number into Q31.32, rounded to nearest, ties away from zero.
/// Errors: kBadNumber, kNumberRange, kNumberPrecision.
[[nodiscard]] Result<Q32, JsonError> parseJsonNumber(const char* text, std::size_t length);

enum class JsonType : uint8_t { kNull, kBool, kNumber, kString, kArray, kObject };

/// Name of a type for messages: "null", "a boolean", "a number", "a string", "an array", "an object".
const char* jsonTypeName(JsonType t);

/// One value of a document. Object members are stored as key (a kString) then value.
struct JsonValue {
  JsonType type = JsonType::kNull;
  bool boolean = false;  ///< kBool
  uint32_t offset = 0;   ///< byte offset of the value's first character in the text
  uint32_t length = 0;   ///< bytes of text, quotes included for strings
  uint32_t end = 0;      ///< index of the first value after this one's subtree
  uint32_t count = 0;    ///< kArray: elements; kObject: members
  Q32 number;            ///< kNumber
};

/// A parsed document. Lifecycle: parse() once; the text must outlive the document (strings are decoded from it).
class JsonDocument {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;

  /// Parses `text[0..length)`. On failure `errorOffset()` and `errorWhat()` say where and what.
  [[nodiscard]] Status<JsonError> parse(const char* text, std::size_t length);
  std::size_t errorOffset() const { return errorOffset_; }
  /// A short description, e.g. "expected ',' or '}' in an object".
  const char* errorWhat() const { return errorWhat_; }

  /// The top-level value is index 0.
  const JsonValue& at(uint32_t i) const { return values_[i]; }
  /// The value of member `key` of object `obj`, or kNone (also when `obj` is not an object).
  uint32_t find(uint32_t obj, const char* key) const;
  /// Element `k` of array `arr`, or kNone when out of range or not an array.
  uint32_t element(uint32_t arr, uint32_t k) const;
  /// Key index of member `m` of object `obj` (its value is the next index), or kNone.
  uint32_t memberKey(uint32_t obj, uint32_t m) const;
  /// Decodes string `i` (escapes resolved, UTF-8) into out[0..capacity) with a NUL; false (out empty) when it
  /// does not fit or `i` is not a string.
  bool copyString(uint32_t i, char* out, std::size_t capacity) const;
  /// True when string value `i` decodes to `s`.
  bool stringEquals(uint32_t i, const char* s) const;

 private:
  class Parser;
  const char* text_ = nullptr;
  StaticVector<JsonValue, limits::kMaxJsonValues> values_;
  std::size_t errorOffset_ = 0;
  const char* errorWhat_ = "";
};

}  // namespace arreg::io
