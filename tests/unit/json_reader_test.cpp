// The strict JSON reader: numbers straight to exact Q31.32 raw values, structure, and errors with byte offsets.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "io/json_reader.hpp"

namespace arreg::io {
namespace {

int64_t rawOf(const char* text) {
  const auto r = parseJsonNumber(text, std::strlen(text));
  EXPECT_TRUE(r.isOk()) << text;
  return r.value().raw();
}
JsonError errorOf(const char* text) {
  const auto r = parseJsonNumber(text, std::strlen(text));
  EXPECT_FALSE(r.isOk()) << text;
  return r.error();
}

constexpr int64_t kOne = int64_t(1) << 32;

TEST(JsonNumber, IntegersAndSimpleFractionsAreExact) {
  EXPECT_EQ(rawOf("0"), 0);
  EXPECT_EQ(rawOf("-0"), 0);
  EXPECT_EQ(rawOf("1"), kOne);
  EXPECT_EQ(rawOf("-80"), -80 * kOne);
  EXPECT_EQ(rawOf("800"), 800 * kOne);
  EXPECT_EQ(rawOf("320.5"), 320 * kOne + kOne / 2);
  EXPECT_EQ(rawOf("-0.25"), -kOne / 4);
  EXPECT_EQ(rawOf("100.000"), 100 * kOne);
  EXPECT_EQ(rawOf("0.0000"), 0);
}

TEST(JsonNumber, ExponentsAndNegatives) {
  EXPECT_EQ(rawOf("1e3"), 1000 * kOne);
  EXPECT_EQ(rawOf("1E+3"), 1000 * kOne);
  EXPECT_EQ(rawOf("25e-2"), kOne / 4);
  EXPECT_EQ(rawOf("-1.5e1"), -15 * kOne);
  EXPECT_EQ(rawOf("0.008e3"), 8 * kOne);
  EXPECT_EQ(rawOf("1e-400"), 0);
  EXPECT_EQ(rawOf("-1e-400"), 0);
  EXPECT_EQ(rawOf("2147483647"), int64_t(2147483647) * kOne);
  EXPECT_EQ(rawOf("-2147483648"), INT64_MIN);
}

TEST(JsonNumber, RoundsToNearestTiesAwayFromZero) {
  // 0.1 * 2^32 = 429496729.6 -> 429496730
  EXPECT_EQ(rawOf("0.1"), 429496730);
  EXPECT_EQ(rawOf("-0.1"), -429496730);
  // 1e-10 * 2^32 = 0.4294967296 -> 0;   2e-10 * 2^32 = 0.859 -> 1
  EXPECT_EQ(rawOf("1e-10"), 0);
  EXPECT_EQ(rawOf("2e-10"), 1);
  EXPECT_EQ(rawOf("-2e-10"), -1);
  // Exactly half an LSB: 2^-33 = 1.16415321826934814453125e-10 -> ties away from zero -> 1, -1
  EXPECT_EQ(rawOf("1.16415321826934814453125e-10"), 1);
  EXPECT_EQ(rawOf("-1.16415321826934814453125e-10"), -1);
  // Just below half an LSB rounds to zero.
  EXPECT_EQ(rawOf("1.16415321826934814453124e-10"), 0);
  // A typical printed double: -0.2834 * 2^32 = -1217193731.6864 -> -1217193732
  EXPECT_EQ(rawOf("-0.2834"), -1217193732);
}

TEST(JsonNumber, RejectsBadGrammarRangeAndPrecision) {
  for (const char* bad :
       {"", "-", "+1", ".5", "1.", "01", "-01", "1e", "1e+", "0x10", "1.2.3", "--1", "1 ", "NaN", "Infinity", "1e5e5"})
    EXPECT_EQ(errorOf(bad), JsonError::kBadNumber) << bad;
  EXPECT_EQ(errorOf("2147483648"), JsonError::kNumberRange);
  EXPECT_EQ(errorOf("-2147483648.0000001"), JsonError::kNumberRange);
  EXPECT_EQ(errorOf("1e11"), JsonError::kNumberRange);
  EXPECT_EQ(errorOf("1e999999999999999999"), JsonError::kNumberRange);
  EXPECT_EQ(errorOf("1.2345678901234567890123456789"), JsonError::kNumberPrecision);  // 29 digits
  EXPECT_EQ(rawOf("1.234567890123456789012345678000000"), 5302428713);  // 28 significant + zeros: 5302428712.77 -> 13
}

class JsonDocumentTest : public ::testing::Test {
 protected:
  Status<JsonError> parse(const std::string& text) {
    text_ = text;
    return doc.parse(text_.data(), text_.size());
  }
  std::string text_;
  JsonDocument doc;
};

TEST_F(JsonDocumentTest, NavigatesObjectsArraysAndScalars) {
  ASSERT_TRUE(parse(R"( {"a": [1, -2.5, true, null], "s": "x\"y\u00e9\ud83d\ude00", "o": {}, "b": false} )").isOk())
      << doc.errorWhat();
  ASSERT_EQ(doc.at(0).type, JsonType::kObject);
  EXPECT_EQ(doc.at(0).count, 4u);
  const uint32_t a = doc.find(0, "a");
  ASSERT_NE(a, JsonDocument::kNone);
  ASSERT_EQ(doc.at(a).type, JsonType::kArray);
  ASSERT_EQ(doc.at(a).count, 4u);
  EXPECT_EQ(doc.at(doc.element(a, 0)).number.raw(), kOne);
  EXPECT_EQ(doc.at(doc.element(a, 1)).number.raw(), -5 * kOne / 2);
  EXPECT_TRUE(doc.at(doc.element(a, 2)).boolean);
  EXPECT_EQ(doc.at(doc.element(a, 3)).type, JsonType::kNull);
  EXPECT_EQ(doc.element(a, 4), JsonDocument::kNone);
  char buf[32];
  ASSERT_TRUE(doc.copyString(doc.find(0, "s"), buf, sizeof buf));
  EXPECT_STREQ(buf, "x\"y\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_FALSE(doc.copyString(doc.find(0, "s"), buf, 4));  // does not fit
  EXPECT_EQ(doc.at(doc.find(0, "o")).type, JsonType::kObject);
  EXPECT_FALSE(doc.at(doc.find(0, "b")).boolean);
  EXPECT_EQ(doc.find(0, "missing"), JsonDocument::kNone);
  EXPECT_EQ(doc.at(a).offset, 7u);
}

struct Malformed {
  const char* text;
  JsonError error;
  std::size_t offset;
};

TEST_F(JsonDocumentTest, MalformedTextReportsKindAndByteOffset) {
  const Malformed cases[] = {
      {"", JsonError::kUnexpectedEnd, 0},
      {"{", JsonError::kUnexpectedEnd, 1},
      {"{\"a\": 1", JsonError::kUnexpectedEnd, 7},
      {"{\"a\" 1}", JsonError::kUnexpectedChar, 5},
      {"{\"a\": 1,}", JsonError::kUnexpectedChar, 8},
      {"[1, 2,]", JsonError::kUnexpectedChar, 6},
      {"[1 2]", JsonError::kUnexpectedChar, 3},
      {"{a: 1}", JsonError::kUnexpectedChar, 1},
      {"[01]", JsonError::kBadNumber, 1},
      {"[1e40]", JsonError::kNumberRange, 1},
      {"[tru]", JsonError::kUnexpectedChar, 1},
      {"\"ab", JsonError::kUnexpectedEnd, 3},
      {"\"a\tb\"", JsonError::kBadString, 2},
      {"\"a\\qb\"", JsonError::kBadString, 3},
      {"\"\\ud800\"", JsonError::kBadString, 7},
      {"\"\xff\"", JsonError::kBadString, 1},
      {"{\"a\": 1, \"a\": 2}", JsonError::kDuplicateKey, 9},
      {"{} x", JsonError::kTrailingData, 3},
      {"[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]", JsonError::kTooDeep, 16},
      {"// comment\n{}", JsonError::kUnexpectedChar, 0},
  };
  for (const Malformed& c : cases) {
    const auto s = parse(c.text);
    ASSERT_FALSE(s.isOk()) << c.text;
    EXPECT_EQ(s.error(), c.error) << c.text << ": " << doc.errorWhat();
    EXPECT_EQ(doc.errorOffset(), c.offset) << c.text << ": " << doc.errorWhat();
    EXPECT_STRNE(doc.errorWhat(), "");
  }
}

TEST_F(JsonDocumentTest, TooManyValuesIsAnErrorNotATruncation) {
  std::string big = "[";
  for (std::size_t i = 0; i < limits::kMaxJsonValues; ++i) big += i ? ",0" : "0";
  big += "]";
  const auto s = parse(big);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), JsonError::kTooManyValues);
}

}  // namespace
}  // namespace arreg::io
