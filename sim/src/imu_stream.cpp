#include "sim/imu_stream.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/imu_model.hpp"
#include "sim/imu_session.hpp"
#include "sim/rng.hpp"

namespace arreg::sim {

ImuStreamGenerator::ImuStreamGenerator(const Trajectory& head, const ImuSpec& spec, std::uint64_t seed,
                                       double durationS) {
  if (durationS < 0) durationS = (head.keyframes().empty() ? 0.0 : head.keyframes().back().tS) + 1.0;
  ImuModel model(mtiConfig(spec, seed), headImuTrajectory(head, imuMount(spec)));
  const double rate = model.config().outputRateHz;
  Rng jitter(seed ^ 0x6c696e6bull);  // "link": the transfer times are their own stream
  std::uint64_t lastArrivalNs = 0;
  for (std::size_t k = 0; double(k) / rate < durationS; ++k) {
    const ImuPacket p = model.nextPacket();
    offsets_.push_back(bytes_.size());
    const double transferUs = spec.linkDelayUs + spec.timingJitterUs * std::abs(jitter.normal());
    const std::uint64_t arrivalNs = std::uint64_t(std::llround(p.measurement.timeS * 1e9 + transferUs * 1e3));
    lastArrivalNs = std::max(lastArrivalNs, arrivalNs);  // a serial line delivers in order
    timesNs_.push_back(lastArrivalNs);
    bytes_.insert(bytes_.end(), p.bytes.begin(), p.bytes.end());
  }
  offsets_.push_back(bytes_.size());
}

void ImuStreamGenerator::reset() { emitted_ = 0; }

std::size_t ImuStreamGenerator::generate(std::uint64_t untilNs, std::uint8_t* out, std::size_t capacity) {
  std::size_t written = 0;
  while (emitted_ < timesNs_.size() && timesNs_[emitted_] <= untilNs) {
    const std::size_t n = offsets_[emitted_ + 1] - offsets_[emitted_];
    if (written + n > capacity) break;
    std::memcpy(out + written, bytes_.data() + offsets_[emitted_], n);
    written += n;
    ++emitted_;
  }
  return written;
}

}  // namespace arreg::sim
