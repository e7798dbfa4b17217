// `arreg detect` end to end, as a separate process: a mix of good and bad frames, config errors, usage errors,
// --help/--version and --debug panels. Checks exit codes, one JSON line per frame (parsed with the strict reader),
// the status of each frame and that stderr names each bad file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <png.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/image_file.hpp"
#include "io/json_reader.hpp"
#include "temp_dir.hpp"

extern char** environ;

namespace arreg {
namespace {

using test::TempDir;

struct RunResult {
  int exitCode = -1;
  std::string out, err;
  std::vector<std::string> lines;
};

/// Runs arreg with `args`, stdout and stderr to files; kills it after 30 s (a hang is a failure, not a stuck CI).
RunResult runArreg(const TempDir& dir, const std::vector<std::string>& args) {
  RunResult r;
  const std::string outPath = dir.file("stdout.txt"), errPath = dir.file("stderr.txt");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // Cross builds run the program through the emulator CMake uses for tests ("qemu-aarch64|-L|/usr/...").
  std::vector<std::string> words;
  std::istringstream emulator(ARREG_EMULATOR);
  for (std::string w; std::getline(emulator, w, '|');)
    if (!w.empty()) words.push_back(w);
  words.push_back(ARREG_EXE);
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return r;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << "arreg hung";
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::readFile(outPath);
  r.err = test::readFile(errPath);
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) r.lines.push_back(line);
  return r;
}

/// One parsed report line.
struct Line {
  std::string text;
  io::JsonDocument doc;
  bool parse(const std::string& t) {
    text = t;
    return doc.parse(text.data(), text.size()).isOk();
  }
  std::string str(const char* key) const {
    char buf[4096];
    return doc.copyString(doc.find(0, key), buf, sizeof buf) ? std::string(buf) : std::string("<missing>");
  }
  int64_t integer(const char* key) const {
    const uint32_t i = doc.find(0, key);
    return i == io::JsonDocument::kNone ? -1 : doc.at(i).number.floorToInt();
  }
};

std::string pgm(int w, int h, char fill) {
  return "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n" + std::string(std::size_t(w) * h, fill);
}

void write16BitPng(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_EQ(setjmp(png_jmpbuf(png)), 0);
  png_init_io(png, f);
  png_set_IHDR(png, info, 4, 2, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<uint8_t> row(8, 0x40);
  for (int y = 0; y < 2; ++y) png_write_row(png, row.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    camera = std::string(ARREG_TEST_DATA) + "/camera_default.json";
    target = std::string(ARREG_TEST_DATA) + "/target_default.json";
  }
  std::vector<std::string> detectArgs(const std::vector<std::string>& frames) const {
    std::vector<std::string> a = {"detect", "--camera", camera, "--target", target};
    a.insert(a.end(), frames.begin(), frames.end());
    return a;
  }
  TempDir dir;
  std::string camera, target;
};

TEST_F(CliTest, MixOfGoodAndBadFramesEachGetsALineAndBadOnesAreNamed) {
  const std::string good = dir.write("good.pgm", pgm(640, 480, char(200)));
  static GreyFrame png;
  ASSERT_TRUE(png.resize(640, 480));
  io::ErrorText msg;
  const std::string goodPng = dir.file("good.png");
  ASSERT_TRUE(io::writeGreyPng(goodPng.c_str(), asConst(png.view()), msg).isOk()) << msg.c_str();
  const std::string deep = dir.file("deep.png");
  write16BitPng(deep);
  const std::string fifo = dir.file("fifo.pgm");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string subdir = dir.file("adir");
  ASSERT_EQ(::mkdir(subdir.c_str(), 0700), 0);
  struct Case {
    std::string path, status;
  };
  const std::vector<Case> cases = {
      {good, "ok"},
      {dir.write("trunc.pgm", pgm(640, 480, 'x').substr(0, 5000)), "error: truncated"},
      {deep, "error: 16-bit"},
      {dir.write("deep.pgm", "P5\n640 480\n65535\n"), "error: 16-bit"},
      {dir.write("big.pgm", "P5\n2000 2000\n255\n"), "error: too-large"},
      {dir.write("empty.pgm", ""), "error: empty"},
      {dir.write("text.png", "hello, not an image"), "error: unknown-format"},
      {dir.file("missing.pgm"), "error: open"},
      {subdir, "error: not-regular-file"},
      {fifo, "error: not-regular-file"},
      {dir.write("small.pgm", pgm(320, 240, char(10))), "error: size-mismatch"},
      {goodPng, "ok"},
  };
  std::vector<std::string> frames;
  for (const Case& c : cases) frames.push_back(c.path);
  const RunResult r = runArreg(dir, detectArgs(frames));
  EXPECT_EQ(r.exitCode, 1) << r.err;
  ASSERT_EQ(r.lines.size(), cases.size()) << r.out;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Line line;
    ASSERT_TRUE(line.parse(r.lines[i])) << "not valid JSON: " << r.lines[i];
    EXPECT_EQ(line.str("frame"), cases[i].path);
    EXPECT_EQ(line.str("status"), cases[i].status) << r.lines[i];
    EXPECT_NE(line.doc.find(0, "cccs"), io::JsonDocument::kNone);
    EXPECT_NE(line.doc.find(0, "targets"), io::JsonDocument::kNone);
    EXPECT_GE(line.integer("time_us"), 0);
    if (cases[i].status == "ok") {
      EXPECT_EQ(line.integer("width"), 640);
      EXPECT_EQ(line.integer("height"), 480);
      EXPECT_EQ(r.err.find(cases[i].path + ":"), std::string::npos) << "good frame named on stderr: " << r.err;
    } else {
      EXPECT_NE(r.err.find("arreg: " + cases[i].path + ": "), std::string::npos) << cases[i].path << "\n" << r.err;
      EXPECT_EQ(line.str("error").rfind(cases[i].path + ": ", 0), 0u) << r.lines[i];
    }
  }
  EXPECT_NE(r.err.find("10 of 12 frames failed"), std::string::npos) << r.err;
}

TEST_F(CliTest, AllGoodFramesExitZero) {
  const std::string a = dir.write("a.pgm", pgm(640, 480, char(0)));
  const RunResult r = runArreg(dir, detectArgs({a, a}));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  ASSERT_EQ(r.lines.size(), 2u);
  EXPECT_EQ(r.lines[0].rfind("{\"frame\": \"" + a + "\", \"width\": 640, \"height\": 480, \"status\": \"ok\"", 0), 0u)
      << r.lines[0];
  EXPECT_EQ(r.err, "");
}

TEST_F(CliTest, UsageErrorsExitTwo) {
  const std::string a = dir.write("a.pgm", pgm(640, 480, char(0)));
  struct Case {
    std::vector<std::string> args;
    std::string stderrHas;
  };
  const std::vector<Case> cases = {
      {{}, "usage: arreg detect"},
      {{"detect", "--camera", camera, "--target", target}, "no frames given"},
      {{"detect", "--camera", camera, "--target", target, "--frobnicate", a}, "unknown option '--frobnicate'"},
      {{"detect", "--target", target, a}, "--camera CAMERA.json is required"},
      {{"detect", "--camera", camera, "--target"}, "option --target needs a value"},
      {{"frobnicate"}, "unknown command 'frobnicate'"},
  };
  for (const Case& c : cases) {
    const RunResult r = runArreg(dir, c.args);
    EXPECT_EQ(r.exitCode, 2) << c.stderrHas;
    EXPECT_NE(r.err.find(c.stderrHas), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST_F(CliTest, BadConfigFilesExitTwoNamingFileAndProblem) {
  const std::string a = dir.write("a.pgm", pgm(640, 480, char(0)));
  const std::string cut = dir.write("cut.json", R"({"width": 640, "height": 480, "fx": 800)");
  RunResult r = runArreg(dir, {"detect", "--camera", cut, "--target", target, a});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(cut + ": byte 39: invalid JSON: expected ',' or '}' in an object"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");

  const std::string badTarget =
      dir.write("t.json", R"({"ccc": {"inner_radius_mm": 12, "outer_radius_mm": 6}, "patterns": []})");
  r = runArreg(dir, {"detect", "--camera", camera, "--target", badTarget, a});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(badTarget + ": byte 8: ccc: inner_radius_mm must be smaller"), std::string::npos) << r.err;

  r = runArreg(dir, {"detect", "--camera", dir.file("none.json"), "--target", target, a});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(dir.file("none.json") + ": cannot open"), std::string::npos) << r.err;
}

TEST_F(CliTest, HelpAndVersion) {
  RunResult r = runArreg(dir, {"--help"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_EQ(r.out.rfind("usage: arreg detect --camera CAMERA.json --target TARGET.json [--debug DIR] FRAME...", 0), 0u);
  r = runArreg(dir, {"--version"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_EQ(r.out, std::string("arreg ") + ARREG_VERSION + "\n");
}

TEST_F(CliTest, DebugWritesTheFourFigure2Panels) {
  const std::string frame = dir.write("scene.01.pgm", pgm(640, 480, char(90)));
  const std::string out = dir.file("debug");
  const RunResult r = runArreg(dir, {"detect", "--camera", camera, "--target", target, "--debug", out, frame});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  static GreyFrame img;
  io::ErrorText msg;
  for (const char* panel : {"a_original", "b_threshold", "c_filtered", "d_detected"}) {
    const std::string p = out + "/scene.01_" + panel + ".png";
    ASSERT_TRUE(io::readGreyImage(p.c_str(), img, msg).isOk()) << msg.c_str();
    EXPECT_EQ(img.width(), 640) << p;
    EXPECT_EQ(img.height(), 480) << p;
  }
  ASSERT_TRUE(io::readGreyImage((out + "/scene.01_a_original.png").c_str(), img, msg).isOk());
  EXPECT_EQ(img.view().at(5, 5), 90);
  ASSERT_TRUE(io::readGreyImage((out + "/scene.01_b_threshold.png").c_str(), img, msg).isOk());
  EXPECT_EQ(img.view().at(5, 5), 0);  // 90 < 128 with the placeholder's threshold
}

}  // namespace
}  // namespace arreg
