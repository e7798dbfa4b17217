// The inertial path allocates nothing per IMU sample: global operator new/delete are replaced and
// malloc/calloc/realloc wrapped (-Wl,--wrap=...), counting while the parser decodes a stream of MTData2 messages,
// ImuClock puts each sample on the frame clock, GyroPredictor<Q32>::add takes it and motion() predicts from the
// history, as the frame loop does (firmware/app/src/frame_loop.cpp, drainImu and predict).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/static_vector.hpp"
#include "fusion/gyro_predictor.hpp"
#include "fusion/imu_clock.hpp"
#include "imu/imu_parser.hpp"
#include "sim/xbus_encoder.hpp"

#include "alloc_counter.hpp"

namespace arreg {
namespace {

imu::ImuParser gParser;  // static storage, as on the board
fusion::ImuClock gClock;
fusion::GyroPredictor<Q32> gGyro;

TEST(FusionAlloc, CountingWorks) {
  gAllocations = 0;
  gCounting = true;
  // through volatile pointers, so the compiler cannot elide the allocation pairs
  int* volatile p = new int(3);
  void* volatile q = std::malloc(10);
  gCounting = false;
  delete p;
  std::free(q);
  EXPECT_EQ(gAllocations.load(), 2);
}

TEST(FusionAlloc, ParserClockAndPredictorAllocateNothingPerSample) {
  // 10 s of a 200 Hz MTi turning about every axis, four messages per 60 Hz frame, encoded before counting
  constexpr int kSamples = 2000, kPerFrame = 4;
  std::vector<std::vector<uint8_t>> frames;
  for (int i = 0; i < kSamples; i += kPerFrame) {
    std::vector<uint8_t> chunk;
    for (int j = i; j < i + kPerFrame; ++j) {
      const double t = j * 5e-3;
      sim::xbus::MtData2Content c;
      c.packetCounter = uint16_t(j);
      c.sampleTimeFine = uint32_t(j * 50);
      c.accelerationMps2 = {0.1, -9.8, 0.2};
      c.rateRadPerS = {1.5 * std::sin(2.1 * t), 0.8 * std::sin(5.3 * t + 1), 3.0 * std::sin(1.7 * t)};
      const std::vector<uint8_t> m = sim::xbus::mtData2(c);
      chunk.insert(chunk.end(), m.begin(), m.end());
    }
    frames.push_back(std::move(chunk));
  }
  ASSERT_TRUE(gParser.init(imu::XbusOutputConfig{}).isOk());
  gClock.configure(2000000);
  gGyro.configure({});
  static StaticVector<imu::ImuSample, limits::kMaxImuSamplesPerRead> samples;
  long predicted = 0;
  double turned = 0;
  gAllocations = 0;
  gCounting = true;
  uint64_t arrival = 20000000, previous = 0;
  for (const std::vector<uint8_t>& chunk : frames) {
    arrival += 20000000;  // four 5 ms samples a frame, read 20 ms apart
    samples.clear();
    const bool fed = gParser.feed(chunk.data(), chunk.size(), arrival, samples).isOk();
    for (const imu::ImuSample& s : samples) gGyro.add(gClock.sampleTimeNs(s), s.rateRadPerS);
    const uint64_t capture = arrival - 3000000;
    fusion::Mat3<Q32> ahead, since;
    const bool a = gGyro.motion(capture, capture + 16666667, ahead) == fusion::GyroGap::kNone;
    const bool b = previous != 0 && gGyro.motion(previous, capture, since) == fusion::GyroGap::kNone;
    predicted += fed && a && b ? 1 : 0;
    turned += a ? std::abs(ahead[0][1].raw()) : 0;
    previous = capture;
  }
  gCounting = false;
  EXPECT_EQ(gAllocations.load(), 0) << "allocations on the inertial path";
  // the samples really went through: every one decoded and taken, and the predictor turning the world
  EXPECT_EQ(gParser.stats().samples, uint32_t(kSamples));
  EXPECT_EQ(gGyro.samples(), limits::kGyroHistory);
  // only in the first read: its messages share one arrival time, and the clock's offset settles on the last one
  EXPECT_LT(gGyro.rejected(), uint32_t(kPerFrame));
  EXPECT_GT(predicted, long(frames.size()) * 9 / 10);
  EXPECT_GT(turned, 0.0);
}

}  // namespace
}  // namespace arreg
