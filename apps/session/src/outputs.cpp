#include "session/outputs.hpp"

#include <cmath>
#include <filesystem>

#include "hal/sim/sim_platform.hpp"
#include "session/registration.hpp"
#include "sim/image_io.hpp"

namespace arreg::session {
namespace {

/// A number with 6 decimals, or null for NaN.
std::string num(double v, int decimals = 6) {
  if (std::isnan(v)) return "null";
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.000000": rounding noise, not a sign
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string poseJson(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  std::string s = "{\"R\":[";
  for (int i = 0; i < 9; ++i) s += (i ? "," : "") + num(R(i / 3, i % 3), 9);
  s += "],\"t_mm\":[";
  for (int i = 0; i < 3; ++i) s += (i ? "," : "") + num(t[i], 6);
  return s + "]}";
}

std::string strList(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ",\"" : "\"") + v[i] + "\"";
  return s + "]";
}

bool writeRgb(const std::string& path, const RgbImage& img) {
  return sim::writePngRgb(path, img.width, img.height, img.rgb);
}

GifWriter::Palette gifPalette() {
  GifWriter::Palette p{};
  for (int i = 0; i < 128; ++i) {
    const auto g = std::uint8_t(2 * i);
    p[std::size_t(i)] = {g, g, g};
    p[std::size_t(128 + i)] = {std::uint8_t(i / 4), std::uint8_t(128 + i), std::uint8_t(i / 4)};
  }
  return p;
}

}  // namespace

OutputWriter::OutputWriter(const SessionOptions& options, const sim::SessionModel& world, const FirmwareSetup& setup)
    : options_(options), world_(world), setup_(setup) {}

OutputWriter::~OutputWriter() {
  if (log_ != nullptr) std::fclose(log_);
}

bool OutputWriter::open(std::string& error) {
  if (options_.outDir.empty()) return true;
  std::error_code ec;
  std::filesystem::create_directories(options_.outDir, ec);
  log_ = std::fopen(path("session.jsonl").c_str(), "wb");
  if (log_ == nullptr) {
    error = path("session.jsonl") + ": cannot create";
    return false;
  }
  files_.push_back("session.jsonl");
  return true;
}

std::vector<PosedModel> OutputWriter::posedModels(const app::FrameRecord& r) const {
  std::vector<PosedModel> v;
  for (std::size_t i = 0; i < r.drawnCount(); ++i)
    v.push_back({r.targets[i].model, toSimPose(r.targets[i].filtered.pose)});
  return v;
}

void OutputWriter::logLine(const app::FrameRecord& r, const FrameOutcome& fo, const sim::FrameTruth& truth) {
  std::string s = "{\"frame\":" + std::to_string(fo.frame) + ",\"t_s\":" + num(fo.tS) +
                  ",\"display_t_s\":" + num(double(r.displayNs) * 1e-9) + ",\"status\":\"" +
                  app::statusName(fo.status) + "\",\"led\":" + (r.ledHigh ? "1" : "0") +
                  ",\"pattern\":" + (fo.pattern.empty() ? "null" : "\"" + fo.pattern + "\"") +
                  ",\"in_view\":" + strList(fo.inView) + ",\"still\":" + (fo.still ? "true" : "false") +
                  ",\"cccs\":" + std::to_string(r.cccs) + ",\"matches\":" + std::to_string(r.matches) +
                  ",\"tracked\":" + (r.tracked ? "true" : "false") + ",\"roi_windows\":" + std::to_string(r.roiWindows);
  int trueObject = -1;
  if (r.targetCount > 0) {
    const app::DrawnTarget& d = r.targets[0];
    const sim::Pose est = toSimPose(d.filtered.pose);
    s += ",\"pose\":" + poseJson(est.R, est.t);
    s.pop_back();
    s += ",\"raw_t_mm\":[" + num(toDouble(d.measured.tMm[0])) + "," + num(toDouble(d.measured.tMm[1])) + "," +
         num(toDouble(d.measured.tMm[2])) + "],\"reproj_rms_px\":" + num(toDouble(d.measured.reprojRmsPx)) +
         ",\"filter_samples\":" + std::to_string(d.filtered.samples) + "}";
    for (std::size_t i = 0; i < world_.scenario().objects.size(); ++i)
      if (world_.scenario().objects[i].patternId == fo.pattern && truth.objects[i].visible) {
        trueObject = int(i);
        break;
      }
  } else {
    s += ",\"pose\":null";
    for (std::size_t i = 0; i < truth.objects.size(); ++i)
      if (truth.objects[i].fullyInView) {
        trueObject = int(i);
        break;
      }
  }
  if (trueObject >= 0) {
    const sim::Pose& tp = truth.objects[std::size_t(trueObject)].cameraFromObject;
    s += ",\"true_pose\":" + poseJson(tp.R, tp.t);
  } else {
    s += ",\"true_pose\":null";
  }
  if (fo.haveError) {
    s += ",\"registration_error_px\":{\"left\":" + num(fo.errorPx[0]) + ",\"right\":" + num(fo.errorPx[1]) + "}";
    s += ",\"registration_error_max_px\":{\"left\":" + num(fo.errorMaxPx[0]) + ",\"right\":" + num(fo.errorMaxPx[1]) +
         "}";
  } else {
    s += ",\"registration_error_px\":null,\"registration_error_max_px\":null";
  }
  if (fo.havePredictionError) {
    s += ",\"prediction_error_px\":{";
    for (std::size_t k = 0; k < kPredictionCount; ++k)
      s += std::string(k ? "," : "") + "\"" + predictionName(Prediction(k)) + "\":" + num(fo.predictionErrorPx[k]);
    s += "}";
  } else {
    s += ",\"prediction_error_px\":null";
  }
  s += ",\"head_dps\":" + num(fo.headSpeedDps, 1);
  s += ",\"inertial\":" + std::string(r.drawnCount() > 0 && r.targets[0].inertial ? "true" : "false");
  s += ",\"source\":" + (r.drawnCount() > 0 ? "\"" + std::string(app::sourceName(r.targets[0].source)) + "\"" : "null");
  if (fo.deadReckoned)
    s += ",\"dead_reckoning\":{\"error_px\":" + num(fo.deadReckoningErrorPx) +
         ",\"bound_px\":" + num(fo.deadReckoningBoundPx) + ",\"since_s\":" + num(fo.deadReckoningS) + "}";
  s += ",\"reacquired\":" + std::string(fo.reacquired ? "true" : "false");
  s += ",\"imu_bytes\":" + std::to_string(r.imuBytes);
  // Real host timings last, so a determinism check can strip them: everything before is reproducible.
  s += ",\"stage_us\":{";
  for (std::size_t k = 0; k < app::kStageCount; ++k)
    s += std::string(k ? "," : "") + "\"" + app::stageName(app::Stage(k)) + "\":" + std::to_string(fo.stageUs[k]);
  s += ",\"total\":" + std::to_string(fo.totalUs) + "}}\n";
  std::fputs(s.c_str(), log_);
}

bool OutputWriter::snapshot(const app::FrameRecord& r, const std::string& name, std::string& error) {
  const hal::sim::SimDevices dev = hal::sim::simDevices();
  const sim::Scenario& sc = world_.scenario();
  const double displayS = double(r.displayNs) * 1e-9;
  struct Out {
    std::string file;
    RgbImage img;
  };
  std::vector<Out> outs;
  outs.push_back({name + "_camera.png", cameraViewWithOverlays(dev.camera.lastFrame(), sc.camera, posedModels(r))});
  const ConstGreyView left = dev.display.frontBuffer(hal::Eye::kLeft);
  const ConstGreyView right = dev.display.frontBuffer(hal::Eye::kRight);
  outs.push_back({name + "_left_eye.png", seeThroughView(world_, displayS, setup_.loop.stereo.left, left)});
  outs.push_back({name + "_right_eye.png", seeThroughView(world_, displayS, setup_.loop.stereo.right, right)});
  outs.push_back({name + "_left_display.png", displayView(left)});
  outs.push_back({name + "_right_display.png", displayView(right)});
  for (const Out& o : outs) {
    if (!writeRgb(path(o.file), o.img)) {
      error = path(o.file) + ": cannot write";
      return false;
    }
    files_.push_back(o.file);
  }
  return true;
}

bool OutputWriter::gifStep(const app::FrameRecord& r, std::string& error) {
  const sim::Scenario& sc = world_.scenario();
  if (int(r.sequence) % sc.gifEvery != 0) return true;
  const hal::sim::SimDevices dev = hal::sim::simDevices();
  const RgbImage cam = cameraViewWithOverlays(dev.camera.lastFrame(), sc.camera, posedModels(r));
  int w = 0, h = 0;
  const std::vector<std::uint8_t> idx = gifFrame(cam, dev.display.frontBuffer(hal::Eye::kLeft),
                                                 dev.display.frontBuffer(hal::Eye::kRight), sc.gifScaleDown, w, h);
  if (gifFramesWritten_ == 0) {
    if (!gif_.open(path("session.gif"), w, h, gifPalette())) {
      error = path("session.gif") + ": cannot create";
      return false;
    }
    files_.push_back("session.gif");
  }
  // Delays in 1/100 s, rounded per frame from the running time so the GIF keeps the session's pace.
  const double periodCs = 100.0 * sc.gifEvery / sc.frameRateHz;
  const int delay = int(std::lround((gifFramesWritten_ + 1) * periodCs) - std::lround(gifFramesWritten_ * periodCs));
  if (!gif_.addFrame(idx, delay)) {
    error = "session.gif: write failed";
    return false;
  }
  ++gifFramesWritten_;
  return true;
}

bool OutputWriter::frame(const app::FrameRecord& r, const FrameOutcome& fo, const sim::FrameTruth& truth,
                         std::string& error) {
  if (options_.outDir.empty()) return true;
  logLine(r, fo, truth);
  const sim::Scenario& sc = world_.scenario();
  if (options_.writeImages) {
    for (const sim::SnapshotSpec& snap : sc.snapshots) {
      const int k = int(std::lround(snap.tS * sc.frameRateHz));
      if (k == int(r.sequence) && !snapshot(r, snap.name, error)) return false;
    }
  }
  if (options_.writeGif && !gifStep(r, error)) return false;
  return true;
}

bool OutputWriter::finish(const SessionResult& result, std::string& error) {
  if (options_.outDir.empty()) return true;
  if (log_ != nullptr) {
    std::fclose(log_);
    log_ = nullptr;
  }
  if (!gif_.close()) {
    error = "session.gif: close failed";
    return false;
  }
  if (options_.writeReport) {
    if (!writeReport(path("report.html"), world_.scenario(), result)) {
      error = path("report.html") + ": cannot write";
      return false;
    }
    files_.push_back("report.html");
  }
  if (!writeSummaryJson(path("summary.json"), world_.scenario(), result)) {
    error = path("summary.json") + ": cannot write";
    return false;
  }
  files_.push_back("summary.json");
  return true;
}

}  // namespace arreg::session
