#pragma once
/// @file imu_clock.hpp
/// Puts each IMU sample on the frame clock. With the device's sample counter (Xsens SampleTimeFine, 10 kHz ticks,
/// unwrapped across its 2^32 wrap) the sample time is device time + offset, the offset being the smallest
/// arrival - device time seen so far (the sample that reached the driver fastest) less the link's configured
/// transfer delay: a constant camera-IMU clock offset, robust to late reads. Without the counter it is the
/// driver's arrival time less that delay. Integer arithmetic; frame-loop calls; no allocation.
#include <cstdint>

#include "imu/imu_parser.hpp"

namespace arreg::fusion {

class ImuClock {
 public:
  /// `linkDelayNs`: the time one message takes from the sensor to the driver (its bytes at the baud rate plus the
  /// sensor's output latency), from the configuration.
  void configure(uint64_t linkDelayNs) {
    linkDelayNs_ = linkDelayNs;
    reset();
  }
  void reset() {
    haveDevice_ = false;
    haveOffset_ = false;
  }
  /// The sample's time on the frame clock, ns.
  uint64_t sampleTimeNs(const imu::ImuSample& s);
  /// The estimated offset, frame clock minus device clock, ns (0 before a counted sample).
  int64_t offsetNs() const { return haveOffset_ ? offsetNs_ - int64_t(linkDelayNs_) : 0; }

 private:
  uint64_t linkDelayNs_ = 0;
  bool haveDevice_ = false, haveOffset_ = false;
  uint32_t lastTicks_ = 0;
  uint64_t deviceTicks_ = 0;  ///< unwrapped SampleTimeFine
  int64_t offsetNs_ = 0;      ///< min(arrival - device time)
};

}  // namespace arreg::fusion
