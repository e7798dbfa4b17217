#pragma once
/// @file imu_stream.hpp
/// The modelled serial IMU of a session: an Xsens MTi 1-series on the head (sim/imu_session.hpp: sensor frame =
/// camera frame, the data sheet's range and noise, drawn bias and scale error), its samples from the scenario's
/// head trajectory, each encoded as the MTData2 message the device sends (sim/xbus_encoder.hpp: PacketCounter,
/// SampleTimeFine, Acceleration and RateOfTurn in 16.32 fixed point), so hal/sim's serial port carries the same
/// bytes the board's UART does and the firmware's parser (firmware/imu) reads both. Samples at the scenario's
/// `imu.rate_hz`, the first at t = 0; the stream is a pure function of the trajectory, the spec and the seed.
/// Timing, as an MTi's: the samples are regular on the device clock and SampleTimeFine is their true time (the
/// device clock is the session clock here); what varies is the transfer. Message k becomes readable at
/// t_k + link_delay_us + |N(0, timing_jitter_us)| (output latency and the line's buffering only add time), no
/// earlier than message k - 1 (the line is first in, first out).
/// Host only. The whole stream is made by the constructor (the encoder allocates), so generate(), called from the
/// frame loop's step through hal/sim, only copies and never allocates.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/scenario.hpp"

namespace arreg::sim {

class ImuStreamGenerator {
 public:
  /// Every sample with time < durationS (default: the head trajectory's last keyframe plus 1 s).
  ImuStreamGenerator(const Trajectory& head, const ImuSpec& spec, std::uint64_t seed, double durationS = -1.0);

  /// Writes every message whose sample time is <= untilNs and not yet emitted, as long as whole messages fit in
  /// `capacity`; returns the bytes written. Allocation free. After durationS the device is silent.
  std::size_t generate(std::uint64_t untilNs, std::uint8_t* out, std::size_t capacity);
  std::uint32_t samplesEmitted() const { return emitted_; }
  /// When each message becomes readable, ns (sample time plus transfer), in message order.
  const std::vector<std::uint64_t>& arrivalTimesNs() const { return timesNs_; }
  /// Back to the first sample (same bytes again).
  void reset();

 private:
  std::vector<std::uint8_t> bytes_;     ///< every message, back to back
  std::vector<std::size_t> offsets_;    ///< start of message k in bytes_; one more entry: the end
  std::vector<std::uint64_t> timesNs_;  ///< when message k is readable: sample time plus transfer
  std::uint32_t emitted_ = 0;
};

}  // namespace arreg::sim
