#pragma once
/// @file imu_link.hpp
/// The serial byte stream from the gyro/accelerometer. The protocol parser (firmware/imu) is separate and pure.
#include <cstddef>
#include <cstdint>

#include "core/result.hpp"

namespace arreg::hal {

struct ImuLinkStats {
  uint64_t bytesRead = 0;
  /// Bytes lost because the receive ring was full (or the driver reported an overrun). A gap in the stream is
  /// counted when every byte before it has been returned by read(), so a change after a read() means the lost
  /// bytes came after the bytes that read() returned.
  uint32_t overruns = 0;
};

enum class ImuLinkError : uint8_t { kNotOpen, kIo, kDeviceLost };

/// Lifecycle: open() once at init (a termios port on the board, a modelled IMU in the simulation); then read() from
/// the frame loop; close() at shutdown. read() never blocks and never allocates.
class ImuLink {
 public:
  virtual ~ImuLink() = default;
  virtual Status<ImuLinkError> open() = 0;
  /// Copies up to `capacity` pending bytes into `dst`; returns how many (0 when nothing is pending).
  /// `arrivalNs` receives the hal::Clock time at which the bytes were taken from the port.
  virtual Result<std::size_t, ImuLinkError> read(uint8_t* dst, std::size_t capacity, uint64_t& arrivalNs) = 0;
  virtual void close() = 0;
  virtual ImuLinkStats stats() const = 0;
};

}  // namespace arreg::hal
