// The session program run twice on the same scenario writes the same outputs: the log with the real-time
// "stage_us" member stripped, every PNG and the GIF, byte for byte.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The log without its `"stage_us":{...}` members (wall-clock measurements, the only run-to-run difference).
std::string stripStageUs(std::string log) {
  const std::string key = ",\"stage_us\":{";
  for (std::size_t at = log.find(key); at != std::string::npos; at = log.find(key, at)) {
    const std::size_t close = log.find('}', at + key.size());
    if (close == std::string::npos) break;
    log.erase(at, close + 1 - at);
  }
  return log;
}

bool runSession(const fs::path& out) {
  fs::remove_all(out);
  const std::string cmd = std::string("\"") + ARREG_SESSION_EXE + "\" --scenario \"" + ARREG_SHORT_SCENARIO +
                          "\" --out \"" + out.string() + "\" > \"" + out.string() + ".stdout\" 2>&1";
  return std::system(cmd.c_str()) == 0;
}

TEST(SessionDeterminism, SameScenarioSameOutputs) {
  const fs::path base = ARREG_TEST_OUT;
  fs::create_directories(base);
  ASSERT_TRUE(runSession(base / "run1"));
  ASSERT_TRUE(runSession(base / "run2"));
  const std::string log1 = stripStageUs(slurp(base / "run1" / "session.jsonl"));
  const std::string log2 = stripStageUs(slurp(base / "run2" / "session.jsonl"));
  ASSERT_GT(log1.size(), 10000u);
  EXPECT_EQ(std::count(log1.begin(), log1.end(), '\n'), 360) << "one line per frame";
  EXPECT_EQ(log1.find("stage_us"), std::string::npos) << "stripped";
  EXPECT_TRUE(log1 == log2) << "session.jsonl differs beyond stage_us";
  int pictures = 0;
  for (const auto& entry : fs::directory_iterator(base / "run1")) {
    const fs::path name = entry.path().filename();
    if (name.extension() != ".png" && name.extension() != ".gif") continue;
    ++pictures;
    ASSERT_TRUE(fs::exists(base / "run2" / name)) << name;
    EXPECT_TRUE(slurp(entry.path()) == slurp(base / "run2" / name)) << name << " differs";
  }
  EXPECT_EQ(pictures, 2 * 5 + 1) << "two snapshots of five pictures each, and the GIF";
  EXPECT_TRUE(fs::exists(base / "run1" / "report.html"));
}

}  // namespace
