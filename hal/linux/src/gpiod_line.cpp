#include "hal/linux/gpiod_line.hpp"

#include <errno.h>
#include <gpiod.h>
#include <stdio.h>
#include <time.h>

namespace arreg::hal::linux_backend {
namespace {

constexpr const char* kConsumer = "arreg";

GpioError fromErrno(int err) {
  switch (err) {
    case ENOENT:
    case ENODEV:
    case ENXIO: return GpioError::kChipAbsent;
    case EBUSY: return GpioError::kLineBusy;
    default: return GpioError::kIo;
  }
}

}  // namespace

const char* gpiodVersion() { return gpiod_version_string(); }

const char* GpiodLine::describe(char* buf, std::size_t capacity) const {
  if (spec_.name[0] != '\0') (void)snprintf(buf, capacity, "line \"%s\"", spec_.name.data());
  else (void)snprintf(buf, capacity, "%s line %d", spec_.chip.data(), spec_.line);
  return buf;
}

Status<GpioError> GpiodLine::failIo(int err) {
  lastErrno_ = err;
  releaseLine();
  return fromErrno(err);
}

Status<GpioError> GpiodLine::request(Direction d) {
  if (line_ != nullptr) return Status<GpioError>::ok();
  errno = 0;
  if (spec_.name[0] != '\0') {
    line_ = gpiod_line_find(spec_.name.data());  // opens the chip that has it
    if (line_ == nullptr) return failIo(errno != 0 ? errno : ENOENT);
    chip_ = gpiod_line_get_chip(line_);
  } else {
    chip_ = gpiod_chip_open_lookup(spec_.chip.data());
    if (chip_ == nullptr) return failIo(errno != 0 ? errno : ENOENT);
    line_ = gpiod_chip_get_line(chip_, unsigned(spec_.line));
    if (line_ == nullptr) return failIo(errno != 0 ? errno : EINVAL);  // offset beyond the chip's lines
  }
  const int r = d == Direction::kOutput ? gpiod_line_request_output(line_, kConsumer, 0)
                                        : gpiod_line_request_both_edges_events(line_, kConsumer);
  if (r != 0) return failIo(errno != 0 ? errno : EIO);
  lastErrno_ = 0;
  return Status<GpioError>::ok();
}

void GpiodLine::releaseLine() {
  if (line_ != nullptr && gpiod_line_is_requested(line_)) gpiod_line_release(line_);
  line_ = nullptr;
  if (chip_ != nullptr) gpiod_chip_close(chip_);  // also frees the line objects of this chip
  chip_ = nullptr;
}

Status<GpioError> GpiodOutput::set(bool high) {
  if (line_ == nullptr) return GpioError::kNotOpen;
  if (gpiod_line_set_value(line_, high ? 1 : 0) != 0) return failIo(errno);
  return Status<GpioError>::ok();
}

Result<bool, GpioError> GpiodOutput::readBack() {
  if (line_ == nullptr) return GpioError::kNotOpen;
  const int v = gpiod_line_get_value(line_);
  if (v < 0) return failIo(errno).error();
  return v != 0;
}

Result<bool, GpioError> GpiodInput::get() {
  if (line_ == nullptr) return GpioError::kNotOpen;
  const int v = gpiod_line_get_value(line_);
  if (v < 0) return failIo(errno).error();
  return v != 0;
}

Result<GpioEdge, GpioError> GpiodInput::waitEdge(uint32_t timeoutMs) {
  if (line_ == nullptr) return GpioError::kNotOpen;
  const timespec ts{time_t(timeoutMs / 1000), long(timeoutMs % 1000) * 1000000L};
  const int r = gpiod_line_event_wait(line_, &ts);
  if (r == 0) return GpioError::kTimeout;
  if (r < 0) return errno == EINTR ? Result<GpioEdge, GpioError>(GpioError::kTimeout) : failIo(errno).error();
  gpiod_line_event ev{};
  if (gpiod_line_event_read(line_, &ev) != 0) return failIo(errno).error();
  GpioEdge e;
  e.rising = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
  // The v1 uAPI stamps events with CLOCK_MONOTONIC since Linux 5.7 (the hal::Clock time base on the board).
  e.timestampNs = uint64_t(ev.ts.tv_sec) * 1000000000u + uint64_t(ev.ts.tv_nsec);
  return e;
}

}  // namespace arreg::hal::linux_backend
