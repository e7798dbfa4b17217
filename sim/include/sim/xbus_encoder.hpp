#pragma once
/// @file xbus_encoder.hpp
/// Host-side generator of Xsens Xbus messages (what an MTi sends), for the IMU model, the HAL simulation and the
/// parser tests. Written from the documents cited in firmware/imu/include/imu/xbus.hpp ([UM] MT0605P.E §5.3.1,
/// §5.3.3, §5.7.1; [LLCP] MT0101P; [FP]), with its own constants on purpose: a round trip through the firmware
/// parser then checks two independent readings of the documents, and both are pinned to the documentation example.
#include <array>
#include <cstdint>
#include <vector>

namespace arreg::sim::xbus {

inline constexpr std::uint8_t kPreamble = 0xFA;
inline constexpr std::uint8_t kBusMaster = 0xFF;
inline constexpr std::uint8_t kMtData2 = 0x36;
inline constexpr std::uint16_t kPacketCounter = 0x1020;
inline constexpr std::uint16_t kSampleTimeFine = 0x1060;
inline constexpr std::uint16_t kAcceleration = 0x4020;
inline constexpr std::uint16_t kRateOfTurn = 0x8020;
inline constexpr std::uint16_t kStatusWord = 0xE020;

/// Format bits 0-1 of a real-valued data identifier.
enum class RealFormat : std::uint8_t { kFloat32 = 0, kFp1220 = 1, kFp1632 = 2, kFloat64 = 3 };

/// A complete message PRE BID MID LEN DATA CS for data.size() <= 254 (throws std::length_error beyond).
std::vector<std::uint8_t> message(std::uint8_t mid, const std::vector<std::uint8_t>& data,
                                  std::uint8_t bid = kBusMaster);

/// Appends one MTData2 packet (DID, Size, data) to `payload`.
void appendItem(std::vector<std::uint8_t>& payload, std::uint16_t did, const std::vector<std::uint8_t>& data);

/// Big-endian bytes of one real in `format`. Fixed-point formats round to nearest and saturate at their range
/// (12.20: +-2048, 16.32: +-32768), as a device clamps its output; floats are IEEE 754.
std::vector<std::uint8_t> encodeReal(double value, RealFormat format);

/// What one MTData2 message carries; items are written in identifier order, as the MTi does ([EX]).
struct MtData2Content {
  bool hasPacketCounter = true;
  std::uint16_t packetCounter = 0;
  bool hasSampleTimeFine = true;
  std::uint32_t sampleTimeFine = 0;          ///< 10 kHz ticks
  std::array<double, 3> accelerationMps2{};  ///< specific force, sensor frame
  RealFormat accelerationFormat = RealFormat::kFp1632;
  std::array<double, 3> rateRadPerS{};  ///< sensor frame
  RealFormat rateFormat = RealFormat::kFp1632;
  bool hasStatusWord = false;
  std::uint32_t statusWord = 0;
};

/// The MTData2 message for `content`.
std::vector<std::uint8_t> mtData2(const MtData2Content& content);

}  // namespace arreg::sim::xbus
