// `arreg-fw` as a process, without devices: --check-config exit codes, usage and config errors naming the file,
// exit 3 when the camera does not appear within its start-up window, and SIGTERM as a clean stop with a final
// stats line. Runs under qemu-user for the board build (the emulator forwards signals).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.hpp"

extern char** environ;

namespace arreg {
namespace {

using test::TempDir;

struct Proc {
  pid_t pid = -1;
  std::string outPath, errPath;
};

Proc spawnFw(const TempDir& dir, const std::vector<std::string>& args) {
  Proc p;
  p.outPath = dir.file("stdout.txt");
  p.errPath = dir.file("stderr.txt");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, p.outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, p.errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words;
  std::istringstream emulator(ARREG_EMULATOR);  // "qemu-aarch64|-L|/usr/aarch64-linux-gnu" for the board build
  for (std::string w; std::getline(emulator, w, '|');)
    if (!w.empty()) words.push_back(w);
  words.push_back(ARREG_FW_EXE);
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  if (posix_spawnp(&p.pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) p.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return p;
}

/// Exit code, or -1 after 60 s (then killed: a hang is a failure).
int waitExit(pid_t pid) {
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << "arreg-fw hung";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct FwRun {
  int exitCode = -1;
  std::string out, err;
};

FwRun runFw(const TempDir& dir, const std::vector<std::string>& args) {
  const Proc p = spawnFw(dir, args);
  FwRun r;
  if (p.pid < 0) return r;
  r.exitCode = waitExit(p.pid);
  r.out = test::readFile(p.outPath);
  r.err = test::readFile(p.errPath);
  return r;
}

class FwCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir.write("camera.json", test::readFile(ARREG_TEST_DATA "/camera_default.json"));
    dir.write("target.json", test::readFile(ARREG_TEST_DATA "/target_default.json"));
  }
  /// A config next to the sample camera and target files (relative paths), with the camera at `device`.
  std::string config(const std::string& device, int openTimeoutMs, const std::string& extra = "") {
    return dir.write("fw.json", R"({"camera": {"device": ")" + device + R"(", "open_timeout_ms": )" +
                                    std::to_string(openTimeoutMs) + R"(}, "intrinsics": "camera.json",
        "target": "target.json", "imu": {"port": "/dev/arreg-no-such-tty", "baud": 115200})" +
                                    extra + "}");
  }
  TempDir dir;
};

TEST_F(FwCliTest, CheckConfigExitsZeroSilentlyOrTwoNamingTheProblem) {
  FwRun r = runFw(dir, {"--config", config("/dev/arreg-no-such-video", 100), "--check-config"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "");
  // A missing intrinsics file: named, exit 2.
  dir.write("fw2.json", R"({"camera": {"device": "/dev/video0"}, "intrinsics": "nope.json", "target": "target.json"})");
  r = runFw(dir, {"--config", dir.file("fw2.json"), "--check-config"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("arreg-fw: error config " + dir.file("fw2.json") + ": " + dir.file("nope.json")),
            std::string::npos)
      << r.err;
  // A bad key: file, byte offset, key path.
  dir.write("fw3.json", R"({"camera": {"device": "/dev/video0", "fps": 0}, "intrinsics": "c", "target": "t"})");
  r = runFw(dir, {"--config=" + dir.file("fw3.json"), "--check-config"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(dir.file("fw3.json") + ": byte 44: camera.fps: must be between 1 and 1000, got 0"),
            std::string::npos)
      << r.err;
  // The camera size must be the intrinsics' size.
  r = runFw(dir, {"--config", config("/dev/video0", 100, R"(, "x": {"camera": 1})"), "--check-config"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  dir.write(
      "fw4.json",
      R"({"camera": {"device": "/dev/video0", "width": 320, "height": 240}, "intrinsics": "camera.json", "target": "target.json"})");
  r = runFw(dir, {"--config", dir.file("fw4.json"), "--check-config"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("camera is 320x240 but the intrinsics"), std::string::npos) << r.err;
}

TEST_F(FwCliTest, UsageErrorsExitTwo) {
  EXPECT_EQ(runFw(dir, {}).exitCode, 2);
  EXPECT_EQ(runFw(dir, {"--config"}).exitCode, 2);
  const FwRun badCount = runFw(dir, {"--config", config("/dev/x", 100), "--max-frames", "ten"});
  EXPECT_EQ(badCount.exitCode, 2);
  EXPECT_NE(badCount.err.find("--max-frames: expected a count, got 'ten'"), std::string::npos) << badCount.err;
  const FwRun negative = runFw(dir, {"--config", config("/dev/x", 100), "--max-frames=-5"});
  EXPECT_EQ(negative.exitCode, 2);
  EXPECT_NE(negative.err.find("--max-frames: expected a count, got '-5'"), std::string::npos) << negative.err;
  EXPECT_EQ(runFw(dir, {"-h"}).exitCode, 0);
  EXPECT_EQ(runFw(dir, {"--config", config("/dev/x", 100), "--bogus"}).exitCode, 2);
  const FwRun help = runFw(dir, {"--help"});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_NE(help.out.find("usage: arreg-fw --config FILE"), std::string::npos);
}

TEST_F(FwCliTest, MissingCameraExitsThreeAfterItsStartupWindow) {
  const FwRun r = runFw(dir, {"--config", config("/dev/arreg-no-such-video", 300)});
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(
                "arreg-fw: warn camera /dev/arreg-no-such-video: cannot start (open: No such file or directory), "
                "retrying for 300 ms\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("arreg-fw: error camera /dev/arreg-no-such-video: not available after 300 ms"),
            std::string::npos)
      << r.err;
}

TEST_F(FwCliTest, RecordWritesTheCalibrationHeaderAndNamesAFileItCannotCreate) {
  const std::string path = dir.path() + "/imu.jsonl";
  const FwRun r = runFw(dir, {"--config", config("/dev/arreg-no-such-video", 100), "--record", path});
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_EQ(test::readFile(path).rfind("{\"recording\":{\"imu_link_delay_us\":0.000,\"camera_from_imu\":[[1.000000000,",
                                       0),
            0u);
  const FwRun bad =
      runFw(dir, {"--config", config("/dev/arreg-no-such-video", 100), "--record", "/nonexistent-dir/imu.jsonl"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find(
                "arreg-fw: error --record /nonexistent-dir/imu.jsonl: cannot create (No such file or directory)"),
            std::string::npos)
      << bad.err;
}

TEST_F(FwCliTest, SigtermIsACleanStopWithAFinalStatsLine) {
  const Proc p = spawnFw(dir, {"--config", config("/dev/arreg-no-such-video", 600000)});
  ASSERT_GT(p.pid, 0);
  // Wait until it is running (the first warning is out), then stop it as systemd would.
  for (int i = 0; i < 3000 && test::readFile(p.errPath).find("cannot start") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(kill(p.pid, SIGTERM), 0);
  EXPECT_EQ(waitExit(p.pid), 0);
  const std::string err = test::readFile(p.errPath);
  EXPECT_NE(err.find("arreg-fw: info final frames=0 dropped=0 timeouts=0 reopens=0 registered=0 dead_reckoned=0 "
                     "reacquired=0 prediction_gaps=0 tracked=0 seeded=0 "
                     "fallbacks=0 imu_bytes=0 imu_packets=0 imu_rejected=0 imu_overruns=0 gpio_edges=0 presents=0 "
                     "present_errors=0 led=0\n"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("arreg-fw: error"), std::string::npos) << err;
}

}  // namespace
}  // namespace arreg
