#pragma once
/// @file recording_line.hpp
/// The lines of a camera-IMU calibration recording (docs/imu_calibration.md), the input of `arreg calibrate-imu`,
/// written by `arreg-fw --record FILE` on the board and `arreg-session --record FILE` in the simulation, byte for
/// byte alike: a header with the firmware's IMU configuration, then per frame the raw IMU samples the frame loop
/// decoded and, when a target was posed, the first target's measured rotation at capture time:
///   {"recording":{"imu_link_delay_us":<us, 3 decimals>,"camera_from_imu":[[..],[..],[..]]}}
///   {"imu":{"arrival_ns":<ns>,"sample_time_fine":<ticks>,"gyro":[wx,wy,wz]}}       rad/s, IMU axes
///   {"frame_ns":<ns>,"pattern":"A","R":[r00,r01,r02,r10,r11,r12,r20,r21,r22]}
/// Numbers as text_writer.hpp prints them, 9 decimals. Allowed in the frame loop: no allocation.
#include <array>
#include <cstddef>
#include <cstdint>

#include "app/text_writer.hpp"
#include "core/fixed.hpp"
#include "core/result.hpp"
#include "imu/imu_parser.hpp"
#include "pose/pose_estimator.hpp"

namespace arreg::app {

/// Bytes of the longest line (the header: 12 numbers of at most 22 characters and 80 of text).
inline constexpr std::size_t kRecordingLineBytes = 512;

/// Each line with its newline into buf[0..capacity), `length` its bytes.
[[nodiscard]] Status<FormatError> formatRecordingHeader(uint64_t imuLinkDelayNs,
                                                        const std::array<std::array<Q32, 3>, 3>& cameraFromImu,
                                                        char* buf, std::size_t capacity, std::size_t& length);
[[nodiscard]] Status<FormatError> formatRecordingSample(const imu::ImuSample& s, char* buf, std::size_t capacity,
                                                        std::size_t& length);
[[nodiscard]] Status<FormatError> formatRecordingPose(uint64_t captureNs, const pose::TargetPose& p, char* buf,
                                                      std::size_t capacity, std::size_t& length);

}  // namespace arreg::app
