#pragma once
/// @file platform.hpp
/// The devices of one backend, wired in one file per backend (hal/sim/src/sim_platform.cpp,
/// hal/linux/src/linux_platform.cpp): every driver object is statically allocated there, and the backend is chosen by
/// which library is linked.
#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/display.hpp"
#include "hal/gpio.hpp"
#include "hal/imu_link.hpp"

namespace arreg::hal {

struct Platform {
  Camera& camera;
  ImuLink& imu;
  GpioOutput& statusLed;
  GpioOutput& cameraTrigger;
  Display& display;
  /// Frame time: capture timestamps, display times, GPIO edges. Virtual and deterministic in the simulation.
  Clock& clock;
  /// Stage timing only (profiling, never fed back into results). CLOCK_MONOTONIC on every backend, so the
  /// simulation's stage times are real host measurements; on the board it may be the same object as `clock`.
  Clock& profilingClock;
};

}  // namespace arreg::hal
