#pragma once
/// The timing probe's inertial path (scenario "fusion"): the firmware's Xbus parser, ImuClock and
/// GyroPredictor<Q32> called as the frame loop calls them (firmware/app/src/frame_loop.cpp: drainImu feeds each
/// read to the parser and every decoded sample through the clock to GyroPredictor::add; predict asks one motion()
/// to display time a frame and one motion() per drawn target for its travel, and carryTracks carries every
/// pattern's fusion::InertialTrack from the previous capture). Sections:
/// - "imu.moving:imu_sample", "imu.still:imu_sample": one MTData2 message fed, decoded, timed and added, onto a full
///   history of a turning head, and onto a still head whose bias is being learned (the costlier add);
/// - "fusion.frame:fusion_frame": the frame loop's spans (capture -> display one frame ahead, and the previous
///   capture -> capture for each of kMaxDrawnTargets targets, kMaxPatterns tracks carried) on a full, turning
///   history;
/// - "fusion.worst:fusion_frame": the same calls, every one over the longest span the predictor
///   accepts (from its oldest sample to maxExtrapolationNs past the newest: every stretch of the ring);
/// - "fusion.burst:imu_burst": one drain of kMaxImuSamplesPerRead messages (the most one drain hands the gyro), in
///   kImuReadChunkBytes reads, onto a full history, then the worst frame's prediction.
/// Every message is made by sim's Xbus encoder before counting starts. Host test code.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/static_vector.hpp"
#include "fusion/gyro_predictor.hpp"
#include "fusion/imu_clock.hpp"
#include "fusion/inertial_track.hpp"
#include "imu/imu_parser.hpp"
#include "probe_rig.hpp"
#include "sim/xbus_encoder.hpp"

namespace arreg::timing {

class FusionRig {
 public:
  static constexpr uint64_t kPeriodNs = 5000000;  ///< 200 Hz, the scenarios' MTi rate
  static constexpr uint64_t kLinkDelayNs = 2000000;

  /// `messages` MTData2 messages of a head turning on every axis (`still`: a head at rest, 0.2 deg/s of bias).
  FusionRig(std::size_t messages, bool still) {
    for (std::size_t k = 0; k < messages; ++k) {
      const double t = double(k) * 5e-3;
      sim::xbus::MtData2Content c;
      c.packetCounter = uint16_t(k);
      c.sampleTimeFine = uint32_t(k * 50);  // 10 kHz ticks
      c.accelerationMps2 = {0.2, -9.8, 0.4};
      c.rateRadPerS = still ? std::array<double, 3>{0.0035, -0.002, 0.001}
                            : std::array<double, 3>{1.5 * std::sin(2.1 * t) + 0.3, 0.8 * std::sin(5.3 * t + 1) - 0.2,
                                                    2.5 * std::sin(1.7 * t) + 0.5};
      offsets_.push_back(bytes_.size());
      const std::vector<uint8_t> m = sim::xbus::mtData2(c);
      bytes_.insert(bytes_.end(), m.begin(), m.end());
    }
    offsets_.push_back(bytes_.size());
    (void)parser_.init(imu::XbusOutputConfig{});
    clock_.configure(kLinkDelayNs);
    gyro_.configure({});
  }

  /// The next `n` messages through the frame loop's drain: read in chunks of at most kImuReadChunkBytes, each
  /// chunk fed to the parser, every decoded sample timed and added. Returns the samples added.
  std::size_t drain(std::size_t n) {
    samples_.clear();
    const std::size_t end = offsets_[next_ + n];
    std::size_t at = offsets_[next_];
    next_ += n;
    const uint64_t arrival = uint64_t(next_) * kPeriodNs + kLinkDelayNs;  // the newest message just in
    while (at < end) {
      const std::size_t chunk = end - at < limits::kImuReadChunkBytes ? end - at : limits::kImuReadChunkBytes;
      const std::size_t before = samples_.size();
      if (!parser_.feed(bytes_.data() + at, chunk, arrival, samples_)) ++outputFull_;
      for (std::size_t i = before; i < samples_.size(); ++i) {
        newestNs_ = clock_.sampleTimeNs(samples_[i]);
        gyro_.add(newestNs_, samples_[i].rateRadPerS);
      }
      at += chunk;
    }
    return samples_.size();
  }

  /// The spans of a frame's motion() calls: capture -> display, previous capture -> capture (each drawn target's
  /// travel), and the tracks' carry.
  struct Spans {
    uint64_t displayFrom, displayTo, travelFrom, travelTo, carryFrom, carryTo;
  };
  /// A frame's prediction: one motion() to display, one per drawn target for its travel, and every pattern's
  /// inertial track carried by one more. Returns the calls that gave a rotation (and the carries that held); the
  /// rotations' largest off-diagonal raw value goes to `turn`.
  int predict(const Spans& sp, long long& turn) {
    int ok = 0;
    fusion::Mat3<Q32> m;
    ok += gyro_.motion(sp.displayFrom, sp.displayTo, m) == fusion::GyroGap::kNone ? 1 : 0;
    turn = std::max<long long>(turn, std::abs((long long)m[0][1].raw()));
    for (std::size_t i = 0; i < limits::kMaxDrawnTargets; ++i) {
      ok += gyro_.motion(sp.travelFrom, sp.travelTo, m) == fusion::GyroGap::kNone ? 1 : 0;
      turn = std::max<long long>(turn, std::abs((long long)m[0][1].raw()));
    }
    // every pattern's track carried from the previous capture (dead reckoning and the windows' hints)
    // (as carryTracks: one motion() for all, every track standing at the same time)
    const fusion::DeadReckoningParams params;
    const fusion::GyroGap gap = gyro_.motion(sp.carryFrom, sp.carryTo, m);
    ok += gap == fusion::GyroGap::kNone ? 1 : 0;
    for (fusion::InertialTrack& track : tracks_) {
      track.restart(sp.carryFrom, fusion::identity3<Q32>(), {Q32(), Q32(), Q32::fromInt(550)});
      ok += track.carry(sp.carryTo, m, gap, params, Q32::fromInt(800)) == fusion::TrackStop::kNone ? 1 : 0;
      turn = std::max<long long>(turn, std::abs((long long)track.R()[0][1].raw()));
    }
    return ok;
  }

  /// The oldest sample the history holds (full: kGyroHistory samples back from the newest).
  uint64_t oldestNs() const { return newestNs_ - (gyro_.samples() - 1) * kPeriodNs; }
  uint64_t newestNs() const { return newestNs_; }
  std::size_t messageBytes() const { return offsets_[1] - offsets_[0]; }
  const fusion::GyroPredictor<Q32>& gyro() const { return gyro_; }
  const imu::ImuParser& parser() const { return parser_; }
  uint32_t outputFull() const { return outputFull_; }

 private:
  std::vector<uint8_t> bytes_;
  std::vector<std::size_t> offsets_;
  std::size_t next_ = 0;
  imu::ImuParser parser_;
  fusion::ImuClock clock_;
  fusion::GyroPredictor<Q32> gyro_;
  std::array<fusion::InertialTrack, limits::kMaxPatterns> tracks_{};
  StaticVector<imu::ImuSample, limits::kMaxImuSamplesPerRead> samples_;
  uint64_t newestNs_ = 0;
  uint32_t outputFull_ = 0;
};

/// The sections of the file comment, counting from the first drain on (the messages are encoded before).
/// `repeats` (native runs) sizes the streams so every repeat has new messages.
inline void fusionScenario(Marks& marks, int repeats) {
  const std::size_t spare = std::size_t(repeats) * (limits::kMaxImuSamplesPerRead + 1) + 64;
  auto moving = std::make_unique<FusionRig>(2 * limits::kGyroHistory + spare, false);
  auto still = std::make_unique<FusionRig>(2 * limits::kGyroHistory + spare, true);
  marks.startCounting();
  for (std::size_t k = 0; k < 2 * limits::kGyroHistory; ++k) {  // a full history, a message a read, uncounted
    (void)moving->drain(1);
    (void)still->drain(1);
  }
  std::size_t added = 0;
  marks.section("imu.moving:imu_sample", [&] { added = moving->drain(1); });
  fact("imu.moving", "samples", (long long)added);
  fact("imu.moving", "message_bytes", (long long)moving->messageBytes());
  fact("imu.moving", "gyro_samples", (long long)moving->gyro().samples());
  marks.section("imu.still:imu_sample", [&] { added = still->drain(1); });
  fact("imu.still", "samples", (long long)added);
  fact("imu.still", "bias_raw", std::abs((long long)still->gyro().bias()[0].raw()));

  // the frame loop's spans: the drain after a capture brings the samples up to it, so the newest sample is at most
  // a sample period older (here 3 ms); displayed a frame later, the previous capture a frame before
  constexpr uint64_t kFrameNs = 16666667;
  long long turn = 0;
  int ok = 0;
  const uint64_t capture = moving->newestNs() + 3000000;
  marks.section("fusion.frame:fusion_frame", [&] {
    ok = moving->predict({capture, capture + kFrameNs, capture - kFrameNs, capture, capture - kFrameNs, capture}, turn);
  });
  fact("fusion.frame", "motions_ok", ok);
  fact("fusion.frame", "turn_raw", turn);
  const uint64_t oldest = moving->oldestNs(), ahead = moving->newestNs() + fusion::GyroParams<Q32>{}.maxExtrapolationNs;
  turn = 0;
  marks.section("fusion.worst:fusion_frame", [&] {
    ok = moving->predict({oldest, ahead, oldest, ahead, oldest, ahead}, turn);
  });
  fact("fusion.worst", "motions_ok", ok);
  fact("fusion.worst", "turn_raw", turn);
  fact("fusion.worst", "gyro_samples", (long long)moving->gyro().samples());
  fact("fusion.worst", "span_ns", (long long)(ahead - oldest));

  turn = 0;
  marks.section("fusion.burst:imu_burst", [&] {
    added = moving->drain(limits::kMaxImuSamplesPerRead);
    const uint64_t from = moving->oldestNs(), to = moving->newestNs() + fusion::GyroParams<Q32>{}.maxExtrapolationNs;
    ok = moving->predict({from, to, from, to, from, to}, turn);
  });
  fact("fusion.burst", "samples", (long long)added);
  fact("fusion.burst", "output_full", moving->outputFull());
  fact("fusion.burst", "samples_dropped", moving->parser().stats().samplesDropped);
  fact("fusion.burst", "motions_ok", ok);
  fact("fusion.burst", "turn_raw", turn);
  fact("fusion.burst", "gyro_samples", (long long)moving->gyro().samples());
  fact("fusion.burst", "rejected", moving->gyro().rejected());
}

}  // namespace arreg::timing
