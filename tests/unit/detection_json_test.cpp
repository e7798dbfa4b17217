// The report line: fixed-point numbers printed by integer arithmetic (rounding, negatives, no -0), CCC order,
// escaping, the targets array, and a full buffer reported as an error. Expected texts computed with exact
// rational arithmetic (Python fractions), not with this code.
#include <gtest/gtest.h>

#include <string>

#include "cli/debug_panels.hpp"
#include "cli/detection_json.hpp"

namespace arreg::cli {
namespace {

std::string fixedText(int64_t raw, int fracBits, int decimals) {
  char buf[64];
  const std::size_t n = formatFixed(raw, fracBits, decimals, buf, sizeof buf);
  return n == 0 ? std::string("<none>") : std::string(buf, n);
}

TEST(FormatFixed, RoundsToNearestTiesAwayFromZeroWithoutNegativeZero) {
  EXPECT_EQ(fixedText(0, 16, 4), "0.0000");
  EXPECT_EQ(fixedText(98304, 16, 4), "1.5000");
  EXPECT_EQ(fixedText(12345678, 16, 4), "188.3801");
  EXPECT_EQ(fixedText(1, 16, 4), "0.0000");
  EXPECT_EQ(fixedText(-1, 16, 4), "0.0000");  // rounds to zero: no "-0.0000"
  EXPECT_EQ(fixedText(3, 16, 4), "0.0000");
  EXPECT_EQ(fixedText(4, 16, 4), "0.0001");
  EXPECT_EQ(fixedText(-4, 16, 4), "-0.0001");
  EXPECT_EQ(fixedText(2048, 16, 4), "0.0313");  // 0.03125 exactly: tie, away from zero
  EXPECT_EQ(fixedText(-2048, 16, 4), "-0.0313");
  EXPECT_EQ(fixedText(163840, 16, 0), "3");  // 2.5
  EXPECT_EQ(fixedText(-163840, 16, 0), "-3");
  EXPECT_EQ(fixedText(-1217193732, 32, 6), "-0.283400");
  EXPECT_EQ(fixedText(INT64_MIN, 32, 3), "-2147483648.000");
  EXPECT_EQ(fixedText(INT64_MAX, 32, 6), "2147483648.000000");
  EXPECT_EQ(fixedText(7, 0, 2), "7.00");
}

TEST(FormatFixed, RejectsBadArgumentsAndSmallBuffers) {
  char buf[4];
  EXPECT_EQ(formatFixed(98304, 16, 4, buf, sizeof buf), 0u);  // "1.5000" needs 7 bytes
  EXPECT_EQ(formatFixed(1, 16, 10, buf, sizeof buf), 0u);
  EXPECT_EQ(formatFixed(1, 63, 1, buf, sizeof buf), 0u);
  EXPECT_EQ(formatFixed(1, 0, 0, buf, sizeof buf), 1u);
  EXPECT_STREQ(buf, "1");
}

vision::Ccc ccc(double x, double y, vision::CccKind kind, double r) {
  vision::Ccc c;
  c.x = Q16::fromRaw(int32_t(x * 65536));
  c.y = Q16::fromRaw(int32_t(y * 65536));
  c.outerRadiusPx = Q16::fromRaw(int32_t(r * 65536));
  c.innerRadiusPx = Q16::fromRaw(int32_t(r * 32768));
  c.kind = kind;
  return c;
}

TEST(FrameLine, FormatsSortedCccsAndEscapesThePath) {
  StaticVector<vision::Ccc, 8> cccs;
  ASSERT_TRUE(cccs.push_back(ccc(100.5, 20.25, vision::CccKind::kWhite, 12.0)));
  ASSERT_TRUE(cccs.push_back(ccc(-3.0625, 10.0, vision::CccKind::kBlack, 6.5)));
  ASSERT_TRUE(cccs.push_back(ccc(50.0, 20.25, vision::CccKind::kBlack, 7.0)));
  sortCccsForOutput(cccs);
  StaticVector<TargetJson, 2> targets;
  FrameReport r;
  r.framePath = "dir/a \"b\"\\c\t\xc3\xa9\xff.png";
  r.width = 640;
  r.height = 480;
  r.cccs = &cccs;
  r.targets = &targets;
  r.timeUs = 1234;
  char buf[1024];
  std::size_t n = 0;
  ASSERT_TRUE(formatFrameLine(r, buf, sizeof buf, n).isOk());
  EXPECT_EQ(std::string(buf, n),
            "{\"frame\": \"dir/a \\\"b\\\"\\\\c\\u0009\xc3\xa9\\ufffd.png\", \"width\": 640, \"height\": 480, "
            "\"status\": \"ok\", \"cccs\": ["
            "{\"x\": -3.0625, \"y\": 10.0000, \"kind\": \"black\", \"r_px\": 6.5000}, "
            "{\"x\": 50.0000, \"y\": 20.2500, \"kind\": \"black\", \"r_px\": 7.0000}, "
            "{\"x\": 100.5000, \"y\": 20.2500, \"kind\": \"white\", \"r_px\": 12.0000}], "
            "\"targets\": [], \"time_us\": 1234}");
}

TEST(FrameLine, ErrorLineHasStatusAndMessage) {
  FrameReport r;
  r.framePath = "f.pgm";
  r.status = "error: truncated";
  r.error = "f.pgm: truncated pixel data at byte 1015: expected 307200 bytes, got 1000";
  char buf[512];
  std::size_t n = 0;
  ASSERT_TRUE(formatFrameLine(r, buf, sizeof buf, n).isOk());
  EXPECT_EQ(std::string(buf, n),
            "{\"frame\": \"f.pgm\", \"width\": 0, \"height\": 0, \"status\": \"error: truncated\", \"error\": "
            "\"f.pgm: truncated pixel data at byte 1015: expected 307200 bytes, got 1000\", \"cccs\": [], "
            "\"targets\": [], \"time_us\": 0}");
}

TEST(FrameLine, FullBufferIsAnErrorAndStaysTerminated) {
  FrameReport r;
  r.framePath = "a-rather-long-frame-name.png";
  char buf[40];
  std::size_t n = 0;
  const auto s = formatFrameLine(r, buf, sizeof buf, n);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), FormatError::kBufferFull);
  EXPECT_EQ(n, 39u);
  EXPECT_EQ(buf[39], '\0');
}

TEST(TargetsJson, FormatsPointsRotationTranslationWithTheirDecimals) {
  StaticVector<TargetJson, 2> targets;
  TargetJson* t = targets.emplaceDefault();
  ASSERT_NE(t, nullptr);
  t->pattern = {'A'};
  for (int i = 0; i < 5; ++i) t->pointsPx[i] = Point2{Q32::fromInt(10 * i), Q32::fromRatio(-1, 3)};
  t->rotation = {{{Q32::one(), Q32(), Q32()},
                  {Q32(), Q32::fromRatio(-1, 2), Q32::fromRatio(-1, 1000000000)},
                  {Q32(), Q32::fromRatio(2, 3), Q32::fromRatio(-1, 2)}}};
  t->translationMm = {Q32::fromRatio(1, 8), Q32::fromInt(-20), Q32::fromRatio(12345678, 10)};
  t->reprojRmsPx = Q32::fromRatio(1, 4);
  t->ambiguity = Q32::fromRatio(7, 10);
  char buf[1024];
  TextWriter w(buf, sizeof buf);
  formatTargets(w, targets);
  ASSERT_FALSE(w.full());
  EXPECT_EQ(std::string(w.c_str()),
            "[{\"pattern\": \"A\", \"points\": [[0.0000, -0.3333], [10.0000, -0.3333], [20.0000, -0.3333], "
            "[30.0000, -0.3333], [40.0000, -0.3333]], \"R\": [[1.000000, 0.000000, 0.000000], "
            "[0.000000, -0.500000, 0.000000], [0.000000, 0.666667, -0.500000]], \"t\": [0.125, -20.000, 1234567.800], "
            "\"reproj_rms_px\": 0.2500, \"ambiguity\": 0.7000}]");
}

TEST(DebugPanels, CrosshairShapesAndClipping) {
  static RgbFrame frame;
  ASSERT_TRUE(frame.resize(21, 21));
  const RgbView v = frame.view();
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 21; ++x) v.set(x, y, Rgb{});
  auto red = [&](int x, int y) { return v.data[y * v.strideBytes + x * 3] == 255; };
  drawCrosshair(v, 10, 10, 4, CrosshairShape::kPlus, Rgb{255, 0, 0});
  EXPECT_TRUE(red(10, 10) && red(6, 10) && red(14, 10) && red(10, 6) && red(10, 14));
  EXPECT_FALSE(red(5, 10) || red(9, 9) || red(11, 11));
  drawCrosshair(v, 0, 20, 30, CrosshairShape::kCross, Rgb{255, 0, 0});  // clipped, must not write outside
  EXPECT_TRUE(red(20, 0) && red(1, 19));
  EXPECT_EQ(crosshairHalfLength(Q16::fromInt(10)), 15);
  EXPECT_EQ(crosshairHalfLength(Q16::fromRatio(1, 2)), 4);
}

}  // namespace
}  // namespace arreg::cli
