// `arreg`: the command-line program, and the one wiring file: every object is statically allocated here, and the
// backends are chosen by the libraries linked (hal_linux: the clock; io: frames and config files).
//
//   arreg detect --camera CAMERA.json --target TARGET.json [--debug DIR] FRAME...
//   arreg poses --camera CAMERA.json --target TARGET.json FRAME...
//   arreg calibrate-imu [options] RECORDING.jsonl   (host builds with sim/: cli/calibrate_imu_command.hpp)
//
// `poses` prints the board program's pose line (app/pose_line.hpp) per frame, the host reference for arreg-fw.
// One JSON line per frame on stdout (cli/detection_json.hpp); messages on stderr, each naming the file. A bad frame
// gets an error status and the next frame is still processed. Exit: 0 all frames ok, 1 some frame failed (or a
// debug image or stdout could not be written), 2 usage or config error (nothing processed).
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "app/pose_line.hpp"
#ifdef ARREG_CALIBRATE_IMU
#include "cli/calibrate_imu_command.hpp"
#endif
#include "cli/debug_panels.hpp"
#include "cli/detect_pipeline.hpp"
#include "cli/detect_pipeline_impl.hpp"
#include "cli/detection_json.hpp"
#include "hal/system_clock.hpp"
#include "io/config_files.hpp"
#include "io/file_util.hpp"
#include "io/image_file.hpp"

namespace arreg::cli {
namespace {

namespace files = io;

constexpr int kExitOk = 0;
constexpr int kExitFrameFailed = 1;
constexpr int kExitUsage = 2;

constexpr const char kUsage[] =
    "usage: arreg detect --camera CAMERA.json --target TARGET.json [--debug DIR] FRAME...\n"
    "       arreg poses --camera CAMERA.json --target TARGET.json FRAME...\n"
#ifdef ARREG_CALIBRATE_IMU
    "       arreg calibrate-imu [options] RECORDING.jsonl   (arreg calibrate-imu --help)\n"
#endif
    "       arreg --help | --version\n"
    "\n"
    "Detects Concentric Contrasting Circle fiducials in each FRAME (8-bit PGM P5 or PNG) and prints one JSON line\n"
    "per frame: {\"frame\", \"width\", \"height\", \"status\", \"cccs\", \"targets\", \"time_us\"}.\n"
    "  --camera FILE  camera intrinsics (JSON: width, height, fx, fy, cx, cy, optional k1 k2 p1 p2 k3)\n"
    "  --target FILE  target model (JSON: ccc radii, 5-point patterns, optional black fiducials)\n"
    "  --debug DIR    write <stem>_a_original.png, _b_threshold.png, _c_filtered.png, _d_detected.png per frame\n"
    "poses: one pose line per frame, as arreg-fw prints for the same pixels:\n"
    "  {\"frame_hash\":\"<FNV-1a 64 of the luma>\",\"cccs\":N,\"targets\":[{\"pattern\",\"R\",\"t\"}]}\n"
    "  (a frame that cannot be read gets a message on stderr and no line).\n"
    "Exit status: 0 all frames ok, 1 some frame failed, 2 usage or configuration error.\n";

struct Options {
  const char* camera = nullptr;
  const char* target = nullptr;
  const char* debugDir = nullptr;
  char** frames = nullptr;  ///< compacted in place in argv
  int frameCount = 0;
};

/// Everything the program needs, allocated once (about 10 MB: frames, the RGB panel, the report line).
struct State {
  files::ConfigScratch scratch;
  CameraIntrinsics camera;
  TargetModel target;
  GreyFrame frame;
  GreyFrame mask;
  RgbFrame rgb;
  StaticVector<vision::Ccc, limits::kMaxReportedCccs> cccs;
  StaticVector<TargetJson, limits::kMaxReportedTargets> targets;
  std::array<char, kFrameLineBytes> line{};
  StaticVector<app::PoseLineTarget, limits::kMaxReportedTargets> poseTargets;
  std::array<char, limits::kMaxPathBytes + 64> debugPath{};
};
State state;

// The pipeline: front end, target recognition and pose (detect_pipeline_impl.hpp, which also gives its policy on
// partial results: reported with status ok, and a warning here on stderr).
DetectPipelineImpl pipelineInstance;
DetectPipeline& pipeline = pipelineInstance;

enum class Parse : uint8_t { kRun, kHelp, kError };

/// The value of option `name` at argv[i] ("--name VALUE" or "--name=VALUE"); advances i. nullptr: not this option.
const char* optionValue(int argc, char** argv, int& i, const char* name, bool& missing) {
  const std::size_t n = std::strlen(name);
  if (std::strncmp(argv[i], name, n) != 0) return nullptr;
  if (argv[i][n] == '=') return argv[i] + n + 1;
  if (argv[i][n] != '\0') return nullptr;
  if (i + 1 >= argc) {
    missing = true;
    return nullptr;
  }
  return argv[++i];
}

Parse parseDetect(int argc, char** argv, Options& opt) {
  opt.frames = argv;
  bool onlyFrames = false;
  for (int i = 0; i < argc; ++i) {
    const char* a = argv[i];
    bool missing = false;
    if (onlyFrames || a[0] != '-' || a[1] == '\0') {
      opt.frames[opt.frameCount++] = argv[i];  // frameCount <= i: compacting in place is safe
    } else if (std::strcmp(a, "--") == 0) {
      onlyFrames = true;
    } else if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      return Parse::kHelp;
    } else if (const char* v = optionValue(argc, argv, i, "--camera", missing)) {
      opt.camera = v;
    } else if (const char* v = optionValue(argc, argv, i, "--target", missing)) {
      opt.target = v;
    } else if (const char* v = optionValue(argc, argv, i, "--debug", missing)) {
      opt.debugDir = v;
    } else {
      std::fprintf(stderr, missing ? "arreg: option %s needs a value\n" : "arreg: unknown option '%s'\n", a);
      return Parse::kError;
    }
  }
  const char* problem = opt.camera == nullptr   ? "--camera CAMERA.json is required"
                        : opt.target == nullptr ? "--target TARGET.json is required"
                        : opt.frameCount == 0   ? "no frames given"
                                                : nullptr;
  if (problem == nullptr) return Parse::kRun;
  std::fprintf(stderr, "arreg: %s\n", problem);
  return Parse::kError;
}

/// Prints the report line; false when it did not fit (then a short error line is printed instead).
bool printReport(const FrameReport& report) {
  std::size_t length = 0;
  bool ok = formatFrameLine(report, state.line.data(), state.line.size(), length).isOk();
  if (!ok) {
    std::fprintf(stderr, "arreg: %s: report does not fit %zu bytes\n", report.framePath, state.line.size());
    FrameReport overflow;
    overflow.framePath = "";
    overflow.status = "error: report-overflow";
    (void)formatFrameLine(overflow, state.line.data(), state.line.size(), length);
  }
  std::fwrite(state.line.data(), 1, length, stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);  // one line per frame as it is done, for pipes
  return ok;
}

/// Reports a failed frame: the message on stderr, a line with "status": "error: <reason>" on stdout. Returns false.
bool reportFailure(FrameReport& report, const char* reason, const files::ErrorText& msg) {
  std::array<char, 64> status{};
  std::snprintf(status.data(), status.size(), "error: %s", reason);
  std::fprintf(stderr, "arreg: %s\n", msg.c_str());
  report.status = status.data();
  report.error = msg.c_str();
  report.cccs = nullptr;
  report.targets = nullptr;
  (void)printReport(report);
  return false;
}

/// "DIR/<stem>_<suffix>.png" in state.debugPath; false when it does not fit.
bool panelPath(const char* dir, const char* framePath, const char* suffix) {
  const char* slash = std::strrchr(framePath, '/');
  const char* base = slash != nullptr ? slash + 1 : framePath;
  const char* dot = std::strrchr(base, '.');
  const int stemLength = int(dot != nullptr && dot != base ? dot - base : int(std::strlen(base)));
  const int n =
      std::snprintf(state.debugPath.data(), state.debugPath.size(), "%s/%.*s_%s.png", dir, stemLength, base, suffix);
  return n > 0 && std::size_t(n) < state.debugPath.size();
}

bool writeGreyPanel(const Options& opt, const char* framePath, const char* suffix, ConstGreyView image) {
  files::ErrorText msg;
  if (!panelPath(opt.debugDir, framePath, suffix)) {
    std::fprintf(stderr, "arreg: %s: debug image path too long\n", framePath);
    return false;
  }
  if (files::writeGreyPng(state.debugPath.data(), image, msg)) return true;
  std::fprintf(stderr, "arreg: %s\n", msg.c_str());
  return false;
}

/// Figure 2 (a)-(d) for the frame in state.frame. Masks the pipeline does not keep are skipped with a note.
bool writePanels(const Options& opt, const char* framePath) {
  const ConstGreyView original = asConst(state.frame.view());
  bool ok = writeGreyPanel(opt, framePath, "a_original", original);
  const DebugMask masks[] = {DebugMask::kThreshold, DebugMask::kFiltered};
  const char* suffixes[] = {"b_threshold", "c_filtered"};
  for (int k = 0; k < 2; ++k) {
    if (state.mask.resize(original.width, original.height) && pipeline.debugMask(masks[k], state.mask.view()))
      ok = writeGreyPanel(opt, framePath, suffixes[k], asConst(state.mask.view())) && ok;
    else std::fprintf(stderr, "arreg: %s: the pipeline has no %s mask; panel skipped\n", framePath, suffixes[k]);
  }
  files::ErrorText msg;
  if (!state.rgb.resize(original.width, original.height)) return false;
  greyToRgb(original, state.rgb.view());
  drawDetections(state.rgb.view(), state.cccs);
  if (!panelPath(opt.debugDir, framePath, "d_detected")) return false;
  const RgbView rgb = state.rgb.view();
  if (files::writeRgbPng(state.debugPath.data(), rgb.data, rgb.width, rgb.height, rgb.strideBytes, msg)) return ok;
  std::fprintf(stderr, "arreg: %s\n", msg.c_str());
  return false;
}

/// Reads, detects and reports one frame; false when anything about it failed.
bool processFrame(const Options& opt, const char* path) {
  files::ErrorText msg;
  FrameReport report;
  report.framePath = path;
  if (const auto s = files::readGreyImage(path, state.frame, msg); !s)
    return reportFailure(report, files::imageErrorName(s.error()), msg);
  report.width = state.frame.width();
  report.height = state.frame.height();
  if (report.width != state.camera.width || report.height != state.camera.height) {
    msg.set("%s: frame is %dx%d but the camera file is for %dx%d", path, report.width, report.height,
            state.camera.width, state.camera.height);
    return reportFailure(report, "size-mismatch", msg);
  }
  state.cccs.clear();
  state.targets.clear();
  // time_us: the frame path's own time, from pixels in memory to results: front end + recognition + pose (file
  // I/O, sorting and printing excluded).
  hal::Clock& clock = hal::systemClock();
  const uint64_t startNs = clock.nowNs();
  const auto run = pipeline.run(asConst(state.frame.view()), state.cccs, state.targets);
  const uint64_t endNs = clock.nowNs();
  if (!run) {
    msg.set("%s: detection failed: %s", path, pipelineErrorName(run.error()));
    return reportFailure(report, pipelineErrorName(run.error()), msg);
  }
  if (const char* warning = pipelineInstance.warning()) std::fprintf(stderr, "arreg: %s: warning: %s\n", path, warning);
  sortCccsForOutput(state.cccs);
  report.cccs = &state.cccs;
  report.targets = &state.targets;
  report.timeUs = (endNs - startNs + 500) / 1000;
  bool ok = printReport(report);
  if (opt.debugDir != nullptr) ok = writePanels(opt, path) && ok;
  return ok;
}

/// Reads and detects one frame and prints its pose line; false when the frame failed (message on stderr).
bool processPoses(const char* path) {
  files::ErrorText msg;
  if (const auto s = files::readGreyImage(path, state.frame, msg); !s) {
    std::fprintf(stderr, "arreg: %s\n", msg.c_str());
    return false;
  }
  if (state.frame.width() != state.camera.width || state.frame.height() != state.camera.height) {
    std::fprintf(stderr, "arreg: %s: frame is %dx%d but the camera file is for %dx%d\n", path, state.frame.width(),
                 state.frame.height(), state.camera.width, state.camera.height);
    return false;
  }
  const ConstGreyView pixels = asConst(state.frame.view());
  if (const auto run = pipeline.run(pixels, state.cccs, state.targets); !run) {
    std::fprintf(stderr, "arreg: %s: detection failed: %s\n", path, pipelineErrorName(run.error()));
    return false;
  }
  if (const char* warning = pipelineInstance.warning()) std::fprintf(stderr, "arreg: %s: warning: %s\n", path, warning);
  state.poseTargets.clear();
  for (const TargetJson& t : state.targets) {
    app::PoseLineTarget p;
    p.pattern = t.pattern;
    p.R = t.rotation;
    p.tMm = t.translationMm;
    (void)state.poseTargets.push_back(p);  // same capacity as state.targets
  }
  std::size_t length = 0;
  if (!app::formatPoseLine(app::lumaHash(pixels, 1), uint32_t(state.cccs.size()), state.poseTargets, state.line.data(),
                           state.line.size(), length)) {
    std::fprintf(stderr, "arreg: %s: pose line does not fit %zu bytes\n", path, state.line.size());
    return false;
  }
  std::fwrite(state.line.data(), 1, length, stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
  return true;
}

int detect(const Options& opt, bool poses) {
  files::ErrorText msg;
  if (const auto s = files::readCameraFile(opt.camera, state.camera, state.scratch, msg); !s) {
    std::fprintf(stderr, "arreg: camera file: %s\n", msg.c_str());
    return kExitUsage;
  }
  if (const auto s = files::readTargetFile(opt.target, state.target, state.scratch, msg); !s) {
    std::fprintf(stderr, "arreg: target file: %s\n", msg.c_str());
    return kExitUsage;
  }
  if (const auto s = pipeline.init(state.camera, state.target); !s) {
    std::fprintf(stderr, "arreg: the pipeline refused the camera or target model (%s)\n", pipelineErrorName(s.error()));
    return kExitUsage;
  }
  if (opt.debugDir != nullptr) {
    if (const auto s = files::ensureDirectory(opt.debugDir, msg); !s) {
      std::fprintf(stderr, "arreg: --debug: %s\n", msg.c_str());
      return kExitUsage;
    }
  }
  int failed = 0;
  // Stop early when nobody reads the report any more (closed pipe): the rest would be lost too.
  for (int i = 0; i < opt.frameCount && !std::ferror(stdout); ++i)
    if (!(poses ? processPoses(opt.frames[i]) : processFrame(opt, opt.frames[i]))) ++failed;
  if (std::ferror(stdout) || std::fflush(stdout) != 0) {
    std::fprintf(stderr, "arreg: error writing the report to stdout\n");
    return kExitFrameFailed;
  }
  if (failed == 0) return kExitOk;
  std::fprintf(stderr, "arreg: %d of %d frames failed\n", failed, opt.frameCount);
  return kExitFrameFailed;
}

int runMain(int argc, char** argv) {
  // A closed stdout (arreg ... | head) must end in an error status, not a signal.
  std::signal(SIGPIPE, SIG_IGN);
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  const char* command = argv[1];
  if (std::strcmp(command, "--help") == 0 || std::strcmp(command, "-h") == 0 || std::strcmp(command, "help") == 0) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (std::strcmp(command, "--version") == 0) {
    std::printf("arreg %s\n", ARREG_VERSION);
    return kExitOk;
  }
#ifdef ARREG_CALIBRATE_IMU
  if (std::strcmp(command, "calibrate-imu") == 0) return calibrateImuCommand(argc - 2, argv + 2);
#endif
  const bool poses = std::strcmp(command, "poses") == 0;
  if (std::strcmp(command, "detect") != 0 && !poses) {
    std::fprintf(stderr, "arreg: unknown command '%s' (try arreg --help)\n", command);
    return kExitUsage;
  }
  Options opt;
  switch (parseDetect(argc - 2, argv + 2, opt)) {
    case Parse::kHelp: std::fputs(kUsage, stdout); return kExitOk;
    case Parse::kError: std::fputs("try arreg --help\n", stderr); return kExitUsage;
    case Parse::kRun: break;
  }
  if (poses && opt.debugDir != nullptr) {
    std::fputs("arreg: poses takes no --debug\n", stderr);
    return kExitUsage;
  }
  return detect(opt, poses);
}

}  // namespace
}  // namespace arreg::cli

int main(int argc, char** argv) { return arreg::cli::runMain(argc, argv); }
