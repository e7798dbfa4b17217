#pragma once
/// tests/timing/budgets.json as the budget tests read it, with the two knobs that let a run show a test failing:
/// ARREG_TIMING_BUDGET_SCALE=<factor> multiplies every budget and ceiling (0.5: every budget halved), and
/// ARREG_TIMING_STRICT=1 ignores the today_ceiling entries (each stage must then be within its design budget).
/// ARREG_TIMING_BUDGETS=<path> reads another copy of the file. Host test code.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "sim/json.hpp"

namespace arreg::timing {

struct StageBudget {
  double instructions = 0;             ///< the design budget, x86-64 instructions per 640x480 frame
  std::optional<double> todayCeiling;  ///< a ceiling above the design budget: the stage's measured worst plus 10 %
};

struct Budgets {
  double cpi = 0, clockHz = 0, frameHz = 0, visionShare = 0;
  double fusionShare = 0;                     ///< the inertial path's share of the frame period (imu_burst must fit it)
  std::map<std::string, StageBudget> stages;  ///< stage and group names ("front_end", "vision")
  std::map<std::string, std::vector<std::string>> groups;
  /// The frame budget (budgets.json "frame_budget", core/limits.hpp): the stages with fixed shares, and the pose
  /// attempts' cost and how many the frame always has.
  std::vector<std::string> fixedStages;
  double poseAttempt = 0, poseReserveAttempts = 0;
  double staticRamBytes = 0, stackBytes = 0;
  bool strict = false;
  double scale = 1.0;
};

inline std::string budgetPath() {
  const char* p = std::getenv("ARREG_TIMING_BUDGETS");
  return p != nullptr ? p : ARREG_TIMING_BUDGET_FILE;
}

inline double numberAt(const sim::JsonValue& v, const char* key) {
  const sim::JsonValue* n = v.find(key);
  return n != nullptr && n->isNumber() ? n->number() : std::nan("");
}

inline StageBudget stageFrom(const sim::JsonValue& v, double scale) {
  StageBudget b;
  b.instructions = numberAt(v, "instructions") * scale;
  const sim::JsonValue* c = v.find("today_ceiling");
  if (c != nullptr && c->isNumber()) b.todayCeiling = c->number() * scale;
  return b;
}

/// Reads the budget file; on failure returns false with `error` naming the file and the problem.
inline bool loadBudgets(Budgets& out, std::string& error) {
  const std::string path = budgetPath();
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  sim::JsonValue root;
  if (!in || !sim::parseJson(text.str(), root, error)) {
    error = path + ": " + (in ? error : std::string("cannot read"));
    return false;
  }
  const char* scale = std::getenv("ARREG_TIMING_BUDGET_SCALE");
  out.scale = scale != nullptr ? std::atof(scale) : 1.0;
  const char* strict = std::getenv("ARREG_TIMING_STRICT");
  out.strict = strict != nullptr && std::string(strict) == "1";
  const sim::JsonValue* ref = root.find("reference");
  const sim::JsonValue* stages = root.find("stages");
  const sim::JsonValue* groups = root.find("groups");
  const sim::JsonValue* memory = root.find("memory");
  if (ref == nullptr || stages == nullptr || groups == nullptr || memory == nullptr) {
    error = path + ": needs the objects reference, stages, groups and memory";
    return false;
  }
  out.cpi = numberAt(*ref, "cpi");
  out.clockHz = numberAt(*ref, "clock_hz");
  out.frameHz = numberAt(*ref, "frame_hz");
  out.visionShare = numberAt(*ref, "vision_share_of_frame");
  out.fusionShare = numberAt(*ref, "fusion_share_of_frame");
  for (const auto& [name, v] : stages->members()) out.stages[name] = stageFrom(v, out.scale);
  for (const auto& [name, v] : groups->members()) {
    StageBudget b = stageFrom(v, out.scale);
    std::vector<std::string>& members = out.groups[name];
    double sum = 0;
    if (const sim::JsonValue* list = v.find("stages"); list != nullptr && list->isArray()) {
      for (const sim::JsonValue& s : list->array()) {
        members.push_back(s.string());
        sum += out.stages.count(s.string()) ? out.stages[s.string()].instructions : 0;
      }
    }
    if (std::isnan(b.instructions)) b.instructions = sum;  // a group without its own budget: its stages' sum
    out.stages[name] = b;
  }
  if (const sim::JsonValue* frame = root.find("frame_budget"); frame != nullptr) {
    if (const sim::JsonValue* list = frame->find("fixed_stages"); list != nullptr && list->isArray())
      for (const sim::JsonValue& st : list->array()) out.fixedStages.push_back(st.string());
    out.poseAttempt = numberAt(*frame, "pose_attempt_instructions") * out.scale;
    out.poseReserveAttempts = numberAt(*frame, "pose_reserve_attempts");
  }
  out.staticRamBytes = numberAt(*memory, "static_ram_bytes") * out.scale;
  out.stackBytes = numberAt(*memory, "stack_bytes") * out.scale;
  return true;
}

}  // namespace arreg::timing
