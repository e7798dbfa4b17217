#pragma once
/// Runs the timing probe under valgrind's callgrind and reads back what it counted: one dump per section
/// ("<frame>:<stage>[.<part>]" -> Ir, the instructions executed) and the probe's "fact" lines. Host test code.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "temp_dir.hpp"

namespace arreg::timing {

struct ProbeRun {
  int exitCode = -1;
  std::string error;  ///< what went wrong, for the failure message
  /// frame -> stage -> instructions, the parts of a stage ("labelling.mid", ".white", ".black") summed.
  std::map<std::string, std::map<std::string, uint64_t>> counts;
  /// frame -> key -> value.
  std::map<std::string, std::map<std::string, long long>> facts;
  long long fact(const std::string& frame, const std::string& key) const {
    const auto f = facts.find(frame);
    if (f == facts.end()) return -1;
    const auto k = f->second.find(key);
    return k == f->second.end() ? -1 : k->second;
  }
};

/// Adds one callgrind.out.N file: its trigger names the section, its summary line is the instruction count.
inline void readDump(const std::filesystem::path& file, ProbeRun& run) {
  std::ifstream in(file);
  std::string line, section;
  uint64_t ir = 0;
  bool haveIr = false;
  const std::string trigger = "desc: Trigger: Client Request: ";
  while (std::getline(in, line)) {
    if (line.rfind(trigger, 0) == 0) section = line.substr(trigger.size());
    if (line.rfind("summary: ", 0) == 0) {
      ir = std::strtoull(line.c_str() + 9, nullptr, 10);
      haveIr = true;
    }
  }
  const std::size_t colon = section.find(':');
  if (!haveIr || colon == std::string::npos) return;  // the final dump at exit, or not one of ours
  const std::string frame = section.substr(0, colon);
  const std::string stage = section.substr(colon + 1, section.find('.', colon) - colon - 1);
  run.counts[frame][stage] += ir;
}

inline void readFacts(const std::string& path, ProbeRun& run) {
  std::ifstream in(path);
  std::string word, frame, key;
  long long value = 0;
  while (in >> word) {
    if (word != "fact") {
      std::getline(in, word);
      continue;
    }
    if (in >> frame >> key >> value) run.facts[frame][key] = value;  // a repeated fact keeps the last value
  }
}

/// valgrind --tool=callgrind on `probe scenario`, dumps into a fresh directory.
inline ProbeRun runUnderCallgrind(const std::string& valgrind, const std::string& probe, const std::string& scenario) {
  ProbeRun run;
  test::TempDir dir;
  const std::string cmd = valgrind + " --tool=callgrind --instr-atstart=no --callgrind-out-file=" + dir.file("cg.out") +
                          " " + probe + " " + scenario + " > " + dir.file("facts.txt") + " 2> " +
                          dir.file("valgrind.txt");
  const int status = std::system(cmd.c_str());
  run.exitCode = status == -1 ? -1 : WEXITSTATUS(status);
  if (run.exitCode != 0) {
    std::ifstream log(dir.file("valgrind.txt"));
    std::stringstream s;
    s << log.rdbuf();
    run.error = "'" + cmd + "' exited " + std::to_string(run.exitCode) + ":\n" + s.str().substr(0, 4000);
    return run;
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    if (entry.path().filename().string().rfind("cg.out.", 0) == 0) readDump(entry.path(), run);
  }
  readFacts(dir.file("facts.txt"), run);
  return run;
}

}  // namespace arreg::timing
