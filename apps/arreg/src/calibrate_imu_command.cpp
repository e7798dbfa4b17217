// `arreg calibrate-imu` (cli/calibrate_imu_command.hpp): options, the recording, the estimate, the output.
#include "cli/calibrate_imu_command.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cli/calibrate_imu.hpp"
#include "cli/imu_recording.hpp"
#include "cli_args/cli_args.hpp"

namespace arreg::cli {

const char kCalibrateImuUsage[] =
    "usage: arreg calibrate-imu [--link-delay-us US] [--min-speed-dps D] [--max-shift-ms M] [--out FILE]\n"
    "                           RECORDING.jsonl\n"
    "Estimates the camera-IMU rotation and clock offset from a recording (arreg-session --record; format in\n"
    "docs/imu_calibration.md) and prints the configuration keys as JSON (stdout, or --out FILE):\n"
    "  {\"camera_from_imu\": [[...], [...], [...]], \"imu_link_delay_us\": N, \"calibration\": {figures}}\n"
    "  --link-delay-us  the link delay the samples are timed with (default: the recording's, else 0)\n"
    "  --min-speed-dps  frame pairs slower than this do not enter the rotation (10)\n"
    "  --max-shift-ms   the clock shift is searched within +-M ms (100)\n"
    "Exit status: 0 ok, 1 some recording line was bad (reported as FILE:LINE and skipped) or the calibration\n"
    "failed, 2 usage error or an unreadable recording.\n";

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = cli_args::kExitUsage;
constexpr const char kProgram[] = "arreg: calibrate-imu";

struct CommandLine {
  ImuCalibrationOptions options;
  const char* recording = nullptr;
  const char* out = nullptr;
};

/// Parses argv; false with a message on stderr.
bool parse(int argc, char** argv, CommandLine& cl) {
  for (int i = 0; i < argc; ++i) {
    const char* a = argv[i];
    const bool more = i + 1 < argc;
    double* target = std::strcmp(a, "--link-delay-us") == 0   ? &cl.options.linkDelayUs
                     : std::strcmp(a, "--min-speed-dps") == 0 ? &cl.options.minSpeedDps
                     : std::strcmp(a, "--max-shift-ms") == 0  ? &cl.options.maxShiftMs
                                                              : nullptr;
    const bool takesValue = target != nullptr || std::strcmp(a, "--out") == 0;
    if (takesValue && !more) return cli_args::missingValue(kProgram, a);
    if (target != nullptr) {
      if (!cli_args::parseDouble(kProgram, a, argv[++i], 0.0, false, 1e9, "expected a number >= 0", *target))
        return false;
    } else if (std::strcmp(a, "--out") == 0) {
      cl.out = argv[++i];
    } else if (a[0] == '-' && a[1] != '\0') {
      std::fprintf(stderr, "%s: unknown option '%s'\n", kProgram, a);
      return false;
    } else if (cl.recording != nullptr) {
      std::fprintf(stderr, "arreg: calibrate-imu: unexpected argument '%s'\n", a);
      return false;
    } else {
      cl.recording = a;
    }
  }
  if (cl.recording != nullptr) return true;
  std::fputs("arreg: calibrate-imu: no recording given\n", stderr);
  return false;
}

void printFigures(const ImuCalibration& c) {
  const Eigen::Matrix3d& R = c.cameraFromImu;
  std::fprintf(
      stderr,
      "arreg: calibrate-imu: camera_from_imu ypr [%.3f, %.3f, %.3f] deg\n"
      "  [[%.6f, %.6f, %.6f], [%.6f, %.6f, %.6f], [%.6f, %.6f, %.6f]]\n"
      "  time shift %.1f us: imu_link_delay_us %.1f -> %.1f; clock offset %.1f us\n"
      "  gyro bias [%.3f, %.3f, %.3f] deg/s; residual RMS %.2f deg/s; pairs %d (%d above the speed threshold)\n",
      c.yprDeg.x(), c.yprDeg.y(), c.yprDeg.z(), R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
      R(2, 2), c.shiftUs, c.configuredLinkDelayUs, c.linkDelayUs, c.clockOffsetUs, c.gyroBiasDps.x(), c.gyroBiasDps.y(),
      c.gyroBiasDps.z(), c.residualRmsDps, c.pairs, c.rotationPairs);
  if (c.linkDelayUs < 0.0)
    std::fputs("arreg: calibrate-imu: warning: the corrected link delay is negative; 0 written\n", stderr);
}

bool writeJson(const char* path, const std::string& json) {
  std::FILE* f = path != nullptr ? std::fopen(path, "w") : stdout;
  if (f == nullptr) {
    std::fprintf(stderr, "arreg: calibrate-imu: %s: cannot create\n", path);
    return false;
  }
  const bool ok = std::fputs(json.c_str(), f) >= 0 && std::fflush(f) == 0;
  if (path != nullptr && std::fclose(f) != 0) return false;
  if (!ok) std::fprintf(stderr, "arreg: calibrate-imu: error writing %s\n", path != nullptr ? path : "stdout");
  return ok;
}

}  // namespace

int calibrateImuCommand(int argc, char** argv) {
  CommandLine cl;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(kCalibrateImuUsage, stdout);
      return kExitOk;
    }
  }
  if (!parse(argc, argv, cl)) {
    std::fputs("try arreg calibrate-imu --help\n", stderr);
    return kExitUsage;
  }
  ImuRecording rec;
  std::vector<std::string> errors;
  const bool opened = readImuRecording(cl.recording, rec, errors);
  for (const std::string& e : errors) std::fprintf(stderr, "arreg: calibrate-imu: %s\n", e.c_str());
  if (!opened) return kExitUsage;
  ImuCalibration c;
  std::string error;
  if (!calibrateImu(rec, cl.options, c, error)) {
    std::fprintf(stderr, "arreg: calibrate-imu: %s: %s\n", cl.recording, error.c_str());
    return kExitBadInput;
  }
  printFigures(c);
  if (!writeJson(cl.out, calibrationJson(c))) return kExitBadInput;
  if (!errors.empty())
    std::fprintf(stderr, "arreg: calibrate-imu: %s: %zu bad lines skipped\n", cl.recording, errors.size());
  return errors.empty() ? kExitOk : kExitBadInput;
}

}  // namespace arreg::cli
