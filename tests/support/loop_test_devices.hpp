#pragma once
/// @file loop_test_devices.hpp
/// Host-test devices for running app::FrameLoop without hardware: a GPIO output that accepts everything, a
/// 640x480 two-eye display backed by vectors, and a clock that advances 1 µs per read (deterministic stage times).
#include <cstdint>
#include <vector>

#include "core/image_view.hpp"
#include "hal/clock.hpp"
#include "hal/display.hpp"
#include "hal/gpio.hpp"

namespace arreg::test {

struct NullOutput final : hal::GpioOutput {
  Status<hal::GpioError> open() override { return Status<hal::GpioError>::ok(); }
  Status<hal::GpioError> set(bool) override { return Status<hal::GpioError>::ok(); }
  void close() override {}
};

struct BufferDisplay final : hal::Display {
  std::vector<uint8_t> eyes[2] = {std::vector<uint8_t>(640 * 480), std::vector<uint8_t>(640 * 480)};
  Status<hal::DisplayError> open() override { return Status<hal::DisplayError>::ok(); }
  hal::DisplayInfo info() const override { return {640, 480}; }
  GreyView backBuffer(hal::Eye e) override { return GreyView{eyes[int(e)].data(), 640, 480, 640}; }
  Status<hal::DisplayError> present() override { return Status<hal::DisplayError>::ok(); }
  void close() override {}
};

struct StepClock final : hal::Clock {
  uint64_t t = 0;
  uint64_t nowNs() override { return t += 1000; }
};

}  // namespace arreg::test
