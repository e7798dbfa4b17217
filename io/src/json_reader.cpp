#include "io/json_reader.hpp"

#include <array>
#include <cstring>

namespace arreg::io {

namespace {
bool isDigit(char c) { return c >= '0' && c <= '9'; }
}  // namespace

const char* jsonTypeName(JsonType t) {
  switch (t) {
    case JsonType::kNull: return "null";
    case JsonType::kBool: return "a boolean";
    case JsonType::kNumber: return "a number";
    case JsonType::kString: return "a string";
    case JsonType::kArray: return "an array";
    case JsonType::kObject: return "an object";
  }
  return "?";
}

// ---- Parser -------------------------------------------------------------------------------------------------------

class JsonDocument::Parser {
 public:
  Parser(JsonDocument& doc, const char* text, std::size_t n) : d_(doc), t_(text), n_(n) {}

  Status<JsonError> document() {
    if (auto s = value(0); !s) return s;
    skipWs();
    if (pos_ != n_) return fail(JsonError::kTrailingData, "unexpected data after the top-level value");
    return Status<JsonError>::ok();
  }

 private:
  Status<JsonError> fail(JsonError e, const char* what) {
    d_.errorOffset_ = pos_;
    d_.errorWhat_ = what;
    return e;
  }
  /// "expected X": kUnexpectedEnd at the end of the text, kUnexpectedChar elsewhere.
  Status<JsonError> expected(const char* what) {
    return fail(pos_ >= n_ ? JsonError::kUnexpectedEnd : JsonError::kUnexpectedChar, what);
  }
  void skipWs() {
    while (pos_ < n_ && (t_[pos_] == ' ' || t_[pos_] == '\t' || t_[pos_] == '\n' || t_[pos_] == '\r')) ++pos_;
  }
  bool peek(char c) const { return pos_ < n_ && t_[pos_] == c; }

  Status<JsonError> value(int depth) {
    skipWs();
    if (pos_ >= n_) return expected("expected a value");
    JsonValue* v = d_.values_.emplaceDefault();
    if (v == nullptr) return fail(JsonError::kTooManyValues, "too many values in the document");
    const uint32_t idx = uint32_t(d_.values_.size() - 1);
    v->offset = uint32_t(pos_);
    Status<JsonError> s = Status<JsonError>::ok();
    const char c = t_[pos_];
    if (c == '{' || c == '[') {
      if (depth >= limits::kMaxJsonDepth) return fail(JsonError::kTooDeep, "nesting too deep");
      s = c == '{' ? object(idx, depth) : array(idx, depth);
    } else if (c == '"') {
      d_.values_[idx].type = JsonType::kString;
      s = string();
    } else if (c == '-' || isDigit(c)) {
      s = number(idx);
    } else {
      s = literal(idx);
    }
    if (!s) return s;
    d_.values_[idx].length = uint32_t(pos_ - d_.values_[idx].offset);
    d_.values_[idx].end = uint32_t(d_.values_.size());
    return s;
  }

  Status<JsonError> object(uint32_t idx, int depth) {
    d_.values_[idx].type = JsonType::kObject;
    ++pos_;
    skipWs();
    if (peek('}')) {
      ++pos_;
      return Status<JsonError>::ok();
    }
    for (;;) {
      skipWs();
      if (!peek('"')) return expected("expected a string key in an object");
      const std::size_t keyOffset = pos_;
      if (auto s = value(depth + 1); !s) return s;
      const uint32_t key = uint32_t(d_.values_.size() - 1);
      if (isDuplicate(idx, key)) {
        pos_ = keyOffset;
        return fail(JsonError::kDuplicateKey, "duplicate key in an object");
      }
      skipWs();
      if (!peek(':')) return expected("expected ':' after an object key");
      ++pos_;
      if (auto s = value(depth + 1); !s) return s;
      ++d_.values_[idx].count;
      skipWs();
      if (peek(',')) {
        ++pos_;
        continue;
      }
      if (peek('}')) {
        ++pos_;
        return Status<JsonError>::ok();
      }
      return expected("expected ',' or '}' in an object");
    }
  }

  bool isDuplicate(uint32_t obj, uint32_t key) const {
    // Decoded comparison; keys that do not fit the buffer are compared by their raw text.
    std::array<char, 128> a{}, b{};
    const bool aFits = d_.copyString(key, a.data(), a.size());
    for (uint32_t m = 0; m < d_.values_[obj].count; ++m) {
      const uint32_t other = d_.memberKey(obj, m);
      const bool bFits = d_.copyString(other, b.data(), b.size());
      if (aFits && bFits
              ? std::strcmp(a.data(), b.data()) == 0
              : (d_.values_[key].length == d_.values_[other].length &&
                 std::memcmp(t_ + d_.values_[key].offset, t_ + d_.values_[other].offset, d_.values_[key].length) == 0))
        return true;
    }
    return false;
  }

  Status<JsonError> array(uint32_t idx, int depth) {
    d_.values_[idx].type = JsonType::kArray;
    ++pos_;
    skipWs();
    if (peek(']')) {
      ++pos_;
      return Status<JsonError>::ok();
    }
    for (;;) {
      if (auto s = value(depth + 1); !s) return s;
      ++d_.values_[idx].count;
      skipWs();
      if (peek(',')) {
        ++pos_;
        continue;
      }
      if (peek(']')) {
        ++pos_;
        return Status<JsonError>::ok();
      }
      return expected("expected ',' or ']' in an array");
    }
  }

  Status<JsonError> literal(uint32_t idx) {
    struct Word {
      const char* text;
      JsonType type;
      bool value;
    };
    static constexpr Word kWords[] = {{"true", JsonType::kBool, true},
                                      {"false", JsonType::kBool, false},
                                      {"null", JsonType::kNull, false}};
    for (const Word& w : kWords) {
      const std::size_t len = std::strlen(w.text);
      if (n_ - pos_ >= len && std::memcmp(t_ + pos_, w.text, len) == 0) {
        d_.values_[idx].type = w.type;
        d_.values_[idx].boolean = w.value;
        pos_ += len;
        return Status<JsonError>::ok();
      }
    }
    return expected("expected a value");
  }

  Status<JsonError> number(uint32_t idx) {
    std::size_t end = pos_;
    while (end < n_ &&
           (isDigit(t_[end]) || t_[end] == '-' || t_[end] == '+' || t_[end] == '.' || t_[end] == 'e' || t_[end] == 'E'))
      ++end;
    const auto r = parseJsonNumber(t_ + pos_, end - pos_);
    if (!r) {
      const JsonError e = r.error();
      return fail(e, e == JsonError::kNumberRange       ? "number out of range (|x| must be below 2^31)"
                     : e == JsonError::kNumberPrecision ? "number has more than 28 significant digits"
                                                        : "malformed number");
    }
    d_.values_[idx].type = JsonType::kNumber;
    d_.values_[idx].number = r.value();
    pos_ = end;
    return Status<JsonError>::ok();
  }

  static int hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }
  /// Reads 4 hex digits after "\u" (pos_ at the first); -1 when malformed.
  int32_t hex4() {
    if (n_ - pos_ < 4) return -1;
    int32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const int h = hexDigit(t_[pos_ + i]);
      if (h < 0) return -1;
      v = v * 16 + h;
    }
    pos_ += 4;
    return v;
  }

  Status<JsonError> escape() {
    ++pos_;  // the backslash
    if (pos_ >= n_) return fail(JsonError::kUnexpectedEnd, "unterminated string");
    const char c = t_[pos_++];
    if (std::strchr("\"\\/bfnrt", c) != nullptr && c != '\0') return Status<JsonError>::ok();
    if (c != 'u') {
      --pos_;
      return fail(JsonError::kBadString, "invalid escape in a string");
    }
    const int32_t u = hex4();
    if (u < 0) return fail(JsonError::kBadString, "\\u needs 4 hex digits");
    if (u >= 0xDC00 && u <= 0xDFFF) return fail(JsonError::kBadString, "unpaired low surrogate");
    if (u >= 0xD800 && u <= 0xDBFF) {
      if (n_ - pos_ < 2 || t_[pos_] != '\\' || t_[pos_ + 1] != 'u')
        return fail(JsonError::kBadString, "unpaired high surrogate");
      pos_ += 2;
      const int32_t low = hex4();
      if (low < 0xDC00 || low > 0xDFFF) return fail(JsonError::kBadString, "unpaired high surrogate");
    }
    return Status<JsonError>::ok();
  }

  /// One UTF-8 sequence starting with a byte >= 0x80: no overlongs, no surrogates, at most U+10FFFF.
  Status<JsonError> utf8() {
    const auto b0 = uint8_t(t_[pos_]);
    const int len = b0 >= 0xC2 && b0 <= 0xDF ? 2 : b0 >= 0xE0 && b0 <= 0xEF ? 3 : b0 >= 0xF0 && b0 <= 0xF4 ? 4 : 0;
    if (len == 0 || n_ - pos_ < std::size_t(len)) return fail(JsonError::kBadString, "invalid UTF-8 in a string");
    uint32_t cp = b0 & (0x7F >> len);
    for (int i = 1; i < len; ++i) {
      const auto b = uint8_t(t_[pos_ + i]);
      if ((b & 0xC0) != 0x80) return fail(JsonError::kBadString, "invalid UTF-8 in a string");
      cp = (cp << 6) | (b & 0x3F);
    }
    const uint32_t minCp = len == 2 ? 0x80 : len == 3 ? 0x800 : 0x10000;
    if (cp < minCp || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
      return fail(JsonError::kBadString, "invalid UTF-8 in a string");
    pos_ += std::size_t(len);
    return Status<JsonError>::ok();
  }

  Status<JsonError> string() {
    ++pos_;  // opening quote
    for (;;) {
      if (pos_ >= n_) return fail(JsonError::kUnexpectedEnd, "unterminated string");
      const auto c = uint8_t(t_[pos_]);
      if (c == '"') {
        ++pos_;
        return Status<JsonError>::ok();
      }
      if (c < 0x20) return fail(JsonError::kBadString, "raw control character in a string");
      Status<JsonError> s = Status<JsonError>::ok();
      if (c == '\\') {
        s = escape();
      } else if (c >= 0x80) {
        s = utf8();
      } else {
        ++pos_;
      }
      if (!s) return s;
    }
  }

  JsonDocument& d_;
  const char* t_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

// ---- Document -----------------------------------------------------------------------------------------------------

Status<JsonError> JsonDocument::parse(const char* text, std::size_t length) {
  text_ = text;
  values_.clear();
  errorOffset_ = 0;
  errorWhat_ = "";
  Parser p(*this, text, length);
  const Status<JsonError> s = p.document();
  if (!s) values_.clear();
  return s;
}

uint32_t JsonDocument::memberKey(uint32_t obj, uint32_t m) const {
  if (obj >= values_.size() || values_[obj].type != JsonType::kObject || m >= values_[obj].count) return kNone;
  uint32_t k = obj + 1;
  for (uint32_t i = 0; i < m; ++i) k = values_[k + 1].end;
  return k;
}

uint32_t JsonDocument::find(uint32_t obj, const char* key) const {
  if (obj >= values_.size() || values_[obj].type != JsonType::kObject) return kNone;
  uint32_t k = obj + 1;
  for (uint32_t i = 0; i < values_[obj].count; ++i) {
    if (stringEquals(k, key)) return k + 1;
    k = values_[k + 1].end;
  }
  return kNone;
}

uint32_t JsonDocument::element(uint32_t arr, uint32_t k) const {
  if (arr >= values_.size() || values_[arr].type != JsonType::kArray || k >= values_[arr].count) return kNone;
  uint32_t e = arr + 1;
  for (uint32_t i = 0; i < k; ++i) e = values_[e].end;
  return e;
}

namespace {
int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return c - 'A' + 10;  // the parser accepted only hex digits
}
uint32_t hex4At(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = v * 16 + uint32_t(hexValue(p[i]));
  return v;
}
/// UTF-8 encoding of `cp` into out; returns the byte count.
int encodeUtf8(uint32_t cp, char* out) {
  if (cp < 0x80) {
    out[0] = char(cp);
    return 1;
  }
  if (cp < 0x800) {
    out[0] = char(0xC0 | (cp >> 6));
    out[1] = char(0x80 | (cp & 0x3F));
    return 2;
  }
  if (cp < 0x10000) {
    out[0] = char(0xE0 | (cp >> 12));
    out[1] = char(0x80 | ((cp >> 6) & 0x3F));
    out[2] = char(0x80 | (cp & 0x3F));
    return 3;
  }
  out[0] = char(0xF0 | (cp >> 18));
  out[1] = char(0x80 | ((cp >> 12) & 0x3F));
  out[2] = char(0x80 | ((cp >> 6) & 0x3F));
  out[3] = char(0x80 | (cp & 0x3F));
  return 4;
}
char simpleEscape(char c) {
  switch (c) {
    case 'b': return '\b';
    case 'f': return '\f';
    case 'n': return '\n';
    case 'r': return '\r';
    case 't': return '\t';
    default: return c;  // " \ /
  }
}
}  // namespace

bool JsonDocument::copyString(uint32_t i, char* out, std::size_t capacity) const {
  if (capacity == 0) return false;
  out[0] = '\0';
  if (i >= values_.size() || values_[i].type != JsonType::kString) return false;
  // The parser validated the text, so escapes here are well-formed.
  const char* p = text_ + values_[i].offset + 1;
  const char* end = text_ + values_[i].offset + values_[i].length - 1;
  std::size_t o = 0;
  while (p < end) {
    std::array<char, 4> enc{};
    int len = 1;
    if (*p != '\\') {
      enc[0] = *p++;
    } else if (p[1] != 'u') {
      enc[0] = simpleEscape(p[1]);
      p += 2;
    } else {
      uint32_t cp = hex4At(p + 2);
      p += 6;
      if (cp >= 0xD800 && cp <= 0xDBFF) {
        cp = 0x10000 + ((cp - 0xD800) << 10) + (hex4At(p + 2) - 0xDC00);
        p += 6;
      }
      len = encodeUtf8(cp, enc.data());
    }
    if (o + std::size_t(len) >= capacity) {
      out[0] = '\0';
      return false;
    }
    std::memcpy(out + o, enc.data(), std::size_t(len));
    o += std::size_t(len);
  }
  out[o] = '\0';
  return true;
}

bool JsonDocument::stringEquals(uint32_t i, const char* s) const {
  std::array<char, 128> buf{};
  return copyString(i, buf.data(), buf.size()) && std::strcmp(buf.data(), s) == 0;
}

}  // namespace arreg::io
