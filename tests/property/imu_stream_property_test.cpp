// Property tests of the Xbus parser on long encoded streams with random corruption, and on garbage.
// Seed: ARREG_PROPERTY_SEED from the environment, else a fixed default; it is printed by every test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "imu/imu_parser.hpp"
#include "sim/rng.hpp"
#include "sim/xbus_encoder.hpp"

namespace arreg::imu {
namespace {

std::uint64_t seed() {
  const char* env = std::getenv("ARREG_PROPERTY_SEED");
  const std::uint64_t s = env != nullptr ? std::strtoull(env, nullptr, 0) : 0x1DEA5EEDull;
  std::printf("[ seed     ] ARREG_PROPERTY_SEED=%llu\n", static_cast<unsigned long long>(s));
  return s;
}

using Format = sim::xbus::RealFormat;

struct Planted {
  std::size_t start = 0;   ///< offset in the stream
  std::size_t length = 0;  ///< bytes as written (after corruption)
  bool intact = true;      ///< bytes identical to the encoder's output
  bool exposed = false;    ///< overlapped by the claimed span of a corrupted header (see markExposure())
  int kind = -1;           ///< corruption applied: 0 flips, 1 insert, 2 delete, 3 burst before, -1 none
  std::uint16_t counter = 0;
  std::uint32_t sampleTimeFine = 0;
  std::array<std::int64_t, 6> raw{};  ///< expected Q32 raw: specific force x y z, rate x y z
};

struct Stream {
  std::vector<std::uint8_t> bytes;
  std::vector<Planted> packets;
  int flips = 0, inserts = 0, deletes = 0, bursts = 0;
};

std::int64_t expectedRaw(double v, Format f) {
  const double onWire = f == Format::kFloat32 ? double(float(v)) : v;
  return std::llround(std::ldexp(onWire, 32));
}

std::vector<std::uint8_t> randomBytes(sim::Rng& rng, int n) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(n));
  for (auto& x : b) x = std::uint8_t(rng.next());
  return b;
}

/// N packets, each corrupted with probability pCorrupt by one of: 1-3 bit flips, 1-8 inserted bytes, 1-3 deleted
/// bytes (all inside the packet), or a 1-300 byte garbage burst before it (the packet itself stays intact).
Stream buildStream(sim::Rng& rng, int n, double pCorrupt, Format format, bool statusWord) {
  Stream s;
  for (int i = 0; i < n; ++i) {
    sim::xbus::MtData2Content c;
    c.packetCounter = std::uint16_t(i);
    c.sampleTimeFine = std::uint32_t(100 * i);
    c.accelerationFormat = c.rateFormat = format;
    c.hasStatusWord = statusWord;
    Planted p;
    for (int k = 0; k < 3; ++k) {
      c.accelerationMps2[std::size_t(k)] = rng.uniform(-150.0, 150.0);
      c.rateRadPerS[std::size_t(k)] = rng.uniform(-30.0, 30.0);
      p.raw[std::size_t(k)] = expectedRaw(c.accelerationMps2[std::size_t(k)], format);
      p.raw[std::size_t(k) + 3] = expectedRaw(c.rateRadPerS[std::size_t(k)], format);
    }
    p.counter = c.packetCounter;
    p.sampleTimeFine = c.sampleTimeFine;
    const std::vector<std::uint8_t> clean = sim::xbus::mtData2(c);
    std::vector<std::uint8_t> bytes = clean;
    if (rng.uniform() < pCorrupt) {
      const int kind = rng.uniformInt(0, 3);
      p.kind = kind;
      if (kind == 0) {
        ++s.flips;
        for (int k = rng.uniformInt(1, 3); k > 0; --k) {
          bytes[std::size_t(rng.uniformInt(0, int(bytes.size()) - 1))] ^= std::uint8_t(1u << rng.uniformInt(0, 7));
        }
      } else if (kind == 1) {
        ++s.inserts;
        const auto at = bytes.begin() + rng.uniformInt(1, int(bytes.size()) - 1);
        const auto junk = randomBytes(rng, rng.uniformInt(1, 8));
        bytes.insert(at, junk.begin(), junk.end());
      } else if (kind == 2) {
        ++s.deletes;
        const int k = rng.uniformInt(1, 3);
        const auto at = bytes.begin() + rng.uniformInt(0, int(bytes.size()) - k);
        bytes.erase(at, at + k);
      } else {
        ++s.bursts;
        const auto junk = randomBytes(rng, rng.uniformInt(1, 300));
        s.bytes.insert(s.bytes.end(), junk.begin(), junk.end());
      }
    }
    p.start = s.bytes.size();
    p.length = bytes.size();
    p.intact = bytes == clean;
    s.bytes.insert(s.bytes.end(), bytes.begin(), bytes.end());
    s.packets.push_back(p);
  }
  return s;
}

/// Marks intact packets that a corrupted message could swallow: any position outside intact packets whose four
/// header bytes pass the parser's header checks claims the table length; an intact packet overlapping that claimed
/// span is "exposed" (it is lost only if the corrupted message also passes the 8-bit checksum and the item check).
void markExposure(Stream& s, std::size_t mtData2Len) {
  std::vector<int> owner(s.bytes.size(), -1);
  for (std::size_t i = 0; i < s.packets.size(); ++i) {
    if (!s.packets[i].intact) continue;
    for (std::size_t k = 0; k < s.packets[i].length; ++k) owner[s.packets[i].start + k] = int(i);
  }
  const std::pair<std::uint8_t, std::size_t> table[] = {{0x36, mtData2Len}, {0x3E, 0}, {0x31, 0}, {0x11, 0}, {0x42, 1}};
  for (std::size_t p = 0; p + 3 < s.bytes.size(); ++p) {
    if (owner[p] >= 0 || s.bytes[p] != 0xFA || s.bytes[p + 1] != 0xFF) continue;
    for (const auto& [mid, len] : table) {
      if (s.bytes[p + 2] != mid || s.bytes[p + 3] != len) continue;
      const std::size_t end = std::min(s.bytes.size(), p + 5 + len);
      for (std::size_t q = p; q < end; ++q) {
        if (owner[q] >= 0) s.packets[std::size_t(owner[q])].exposed = true;
      }
    }
  }
}

struct Outcome {
  std::vector<ImuSample> samples;
  ImuParserStats stats;
};

Outcome parseInChunks(const std::vector<std::uint8_t>& bytes, const XbusOutputConfig& cfg, sim::Rng& rng) {
  ImuParser parser;
  EXPECT_TRUE(parser.init(cfg).isOk());
  Outcome o;
  StaticVector<ImuSample, limits::kMaxImuSamplesPerRead> out;
  std::size_t off = 0;
  std::uint64_t t = 0;
  while (off < bytes.size()) {
    const std::size_t n = std::min(bytes.size() - off, std::size_t(rng.uniformInt(1, 512)));
    out.clear();
    t += 1000;
    EXPECT_TRUE(parser.feed(bytes.data() + off, n, t, out).isOk());
    o.samples.insert(o.samples.end(), out.begin(), out.end());
    off += n;
  }
  o.stats = parser.stats();
  EXPECT_EQ(o.stats.bytesFed,
            o.stats.bytesAccepted + o.stats.bytesSkipped + o.stats.bytesRejected + parser.bufferedBytes());
  return o;
}

/// What the decoded samples were: a sample is genuine when it equals an intact planted packet exactly (counter,
/// time and all six values); anything else is a false accept (a corrupted message that passed every check).
struct SampleTally {
  std::vector<int> seen;  ///< genuine decodes per planted packet
  int outOfOrder = 0;
  int falseAccepts = 0;
  std::array<int, 4> falseByKind{};  ///< by the corruption of the packet whose counter it carries
};

SampleTally tallySamples(const Stream& s, const std::vector<ImuSample>& samples) {
  SampleTally t;
  t.seen.assign(s.packets.size(), 0);
  int last = -1;
  for (const ImuSample& x : samples) {
    const std::size_t i = x.packetCounter;  // counters are 0..n-1, unique in the stream
    bool genuine = i < s.packets.size() && s.packets[i].intact && x.sampleTimeFine == s.packets[i].sampleTimeFine;
    for (std::size_t k = 0; genuine && k < 3; ++k) {
      genuine =
          x.specificForceMps2[k].raw() == s.packets[i].raw[k] && x.rateRadPerS[k].raw() == s.packets[i].raw[k + 3];
    }
    if (!genuine) {
      ++t.falseAccepts;
      if (i < s.packets.size() && s.packets[i].kind >= 0) ++t.falseByKind[std::size_t(s.packets[i].kind)];
      continue;
    }
    if (int(i) <= last) ++t.outOfOrder;
    last = std::max(last, int(i));
    ++t.seen[i];
  }
  return t;
}

/// Losses and recovery over the planted packets. Recovery: after each run of corruption (corrupted packets and
/// garbage bursts, back to back), the first intact packet that no corrupted header's span reaches must be decoded.
struct PacketTally {
  int intact = 0, exposed = 0, lost = 0, lostExposed = 0, duplicates = 0, runs = 0, recovered = 0;
  bool endsInCorruption = false;
};

PacketTally tallyPackets(const Stream& s, const std::vector<int>& seen) {
  PacketTally t;
  bool afterCorruption = false;
  for (std::size_t i = 0; i < s.packets.size(); ++i) {
    const Planted& p = s.packets[i];
    t.duplicates += seen[i] > 1;
    const bool burstBefore = i > 0 && p.start != s.packets[i - 1].start + s.packets[i - 1].length;
    if ((burstBefore || !p.intact) && !afterCorruption) afterCorruption = true, ++t.runs;
    if (!p.intact) continue;
    ++t.intact;
    t.exposed += p.exposed;
    if (seen[i] == 0) (p.exposed ? t.lostExposed : t.lost) += 1;
    if (afterCorruption && !p.exposed) {
      t.recovered += seen[i] == 1;
      afterCorruption = false;
    }
  }
  t.endsInCorruption = afterCorruption;
  return t;
}

void runCorruptedStream(Format format, bool statusWord, bool limits, const char* label) {
  sim::Rng rng(seed());
  const int n = 20000;
  const auto prec = xbus::Precision(int(format));
  XbusOutputConfig cfg{prec, prec, true, true, statusWord, 0};
  if (limits) {
    // 1.25 x the MTi 1-series ranges (2000 deg/s = 34.9 rad/s, 16 g = 156.9 m/s^2); the stream stays within them.
    cfg.rateLimitRadPerS = Q32::fromRatio(436, 10);
    cfg.specificForceLimitMps2 = Q32::fromInt(196);
  }
  Stream s = buildStream(rng, n, 0.15, format, statusWord);
  markExposure(s, mtData2PayloadBytes(cfg));
  const Outcome o = parseInChunks(s.bytes, cfg, rng);
  const SampleTally st = tallySamples(s, o.samples);
  const PacketTally pt = tallyPackets(s, st.seen);
  const auto& r = o.stats.rejected;
  std::printf("[ %-10s ] %d packets, %zu bytes; corruption: %d flips, %d inserts, %d deletes, %d bursts\n", label, n,
              s.bytes.size(), s.flips, s.inserts, s.deletes, s.bursts);
  std::printf(
      "[ %-10s ] intact %d (exposed %d), decoded %zu; lost intact: %d unexposed, %d exposed; next intact "
      "packet decoded after %d of %d corruption runs\n",
      label, pt.intact, pt.exposed, o.samples.size(), pt.lost, pt.lostExposed, pt.recovered, pt.runs);
  std::printf("[ %-10s ] false accepts %d (by corruption: flips %d, inserts %d, deletes %d)\n", label, st.falseAccepts,
              st.falseByKind[0], st.falseByKind[1], st.falseByKind[2]);
  std::printf("[ %-10s ] rejections: bus id %u, unknown id %u, length %u, checksum %u, truncated %u, item %u\n", label,
              r[0], r[1], r[2], r[3], r[4], r[5]);
  EXPECT_EQ(pt.lost, 0) << "an intact packet outside every corrupted message's span was not decoded";
  EXPECT_EQ(pt.recovered, pt.runs - (pt.endsInCorruption ? 1 : 0));
  EXPECT_EQ(st.outOfOrder, 0);
  EXPECT_EQ(pt.duplicates, 0);
  // An exposed packet is lost only to a corrupted message that was accepted in its place.
  EXPECT_LE(pt.lostExposed, st.falseAccepts);
  // The 8-bit checksum passes ~1/256 of the corrupted messages whose items still line up; allow 2 %.
  EXPECT_LE(st.falseAccepts, (s.flips + s.inserts + s.deletes) / 50);
  EXPECT_GT(pt.intact, n * 8 / 10);
}

TEST(ImuStreamProperty, RecoversAfterCorruptionAndLosesNoIntactPacketFp1632) {
  runCorruptedStream(Format::kFp1632, false, false, "fp1632");
}

TEST(ImuStreamProperty, RecoversAfterCorruptionAndLosesNoIntactPacketFp1632WithLimits) {
  runCorruptedStream(Format::kFp1632, false, true, "fp1632+lim");
}

TEST(ImuStreamProperty, RecoversAfterCorruptionAndLosesNoIntactPacketFloat32WithLimits) {
  runCorruptedStream(Format::kFloat32, true, true, "f32+lim");
}

/// Every single-byte fault at every position of the middle packet of three: each of the 255 other values in
/// place of the byte, the byte deleted, and each of 0x00 0xFA 0xFF 0x36 0xAA inserted before it. Whatever the
/// fault, the packets before and after are decoded exactly (recovery within one packet, no intact packet lost) and
/// the damaged one is never accepted (a one-byte change always breaks the checksum, or the framing); a stray byte
/// that leaves the packet whole (before its preamble, or a second preamble) costs nothing.
TEST(ImuStreamProperty, AnySingleCorruptedByteLosesOnlyItsOwnPacket) {
  std::vector<std::vector<std::uint8_t>> pkt;
  for (int i = 0; i < 3; ++i) {
    sim::xbus::MtData2Content c;
    c.packetCounter = std::uint16_t(40 + i);
    c.sampleTimeFine = std::uint32_t(1000 * (i + 1));
    for (int k = 0; k < 3; ++k) {
      c.accelerationMps2[std::size_t(k)] = 1.5 * (k + 1) - i;
      c.rateRadPerS[std::size_t(k)] = 0.25 * (k - 1) + 0.1 * i;
    }
    pkt.push_back(sim::xbus::mtData2(c));
  }
  sim::Rng rng(seed());
  int cases = 0, failures = 0;
  auto run = [&](const std::vector<std::uint8_t>& middle, const char* what, std::size_t pos, int value) {
    std::vector<std::uint8_t> bytes = pkt[0];
    bytes.insert(bytes.end(), middle.begin(), middle.end());
    bytes.insert(bytes.end(), pkt[2].begin(), pkt[2].end());
    const Outcome o = parseInChunks(bytes, XbusOutputConfig{}, rng);
    // An insertion before the preamble, or of a second preamble after it, leaves the packet whole behind a stray
    // byte: then it must be decoded too, exactly.
    const bool stillWhole = std::search(middle.begin(), middle.end(), pkt[1].begin(), pkt[1].end()) != middle.end();
    bool first = false, last = false, middleAccepted = false, middleExact = false;
    for (const ImuSample& x : o.samples) {
      first |= x.packetCounter == 40 && x.sampleTimeFine == 1000;
      last |= x.packetCounter == 42 && x.sampleTimeFine == 3000;
      middleAccepted |= x.packetCounter != 40 && x.packetCounter != 42;
      middleExact |= x.packetCounter == 41 && x.sampleTimeFine == 2000;
    }
    ++cases;
    const bool middleOk = stillWhole ? middleExact && o.samples.size() == 3 : !middleAccepted && o.samples.size() == 2;
    if (!first || !last || !middleOk) {
      if (++failures <= 10)
        ADD_FAILURE() << what << " at byte " << pos << " (value " << value << "): first " << first << " last " << last
                      << " middle accepted " << middleAccepted << ", " << o.samples.size() << " samples";
    }
  };
  const std::vector<std::uint8_t>& b = pkt[1];
  for (std::size_t j = 0; j < b.size(); ++j) {
    for (int v = 0; v < 256; ++v) {
      if (v == b[j]) continue;
      std::vector<std::uint8_t> m = b;
      m[j] = std::uint8_t(v);
      run(m, "substituted", j, v);
    }
    std::vector<std::uint8_t> d = b;
    d.erase(d.begin() + std::ptrdiff_t(j));
    run(d, "deleted", j, -1);
    for (int v : {0x00, 0xFA, 0xFF, 0x36, 0xAA}) {
      std::vector<std::uint8_t> m = b;
      m.insert(m.begin() + std::ptrdiff_t(j), std::uint8_t(v));
      run(m, "inserted", j, v);
    }
  }
  std::printf(
      "[ one byte ] %d single-byte faults over the %zu bytes of a packet, %d lost a neighbour or were accepted\n",
      cases, b.size(), failures);
  EXPECT_EQ(failures, 0);
}

TEST(ImuStreamProperty, PureGarbageYieldsNoPackets) {
  sim::Rng rng(seed());
  const std::vector<std::uint8_t> garbage = randomBytes(rng, 4 << 20);  // 4 MiB
  const Outcome o = parseInChunks(garbage, XbusOutputConfig{}, rng);
  const ImuParserStats& st = o.stats;
  std::printf(
      "[ garbage  ] %zu bytes: %u messages accepted, %u samples; candidates %llu (bus id %u, unknown id %u, "
      "length %u, checksum %u, item %u)\n",
      garbage.size(), st.messagesAccepted, st.samples, static_cast<unsigned long long>(st.bytesRejected),
      st.rejected[0], st.rejected[1], st.rejected[2], st.rejected[3], st.rejected[5]);
  EXPECT_EQ(st.messagesAccepted, 0u);
  EXPECT_EQ(o.samples.size(), 0u);
  // About one preamble in 256 bytes, and almost all die on the bus id.
  EXPECT_NEAR(double(st.bytesRejected), garbage.size() / 256.0, 5 * std::sqrt(garbage.size() / 256.0));
}

TEST(ImuStreamProperty, ChecksumFalseAcceptRate) {
  // Candidates that pass every header check: (a) the right item headers with random data and a random checksum
  // byte; (b) random payload. (a) measures the 8-bit checksum alone (expect 1/256); (b) adds the item check.
  sim::Rng rng(seed());
  const XbusOutputConfig cfg{};
  sim::xbus::MtData2Content c;
  const std::vector<std::uint8_t> shape = sim::xbus::mtData2(c);
  const int trials = 200000;
  std::vector<std::uint8_t> a, b;
  for (int i = 0; i < trials; ++i) {
    std::vector<std::uint8_t> f = shape;
    // Randomise every data byte, keep PRE BID MID LEN and the item headers (offsets 4-6, 9-11, 16-18, 37-39).
    for (std::size_t k = 4; k < f.size(); ++k) {
      const std::size_t off = k - 4;
      const bool header = off < 3 || (off >= 5 && off < 8) || (off >= 12 && off < 15) || (off >= 33 && off < 36);
      if (!header) f[k] = std::uint8_t(rng.next());
    }
    a.insert(a.end(), f.begin(), f.end());
    for (std::size_t k = 4; k < f.size(); ++k) f[k] = std::uint8_t(rng.next());
    b.insert(b.end(), f.begin(), f.end());
  }
  const Outcome oa = parseInChunks(a, cfg, rng);
  const Outcome ob = parseInChunks(b, cfg, rng);
  const double rateA = double(oa.stats.samples) / trials;
  const double p = 1.0 / 256.0;
  std::printf(
      "[ checksum ] item headers intact: %u of %d accepted (rate %.5f, 1/256 = %.5f); random payload: %u "
      "of %d accepted, %u reached the item check\n",
      oa.stats.samples, trials, rateA, p, ob.stats.samples, trials, ob.stats.rejected[5]);
  EXPECT_NEAR(rateA, p, 5 * std::sqrt(p * (1 - p) / trials));
  EXPECT_EQ(ob.stats.samples, 0u);
}

}  // namespace
}  // namespace arreg::imu
