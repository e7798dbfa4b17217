// The Xbus MTData2 parser (firmware/imu): the documentation's example byte for byte, exact Q32 scales, one counter
// per rejection reason, resynchronisation after a bad message, and the arrival timestamps.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

#include "imu/imu_parser.hpp"
#include "imu/xbus_real.hpp"
#include "xbus_test_frames.hpp"

namespace arreg::imu {
namespace {

using test::frame;
using xbus::Precision;

constexpr XbusOutputConfig kDocConfig{Precision::kFloat32, Precision::kFloat32, true, true, true, 0};

/// Q32 raw of the IEEE single with bits `bits`, computed with doubles (exact: ldexp scales by a power of two and
/// llround rounds half away from zero, as the parser does).
int64_t rawOfFloatBits(uint32_t bits) { return std::llround(std::ldexp(double(std::bit_cast<float>(bits)), 32)); }

struct Fixture {
  ImuParser parser;
  StaticVector<ImuSample, 8> out;
  explicit Fixture(const XbusOutputConfig& cfg) { EXPECT_TRUE(parser.init(cfg).isOk()); }
  void feed(const std::vector<uint8_t>& b, uint64_t t = 0) { EXPECT_TRUE(parser.feed(b.data(), b.size(), t, out)); }
  void expectAccounted() const {
    const ImuParserStats& s = parser.stats();
    EXPECT_EQ(s.bytesFed, s.bytesAccepted + s.bytesSkipped + s.bytesRejected + parser.bufferedBytes());
  }
};

/// PacketCounter + Fp1632 acceleration + Fp1632 rate payload with the given 6-byte reals.
std::vector<uint8_t> fp1632Payload(uint16_t counter, const std::vector<uint8_t>& accel,
                                   const std::vector<uint8_t>& rate) {
  std::vector<uint8_t> p{0x10, 0x20, 0x02, uint8_t(counter >> 8), uint8_t(counter)};
  p.insert(p.end(), {0x40, 0x22, 18});
  p.insert(p.end(), accel.begin(), accel.end());
  p.insert(p.end(), {0x80, 0x22, 18});
  p.insert(p.end(), rate.begin(), rate.end());
  return p;
}
constexpr XbusOutputConfig kFp1632Config{Precision::kFp1632, Precision::kFp1632, true, false, false, 0};
std::vector<uint8_t> zeros(std::size_t n) { return std::vector<uint8_t>(n, 0); }

TEST(ImuParser, DecodesTheDocumentationExampleByteForByte) {
  Fixture f(kDocConfig);
  f.feed(test::kDocExampleMtData2, 123456789);
  ASSERT_EQ(f.out.size(), 1u);
  const ImuSample& s = f.out[0];
  EXPECT_EQ(s.arrivalNs, 123456789u);
  EXPECT_EQ(s.packetCounter, 0xDFC5);  // 57285, as the example states
  EXPECT_EQ(s.sampleTimeFine, 0x00459DA0u);
  EXPECT_EQ(s.statusWord, 0x81u);
  EXPECT_EQ(s.fields, ImuSample::kHasPacketCounter | ImuSample::kHasSampleTimeFine | ImuSample::kHasStatusWord);
  const uint32_t acc[3] = {0xBEDC9AFA, 0x3F549F37, 0x411CBB70};
  const uint32_t gyr[3] = {0xBBAA5C80, 0x3B8C5501, 0xBB813300};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.specificForceMps2[i].raw(), rawOfFloatBits(acc[i])) << i;
    EXPECT_EQ(s.rateRadPerS[i].raw(), rawOfFloatBits(gyr[i])) << i;
  }
  // The device lay flat: about +1 g on z of the sensor frame, a few mrad/s of rate.
  EXPECT_NEAR(std::ldexp(double(s.specificForceMps2[2].raw()), -32), 9.795761, 1e-6);
  EXPECT_NEAR(std::ldexp(double(s.rateRadPerS[0].raw()), -32), -0.005199015, 1e-9);
  EXPECT_EQ(f.parser.stats().samples, 1u);
  EXPECT_EQ(f.parser.stats().bytesAccepted, test::kDocExampleMtData2.size());
  f.expectAccounted();
}

TEST(ImuParser, FixedPointFormatsAreExact) {
  // Fp1632 ([FP]): 32 fraction bits, then the 16-bit integer part. 1.5 = int 1, frac 0x80000000;
  // -0.5 = int -1 (0xFFFF), frac 0x80000000; -32768 + 2^-32 = int 0x8000, frac 1.
  const std::vector<uint8_t> accel = {0x80, 0, 0, 0, 0x00, 0x01, 0x80, 0, 0, 0, 0xFF, 0xFF, 0, 0, 0, 1, 0x80, 0x00};
  const std::vector<uint8_t> rate = {0, 0, 0, 1, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0xFF, 0, 0, 0, 0, 0, 0};
  Fixture f(kFp1632Config);
  f.feed(frame(0x36, fp1632Payload(7, accel, rate)));
  ASSERT_EQ(f.out.size(), 1u);
  const ImuSample& s = f.out[0];
  EXPECT_EQ(s.packetCounter, 7);
  EXPECT_EQ(s.specificForceMps2[0].raw(), (int64_t(3) << 31));
  EXPECT_EQ(s.specificForceMps2[1].raw(), -(int64_t(1) << 31));
  EXPECT_EQ(s.specificForceMps2[2].raw(), -(int64_t(32768) << 32) + 1);
  EXPECT_EQ(s.rateRadPerS[0].raw(), 1);                           // one LSB, 2^-32 rad/s
  EXPECT_EQ(s.rateRadPerS[1].raw(), (int64_t(32768) << 32) - 1);  // largest 16.32 value
  EXPECT_EQ(s.rateRadPerS[2].raw(), 0);

  // Fp1220 ([FP]): int32 scaled by 2^20. 0x00100000 = 1.0, 0xFFF00000 = -1.0, 0x80000000 = -2048.
  std::vector<uint8_t> p{0x40, 0x21, 12, 0x00, 0x10, 0, 0, 0xFF, 0xF0, 0,    0,    0x80, 0, 0, 0,
                         0x80, 0x21, 12, 0,    0,    0, 1, 0x7F, 0xFF, 0xFF, 0xFF, 0,    0, 0, 0};
  Fixture g({Precision::kFp1220, Precision::kFp1220, false, false, false, 0});
  g.feed(frame(0x36, p));
  ASSERT_EQ(g.out.size(), 1u);
  EXPECT_EQ(g.out[0].fields, 0);
  EXPECT_EQ(g.out[0].specificForceMps2[0].raw(), int64_t(1) << 32);
  EXPECT_EQ(g.out[0].specificForceMps2[1].raw(), -(int64_t(1) << 32));
  EXPECT_EQ(g.out[0].specificForceMps2[2].raw(), -(int64_t(2048) << 32));
  EXPECT_EQ(g.out[0].rateRadPerS[0].raw(), int64_t(1) << 12);
  EXPECT_EQ(g.out[0].rateRadPerS[1].raw(), ((int64_t(1) << 31) - 1) << 12);
}

TEST(ImuParser, FloatingPointDecodingMatchesDoubleOverRandomBitPatterns) {
  // Sweep: every finite value below 2^31 must decode to llround(v * 2^32) exactly (0 LSB); others are refused.
  uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&] {
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return state;
  };
  int accepted32 = 0, accepted64 = 0;
  for (int i = 0; i < 200000; ++i) {
    // Bias exponents towards the interesting band |v| in [2^-40, 2^33].
    const uint32_t b32 = (uint32_t(next()) & 0x807FFFFFu) | (uint32_t(87 + next() % 74) << 23);
    const uint64_t b64 = (next() & 0x800FFFFFFFFFFFFFull) | (uint64_t(983 + next() % 74) << 52);
    const double v32 = double(std::bit_cast<float>(b32));
    const double v64 = std::bit_cast<double>(b64);
    Q32 q;
    const bool ok32 = xbus::q32FromFloat32Bits(b32, q);
    ASSERT_EQ(ok32, std::fabs(v32) < 2147483648.0) << std::hex << b32;
    if (ok32) {
      ASSERT_EQ(q.raw(), std::llround(std::ldexp(v32, 32))) << std::hex << b32;
      ++accepted32;
    }
    const bool ok64 = xbus::q32FromFloat64Bits(b64, q);
    ASSERT_EQ(ok64, std::fabs(v64) < 2147483648.0) << std::hex << b64;
    if (ok64) {
      ASSERT_EQ(q.raw(), std::llround(std::ldexp(v64, 32))) << std::hex << b64;
      ++accepted64;
    }
  }
  EXPECT_GT(accepted32, 100000);
  EXPECT_GT(accepted64, 100000);
  Q32 q;
  EXPECT_FALSE(xbus::q32FromFloat32Bits(0x7FC00000u, q));  // NaN
  EXPECT_FALSE(xbus::q32FromFloat32Bits(0xFF800000u, q));  // -inf
  EXPECT_FALSE(xbus::q32FromFloat64Bits(0x7FF0000000000000ull, q));
  EXPECT_TRUE(xbus::q32FromFloat32Bits(0x00000001u, q));  // smallest subnormal rounds to 0
  EXPECT_EQ(q.raw(), 0);
}

TEST(ImuParser, EachRejectionReasonHasItsOwnCounter) {
  const std::vector<uint8_t> good = frame(0x36, fp1632Payload(1, zeros(18), zeros(18)));
  struct Case {
    const char* name;
    std::vector<uint8_t> bytes;
    ImuReject reason;
  };
  std::vector<uint8_t> badSum = good;
  badSum[good.size() - 1] ^= 0x01;
  std::vector<uint8_t> badItem = good;
  badItem[5] = 0x30;  // PacketCounter DID 0x1020 -> 0x1030 (Itow): not configured
  test::fixChecksum(badItem);
  std::vector<uint8_t> badSize = good;
  badSize[6] = 0x03;  // PacketCounter Size 2 -> 3: the item walk no longer lines up
  test::fixChecksum(badSize);
  const std::vector<Case> cases = {
      {"bus id", frame(0x36, fp1632Payload(1, zeros(18), zeros(18)), 0x01), ImuReject::kBadBusId},
      {"unknown id", frame(0x99, zeros(4)), ImuReject::kUnknownId},
      {"length", frame(0x36, zeros(10)), ImuReject::kLengthMismatch},
      {"extended length", {0xFA, 0xFF, 0x36, 0xFF, 0x00, 0x2A}, ImuReject::kLengthMismatch},
      {"ack length", frame(0x31, zeros(1)), ImuReject::kLengthMismatch},
      {"checksum", badSum, ImuReject::kBadChecksum},
      {"data item id", badItem, ImuReject::kBadDataItem},
      {"data item size", badSize, ImuReject::kBadDataItem},
  };
  for (const Case& c : cases) {
    Fixture f(kFp1632Config);
    f.feed(c.bytes);
    f.feed(good);  // and the search resumes: the next good message is decoded
    ASSERT_EQ(f.out.size(), 1u) << c.name;
    const ImuParserStats& s = f.parser.stats();
    for (std::size_t r = 0; r < kImuRejectCount; ++r) {
      EXPECT_EQ(s.rejected[r], r == std::size_t(c.reason) ? 1u : 0u) << c.name << " reason " << r;
    }
    f.expectAccounted();
  }
}

TEST(ImuParser, RejectsNonFiniteAndOutOfRangeFloats) {
  Fixture f(kDocConfig);
  std::vector<uint8_t> nan = test::kDocExampleMtData2;
  nan[19] = 0x7F, nan[20] = 0xC0, nan[21] = 0, nan[22] = 0;  // acceleration x = NaN
  test::fixChecksum(nan);
  std::vector<uint8_t> huge = test::kDocExampleMtData2;
  huge[34] = 0x4F, huge[35] = 0x00, huge[36] = 0, huge[37] = 0;  // rate x = 2^31: does not fit Q32
  test::fixChecksum(huge);
  f.feed(nan);
  f.feed(huge);
  EXPECT_EQ(f.out.size(), 0u);
  EXPECT_EQ(f.parser.stats().rejectedFor(ImuReject::kBadDataItem), 2u);
  f.expectAccounted();
}

TEST(ImuParser, PlausibilityLimitsRejectImpossibleValues) {
  // 1.5 and -0.5 (see FixedPointFormatsAreExact) pass a limit of 1.5; 1.5 + 2^-32 does not.
  std::vector<uint8_t> accel = {0x80, 0, 0, 0, 0x00, 0x01, 0x80, 0, 0, 0, 0xFF, 0xFF, 0, 0, 0, 0, 0, 0};
  XbusOutputConfig cfg = kFp1632Config;
  cfg.specificForceLimitMps2 = Q32::fromRatio(3, 2);
  cfg.rateLimitRadPerS = Q32::fromInt(1);
  Fixture f(cfg);
  f.feed(frame(0x36, fp1632Payload(1, accel, zeros(18))));
  EXPECT_EQ(f.out.size(), 1u);
  accel[3] = 1;  // 1.5 + 2^-32
  f.feed(frame(0x36, fp1632Payload(2, accel, zeros(18))));
  std::vector<uint8_t> rate = zeros(18);
  rate[16] = 0xFF, rate[17] = 0xFE;  // rate z = -2: beyond the 1 rad/s limit
  f.feed(frame(0x36, fp1632Payload(3, zeros(18), rate)));
  EXPECT_EQ(f.out.size(), 1u);
  EXPECT_EQ(f.parser.stats().rejectedFor(ImuReject::kBadDataItem), 2u);
  f.expectAccounted();
}

TEST(ImuParser, TruncatedByGapOrTimeout) {
  const std::vector<uint8_t> good = frame(0x36, fp1632Payload(1, zeros(18), zeros(18)));
  {
    Fixture f(kFp1632Config);
    f.feed(std::vector<uint8_t>(good.begin(), good.begin() + 20));
    f.parser.notifyGap();
    EXPECT_EQ(f.parser.stats().rejectedFor(ImuReject::kTruncated), 1u);
    EXPECT_EQ(f.parser.bufferedBytes(), 0u);
    f.feed(good);
    EXPECT_EQ(f.out.size(), 1u);
    f.parser.notifyGap();  // nothing pending: not counted
    EXPECT_EQ(f.parser.stats().rejectedFor(ImuReject::kTruncated), 1u);
    f.expectAccounted();
  }
  {
    XbusOutputConfig cfg = kFp1632Config;
    cfg.frameTimeoutNs = 50'000'000;
    Fixture f(cfg);
    f.feed(std::vector<uint8_t>(good.begin(), good.begin() + 20), 1'000'000'000);
    f.feed(good, 1'100'000'000);  // 100 ms later: the first part is stale
    ASSERT_EQ(f.out.size(), 1u);
    EXPECT_EQ(f.out[0].arrivalNs, 1'100'000'000u);
    EXPECT_EQ(f.parser.stats().rejectedFor(ImuReject::kTruncated), 1u);
    EXPECT_EQ(f.parser.stats().rejectedFor(ImuReject::kBadChecksum), 0u);
    f.expectAccounted();
  }
}

TEST(ImuParser, ResumesOneByteAfterAFalsePreamble) {
  // A false header FA FF 36 LEN claims the next 48 bytes; a real GoToConfigAck and the start of a real MTData2 sit
  // inside that span. The false candidate fails its checksum only when its 52nd byte arrives; the search then
  // resumes one byte after its preamble and finds both real messages. Dropping the whole claimed frame would lose
  // both.
  const std::vector<uint8_t> good = frame(0x36, fp1632Payload(42, zeros(18), zeros(18)));
  std::vector<uint8_t> first{0xFA, 0xFF, 0x36, uint8_t(good.size() - 5), 0xFA, 0xFF, 0x31, 0x00, 0xD0};
  first.insert(first.end(), good.begin(), good.begin() + 10);
  Fixture f(kFp1632Config);
  f.feed(first, 100);
  EXPECT_EQ(f.parser.stats().controlMessages, 0u);  // the false candidate is still waiting for its last byte
  EXPECT_EQ(f.parser.bufferedBytes(), first.size());
  f.feed(std::vector<uint8_t>(good.begin() + 10, good.end()), 200);
  EXPECT_EQ(f.parser.stats().rejectedFor(ImuReject::kBadChecksum), 1u);
  EXPECT_EQ(f.parser.stats().controlMessages, 1u);
  ASSERT_EQ(f.out.size(), 1u);
  EXPECT_EQ(f.out[0].packetCounter, 42);
  EXPECT_EQ(f.out[0].arrivalNs, 200u);
  EXPECT_EQ(f.parser.bufferedBytes(), 0u);
  f.expectAccounted();
}

TEST(ImuParser, TimestampIsTheArrivalOfTheLastByte) {
  Fixture f(kDocConfig);
  const auto& m = test::kDocExampleMtData2;
  const uint8_t* p = m.data();
  EXPECT_TRUE(f.parser.feed(p, 3, 10, f.out));
  EXPECT_TRUE(f.parser.feed(p + 3, 40, 20, f.out));
  EXPECT_EQ(f.out.size(), 0u);
  EXPECT_EQ(f.parser.bufferedBytes(), 43u);
  EXPECT_TRUE(f.parser.feed(p + 43, m.size() - 43, 30, f.out));
  ASSERT_EQ(f.out.size(), 1u);
  EXPECT_EQ(f.out[0].arrivalNs, 30u);
  // Byte at a time.
  Fixture g(kDocConfig);
  for (std::size_t i = 0; i < m.size(); ++i) EXPECT_TRUE(g.parser.feed(p + i, 1, 1000 + i, g.out));
  ASSERT_EQ(g.out.size(), 1u);
  EXPECT_EQ(g.out[0].arrivalNs, 1000u + m.size() - 1);
}

TEST(ImuParser, ControlMessagesAndDeviceErrors) {
  Fixture f(kFp1632Config);
  f.feed({0xFA, 0xFF, 0x31, 0x00, 0xD0});  // GoToConfigAck, as in [EX]
  f.feed(frame(0x42, {0x20}));             // Error, code 0x20
  f.feed(frame(0x3E, {}));                 // WakeUp
  const ImuParserStats& s = f.parser.stats();
  EXPECT_EQ(s.controlMessages, 3u);
  EXPECT_EQ(s.deviceErrors, 1u);
  EXPECT_EQ(s.lastDeviceError, 0x20);
  EXPECT_EQ(s.messagesAccepted, 3u);
  EXPECT_EQ(f.out.size(), 0u);
  f.expectAccounted();
}

TEST(ImuParser, OutputFullIsReportedAndCounted) {
  ImuParser parser;
  ASSERT_TRUE(parser.init(kFp1632Config).isOk());
  StaticVector<ImuSample, 1> out;
  std::vector<uint8_t> two = frame(0x36, fp1632Payload(1, zeros(18), zeros(18)));
  const std::vector<uint8_t> second = frame(0x36, fp1632Payload(2, zeros(18), zeros(18)));
  two.insert(two.end(), second.begin(), second.end());
  const Status<ImuError> st = parser.feed(two.data(), two.size(), 5, out);
  ASSERT_FALSE(st.isOk());
  EXPECT_EQ(st.error(), ImuError::kOutputFull);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].packetCounter, 1);
  EXPECT_EQ(parser.stats().samples, 2u);
  EXPECT_EQ(parser.stats().samplesDropped, 1u);
  EXPECT_EQ(out.overflowCount(), 1u);
}

TEST(ImuParser, InitRejectsNothingValidAndResets) {
  ImuParser parser;
  ASSERT_TRUE(parser.init(kDocConfig).isOk());
  StaticVector<ImuSample, 2> out;
  const auto& m = test::kDocExampleMtData2;
  EXPECT_TRUE(parser.feed(m.data(), 10, 0, out));
  ASSERT_TRUE(parser.init(kDocConfig).isOk());
  EXPECT_EQ(parser.bufferedBytes(), 0u);
  EXPECT_EQ(parser.stats().bytesFed, 0u);
  // With a configuration that does not match the device, the example is a length mismatch.
  ASSERT_TRUE(parser.init(kFp1632Config).isOk());
  EXPECT_TRUE(parser.feed(m.data(), m.size(), 0, out));
  EXPECT_EQ(out.size(), 0u);
  EXPECT_EQ(parser.stats().rejectedFor(ImuReject::kLengthMismatch), 1u);
}

}  // namespace
}  // namespace arreg::imu
