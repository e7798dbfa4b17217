// `arreg-fw`: the board program, and its wiring file. The frame loop runs on the backend linked with it
// (arreg_hal_linux: V4L2, termios, libgpiod, fbdev), configured from one JSON file (io/fw_config.hpp).
//
//   arreg-fw --config FILE [--max-frames N] [--record FILE] [--check-config]
//
// stdout: one pose line per captured frame (app/pose_line.hpp); --record FILE: the camera-IMU calibration
// recording (app/recording_line.hpp). stderr: "arreg-fw: <info|warn|error> ..." lines for
// the journal, a stats line every log.stats_every_frames frames and a final one at exit.
// Exit: 0 clean stop (SIGTERM/SIGINT, or --max-frames reached); 2 usage or config error; 3 the camera could not be
// started within camera.open_timeout_ms; 1 any other fatal error.
#include <cerrno>
#include <csignal>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "app/frame_loop.hpp"
#include "app/pose_line.hpp"
#include "app/recording_line.hpp"
#include "hal/board.hpp"
#include "hal/system_clock.hpp"
#include "io/config_files.hpp"
#include "io/fw_config.hpp"
#include "overlay/eye.hpp"
#include "overlay/pc_models.hpp"

namespace arreg::app {
namespace {

namespace files = io;

constexpr int kExitOk = 0;
constexpr int kExitFatal = 1;
constexpr int kExitUsage = 2;
constexpr int kExitNoCamera = 3;
constexpr uint32_t kStartRetryMs = 200;

constexpr const char kUsage[] =
    "usage: arreg-fw --config FILE [--max-frames N] [--record FILE] [--check-config]\n"
    "       arreg-fw --help | --version\n"
    "Runs the registration frame loop on the board's camera, IMU, GPIO lines and display.\n"
    "  --config FILE   the board config (JSON; default install: /etc/arreg/arreg-fw.json)\n"
    "  --max-frames N  stop after N captured frames (0: run until SIGTERM or SIGINT)\n"
    "  --record FILE   also write the camera-IMU calibration recording (arreg calibrate-imu) to FILE\n"
    "  --check-config  read and validate the config and the files it names, then exit\n"
    "Exit status: 0 clean stop, 1 fatal error, 2 usage or config error, 3 camera not available.\n";

volatile std::sig_atomic_t gStop = 0;
extern "C" void onSignal(int) { gStop = 1; }

struct Options {
  const char* config = nullptr;
  uint64_t maxFrames = 0;
  bool checkOnly = false;
  const char* record = nullptr;
};

/// Everything, allocated once and statically (the frame loop holds ~10 MB of buffers).
struct State {
  files::ConfigScratch scratch;
  files::FwConfig config;
  CameraIntrinsics camera;
  TargetModel target;
  overlay::OverlayLibrary overlays;
  FrameLoopConfig loop;
  std::array<char, kPoseLineBytes> line{};
  std::array<char, kRecordingLineBytes> recordLine{};
  std::FILE* record = nullptr;  ///< --record: opened at start, written every frame
  bool recordFailed = false;
  StaticVector<PoseLineTarget, limits::kMaxReportedTargets> poses;
};
State state;
FrameLoop frameLoop;

void logLine(hal::LogLevel level, const char* message) {
  static constexpr const char* kLevels[] = {"info", "warn", "error"};
  std::fprintf(stderr, "arreg-fw: %s %s\n", kLevels[int(level)], message);
}

void logf(hal::LogLevel level, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void logf(hal::LogLevel level, const char* fmt, ...) {
  char text[1200];
  va_list ap;
  va_start(ap, fmt);
  (void)std::vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  logLine(level, text);
}

/// 0 to run, -1 for --help/--version (printed), else the exit code.
int parseArgs(int argc, char** argv, Options& opt) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool hasNext = i + 1 < argc;
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      std::fputs(kUsage, stdout);
      return -1;
    } else if (std::strcmp(a, "--version") == 0) {
      std::printf("arreg-fw %s\n", ARREG_VERSION);
      return -1;
    } else if (std::strcmp(a, "--check-config") == 0) {
      opt.checkOnly = true;
    } else if (std::strncmp(a, "--config=", 9) == 0) {
      opt.config = a + 9;
    } else if (std::strcmp(a, "--config") == 0 && hasNext) {
      opt.config = argv[++i];
    } else if (std::strncmp(a, "--record=", 9) == 0) {
      opt.record = a + 9;
    } else if (std::strcmp(a, "--record") == 0 && hasNext) {
      opt.record = argv[++i];
    } else if ((std::strcmp(a, "--max-frames") == 0 && hasNext) || std::strncmp(a, "--max-frames=", 13) == 0) {
      const char* v = a[12] == '=' ? a + 13 : argv[++i];
      char* end = nullptr;
      const unsigned long long n = std::strtoull(v, &end, 10);
      if (*v < '0' || *v > '9' || end == v || *end != '\0') {
        logf(hal::LogLevel::kError, "--max-frames: expected a count, got '%s'", v);
        return kExitUsage;
      }
      opt.maxFrames = n;
    } else {
      logf(hal::LogLevel::kError, "unknown option or missing value: '%s' (try arreg-fw --help)", a);
      return kExitUsage;
    }
  }
  if (opt.config != nullptr) return 0;
  logf(hal::LogLevel::kError, "--config FILE is required (try arreg-fw --help)");
  return kExitUsage;
}

/// The inertial prediction and dead reckoning from the config (io/fw_config.hpp, "fusion").
void applyFusion(const files::FusionSpec& f, app::FrameLoopConfig& loop) {
  loop.gyro.cameraFromImu = f.cameraFromImu;
  loop.imuLinkDelayNs = uint64_t(f.imuLinkDelayUs) * 1000;
  loop.exposureMidOffsetNs = int64_t(f.exposureMidOffsetUs) * 1000;
  loop.inertialPrediction = f.inertialPrediction;
  loop.inertialWindows = f.inertialWindows;
  if (f.haveDisplayLatency)
    loop.displayLatencyNs = uint64_t((f.displayLatencyMs * Q32::fromInt(1000)).floorToInt()) * 1000;
  fusion::DeadReckoningParams& dr = loop.deadReckoning;
  dr.drawBoundPx = f.drawBoundPx;
  dr.holdBoundPx = f.holdBoundPx;
  dr.maxNs = uint64_t(f.maxDeadReckoningMs) * 1000000;
  dr.pivotMm = f.pivotMm;
  dr.pivotErrorMm = f.pivotErrorMm;
  dr.biasRadPerS = f.biasDps * Q32::fromRatio(314159265, 18000000000);
  dr.scale = f.scale;
}

/// The stereo calibration from the config; false (logged) when it does not make a valid display.
bool buildStereo(const files::FwConfig& c, const char* path, overlay::StereoCalibration& out) {
  overlay::DisplayParams dp;
  dp.width = c.board.display.eyeWidth;
  dp.height = c.board.display.eyeHeight;
  if (c.stereo.haveTanHalfFovX) dp.tanHalfFovX = c.stereo.tanHalfFovX;
  dp.nearMm = c.stereo.nearMm;
  overlay::HeadModel head;
  head.ipdMm = c.stereo.ipdMm;
  head.cameraOffsetMm = {c.stereo.cameraOffsetMm[0], c.stereo.cameraOffsetMm[1], c.stereo.cameraOffsetMm[2]};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) head.eyeFromCameraR.at(i, j) = c.stereo.eyeFromCameraR[std::size_t(i)][std::size_t(j)];
  const auto st = overlay::makeStereo(head, dp);
  if (!st) {
    logf(hal::LogLevel::kError, "%s: stereo/display: the eye size, field of view or IPD do not make a display", path);
    return false;
  }
  out = st.value();
  return true;
}

/// Reads the config and every file it names; 0 or kExitUsage (logged, naming the file and the problem).
int loadConfig(const char* path) {
  files::ErrorText msg;
  if (!files::readFwConfig(path, state.config, state.scratch, msg)) {
    logf(hal::LogLevel::kError, "config %s", msg.c_str());
    return kExitUsage;
  }
  const files::FwConfig& c = state.config;
  if (!files::readCameraFile(c.intrinsicsPath.data(), state.camera, state.scratch, msg) ||
      !files::readTargetFile(c.targetPath.data(), state.target, state.scratch, msg)) {
    logf(hal::LogLevel::kError, "config %s: %s", path, msg.c_str());
    return kExitUsage;
  }
  if (state.camera.width != c.board.camera.width || state.camera.height != c.board.camera.height) {
    logf(hal::LogLevel::kError, "config %s: camera is %dx%d but the intrinsics %s are for %dx%d", path,
         c.board.camera.width, c.board.camera.height, c.intrinsicsPath.data(), state.camera.width, state.camera.height);
    return kExitUsage;
  }
  if (!overlay::buildPcMaintenanceLibrary(state.overlays)) {
    logf(hal::LogLevel::kError, "the built-in overlay models do not build");
    return kExitFatal;
  }
  FrameLoopConfig& loop = state.loop;
  loop.camera = state.camera;
  loop.target = &state.target;
  loop.overlays = &state.overlays;
  loop.hashFrames = true;
  // By default every frame is searched in full: the pose line (cccs, targets) is then what `arreg poses` finds in the
  // whole frame; ROI tracking finds only the tracked CCCs ("tracking": "seeds" or "windows" in the config).
  loop.roiTracking = c.tracking != io::TrackingChoice::kOff;
  loop.roiSeeds = c.tracking == io::TrackingChoice::kSeeds;
  loop.displayLatencyNs = 1000000000ull / uint64_t(c.board.camera.fps);
  applyFusion(c.fusion, loop);
  return buildStereo(c, path, loop.stereo) ? kExitOk : kExitUsage;
}

void installSignals() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll() and sleeps return at once, so the loop sees the flag
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

/// Starts the camera, retrying every 200 ms for the configured window. True when streaming.
bool startCamera(hal::Board& board) {
  const hal::CameraSpec& cam = state.config.board.camera;
  hal::Clock& clock = hal::systemClock();
  const uint64_t deadline = clock.nowNs() + uint64_t(cam.openTimeoutMs) * 1000000u;
  char why[400];
  for (bool reported = false;; reported = true) {
    if (board.platform().camera.start()) return true;
    if (!reported)
      logf(hal::LogLevel::kWarn, "camera %s: cannot start (%s), retrying for %u ms", cam.device.data(),
           board.cameraProblem(why, sizeof why), unsigned(cam.openTimeoutMs));
    if (gStop != 0 || clock.nowNs() >= deadline) break;
    board.sleepMs(kStartRetryMs);
  }
  if (gStop == 0)
    logf(hal::LogLevel::kError, "camera %s: not available after %u ms (%s)", cam.device.data(),
         unsigned(cam.openTimeoutMs), board.cameraProblem(why, sizeof why));
  return false;
}

struct Counters {
  uint64_t captured = 0;
  uint64_t registered = 0;
  uint64_t deadReckoned = 0;  ///< frames drawn from the gyro alone
  uint64_t imuBytes = 0;
  int led = -1;
  bool stalled = false;          ///< a "no frames" episode has been reported
  uint32_t timeoutsAtFrame = 0;  ///< the camera's timeout count at the last frame
};

/// A step without a frame (timeout or a lost device the camera itself reports): a stall is reported once per
/// episode, and its end when frames come again.
void noFrame(hal::Board& board, Counters& n) {
  if (n.stalled) return;
  const hal::CameraStats st = board.platform().camera.stats();
  if (st.timeouts == n.timeoutsAtFrame) return;  // no poll timeout: a lost device, which the camera has logged
  n.stalled = true;
  logf(hal::LogLevel::kWarn, "camera %s: no frame within %u ms (stream stalled), waiting",
       state.config.board.camera.device.data(), unsigned(state.loop.cameraTimeoutMs));
}

void logStats(hal::Board& board, const Counters& n, const char* kind) {
  hal::Platform& p = board.platform();
  const hal::CameraStats cam = p.camera.stats();
  const hal::BoardStats b = board.stats();
  const imu::ImuParserStats& imu = frameLoop.imuStats();
  uint32_t rejected = 0;
  for (uint32_t r : imu.rejected) rejected += r;
  const FrameRecord& loop = frameLoop.last();  // its tracking counters run since init
  logf(hal::LogLevel::kInfo,
       "%s frames=%u dropped=%u timeouts=%u reopens=%u registered=%llu dead_reckoned=%llu reacquired=%u "
       "prediction_gaps=%u tracked=%u seeded=%u fallbacks=%u "
       "imu_bytes=%llu imu_packets=%u imu_rejected=%u imu_overruns=%u gpio_edges=%u presents=%u present_errors=%u "
       "led=%d",
       kind, unsigned(cam.framesDelivered), unsigned(cam.framesDropped), unsigned(cam.timeouts), unsigned(cam.reopens),
       (unsigned long long)n.registered, (unsigned long long)n.deadReckoned, unsigned(loop.reacquisitions),
       unsigned(loop.predictionGaps), unsigned(loop.trackingHits), unsigned(loop.seededHits),
       unsigned(loop.trackingFallbacks), (unsigned long long)n.imuBytes, unsigned(imu.messagesAccepted),
       unsigned(rejected), unsigned(p.imu.stats().overruns), unsigned(b.gpioEdges), unsigned(b.presents),
       unsigned(b.presentErrors), n.led < 0 ? 0 : n.led);
}

/// One recording line out (a write error is reported once; the run goes on).
void recordLine(Status<FormatError> formatted, std::size_t length) {
  if (state.recordFailed) return;
  if (formatted && std::fwrite(state.recordLine.data(), 1, length, state.record) == length) return;
  state.recordFailed = true;
  logf(hal::LogLevel::kError, "--record: write failed (%s); the recording stops here", std::strerror(errno));
}

/// The IMU samples and the pose of the frame just processed, as calibration recording lines.
void recordFrame(const FrameRecord& r) {
  if (state.record == nullptr) return;
  std::size_t n = 0;
  for (const imu::ImuSample& s : frameLoop.imuSamples()) {
    const auto formatted = formatRecordingSample(s, state.recordLine.data(), state.recordLine.size(), n);
    recordLine(formatted, n);
  }
  if (r.targetCount == 0) return;
  const auto formatted =
      formatRecordingPose(r.captureNs, r.targets[0].measured, state.recordLine.data(), state.recordLine.size(), n);
  recordLine(formatted, n);
}

/// Opens --record's file and writes its header; false (logged) when it cannot be created.
bool openRecording(const char* path) {
  state.record = std::fopen(path, "w");
  if (state.record == nullptr) {
    logf(hal::LogLevel::kError, "--record %s: cannot create (%s)", path, std::strerror(errno));
    return false;
  }
  std::size_t n = 0;
  const auto formatted = formatRecordingHeader(state.loop.imuLinkDelayNs, state.loop.gyro.cameraFromImu,
                                               state.recordLine.data(), state.recordLine.size(), n);
  recordLine(formatted, n);
  return true;
}

/// Prints the pose line of the frame just processed.
void printPoseLine(const FrameRecord& r) {
  state.poses.clear();
  for (std::size_t i = 0; i < r.targetCount; ++i) {
    const pose::TargetPose& m = r.targets[i].measured;
    PoseLineTarget t;
    t.pattern = m.id;
    t.R = m.R;
    t.tMm = m.tMm;
    (void)state.poses.push_back(t);  // kMaxDrawnTargets <= kMaxReportedTargets
  }
  std::size_t length = 0;
  if (!formatPoseLine(r.frameHash, r.cccs, state.poses, state.line.data(), state.line.size(), length)) return;
  state.line[length] = '\n';
  std::fwrite(state.line.data(), 1, length + 1, stdout);
  std::fflush(stdout);
}

void afterFrame(hal::Board& board, const FrameRecord& r, Counters& n) {
  if (n.stalled) logf(hal::LogLevel::kInfo, "camera %s: frames again", state.config.board.camera.device.data());
  n.stalled = false;
  n.timeoutsAtFrame = board.platform().camera.stats().timeouts;
  ++n.captured;
  n.imuBytes += r.imuBytes;
  if (r.targetCount > 0) ++n.registered;
  if (r.status == TrackStatus::kDeadReckoning) ++n.deadReckoned;
  printPoseLine(r);
  recordFrame(r);
  if (int(r.ledHigh) != n.led) {
    n.led = int(r.ledHigh);
    logf(hal::LogLevel::kInfo, "led %d frame=%llu", n.led, (unsigned long long)n.captured);
  }
  const uint32_t every = state.config.statsEveryFrames;
  if (every != 0 && n.captured % every == 0) logStats(board, n, "stats");
}

int run(const Options& opt) {
  if (opt.record != nullptr && !openRecording(opt.record)) return kExitUsage;
  installSignals();
  hal::Board& board = hal::configureBoard(state.config.board, logLine);
  if (!startCamera(board)) {
    if (gStop == 0) return kExitNoCamera;
    logStats(board, Counters{}, "final");  // stopped while waiting for the camera: still a clean stop
    return kExitOk;
  }
  if (const auto s = frameLoop.init(board.platform(), state.loop); !s) {
    logf(hal::LogLevel::kError, "frame loop init failed (%s)",
         s.error() == FrameLoopError::kBadConfig ? "configuration" : "device open");
    frameLoop.shutdown();
    return s.error() == FrameLoopError::kBadConfig ? kExitUsage : kExitFatal;
  }
  logf(hal::LogLevel::kInfo, "running: camera %s %dx%d at %d fps", state.config.board.camera.device.data(),
       state.camera.width, state.camera.height, state.config.board.camera.fps);
  Counters n;
  while (gStop == 0 && (opt.maxFrames == 0 || n.captured < opt.maxFrames)) {
    const Status<FrameLoopError> s = frameLoop.step();
    board.service();
    if (s || s.error() == FrameLoopError::kDisplay) {
      afterFrame(board, frameLoop.last(), n);
    } else if (s.error() == FrameLoopError::kEndOfStream) {
      break;
    } else if (gStop == 0) {
      noFrame(board, n);  // kCamera: a timeout, or a lost device that the camera reports and reopens itself
    }
  }
  logStats(board, n, "final");
  frameLoop.shutdown();
  if (state.record != nullptr && std::fclose(state.record) != 0 && !state.recordFailed)
    logf(hal::LogLevel::kError, "--record: close failed (%s)", std::strerror(errno));
  return kExitOk;
}

int runMain(int argc, char** argv) {
  Options opt;
  if (const int rc = parseArgs(argc, argv, opt); rc != 0) return rc < 0 ? kExitOk : rc;
  if (const int rc = loadConfig(opt.config); rc != 0) return rc;
  if (opt.checkOnly) return kExitOk;
  return run(opt);
}

}  // namespace
}  // namespace arreg::app

int main(int argc, char** argv) { return arreg::app::runMain(argc, argv); }
