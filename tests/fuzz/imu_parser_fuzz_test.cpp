// Deterministic fuzzing of the Xbus parser (no libFuzzer needed): random configurations, random mixtures of garbage,
// valid, mutated and cut messages, random chunking, clock steps and gaps. The parser must never crash (run it under
// the host-asan preset too) and its books must balance after every call.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "imu/imu_parser.hpp"
#include "xbus_test_frames.hpp"

namespace arreg::imu {
namespace {

struct Gen {
  uint64_t s;
  uint64_t next() {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    return s;
  }
  uint32_t below(uint32_t n) { return uint32_t(next() % n); }
  bool chance(uint32_t percent) { return below(100) < percent; }
};

/// A valid MTData2 payload for `cfg` with random item data (items in identifier order, as the device sends them).
std::vector<uint8_t> payloadFor(const XbusOutputConfig& cfg, Gen& g) {
  std::vector<uint8_t> p;
  auto item = [&](uint16_t did, std::size_t n) {
    p.push_back(uint8_t(did >> 8)), p.push_back(uint8_t(did)), p.push_back(uint8_t(n));
    for (std::size_t i = 0; i < n; ++i) p.push_back(uint8_t(g.next()));
  };
  if (cfg.packetCounter) item(xbus::kDidPacketCounter, 2);
  if (cfg.sampleTimeFine) item(xbus::kDidSampleTimeFine, 4);
  item(uint16_t(xbus::kDidAcceleration | uint16_t(cfg.accelerationPrecision)),
       3 * xbus::realBytes(cfg.accelerationPrecision));
  item(uint16_t(xbus::kDidRateOfTurn | uint16_t(cfg.rateOfTurnPrecision)),
       3 * xbus::realBytes(cfg.rateOfTurnPrecision));
  if (cfg.statusWord) item(xbus::kDidStatusWord, 4);
  return p;
}

XbusOutputConfig randomConfig(Gen& g) {
  XbusOutputConfig c;
  c.accelerationPrecision = xbus::Precision(g.below(4));
  c.rateOfTurnPrecision = xbus::Precision(g.below(4));
  c.packetCounter = g.chance(70);
  c.sampleTimeFine = g.chance(70);
  c.statusWord = g.chance(30);
  c.frameTimeoutNs = g.chance(30) ? 1 + g.below(5000) : 0;
  if (g.chance(40)) c.rateLimitRadPerS = Q32::fromInt(1 + g.below(100));
  if (g.chance(40)) c.specificForceLimitMps2 = Q32::fromInt(1 + g.below(300));
  return c;
}

/// One piece of stream: garbage, a valid message, a mutated or cut one, or a lone header.
void appendPiece(std::vector<uint8_t>& s, const XbusOutputConfig& cfg, Gen& g) {
  const uint32_t kind = g.below(6);
  std::vector<uint8_t> m;
  if (kind == 0) {
    for (uint32_t n = g.below(400); n > 0; --n) s.push_back(uint8_t(g.next()));
    return;
  }
  if (kind == 1) {
    const uint8_t mids[] = {0x3E, 0x31, 0x11, 0x42, 0x10, 0x30};
    const uint8_t mid = mids[g.below(6)];
    m = test::frame(mid, std::vector<uint8_t>(mid == 0x42 ? 1 : 0, uint8_t(g.next())));
  } else {
    m = test::frame(0x36, payloadFor(cfg, g));
  }
  if (kind == 3) {
    for (uint32_t k = 1 + g.below(4); k > 0; --k) m[g.below(uint32_t(m.size()))] ^= uint8_t(1u << g.below(8));
  } else if (kind == 4) {
    m.resize(g.below(uint32_t(m.size())));  // cut short
  } else if (kind == 5) {
    const uint8_t mid = uint8_t(g.chance(50) ? 0x36 : g.next());
    s.push_back(0xFA), s.push_back(0xFF), s.push_back(mid), s.push_back(uint8_t(g.next()));
    return;
  }
  s.insert(s.end(), m.begin(), m.end());
}

void checkBooks(const ImuParser& p, uint64_t pushed) {
  const ImuParserStats& s = p.stats();
  ASSERT_EQ(s.bytesFed, s.bytesAccepted + s.bytesSkipped + s.bytesRejected + p.bufferedBytes());
  ASSERT_LT(p.bufferedBytes(), limits::kXbusMaxFrameBytes);
  ASSERT_EQ(s.messagesAccepted, s.samples + s.controlMessages);
  uint64_t rejections = 0;
  for (uint32_t r : s.rejected) rejections += r;
  ASSERT_LE(rejections, s.bytesRejected);
  ASSERT_LE(s.deviceErrors, s.controlMessages);
  ASSERT_EQ(uint64_t(s.samples - s.samplesDropped), pushed);
}

void checkSample(const ImuSample& x, const XbusOutputConfig& cfg) {
  uint8_t allowed = 0;
  if (cfg.packetCounter) allowed |= ImuSample::kHasPacketCounter;
  if (cfg.sampleTimeFine) allowed |= ImuSample::kHasSampleTimeFine;
  if (cfg.statusWord) allowed |= ImuSample::kHasStatusWord;
  ASSERT_EQ(x.fields, allowed);
  for (std::size_t i = 0; i < 3; ++i) {
    if (cfg.rateLimitRadPerS.raw() > 0) {
      ASSERT_LE(abs(x.rateRadPerS[i]), cfg.rateLimitRadPerS);
    }
    if (cfg.specificForceLimitMps2.raw() > 0) {
      ASSERT_LE(abs(x.specificForceMps2[i]), cfg.specificForceLimitMps2);
    }
  }
}

TEST(ImuParserFuzz, NeverCrashesAndEveryByteIsAccountedFor) {
  const char* env = std::getenv("ARREG_FUZZ_SEED");
  const uint64_t seed = env != nullptr ? std::strtoull(env, nullptr, 0) : 0xF0220BADull;
  std::printf("[ seed     ] ARREG_FUZZ_SEED=%llu\n", static_cast<unsigned long long>(seed));
  Gen g{(seed ^ 0x9E3779B97F4A7C15ull) == 0 ? 1 : (seed ^ 0x9E3779B97F4A7C15ull)};  // xorshift needs a non-zero state
  ImuParser parser;  // one object for the whole run: reconfiguration is exercised too
  uint64_t totalBytes = 0, totalSamples = 0, totalRejections = 0;
  for (int round = 0; round < 30000; ++round) {
    const XbusOutputConfig cfg = randomConfig(g);
    ASSERT_TRUE(parser.init(cfg).isOk());
    std::vector<uint8_t> stream;
    for (uint32_t k = 4 + g.below(20); k > 0; --k) appendPiece(stream, cfg, g);
    StaticVector<ImuSample, 4> out;
    uint64_t pushed = 0, t = g.next() >> 8;
    for (std::size_t off = 0; off < stream.size();) {
      const std::size_t n = std::min<std::size_t>(stream.size() - off, g.below(300));
      t = g.chance(5) ? t - g.below(1000) : t + g.below(3000);  // the clock sometimes steps back
      if (g.chance(50)) out.clear();
      const std::size_t before = out.size();
      (void)parser.feed(stream.data() + off, n, t, out);  // kOutputFull is expected here
      for (std::size_t i = before; i < out.size(); ++i) checkSample(out[i], cfg);
      pushed += out.size() - before;
      if (g.chance(3)) parser.notifyGap();
      checkBooks(parser, pushed);
      off += n;
    }
    totalBytes += parser.stats().bytesFed;
    totalSamples += parser.stats().samples;
    for (uint32_t r : parser.stats().rejected) totalRejections += r;
  }
  std::printf("[ fuzz     ] %llu bytes, %llu samples, %llu rejections\n", static_cast<unsigned long long>(totalBytes),
              static_cast<unsigned long long>(totalSamples), static_cast<unsigned long long>(totalRejections));
  EXPECT_GT(totalSamples, 5000u);  // the generator does reach the decoder
}

}  // namespace
}  // namespace arreg::imu
