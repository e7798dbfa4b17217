#pragma once
/// @file serial_link.hpp
/// hal::ImuLink over a termios serial port: raw 8N1, no flow control, the configured baud rate, non-blocking
/// reads into a fixed receive ring.
///
/// Lifecycle: configure() at init; open() opens and configures the port (kNotOpen if it cannot be opened, kIo if it
/// is not a tty or the rate is refused); read() pumps the port into the ring and copies out of it; close().
/// A hung-up or vanished port (POLLHUP/POLLERR, EIO, ENODEV) is closed and reported as kDeviceLost once; later
/// read() calls reopen it every retryPeriodMs. read() and pump() never block and never allocate.
///
/// Overruns: bytes that arrive while the ring is full are read from the port and discarded (the oldest bytes are
/// kept: the parser is mid-message on them). The gap is placed in the stream: read() stops at it, and the discarded
/// bytes are added to stats().overruns once every byte before the gap has been handed out, so a caller that checks
/// the counter after each read() knows the gap follows the bytes it just got (the frame loop then tells the parser).
/// One gap is placed at a time; drops while one is pending join it. Where the driver supports TIOCGICOUNT its
/// hardware and buffer overrun counts are added as well (their position in the stream is not known).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/static_vector.hpp"
#include "hal/board.hpp"
#include "hal/imu_link.hpp"

namespace arreg::hal::linux_backend {

/// Receive ring: 32 KiB is 2.8 s at 115200 baud (11.5 bytes/ms): the frame loop drains it every frame, so only a
/// stall of the whole program that long loses bytes (4 KiB, 350 ms, lost bytes in TCG guests on a loaded host).
inline constexpr std::size_t kSerialRingBytes = 32768;

/// True when `baud` maps to a termios Bxxx constant here (9600 .. 4000000, the standard rates).
bool serialBaudSupported(uint32_t baud);

class SerialLink final : public ImuLink {
 public:
  SerialLink() = default;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
  ~SerialLink() override { close(); }

  void configure(const char* path, uint32_t baud, uint32_t retryPeriodMs);
  Status<ImuLinkError> open() override;
  Result<std::size_t, ImuLinkError> read(uint8_t* dst, std::size_t capacity, uint64_t& arrivalNs) override;
  void close() override;
  ImuLinkStats stats() const override { return stats_; }

  /// Moves pending port bytes into the ring (frame-loop call). kDeviceLost when the port went away just now.
  Status<ImuLinkError> pump();
  std::size_t buffered() const { return ring_.size(); }
  bool isOpen() const { return fd_ >= 0; }
  uint32_t reopens() const { return reopens_; }
  int lastErrno() const { return lastErrno_; }

 private:
  Status<ImuLinkError> lose(int err);
  void readIcount();

  std::array<char, kDevicePathBytes> path_{};
  uint32_t baud_ = 115200;
  uint32_t retryPeriodMs_ = 1000;
  int fd_ = -1;
  bool wanted_ = false;  ///< open() was called and close() was not: a lost port is reopened
  uint64_t retryAtNs_ = 0;
  RingBuffer<uint8_t, kSerialRingBytes> ring_;
  std::size_t gapAt_ = 0;  ///< ring bytes before the pending gap (valid when gapBytes_ > 0)
  uint32_t gapBytes_ = 0;  ///< bytes discarded at the pending gap, not yet in stats_.overruns
  ImuLinkStats stats_{};
  uint32_t reopens_ = 0;
  bool haveIcount_ = false;
  uint32_t lastHwOverruns_ = 0;
  int lastErrno_ = 0;
};

}  // namespace arreg::hal::linux_backend
