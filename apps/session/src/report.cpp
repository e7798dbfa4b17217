// The session's report.html (plots of registration, prediction, dead reckoning, status and stage times, and the
// summary tables) and summary.json, from the scored frames (session/outputs.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "session/outputs.hpp"
#include "session/registration.hpp"

namespace arreg::session {
namespace {

std::string fmt(double v, int d = 2) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", d, v);
  return b;
}

constexpr int kW = 960, kH = 180, kL = 50, kR = 10, kT = 10, kB = 25;

/// An SVG line plot of one or more series over time (x = t_s), y clamped to [0, yMax].
std::string plot(const std::vector<FrameOutcome>& f,
                 const std::vector<std::pair<std::string, std::vector<double>>>& series,
                 const std::vector<std::string>& colours, double yMax, const std::string& yLabel) {
  std::ostringstream s;
  const double tMax = f.empty() ? 1.0 : std::max(1e-9, f.back().tS);
  auto X = [&](double t) { return kL + (kW - kL - kR) * t / tMax; };
  auto Y = [&](double y) { return kT + (kH - kT - kB) * (1.0 - std::min(y, yMax) / yMax); };
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kW << "' height='" << kH << "' font-size='11'>";
  s << "<rect x='" << kL << "' y='" << kT << "' width='" << kW - kL - kR << "' height='" << kH - kT - kB
    << "' fill='#fafafa' stroke='#999'/>";
  // Still frames shaded.
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i].still) {
      const double x0 = X(f[i].tS), x1 = X(i + 1 < f.size() ? f[i + 1].tS : f[i].tS);
      s << "<rect x='" << fmt(x0) << "' y='" << kT << "' width='" << fmt(std::max(0.5, x1 - x0)) << "' height='"
        << kH - kT - kB << "' fill='#e3f0e3'/>";
    }
  for (int k = 0; k <= 4; ++k) {
    const double y = yMax * k / 4.0;
    s << "<text x='" << kL - 4 << "' y='" << fmt(Y(y) + 4) << "' text-anchor='end'>" << fmt(y, 1) << "</text>";
  }
  for (int t = 0; t <= int(tMax); t += 2)
    s << "<text x='" << fmt(X(t)) << "' y='" << kH - 8 << "' text-anchor='middle'>" << t << " s</text>";
  s << "<text x='4' y='" << kT + 10 << "'>" << yLabel << "</text>";
  for (std::size_t k = 0; k < series.size(); ++k) {
    s << "<polyline fill='none' stroke='" << colours[k % colours.size()] << "' stroke-width='1' points='";
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double v = series[k].second[i];
      if (std::isnan(v)) continue;
      s << fmt(X(f[i].tS), 1) << "," << fmt(Y(v), 1) << " ";
    }
    s << "'/>";
    s << "<text x='" << kW - kR - 150 + 70 * int(k) << "' y='" << kT + 12 << "' fill='" << colours[k % colours.size()]
      << "'>" << series[k].first << "</text>";
  }
  s << "</svg>";
  return s.str();
}

std::string statusStrip(const std::vector<FrameOutcome>& f) {
  std::ostringstream s;
  const double tMax = f.empty() ? 1.0 : std::max(1e-9, f.back().tS);
  auto X = [&](double t) { return kL + (kW - kL - kR) * t / tMax; };
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kW << "' height='70' font-size='11'>";
  s << "<text x='4' y='20'>status</text><text x='4' y='48'>in view</text>";
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double x0 = X(f[i].tS), w = std::max(0.6, X(i + 1 < f.size() ? f[i + 1].tS : f[i].tS) - x0);
    const char* c = f[i].status == app::TrackStatus::kRegistered      ? (f[i].pattern == "A" ? "#2a7" : "#27a")
                    : f[i].status == app::TrackStatus::kDeadReckoning ? "#a5c"
                    : f[i].status == app::TrackStatus::kLost          ? "#d54"
                                                                      : "#db3";
    s << "<rect x='" << fmt(x0) << "' y='8' width='" << fmt(w) << "' height='18' fill='" << c << "'/>";
    if (!f[i].inView.empty())
      s << "<rect x='" << fmt(x0) << "' y='36' width='" << fmt(w) << "' height='18' fill='"
        << (f[i].inView[0] == "A" ? "#2a7" : "#27a") << "'/>";
  }
  s << "</svg><div class='legend'>status: <span style='color:#2a7'>registered A</span>, <span style='color:#27a'>"
       "registered B</span>, <span style='color:#a5c'>dead reckoning</span>, <span style='color:#d54'>lost</span>, "
       "<span style='color:#db3'>searching</span>; "
       "in view: a pattern fully in the camera's view (truth)</div>";
  return s.str();
}

/// The p-th quantile (nearest rank) of the finite values of v; 0 when none is.
double percentile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(p * double(v.size())))];
}

/// The smallest 1, 2 or 5 x 10^k at or above x: a plot's y range.
double niceScale(double x) {
  double step = 1.0;
  while (step * 10 <= x) step *= 10;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * step >= x) return m * step;
  return 10 * step;
}

std::string distRow(const std::string& name, const Distribution& d, int decimals = 3) {
  return "<tr><td>" + name + "</td><td>" + std::to_string(d.n) + "</td><td>" + fmt(d.mean, decimals) + "</td><td>" +
         fmt(d.p50, decimals) + "</td><td>" + fmt(d.p95, decimals) + "</td><td>" + fmt(d.max, decimals) + "</td></tr>";
}

}  // namespace

namespace {

/// The per-frame series the plots draw.
struct Series {
  std::vector<double> el, er, capture, detect, trackUs, ov, present, headSpeed, drError, drBound;
  std::array<std::vector<double>, kPredictionCount> predicted;
};

Series seriesOf(const std::vector<FrameOutcome>& f) {
  Series v;
  for (const FrameOutcome& o : f) {
    v.el.push_back(o.haveError ? o.errorPx[0] : std::nan(""));
    v.er.push_back(o.haveError ? o.errorPx[1] : std::nan(""));
    v.capture.push_back(o.stageUs[std::size_t(app::Stage::kCapture)] / 1000.0);
    v.detect.push_back(o.detectUs);
    v.trackUs.push_back(o.stageUs[std::size_t(app::Stage::kTrack)]);
    v.ov.push_back(o.stageUs[std::size_t(app::Stage::kOverlay)]);
    v.present.push_back(o.stageUs[std::size_t(app::Stage::kPresent)]);
    for (std::size_t k = 0; k < kPredictionCount; ++k)
      v.predicted[k].push_back(o.havePredictionError ? o.predictionErrorPx[k] : std::nan(""));
    v.headSpeed.push_back(o.headSpeedDps);
    v.drError.push_back(o.deadReckoned ? o.deadReckoningErrorPx : std::nan(""));
    v.drBound.push_back(o.deadReckoned ? o.deadReckoningBoundPx : std::nan(""));
  }
  return v;
}

void writePlots(std::ostream& o, const std::vector<FrameOutcome>& f) {
  const Series v = seriesOf(f);
  o << "<h2>Registration error (display px, mean over drawn overlay vertices)</h2>"
    << plot(f, {{"left", v.el}, {"right", v.er}}, {"#c33", "#36c"}, 10.0, "px (clamped at 10)");
  o << plot(f, {{"left", v.el}, {"right", v.er}}, {"#c33", "#36c"}, 2.0, "px (zoom, clamped at 2)");
  o << "<h2>Prediction to display time (display px, both eyes; the inertial one is drawn)</h2>"
    << plot(f, {{"none", v.predicted[0]}, {"vision-only", v.predicted[1]}, {"inertial", v.predicted[2]}},
            {"#999", "#c63", "#36c"}, 20.0, "px (clamped at 20)")
    << plot(f, {{"head", v.headSpeed}}, {"#333"}, 200.0, "head deg/s");
  o << "<h2>Dead reckoning (display px: the error of overlays drawn by the gyro alone, and their bound)</h2>"
    << plot(f, {{"error", v.drError}, {"bound", v.drBound}}, {"#a5c", "#999"}, 20.0, "px (clamped at 20)");
  o << "<h2>Status</h2>" << statusStrip(f);
  // the firmware's stages on their own scale (tens of us); the capture stage apart: in the simulation it holds the
  // wait for the renderer, milliseconds
  const double stageScale = niceScale(std::max({percentile(v.detect, 0.99), percentile(v.ov, 0.99), 10.0}));
  o << "<h2>Firmware stage times (us, host monotonic clock)</h2>"
    << plot(f, {{"detect", v.detect}, {"track", v.trackUs}, {"overlay", v.ov}, {"present", v.present}},
            {"#c63", "#36c", "#393", "#999"}, stageScale, "us (clamped)")
    << "<h2>Capture (ms: in the simulation, the wait for the renderer)</h2>"
    << plot(f, {{"capture", v.capture}}, {"#333"}, niceScale(std::max(percentile(v.capture, 0.99), 1.0)),
            "ms (clamped)");
}

void row(std::ostream& o, const std::string& k, const std::string& v) {
  o << "<tr><td>" << k << "</td><td>" << v << "</td></tr>";
}

void writeSummaryTable(std::ostream& o, const SessionStats& st) {
  o << "<h2>Summary</h2><table><tr><th>figure</th><th>value</th></tr>";
  row(o, "frames", std::to_string(st.frames));
  row(o, "session wall time (s)", fmt(st.wallS, 1));
  row(o, "frames with a target fully in view", std::to_string(st.fullyInViewFrames));
  row(o, "registered when fully in view",
      std::to_string(st.registeredWhenInView) + " (" + fmt(st.registeredPct, 2) + " %)");
  row(o, "correct pattern when fully in view", std::to_string(st.correctPatternWhenInView));
  row(o, "pattern A drawn (frames, first..last)",
      std::to_string(st.framesA) + ", " + std::to_string(st.firstA) + ".." + std::to_string(st.lastA));
  row(o, "pattern B drawn (frames, first..last)",
      std::to_string(st.framesB) + ", " + std::to_string(st.firstB) + ".." + std::to_string(st.lastB));
  row(o, "still frames", std::to_string(st.stillFrames));
  row(o, "status LED level changes", std::to_string(st.ledChanges));
  row(o, "camera trigger level changes", std::to_string(st.triggerChanges));
  row(o, "IMU bytes read", std::to_string(st.imuBytes));
  o << "</table>";
}

void writeErrorTables(std::ostream& o, const SessionStats& st) {
  o << "<h3>Registration error per frame (display px)</h3><table><tr><th>set</th><th>frames</th><th>mean</th>"
       "<th>p50</th><th>p95</th><th>max</th></tr>";
  o << distRow("still, left eye", st.stillError[0]) << distRow("still, right eye", st.stillError[1])
    << distRow("motion, left eye", st.motionError[0]) << distRow("motion, right eye", st.motionError[1]);
  for (std::size_t k = 0; k < kPredictionCount; ++k)
    o << distRow(std::string("motion, ") + predictionName(Prediction(k)) + " prediction", st.motionPrediction[k])
      << distRow(std::string("still, ") + predictionName(Prediction(k)) + " prediction", st.stillPrediction[k]);
  o << distRow("dead reckoning, first second", st.deadReckoningFirstSecond);
  o << "</table><h3>Dead reckoning and re-acquisition</h3><table><tr><th>figure</th><th>value</th></tr>";
  row(o, "frames drawn by dead reckoning", std::to_string(st.deadReckoningFrames));
  row(o, "returns to the view", std::to_string(st.returns));
  row(o, "most frames from a return to its registration", std::to_string(st.reacquireMaxFrames));
  row(o, "returns registered from the gyro's windows", std::to_string(st.reacquiredByWindows));
  row(o, "full-frame fallbacks during returns", std::to_string(st.reacquireFallbacks));
  row(o, "tracked frames in the gyro's windows", std::to_string(st.inertialWindowFrames));
  o << "</table><h3>Stage times (us)</h3><table><tr><th>stage</th><th>frames</th><th>mean</th><th>p50</th><th>p95</th>"
       "<th>max</th></tr>";
  for (std::size_t k = 0; k < app::kStageCount; ++k) o << distRow(app::stageName(app::Stage(k)), st.stageUs[k], 0);
  o << distRow("total", st.totalUs, 0) << "</table>";
}

}  // namespace

bool writeReport(const std::string& path, const sim::Scenario& sc, const SessionResult& r) {
  const SessionStats& st = r.stats;
  std::ofstream o(path);
  o << "<!doctype html><html><head><meta charset='utf-8'><title>arreg session: " << sc.name << "</title>"
    << "<style>body{font-family:sans-serif;max-width:1000px;margin:1em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}td:first-child{text-align:left}"
       ".legend{font-size:12px;color:#555}</style></head><body>";
  o << "<h1>arreg session: " << sc.name << "</h1><p>" << st.frames << " frames at " << fmt(sc.frameRateHz, 0) << " Hz ("
    << fmt(sc.durationS, 1) << " s of scenario), run in " << fmt(st.wallS, 1)
    << " s wall time. Shaded: frames where head and PC have been still for at least " << fmt(sc.stillWindowS, 1)
    << " s.</p>";
  writePlots(o, r.frames);
  writeSummaryTable(o, st);
  writeErrorTables(o, st);
  o << "<h2>Pictures</h2>";
  for (const std::string& file : r.files)
    if (file.size() > 4 && file.substr(file.size() - 4) == ".png")
      o << "<figure style='display:inline-block;margin:4px'><img src='" << file << "' width='310'><figcaption>" << file
        << "</figcaption></figure>";
  o << "<p><img src='session.gif' width='960'></p></body></html>\n";
  return bool(o);
}

bool writeSummaryJson(const std::string& path, const sim::Scenario& sc, const SessionResult& r) {
  const SessionStats& st = r.stats;
  std::ofstream o(path);
  auto d = [](const Distribution& x) {
    return "{\"n\":" + std::to_string(x.n) + ",\"mean\":" + fmt(x.mean, 4) + ",\"p50\":" + fmt(x.p50, 4) +
           ",\"p95\":" + fmt(x.p95, 4) + ",\"max\":" + fmt(x.max, 4) + "}";
  };
  o << "{\"scenario\":\"" << sc.name << "\",\"frames\":" << st.frames << ",\"wall_s\":" << fmt(st.wallS, 2)
    << ",\"fully_in_view_frames\":" << st.fullyInViewFrames
    << ",\"registered_when_in_view\":" << st.registeredWhenInView << ",\"registered_pct\":" << fmt(st.registeredPct, 3)
    << ",\"correct_pattern_when_in_view\":" << st.correctPatternWhenInView << ",\"frames_A\":" << st.framesA
    << ",\"first_A\":" << st.firstA << ",\"last_A\":" << st.lastA << ",\"frames_B\":" << st.framesB
    << ",\"first_B\":" << st.firstB << ",\"last_B\":" << st.lastB << ",\"still_frames\":" << st.stillFrames
    << ",\"still_error_px\":{\"left\":" << d(st.stillError[0]) << ",\"right\":" << d(st.stillError[1])
    << "},\"motion_error_px\":{\"left\":" << d(st.motionError[0]) << ",\"right\":" << d(st.motionError[1])
    << "},\"prediction_error_px\":{";
  for (int still = 1; still >= 0; --still) {
    o << (still ? "\"still\":{" : ",\"motion\":{");
    for (std::size_t k = 0; k < kPredictionCount; ++k)
      o << (k ? "," : "") << "\"" << predictionName(Prediction(k))
        << "\":" << d(still ? st.stillPrediction[k] : st.motionPrediction[k]);
    o << "}";
  }
  o << ",\"inertial_by_head_speed\":{\"up_to_110_dps\":" << d(st.inertialBySpeed[0])
    << ",\"over_110_dps\":" << d(st.inertialBySpeed[1]) << "}";
  o << "},\"stage_us\":{";
  for (std::size_t k = 0; k < app::kStageCount; ++k)
    o << (k ? "," : "") << "\"" << app::stageName(app::Stage(k)) << "\":" << d(st.stageUs[k]);
  o << ",\"total\":" << d(st.totalUs) << "},\"tracking\":{\"hits\":" << st.trackingHits
    << ",\"seeded_hits\":" << st.seededHits << ",\"fallbacks\":" << st.trackingFallbacks
    << ",\"inertial_window_frames\":" << st.inertialWindowFrames << ",\"tracked_detect_us\":" << d(st.trackedDetectUs)
    << ",\"full_detect_us\":" << d(st.fullDetectUs) << "}";
  o << ",\"dead_reckoning\":{\"frames\":" << st.deadReckoningFrames
    << ",\"first_second_error_px\":" << d(st.deadReckoningFirstSecond)
    << "},\"reacquisition\":{\"returns\":" << st.returns << ",\"max_frames\":" << st.reacquireMaxFrames
    << ",\"by_windows\":" << st.reacquiredByWindows << ",\"fallbacks\":" << st.reacquireFallbacks << "}}\n";
  return bool(o);
}

}  // namespace arreg::session
