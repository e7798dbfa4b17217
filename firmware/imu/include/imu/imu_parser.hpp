#pragma once
/// @file imu_parser.hpp
/// A pure, byte-fed parser of the Xsens Xbus protocol (see xbus.hpp for the protocol, documents and citations):
/// bytes in, `ImuSample`s out. No I/O, no allocation, no floating point.
///
/// Lifecycle: construct (statically), `init()` once with the output configuration the device was given (it fixes
/// the length table), then `feed()` from the frame loop with whatever the link returned, and `notifyGap()` whenever
/// the link reports lost bytes (an overrun). `init()` may be called again to reconfigure; it clears the buffer and
/// the statistics.
///
/// Framing rules (PX4 / ArduPilot style, STYLE.md):
/// - sync on the preamble 0xFA; the payload length of each message id comes from a table built in init(), and the
///   LEN byte on the wire is only compared with it, never used to size anything;
/// - a candidate is rejected as soon as a header byte is wrong (bus id, unknown message id, length mismatch), or
///   when complete with a bad checksum or a bad MTData2 data item; after ANY rejection the search resumes one byte
///   after the rejected preamble, so a real message hidden behind a false preamble is still found;
/// - every rejection reason has its own counter; every byte fed is accounted for exactly once (ImuParserStats).
///
/// Checksum strength: the Xbus checksum is an 8-bit sum, so a frame with a valid header and random content passes
/// it with probability 1/256; every MTData2 candidate must additionally carry exactly the configured data
/// identifiers with their sizes, which random bytes match with probability 2^-24 per item.
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/fixed.hpp"
#include "core/limits.hpp"
#include "core/result.hpp"
#include "core/static_vector.hpp"
#include "imu/xbus.hpp"

namespace arreg::imu {

/// One inertial sample, in the sensor frame S of the device (the frame printed on the MTi housing).
struct ImuSample {
  /// hal::Clock time, ns, of the feed() call that delivered the last byte of the message.
  uint64_t arrivalNs = 0;
  /// XDI_PacketCounter: +1 per message, wraps at 2^16 ([UM] §4.12.1). Valid when kHasPacketCounter is set.
  uint16_t packetCounter = 0;
  /// XDI_SampleTimeFine: device sample time in 10 kHz ticks, wraps at 2^32 ([UM] §4.12.3).
  uint32_t sampleTimeFine = 0;
  /// XDI_StatusWord flags, when configured.
  uint32_t statusWord = 0;
  /// XDI_RateOfTurn: angular rate of S relative to inertial space, expressed in S, rad/s, Q32.
  std::array<Q32, 3> rateRadPerS{};
  /// XDI_Acceleration: specific force (includes the reaction to gravity: +g along the up axis at rest), in S,
  /// m/s^2, Q32.
  std::array<Q32, 3> specificForceMps2{};
  /// Which optional fields the message carried (kHas*).
  uint8_t fields = 0;

  static constexpr uint8_t kHasPacketCounter = 1;
  static constexpr uint8_t kHasSampleTimeFine = 2;
  static constexpr uint8_t kHasStatusWord = 4;
};

/// What the device was configured to send in MTData2 (SetOutputConfiguration, [UM] §5.3.3), all items at one
/// output rate, so every MTData2 message carries exactly these items. Acceleration and rate of turn are mandatory.
struct XbusOutputConfig {
  xbus::Precision accelerationPrecision = xbus::Precision::kFp1632;
  xbus::Precision rateOfTurnPrecision = xbus::Precision::kFp1632;
  bool packetCounter = true;
  bool sampleTimeFine = true;
  bool statusWord = false;
  /// A message whose first byte is older than this when more bytes arrive is abandoned as truncated; 0 disables.
  /// A UART never pauses inside a message, so tens of milliseconds is safe whatever the polling period.
  uint64_t frameTimeoutNs = 0;
  /// Plausibility limits, Q32: a component with a larger magnitude is a kBadDataItem; zero disables. The device
  /// saturates at its range, so a little above the range (e.g. 1.25 x) can only be a corrupted message that
  /// passed the 8-bit checksum; this catches most of those, as the shifted bytes land far outside the range.
  Q32 rateLimitRadPerS{};
  Q32 specificForceLimitMps2{};
};

/// MTData2 payload bytes for `cfg`: the entry of the length table for MID 0x36.
constexpr std::size_t mtData2PayloadBytes(const XbusOutputConfig& cfg) {
  std::size_t n = 2 * xbus::kItemHeaderBytes + 3 * xbus::realBytes(cfg.accelerationPrecision) +
                  3 * xbus::realBytes(cfg.rateOfTurnPrecision);
  if (cfg.packetCounter) n += xbus::kItemHeaderBytes + xbus::kPacketCounterBytes;
  if (cfg.sampleTimeFine) n += xbus::kItemHeaderBytes + xbus::kSampleTimeFineBytes;
  if (cfg.statusWord) n += xbus::kItemHeaderBytes + xbus::kStatusWordBytes;
  return n;
}
// The [EX] message (counter, SampleTimeFine, Float32 acceleration and rate of turn, status word) has LEN 0x31.
static_assert(mtData2PayloadBytes({xbus::Precision::kFloat32, xbus::Precision::kFloat32, true, true, true}) == 0x31);
// The largest configuration must fit a standard message and the parser buffer.
static_assert(mtData2PayloadBytes({xbus::Precision::kFloat64, xbus::Precision::kFloat64, true, true, true}) <=
              limits::kXbusMaxPayloadBytes);

/// Why a candidate message was rejected; each has its own counter.
enum class ImuReject : uint8_t {
  kBadBusId,        ///< BID is not 0xFF
  kUnknownId,       ///< MID not in the length table
  kLengthMismatch,  ///< LEN differs from the table (including the extended-length escape 0xFF)
  kBadChecksum,     ///< sum of BID..CS is not 0 mod 256
  kTruncated,       ///< the link lost bytes (notifyGap) or the frame timed out before it was complete
  kBadDataItem,     ///< MTData2 item with an unexpected identifier, size or duplicate, a NaN/infinite real, or a
                    ///< value beyond Q32 or the configured plausibility limit
  kCount
};
inline constexpr std::size_t kImuRejectCount = std::size_t(ImuReject::kCount);

enum class ImuError : uint8_t {
  kBadConfig,   ///< init(): the configuration does not fit a standard message
  kOutputFull,  ///< feed(): `out` was full; the sample was decoded, counted in samplesDropped, and not stored
};

struct ImuParserStats {
  uint64_t bytesFed = 0;       ///< every byte given to feed()
  uint64_t bytesAccepted = 0;  ///< bytes of accepted messages (any known MID)
  uint64_t bytesSkipped = 0;   ///< non-preamble bytes passed over while searching for a preamble
  uint64_t bytesRejected = 0;  ///< rejected preambles (one per rejection) and bytes flushed by notifyGap()
  uint32_t messagesAccepted = 0;
  uint32_t samples = 0;          ///< MTData2 messages decoded into a sample
  uint32_t samplesDropped = 0;   ///< of those, not stored because `out` was full
  uint32_t controlMessages = 0;  ///< accepted WakeUp / acknowledgement / Error messages
  uint32_t deviceErrors = 0;     ///< accepted Error messages; the last code is in lastDeviceError
  uint8_t lastDeviceError = 0;
  std::array<uint32_t, kImuRejectCount> rejected{};

  uint32_t rejectedFor(ImuReject r) const { return rejected[std::size_t(r)]; }
};

class ImuParser {
 public:
  /// Builds the length table for `cfg` and clears buffer and statistics. Not for the frame loop (init only).
  [[nodiscard]] Status<ImuError> init(const XbusOutputConfig& cfg);

  /// Consumes `n` bytes that arrived at `arrivalNs`; appends one sample per accepted MTData2 message to `out`.
  /// Every byte is consumed (buffered or accounted); returns kOutputFull if any sample could not be stored.
  /// Allowed in the frame loop: bounded time (O(n * kXbusMaxFrameBytes) worst case), no allocation.
  [[nodiscard]] Status<ImuError> feed(const uint8_t* bytes, std::size_t n, uint64_t arrivalNs, IVector<ImuSample>& out);

  /// The link lost bytes after the last feed(): a message in progress cannot be completed; the buffered bytes are
  /// dropped and, if they held a candidate, counted once as kTruncated.
  void notifyGap();

  const ImuParserStats& stats() const { return stats_; }
  /// Bytes held for a message not yet complete (always < limits::kXbusMaxFrameBytes between calls).
  std::size_t bufferedBytes() const { return size_ - head_; }

 private:
  enum class Verdict : uint8_t { kNeedMore, kAccept, kReject };
  struct Examined {
    Verdict verdict;
    ImuReject reason;
    std::size_t frameBytes;
  };
  struct LengthEntry {
    uint8_t mid;
    uint8_t payloadBytes;
  };

  Status<ImuError> scan(IVector<ImuSample>& out);
  void expireStale(uint64_t nowNs, IVector<ImuSample>& out, bool& full);
  Examined examine(const uint8_t* frame, std::size_t avail) const;
  const LengthEntry* lookup(uint8_t mid) const;
  bool decodeMtData2(const uint8_t* payload, std::size_t len, ImuSample& sample) const;
  bool decodeItem(uint16_t did, const uint8_t* data, std::size_t size, ImuSample& sample, uint8_t& seen) const;
  Status<ImuError> accept(const uint8_t* frame, std::size_t frameBytes, IVector<ImuSample>& out);
  void reject(ImuReject reason);
  void compact();

  static constexpr std::size_t kTableEntries = 5;
  XbusOutputConfig cfg_{};
  std::array<LengthEntry, kTableEntries> table_{};
  std::array<uint8_t, limits::kXbusMaxFrameBytes> buf_{};
  /// arrivalNs of each buffered byte, so a message completed by a rescan still gets its own last byte's time.
  std::array<uint64_t, limits::kXbusMaxFrameBytes> arrivalNs_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  ImuParserStats stats_{};
};

}  // namespace arreg::imu
