// The host programs as processes (arreg calibrate-imu, arreg-session, arreg-render; arreg-fw's own in
// fw_cli_test.cpp): --help prints the usage on stdout and exits 0; an unknown option, a missing value or a bad
// number exits 2 with a line naming the option and the text given; a short session run piped writes nothing on
// stderr (its progress line is for terminals) and creates its outputs with mode 0644 under umask 022.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.hpp"

extern char** environ;

namespace arreg {
namespace {

using test::TempDir;

struct ProgramRun {
  int exitCode = -1;
  std::string out, err;
};

/// Runs `exe args` in `dir` with stdout and stderr to files (so stderr is not a terminal); kills it after 60 s.
ProgramRun run(const TempDir& dir, const std::string& exe, const std::vector<std::string>& args) {
  ProgramRun r;
  const std::string outPath = dir.file("stdout.txt"), errPath = dir.file("stderr.txt");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words{exe};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << exe;
    return r;
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << exe << " hung";
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::readFile(outPath);
  r.err = test::readFile(errPath);
  return r;
}

struct BadValue {
  std::vector<std::string> args;
  std::string expected;  ///< the start of the message: "<program>: <option>: " ... "'<value>'"
  std::string value;
};

void expectHelp(const TempDir& dir, const std::string& exe, const std::vector<std::string>& args) {
  const ProgramRun r = run(dir, exe, args);
  EXPECT_EQ(r.exitCode, 0) << exe;
  EXPECT_EQ(r.out.rfind("usage:", 0), 0u) << exe << " stdout: " << r.out;
  EXPECT_EQ(r.err, "") << exe;
}

void expectRejected(const TempDir& dir, const std::string& exe, const BadValue& b) {
  const ProgramRun r = run(dir, exe, b.args);
  std::string line;
  for (const std::string& a : b.args) line += a + " ";
  EXPECT_EQ(r.exitCode, 2) << line;
  EXPECT_EQ(r.err.rfind(b.expected, 0), 0u) << line << "stderr: " << r.err;
  EXPECT_NE(r.err.find("'" + b.value + "'"), std::string::npos) << line << "stderr: " << r.err;
  EXPECT_EQ(r.out, "") << line;
}

#ifdef ARREG_EXE
TEST(HostCliTest, CalibrateImuHelpAndBadValues) {
  TempDir dir;
  expectHelp(dir, ARREG_EXE, {"calibrate-imu", "--help"});
  expectHelp(dir, ARREG_EXE, {"calibrate-imu", "-h"});
  const std::string rec = dir.write("rec.jsonl", "");
  for (const char* option : {"--link-delay-us", "--min-speed-dps", "--max-shift-ms"}) {
    const std::string o = option;
    const std::string prefix = "arreg: calibrate-imu: " + o + ": ";
    expectRejected(dir, ARREG_EXE, {{"calibrate-imu", o, "abc", rec}, prefix, "abc"});
    expectRejected(dir, ARREG_EXE, {{"calibrate-imu", o, "-1", rec}, prefix, "-1"});
    expectRejected(dir, ARREG_EXE, {{"calibrate-imu", o, "3x", rec}, prefix, "3x"});
  }
  const ProgramRun missing = run(dir, ARREG_EXE, {"calibrate-imu", rec, "--max-shift-ms"});
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_EQ(missing.err.rfind("arreg: calibrate-imu: --max-shift-ms: needs a value", 0), 0u) << missing.err;
  expectRejected(dir, ARREG_EXE,
                 {{"calibrate-imu", "--bogus", rec}, "arreg: calibrate-imu: unknown option", "--bogus"});
}
#endif

#ifdef ARREG_RENDER_EXE
TEST(HostCliTest, RenderHelpAndBadValues) {
  TempDir dir;
  expectHelp(dir, ARREG_RENDER_EXE, {"--help"});
  expectHelp(dir, ARREG_RENDER_EXE, {"-h"});
  const std::string out = dir.file("frames");
  const std::vector<std::pair<std::string, std::vector<std::string>>> bad = {{"--count", {"abc", "0", "-2", "1.5"}},
                                                                             {"--seed", {"abc", "-1"}},
                                                                             {"--noise", {"abc", "-1"}},
                                                                             {"--blur", {"x", "-0.5"}},
                                                                             {"--clutter", {"many", "-1"}},
                                                                             {"--gradient", {"steep", "-1"}},
                                                                             {"--supersample", {"abc", "0", "17"}},
                                                                             {"--pattern", {"C"}}};
  for (const auto& [option, values] : bad)
    for (const std::string& v : values)
      expectRejected(dir, ARREG_RENDER_EXE, {{"--out", out, option, v}, "arreg-render: " + option + ": ", v});
  const ProgramRun missing = run(dir, ARREG_RENDER_EXE, {"--out", out, "--count"});
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_EQ(missing.err.rfind("arreg-render: --count: needs a value", 0), 0u) << missing.err;
  expectRejected(dir, ARREG_RENDER_EXE, {{"--out", out, "--bogus"}, "arreg-render: unknown option", "--bogus"});
  EXPECT_FALSE(std::filesystem::exists(out + "/truth.jsonl"));
}

TEST(HostCliTest, RenderOutputsAre0644) {
  TempDir dir;
  const std::string out = dir.file("frames");
  const mode_t saved = ::umask(022);
  const ProgramRun r =
      run(dir, ARREG_RENDER_EXE, {"--out", out, "--count", "1", "--seed", "3", "--png", "--supersample", "1"});
  ::umask(saved);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* name : {"/truth.jsonl", "/frame_0000.pgm", "/frame_0000.png"}) {
    struct stat st {};
    ASSERT_EQ(::stat((out + name).c_str(), &st), 0) << name;
    EXPECT_EQ(st.st_mode & 07777, 0644u) << name;
  }
}
#endif

#ifdef ARREG_SESSION_EXE
TEST(HostCliTest, SessionHelpAndBadValues) {
  TempDir dir;
  expectHelp(dir, ARREG_SESSION_EXE, {"--help"});
  expectHelp(dir, ARREG_SESSION_EXE, {"-h"});
  const std::string out = dir.file("session");
  for (const char* v : {"abc", "-1", "0", "2s", ""})
    expectRejected(dir, ARREG_SESSION_EXE, {{"--out", out, "--duration", v}, "arreg-session: --duration: ", v});
  for (const char* v : {"abc", "0", "-3", "65", "1.5"})
    expectRejected(dir, ARREG_SESSION_EXE, {{"--out", out, "--threads", v}, "arreg-session: --threads: ", v});
  const ProgramRun missing = run(dir, ARREG_SESSION_EXE, {"--out", out, "--duration"});
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_EQ(missing.err.rfind("arreg-session: --duration: needs a value", 0), 0u) << missing.err;
  expectRejected(dir, ARREG_SESSION_EXE, {{"--out", out, "--bogus"}, "arreg-session: unknown option", "--bogus"});
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
}

TEST(HostCliTest, SessionPipedIsQuietAndItsOutputsAre0644) {
  TempDir dir;
  const std::string out = dir.file("session");
  const std::string rec = dir.file("recording.jsonl");
  const mode_t saved = ::umask(022);
  const ProgramRun r = run(dir, ARREG_SESSION_EXE, {"--duration", "0.2", "--no-images", "--out", out, "--record", rec});
  ::umask(saved);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no progress line: stderr is a file
  EXPECT_EQ(r.out.rfind("arreg-session: ", 0), 0u) << r.out;
  for (const std::string& path :
       {out + "/session.gif", out + "/session.jsonl", out + "/summary.json", out + "/report.html", rec}) {
    struct stat st {};
    ASSERT_EQ(::stat(path.c_str(), &st), 0) << path;
    EXPECT_EQ(st.st_mode & 07777, 0644u) << path;
  }
}

/// On a terminal (util-linux's script(1) gives it one) the run draws "\r  frame N/60 (P %)" on stderr and clears it.
TEST(HostCliTest, SessionOnATerminalShowsItsProgress) {
  if (::access("/usr/bin/script", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/script (util-linux)";
  TempDir dir;
  const std::string command =
      std::string(ARREG_SESSION_EXE) + " --duration 1 --no-images --no-gif --out " + dir.file("session");
  const ProgramRun r = run(dir, "/usr/bin/script", {"-qec", command, "/dev/null"});
  ASSERT_EQ(r.exitCode, 0) << r.out;
  EXPECT_NE(r.out.find("\r  frame 1/60 ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\r\033[K"), std::string::npos) << r.out;
  EXPECT_LT(r.out.find("\r\033[K"), r.out.find("arreg-session: ")) << r.out;
}
#endif

}  // namespace
}  // namespace arreg
