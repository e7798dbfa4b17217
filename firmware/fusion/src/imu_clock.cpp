#include "fusion/imu_clock.hpp"

namespace arreg::fusion {

namespace {
constexpr uint64_t kNsPerTick = 100000;  // SampleTimeFine counts 10 kHz ticks
}  // namespace

uint64_t ImuClock::sampleTimeNs(const imu::ImuSample& s) {
  if ((s.fields & imu::ImuSample::kHasSampleTimeFine) == 0)
    return s.arrivalNs > linkDelayNs_ ? s.arrivalNs - linkDelayNs_ : 0;
  // unwrap: the counter advances by less than 2^31 ticks (2.5 days) between two samples
  deviceTicks_ = haveDevice_ ? deviceTicks_ + uint32_t(s.sampleTimeFine - lastTicks_) : s.sampleTimeFine;
  lastTicks_ = s.sampleTimeFine;
  haveDevice_ = true;
  const int64_t deviceNs = int64_t(deviceTicks_ * kNsPerTick);
  const int64_t seen = int64_t(s.arrivalNs) - deviceNs;
  if (!haveOffset_ || seen < offsetNs_) offsetNs_ = seen;
  haveOffset_ = true;
  const int64_t t = deviceNs + offsetNs();
  return t > 0 ? uint64_t(t) : 0;
}

}  // namespace arreg::fusion
