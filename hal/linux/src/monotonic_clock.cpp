#include "hal/linux/monotonic_clock.hpp"

#include <time.h>

#include "hal/system_clock.hpp"

namespace arreg::hal {

namespace linux_backend {

uint64_t MonotonicClock::nowNs() {
  timespec ts{};
  // CLOCK_MONOTONIC cannot fail with a valid pointer on Linux; 0 keeps the "never decreases" promise trivially
  // broken only in the impossible case.
  if (::clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;
  return uint64_t(ts.tv_sec) * 1000000000u + uint64_t(ts.tv_nsec);
}

}  // namespace linux_backend

Clock& systemClock() {
  // Statically allocated, the one instance of this backend (ArduPilot style: chosen by which library is linked).
  static linux_backend::MonotonicClock clock;
  return clock;
}

}  // namespace arreg::hal
