#pragma once
/// @file calibrate_imu_command.hpp
/// `arreg calibrate-imu [options] RECORDING.jsonl`: cli/calibrate_imu.hpp on a recording file; the configuration
/// keys as JSON on stdout (or --out FILE), the figures on stderr. Exit: 0 ok, 1 some line of the recording was bad
/// or the calibration failed, 2 usage or an unreadable file. Kept apart from calibrate_imu.hpp so the program's
/// wiring file does not include Eigen.
namespace arreg::cli {

int calibrateImuCommand(int argc, char** argv);  ///< argv: the arguments after "calibrate-imu"
extern const char kCalibrateImuUsage[];

}  // namespace arreg::cli
