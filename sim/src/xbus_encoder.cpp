#include "sim/xbus_encoder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace arreg::sim::xbus {
namespace {

void putBe(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(std::uint8_t(v >> (8 * i)));
}

std::int64_t roundScaled(double value, int fractionBits, double limit) {
  const double clamped = std::clamp(value, -limit, limit);
  const double scaled = std::ldexp(clamped, fractionBits);
  // The positive limit itself is not representable; clamp to the largest code.
  const double maxCode = std::ldexp(limit, fractionBits) - 1.0;
  return std::llround(std::min(scaled, maxCode));
}

}  // namespace

std::vector<std::uint8_t> message(std::uint8_t mid, const std::vector<std::uint8_t>& data, std::uint8_t bid) {
  if (data.size() > 254) throw std::length_error("xbus: standard messages carry at most 254 data bytes");
  std::vector<std::uint8_t> m{kPreamble, bid, mid, std::uint8_t(data.size())};
  m.insert(m.end(), data.begin(), data.end());
  unsigned sum = 0;
  for (std::size_t i = 1; i < m.size(); ++i) sum += m[i];
  m.push_back(std::uint8_t((0x100 - (sum & 0xFF)) & 0xFF));
  return m;
}

void appendItem(std::vector<std::uint8_t>& payload, std::uint16_t did, const std::vector<std::uint8_t>& data) {
  putBe(payload, did, 2);
  payload.push_back(std::uint8_t(data.size()));
  payload.insert(payload.end(), data.begin(), data.end());
}

std::vector<std::uint8_t> encodeReal(double value, RealFormat format) {
  std::vector<std::uint8_t> out;
  switch (format) {
    case RealFormat::kFloat32: putBe(out, std::bit_cast<std::uint32_t>(float(value)), 4); break;
    case RealFormat::kFloat64: putBe(out, std::bit_cast<std::uint64_t>(value), 8); break;
    case RealFormat::kFp1220: putBe(out, std::uint32_t(std::int32_t(roundScaled(value, 20, 2048.0))), 4); break;
    case RealFormat::kFp1632: {
      // 48-bit two's complement: 32 fraction bits first, then the 16-bit integer part.
      const auto raw = std::uint64_t(roundScaled(value, 32, 32768.0));
      putBe(out, raw & 0xFFFFFFFFu, 4);
      putBe(out, (raw >> 32) & 0xFFFFu, 2);
      break;
    }
  }
  return out;
}

std::vector<std::uint8_t> mtData2(const MtData2Content& c) {
  std::vector<std::uint8_t> payload;
  std::vector<std::uint8_t> field;
  auto vec = [&](const std::array<double, 3>& v, RealFormat f) {
    field.clear();
    for (double x : v) {
      const auto b = encodeReal(x, f);
      field.insert(field.end(), b.begin(), b.end());
    }
    return field;
  };
  if (c.hasPacketCounter) {
    field.clear();
    putBe(field, c.packetCounter, 2);
    appendItem(payload, kPacketCounter, field);
  }
  if (c.hasSampleTimeFine) {
    field.clear();
    putBe(field, c.sampleTimeFine, 4);
    appendItem(payload, kSampleTimeFine, field);
  }
  appendItem(payload, std::uint16_t(kAcceleration | std::uint16_t(c.accelerationFormat)),
             vec(c.accelerationMps2, c.accelerationFormat));
  appendItem(payload, std::uint16_t(kRateOfTurn | std::uint16_t(c.rateFormat)), vec(c.rateRadPerS, c.rateFormat));
  if (c.hasStatusWord) {
    field.clear();
    putBe(field, c.statusWord, 4);
    appendItem(payload, kStatusWord, field);
  }
  return message(kMtData2, payload);
}

}  // namespace arreg::sim::xbus
