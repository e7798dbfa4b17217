#pragma once
/// @file config_reader.hpp
/// Internal to io/: the validating reader shared by the camera, target and board-program config files. Every
/// failure formats "<file>: byte <offset>: <key path>: <problem>" into the caller's ErrorText once.
#include <array>
#include <cstdio>

#include "core/result.hpp"
#include "io/config_files.hpp"
#include "io/error_text.hpp"
#include "io/file_util.hpp"
#include "io/json_reader.hpp"

namespace arreg::io::detail {

using Index = uint32_t;
inline constexpr Index kNone = JsonDocument::kNone;
inline constexpr int64_t kFracMask = (int64_t(1) << 32) - 1;

/// A key path for messages ("patterns[1].points_mm[2]"), built on the stack as the reader descends.
struct KeyPath {
  std::array<char, 96> text{};
  KeyPath() = default;
  KeyPath(const KeyPath& parent, const char* key) {
    // Truncation is acceptable for a message; using the result keeps -Wformat-truncation quiet about it.
    if (std::snprintf(text.data(), text.size(), parent.text[0] != '\0' ? "%s.%s" : "%s%s", parent.text.data(), key) < 0)
      text[0] = '\0';
  }
  KeyPath(const KeyPath& parent, uint32_t index) {
    if (std::snprintf(text.data(), text.size(), "%s[%u]", parent.text.data(), unsigned(index)) < 0) text[0] = '\0';
  }
  const char* c_str() const { return text[0] != '\0' ? text.data() : "(top level)"; }
};

/// Validation over one parsed document; every failure formats `msg` once and returns the error.
class Reader {
 public:
  Reader(const char* name, const char* text, const JsonDocument& doc, ErrorText& msg)
      : name_(name), text_(text), doc_(doc), msg_(msg) {}

  Status<ConfigError> fail(ConfigError e, Index at, const KeyPath& path, const char* problem) {
    msg_.set("%s: byte %u: %s: %s", name_, unsigned(doc_.at(at).offset), path.c_str(), problem);
    return e;
  }
  /// "<problem>, got <the value's text>" (the source text, exact and short).
  Status<ConfigError> failWithValue(ConfigError e, Index at, const KeyPath& path, const char* problem) {
    const JsonValue& v = doc_.at(at);
    const int shown = v.length > 40 ? 40 : int(v.length);
    msg_.set("%s: byte %u: %s: %s, got %.*s", name_, unsigned(v.offset), path.c_str(), problem, shown,
             text_ + v.offset);
    return e;
  }

  Status<ConfigError> expectType(Index i, JsonType type, const KeyPath& path) {
    if (doc_.at(i).type == type) return Status<ConfigError>::ok();
    std::array<char, 64> p{};
    std::snprintf(p.data(), p.size(), "expected %s, got %s", jsonTypeName(type), jsonTypeName(doc_.at(i).type));
    return fail(ConfigError::kWrongType, i, path, p.data());
  }

  /// Member `key` of `obj` with type `type`; `out` = kNone when absent and not required.
  Status<ConfigError> member(Index obj, const KeyPath& objPath, const char* key, JsonType type, bool required,
                             Index& out) {
    out = doc_.find(obj, key);
    if (out == kNone) {
      if (!required) return Status<ConfigError>::ok();
      msg_.set("%s: byte %u: %s: missing \"%s\"", name_, unsigned(doc_.at(obj).offset), objPath.c_str(), key);
      return ConfigError::kMissingField;
    }
    return expectType(out, type, KeyPath(objPath, key));
  }

  Status<ConfigError> number(Index obj, const KeyPath& objPath, const char* key, bool required, Q32& out) {
    Index i = kNone;
    if (auto s = member(obj, objPath, key, JsonType::kNumber, required, i); !s) return s;
    if (i != kNone) out = doc_.at(i).number;
    return Status<ConfigError>::ok();
  }

  Status<ConfigError> positive(Index obj, const KeyPath& objPath, const char* key, Q32& out) {
    if (auto s = number(obj, objPath, key, true, out); !s) return s;
    if (out.raw() <= 0)
      return failWithValue(ConfigError::kInvalidValue, doc_.find(obj, key), KeyPath(objPath, key), "must be positive");
    return Status<ConfigError>::ok();
  }

  /// An integer in [1, max].
  Status<ConfigError> size(Index obj, const KeyPath& objPath, const char* key, int max, int& out) {
    Q32 v;
    if (auto s = number(obj, objPath, key, true, v); !s) return s;
    const Index i = doc_.find(obj, key);
    if ((v.raw() & kFracMask) != 0)
      return failWithValue(ConfigError::kWrongType, i, KeyPath(objPath, key), "expected an integer");
    std::array<char, 64> p{};
    std::snprintf(p.data(), p.size(), "must be between 1 and %d", max);
    if (v.raw() <= 0 || v.floorToInt() > max)
      return failWithValue(ConfigError::kInvalidValue, i, KeyPath(objPath, key), p.data());
    out = int(v.floorToInt());
    return Status<ConfigError>::ok();
  }

  /// [x, y] with two numbers.
  Status<ConfigError> point(Index i, const KeyPath& path, Point2& out) {
    if (auto s = expectType(i, JsonType::kArray, path); !s) return s;
    if (doc_.at(i).count != 2) return failWithValue(ConfigError::kInvalidValue, i, path, "expected [x, y]");
    const Index x = doc_.element(i, 0), y = doc_.element(i, 1);
    if (auto s = expectType(x, JsonType::kNumber, KeyPath(path, 0u)); !s) return s;
    if (auto s = expectType(y, JsonType::kNumber, KeyPath(path, 1u)); !s) return s;
    out = Point2{doc_.at(x).number, doc_.at(y).number};
    return Status<ConfigError>::ok();
  }

  const JsonDocument& doc() const { return doc_; }

 private:
  const char* name_;
  const char* text_;
  const JsonDocument& doc_;
  ErrorText& msg_;
};

inline Status<ConfigError> parseDocument(const char* name, const char* text, std::size_t length, ConfigScratch& scratch,
                                         ErrorText& msg) {
  if (scratch.doc.parse(text, length)) return Status<ConfigError>::ok();
  msg.set("%s: byte %zu: invalid JSON: %s", name, scratch.doc.errorOffset(), scratch.doc.errorWhat());
  return ConfigError::kSyntax;
}

inline Status<ConfigError> readText(const char* path, ConfigScratch& scratch, std::size_t& length, ErrorText& msg) {
  if (readWholeFile(path, scratch.text.data(), scratch.text.size(), length, msg)) return Status<ConfigError>::ok();
  return ConfigError::kFile;
}

}  // namespace arreg::io::detail
