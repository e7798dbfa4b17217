#pragma once
/// @file gpiod_line.hpp
/// hal::GpioOutput and hal::GpioInput over libgpiod 1.6 (v1 API, GPIO character device), consumer label "arreg".
/// Lines are found by chip and offset (gpiod_chip_open_lookup accepts "gpiochip0", "/dev/gpiochip0" or "0") or by
/// line name over all chips (gpiod_line_find).
///
/// Lifecycle: configure() at init; open() requests the line (errors: kChipAbsent when the chip or the named line
/// does not exist, kLineBusy when another consumer holds it, kIo otherwise, errno in lastErrno()); set() / get() /
/// waitEdge() after a successful open() (kNotOpen before); close() releases line and chip. libgpiod allocates in
/// open() only; set(), get() and waitEdge() do not.
#include <cstdint>

#include "hal/board.hpp"
#include "hal/gpio.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace arreg::hal::linux_backend {

/// "libgpiod <version>" of the linked library, for the log.
const char* gpiodVersion();

/// A requested line: what output and input share.
class GpiodLine {
 public:
  void configure(const GpioLineSpec& spec) { spec_ = spec; }
  /// Chip (or name) and offset, for messages: "gpiochip0 line 1" or "line \"imu-drdy\"".
  const char* describe(char* buf, std::size_t capacity) const;
  int lastErrno() const { return lastErrno_; }
  bool isOpen() const { return line_ != nullptr; }

 protected:
  enum class Direction : uint8_t { kOutput, kBothEdges };
  Status<GpioError> request(Direction d);
  void releaseLine();
  Status<GpioError> failIo(int err);

  GpioLineSpec spec_{};
  gpiod_chip* chip_ = nullptr;
  gpiod_line* line_ = nullptr;
  int lastErrno_ = 0;
};

class GpiodOutput final : public GpioOutput, public GpiodLine {
 public:
  ~GpiodOutput() override { close(); }
  Status<GpioError> open() override { return request(Direction::kOutput); }
  Status<GpioError> set(bool high) override;
  /// The line's value as the chip reports it (an output reads back what was set). Not a frame-loop call.
  Result<bool, GpioError> readBack();
  void close() override { releaseLine(); }
};

class GpiodInput final : public GpioInput, public GpiodLine {
 public:
  ~GpiodInput() override { close(); }
  Status<GpioError> open() override { return request(Direction::kBothEdges); }
  Result<bool, GpioError> get() override;
  Result<GpioEdge, GpioError> waitEdge(uint32_t timeoutMs) override;
  void close() override { releaseLine(); }
};

}  // namespace arreg::hal::linux_backend
