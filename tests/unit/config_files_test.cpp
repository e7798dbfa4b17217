// Camera and target files: the sample files parse to exact values; every kind of bad file gets a message naming
// the file, the byte offset or key path, and the problem.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "io/config_files.hpp"
#include "temp_dir.hpp"

namespace arreg::io {
namespace {

constexpr int64_t kOne = int64_t(1) << 32;

class ConfigTest : public ::testing::Test {
 protected:
  Status<ConfigError> camera(const std::string& text) {
    text_ = text;
    return parseCameraJson("cam.json", text_.data(), text_.size(), cam, scratch, msg);
  }
  Status<ConfigError> target(const std::string& text) {
    text_ = text;
    return parseTargetJson("tgt.json", text_.data(), text_.size(), model, scratch, msg);
  }
  void expectError(const Status<ConfigError>& s, ConfigError want, const std::string& message) {
    ASSERT_FALSE(s.isOk()) << text_;
    EXPECT_EQ(s.error(), want) << msg.c_str();
    EXPECT_EQ(std::string(msg.c_str()), message) << text_;
  }

  std::string text_;
  static ConfigScratch scratch;
  CameraIntrinsics cam;
  TargetModel model;
  ErrorText msg;
};
ConfigScratch ConfigTest::scratch;

const std::string kPatterns =
    R"("patterns": [{"id": "A", "points_mm": [[-80,-50],[80,-50],[80,50],[-80,50],[20,-50]]}])";

TEST_F(ConfigTest, SampleFilesParseExactly) {
  ASSERT_TRUE(readCameraFile(ARREG_TEST_DATA "/camera_default.json", cam, scratch, msg).isOk()) << msg.c_str();
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 480);
  EXPECT_EQ(cam.fx.raw(), 800 * kOne);
  EXPECT_EQ(cam.fy.raw(), 780 * kOne);
  EXPECT_EQ(cam.cx.raw(), 320 * kOne + kOne / 2);
  EXPECT_EQ(cam.cy.raw(), 240 * kOne + kOne / 2);
  EXPECT_FALSE(cam.hasDistortion());

  ASSERT_TRUE(readTargetFile(ARREG_TEST_DATA "/target_default.json", model, scratch, msg).isOk()) << msg.c_str();
  EXPECT_EQ(model.ccc.innerRadiusMm.raw(), 6 * kOne);
  EXPECT_EQ(model.ccc.outerRadiusMm.raw(), 12 * kOne);
  ASSERT_EQ(model.patterns.size(), 2u);
  EXPECT_STREQ(model.patterns[0].id.data(), "A");
  EXPECT_STREQ(model.patterns[1].id.data(), "B");
  EXPECT_EQ(model.patterns[0].pointsMm[4], (Point2{Q32::fromInt(20), Q32::fromInt(-50)}));
  EXPECT_EQ(model.patterns[1].pointsMm[4], (Point2{Q32::fromInt(-20), Q32::fromInt(-50)}));
  ASSERT_EQ(model.fiducialsMm.size(), 3u);
  EXPECT_EQ(model.fiducialsMm[2], (Point2{Q32::fromInt(40), Q32::fromInt(10)}));
}

TEST_F(ConfigTest, CameraDistortionOptionalAndUnknownKeysIgnored) {
  ASSERT_TRUE(camera(R"({"width": 640, "height": 480, "fx": 800, "fy": 780, "cx": 320.5, "cy": 240.5,
                         "k1": -0.25, "p2": 1e-3, "model": "pinhole", "notes": [1, {"x": null}]})")
                  .isOk())
      << msg.c_str();
  EXPECT_EQ(cam.k1.raw(), -kOne / 4);
  EXPECT_EQ(cam.p2.raw(), 4294967);  // 0.001 * 2^32 = 4294967.296
  EXPECT_EQ(cam.k2.raw(), 0);
  EXPECT_TRUE(cam.hasDistortion());
}

TEST_F(ConfigTest, CameraErrorsNameFileOffsetKeyAndProblem) {
  expectError(camera(R"({"width": 640, "height": 480, "fx": 800, "cx": 320.5, "cy": 240.5})"),
              ConfigError::kMissingField, "cam.json: byte 0: (top level): missing \"fy\"");
  expectError(camera(R"({"width": 640, "height": 480, "fx": "800", "fy": 1, "cx": 1, "cy": 1})"),
              ConfigError::kWrongType, "cam.json: byte 36: fx: expected a number, got a string");
  expectError(camera(R"({"width": 640, "height": 480, "fx": -800, "fy": 1, "cx": 1, "cy": 1})"),
              ConfigError::kInvalidValue, "cam.json: byte 36: fx: must be positive, got -800");
  expectError(camera(R"({"width": 640, "height": 480, "fx": 800, "fy": 0, "cx": 1, "cy": 1})"),
              ConfigError::kInvalidValue, "cam.json: byte 47: fy: must be positive, got 0");
  expectError(camera(R"({"width": 640.5, "height": 480, "fx": 1, "fy": 1, "cx": 1, "cy": 1})"), ConfigError::kWrongType,
              "cam.json: byte 10: width: expected an integer, got 640.5");
  expectError(camera(R"({"width": 4000, "height": 480, "fx": 1, "fy": 1, "cx": 1, "cy": 1})"),
              ConfigError::kInvalidValue, "cam.json: byte 10: width: must be between 1 and 1280, got 4000");
  expectError(camera(R"({"width": 640, "height": 480, "fx": 1, "fy": 1, "cx": 700, "cy": 1})"),
              ConfigError::kInvalidValue, "cam.json: byte 54: cx: must lie inside the image, got 700");
  expectError(camera(R"({"width": 640, "height": 480, "fx": 800, )"), ConfigError::kSyntax,
              "cam.json: byte 41: invalid JSON: expected a string key in an object");
  expectError(camera(R"([640, 480])"), ConfigError::kWrongType,
              "cam.json: byte 0: (top level): expected an object, got an array");
}

TEST_F(ConfigTest, TargetErrorsNameKeyPaths) {
  expectError(target(R"({"ccc": {"inner_radius_mm": 12, "outer_radius_mm": 6}, )" + kPatterns + "}"),
              ConfigError::kInvalidValue,
              "tgt.json: byte 8: ccc: inner_radius_mm must be smaller than outer_radius_mm");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6}, )" + kPatterns + "}"), ConfigError::kMissingField,
              "tgt.json: byte 8: ccc: missing \"outer_radius_mm\"");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, "patterns": [)"
                     R"({"id": "A", "points_mm": [[0,0],[1,0],[1,1],[0,1],[0.5,0]]},)"
                     R"({"id": "B", "points_mm": [[0,0],[1,0],[1,1],[0,1]]}]})"),
              ConfigError::kInvalidValue,
              "tgt.json: byte 153: patterns[1].points_mm: expected exactly 5 points, got 4");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, "patterns": [)"
                     R"({"id": "A", "points_mm": [[0,0],[1,0],[1,1],[0,1],[0.5,"x"]]}]})"),
              ConfigError::kWrongType,
              "tgt.json: byte 123: patterns[0].points_mm[4][1]: expected a number, got a string");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, "patterns": [)"
                     R"({"id": "A", "points_mm": [[0,0],[1,0],[1,1],[0,1],[0.5]]}]})"),
              ConfigError::kInvalidValue, "tgt.json: byte 118: patterns[0].points_mm[4]: expected [x, y], got [0.5]");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, "patterns": []})"),
              ConfigError::kInvalidValue, "tgt.json: byte 67: patterns: at least one pattern is needed");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, "patterns": [)"
                     R"({"id": "A", "points_mm": [[0,0],[1,0],[1,1],[0,1],[0.5,0]]},)"
                     R"({"id": "A", "points_mm": [[0,0],[1,0],[1,1],[0,1],[0.5,0]]}]})"),
              ConfigError::kInvalidValue, "tgt.json: byte 135: patterns[1].id: duplicate pattern id, got \"A\"");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, "patterns": [)"
                     R"({"id": "", "points_mm": [[0,0],[1,0],[1,1],[0,1],[0.5,0]]}]})"),
              ConfigError::kInvalidValue, "tgt.json: byte 75: patterns[0].id: id must have 1 to 15 characters");
  expectError(target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, )" + kPatterns +
                     R"(, "fiducials_mm": {"a": 1}})"),
              ConfigError::kWrongType, "tgt.json: byte 159: fiducials_mm: expected an array, got an object");
}

TEST_F(ConfigTest, TooManyPatternsOrFiducialsIsACapacityError) {
  std::string fids = "[";
  for (std::size_t i = 0; i <= limits::kMaxFiducials; ++i) fids += i ? ",[0,0]" : "[0,0]";
  fids += "]";
  const auto s = target(R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, )" + kPatterns +
                        R"(, "fiducials_mm": )" + fids + "}");
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ConfigError::kCapacity);
  EXPECT_NE(std::string(msg.c_str()).find("fiducials_mm: 33 fiducials, at most 32 allowed"), std::string::npos)
      << msg.c_str();

  std::string pats = R"({"ccc": {"inner_radius_mm": 6, "outer_radius_mm": 12}, "patterns": [)";
  for (std::size_t i = 0; i <= limits::kMaxPatterns; ++i)
    pats += std::string(i ? "," : "") + R"({"id": "P)" + std::to_string(i) +
            R"(", "points_mm": [[0,0],[1,0],[1,1],[0,1],[0.5,0]]})";
  const auto t = target(pats + "]}");
  ASSERT_FALSE(t.isOk());
  EXPECT_EQ(t.error(), ConfigError::kCapacity);
  EXPECT_NE(std::string(msg.c_str()).find("patterns: 9 patterns, at most 8 allowed"), std::string::npos) << msg.c_str();
}

TEST_F(ConfigTest, FileProblemsNameTheFile) {
  test::TempDir dir;
  const std::string empty = dir.write("empty.json", "");
  auto s = readCameraFile(empty.c_str(), cam, scratch, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ConfigError::kSyntax);
  EXPECT_EQ(std::string(msg.c_str()), empty + ": byte 0: invalid JSON: expected a value");

  s = readCameraFile(dir.file("nope.json").c_str(), cam, scratch, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ConfigError::kFile);
  EXPECT_EQ(std::string(msg.c_str()).rfind(dir.file("nope.json") + ": cannot open", 0), 0u) << msg.c_str();

  s = readTargetFile(dir.path().c_str(), model, scratch, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ConfigError::kFile);
  EXPECT_EQ(std::string(msg.c_str()), dir.path() + ": is a directory, expected a regular file");

  const std::string big = dir.write("big.json", std::string(limits::kMaxConfigFileBytes + 1, ' '));
  s = readTargetFile(big.c_str(), model, scratch, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ConfigError::kFile);
}

}  // namespace
}  // namespace arreg::io
