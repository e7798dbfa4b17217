#pragma once
/// @file xbus.hpp
/// Wire constants and layouts of the Xsens Xbus protocol, as spoken by the MTi 1-series (MTi-3 class) modules over
/// a UART. Header only, constexpr, no I/O; allowed in the frame loop.
///
/// Why Xbus: the board is belt-worn and needs a small serial IMU; the MTi 1-series is a 12 x 12 mm module with a
/// UART, its protocol is published in full, and MTData2 can carry rate of turn and acceleration in the fixed-point
/// formats 12.20 and 16.32, which map onto our Q32 without any floating point.
///
/// Documents (public), cited below by their tags:
/// - [UM]   Xsens, "MTi User Manual", document MT0605P.E:
///          §4.1.1 (MTData2 data identifiers and their hex values), §4.12.1 (packet counter), §4.12.3 (SampleTimeFine:
///          4 bytes, 0.1 ms resolution), §5.3.1 (message structure: PRE BID MID LEN DATA CS, LEN max 254, 0xFF
///          reserved, checksum), §5.3.3 (MTData2, MID 0x36: packets of 2-byte Data Identifier, 1-byte Size, data;
///          GoToConfig 0x30, GoToMeasurement 0x10), §5.7.1 (all binary data is big-endian).
/// - [LLCP] Xsens, "MT Low Level Communication Protocol Documentation", document MT0101P (rev. 2019.A): the full
///          data identifier list, the format bits of a data identifier (precision in bits 0-1: Float32 0, Fp1220 1,
///          Fp1632 2, Float64 3; coordinate system in bits 2-3), units (rad/s, m/s^2), acknowledgements (MID + 1)
///          and the Error message (0x42).
/// - [FP]   Xsens knowledge base, "An explanation of the MTi fixed point output formats": 12.20 is a signed 32-bit
///          integer scaled by 2^20; 16.32 is a signed 48-bit integer scaled by 2^32.
/// - [EX]   Movella MTi documentation, "MT low level communication protocol example": a complete MTData2 message
///          (packet counter, SampleTimeFine, acceleration, rate of turn, status word), used byte for byte in
///          tests/unit/imu_parser_test.cpp.
#include <cstddef>
#include <cstdint>

namespace arreg::imu::xbus {

// ---- Message framing ([UM] §5.3.1) -------------------------------------------------------------------------------
inline constexpr uint8_t kPreamble = 0xFA;
/// BID of every message between a host and a single MTi ("master device").
inline constexpr uint8_t kBidMaster = 0xFF;
/// LEN value that announces a 2-byte extended length; no message in the parser's length table uses it.
inline constexpr uint8_t kLenExtended = 0xFF;
/// PRE, BID, MID, LEN.
inline constexpr std::size_t kHeaderBytes = 4;
inline constexpr std::size_t kChecksumBytes = 1;
inline constexpr std::size_t kOverheadBytes = kHeaderBytes + kChecksumBytes;
/// Offsets inside a message.
inline constexpr std::size_t kOffsetBid = 1;
inline constexpr std::size_t kOffsetMid = 2;
inline constexpr std::size_t kOffsetLen = 3;
inline constexpr std::size_t kOffsetData = 4;
static_assert(kOffsetData == kHeaderBytes, "DATA follows LEN directly in a standard (non-extended) message");
static_assert(kOverheadBytes == 5, "[UM] 5.3.1: total length is five to 259 bytes for 0..254 data bytes");

// ---- Message identifiers the device sends ([UM] §5.3.3, [LLCP]) -------------------------------------------------
inline constexpr uint8_t kMidWakeUp = 0x3E;
inline constexpr uint8_t kMidGoToConfigAck = 0x31;
inline constexpr uint8_t kMidGoToMeasurementAck = 0x11;
inline constexpr uint8_t kMidError = 0x42;
inline constexpr uint8_t kMidMtData2 = 0x36;

// ---- MTData2 packets ([UM] §5.3.3): Data Identifier (2 bytes, big-endian), Size (1 byte), Size data bytes -----------
inline constexpr std::size_t kItemHeaderBytes = 3;
static_assert(kItemHeaderBytes == sizeof(uint16_t) + sizeof(uint8_t), "item header is DID(2) + Size(1)");

/// Data identifiers ([UM] §4.1.1). The low nibble of a real-valued identifier holds its format bits.
inline constexpr uint16_t kDidPacketCounter = 0x1020;   ///< uint16, +1 per message ([UM] §4.12.1)
inline constexpr uint16_t kDidSampleTimeFine = 0x1060;  ///< uint32, 10 kHz ticks ([UM] §4.12.3)
inline constexpr uint16_t kDidAcceleration = 0x4020;    ///< 3 reals, m/s^2, sensor frame, includes gravity
inline constexpr uint16_t kDidRateOfTurn = 0x8020;      ///< 3 reals, rad/s, sensor frame
inline constexpr uint16_t kDidStatusWord = 0xE020;      ///< uint32 status flags
inline constexpr uint16_t kDidPrecisionMask = 0x0003;   ///< [LLCP] format bits 0-1
inline constexpr uint16_t kDidCoordinateMask = 0x000C;  ///< [LLCP] format bits 2-3 (ENU 0, NED 4, NWU 8)
inline constexpr std::size_t kPacketCounterBytes = 2;
inline constexpr std::size_t kSampleTimeFineBytes = 4;
inline constexpr std::size_t kStatusWordBytes = 4;
/// SampleTimeFine ticks per second ([UM] §4.12.3: 0.1 ms resolution).
inline constexpr uint32_t kSampleTimeFineHz = 10000;

/// How a real number is sent ([LLCP] format bits 0-1; [FP]).
enum class Precision : uint8_t { kFloat32 = 0, kFp1220 = 1, kFp1632 = 2, kFloat64 = 3 };

/// Bytes of one real in `p`: IEEE single 4, 12.20 4, 16.32 6 (32-bit fraction then 16-bit integer part), IEEE binary64 8.
constexpr std::size_t realBytes(Precision p) {
  switch (p) {
    case Precision::kFloat32: return 4;
    case Precision::kFp1220: return 4;
    case Precision::kFp1632: return 6;
    case Precision::kFloat64: return 8;
  }
  return 0;
}
static_assert(realBytes(Precision::kFp1632) == 6, "[FP] 16.32 is 48 bits on the wire");

/// The checksum byte that makes the low byte of BID + MID + LEN + DATA + CS zero ([UM] §5.3.1).
constexpr uint8_t checksumFor(const uint8_t* bidToLastData, std::size_t n) {
  uint32_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += bidToLastData[i];
  return uint8_t(0x100 - (sum & 0xFF));
}

// ---- Explicit big-endian field reads ([UM] §5.7.1); never a cast of the buffer to a struct -----------------------
constexpr uint16_t readBe16(const uint8_t* p) { return uint16_t((uint16_t(p[0]) << 8) | p[1]); }
constexpr uint32_t readBe32(const uint8_t* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}
constexpr uint64_t readBe64(const uint8_t* p) { return (uint64_t(readBe32(p)) << 32) | readBe32(p + 4); }

}  // namespace arreg::imu::xbus
