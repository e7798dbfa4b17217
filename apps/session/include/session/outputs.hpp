#pragma once
/// @file outputs.hpp
/// Writes a session's files as it runs: session.jsonl, PNG snapshots, session.gif; then report.html and
/// summary.json at the end. All numbers are printed with fixed formats, so equal runs give equal bytes
/// (apart from the "stage_us" member of each log line, which holds real host timings).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/frame_loop.hpp"
#include "session/firmware_setup.hpp"
#include "session/gif_writer.hpp"
#include "session/pictures.hpp"
#include "session/session_runner.hpp"
#include "sim/session_model.hpp"

namespace arreg::session {

class OutputWriter {
 public:
  OutputWriter(const SessionOptions& options, const sim::SessionModel& world, const FirmwareSetup& setup);
  ~OutputWriter();
  bool open(std::string& error);
  bool frame(const app::FrameRecord& r, const FrameOutcome& outcome, const sim::FrameTruth& truth, std::string& error);
  bool finish(const SessionResult& result, std::string& error);
  const std::vector<std::string>& files() const { return files_; }

 private:
  void logLine(const app::FrameRecord& r, const FrameOutcome& fo, const sim::FrameTruth& truth);
  bool snapshot(const app::FrameRecord& r, const std::string& name, std::string& error);
  bool gifStep(const app::FrameRecord& r, std::string& error);
  std::vector<PosedModel> posedModels(const app::FrameRecord& r) const;
  std::string path(const std::string& file) const { return options_.outDir + "/" + file; }

  const SessionOptions& options_;
  const sim::SessionModel& world_;
  const FirmwareSetup& setup_;
  std::FILE* log_ = nullptr;
  GifWriter gif_;
  int gifFramesWritten_ = 0;
  std::vector<std::string> files_;
};

/// report.html: plots of registration error, status and stage times over the session, and a summary table.
bool writeReport(const std::string& path, const sim::Scenario& scenario, const SessionResult& result);
/// summary.json: the summary figures as one JSON object.
bool writeSummaryJson(const std::string& path, const sim::Scenario& scenario, const SessionResult& result);

}  // namespace arreg::session
