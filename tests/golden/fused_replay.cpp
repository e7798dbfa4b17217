// fused_replay CAMERA_JSON TARGET_JSON IMU_XBUS IMU_ARRIVALS FRAME_LIST: runs app::FrameLoop, inertial prediction
// on, over recorded inputs and prints what it draws, for comparing builds bit for bit
// (tests/golden/fused_identity.sh: the host build against the board build under qemu-aarch64).
//   FRAME_LIST    one line per frame: capture time ns, PGM path
//   IMU_XBUS      the IMU's Xbus bytes; IMU_ARRIVALS one line per message: time ns it reaches the driver, bytes
// The replayed link hands the loop, at each capture, every byte that arrived up to that capture, in reads of the
// size the loop asks for. Output, one line per frame and one per drawn target:
//   frame <sequence> capture <ns> status <name> targets <vision poses> drawn <with the dead-reckoned> imu <samples>
//         gaps <prediction gaps since init>
//   target <i> pattern <index> source <measured|predicted|dead_reckoning> inertial <0|1> bound <raw Q32, hex>
//         R <9 raw Q32, hex, row-major> t <3 raw Q32, hex>
// Firmware and io/ only (no sim/): it builds in every preset. Exit 0 after the last frame, 1 on a bad input.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/frame_loop.hpp"
#include "io/config_files.hpp"
#include "io/image_file.hpp"
#include "loop_test_devices.hpp"
#include "overlay/pc_models.hpp"

namespace arreg {
namespace {

struct ListedFrame {
  uint64_t captureNs = 0;
  std::string path;
};

/// The recorded IMU link: message k's bytes become readable at arrivals[k].
class ReplayImu final : public hal::ImuLink {
 public:
  std::vector<uint8_t> bytes;
  std::vector<uint64_t> arrivals;  ///< per message
  std::vector<std::size_t> ends;   ///< per message: one past its last byte in `bytes`
  uint64_t nowNs = 0;              ///< the current capture: what arrived by then is readable

  Status<hal::ImuLinkError> open() override { return Status<hal::ImuLinkError>::ok(); }
  Result<std::size_t, hal::ImuLinkError> read(uint8_t* dst, std::size_t capacity, uint64_t& arrivalNs) override {
    std::size_t readable = next_;
    while (message_ < arrivals.size() && arrivals[message_] <= nowNs) readable = ends[message_++];
    readable_ = readable > readable_ ? readable : readable_;
    const std::size_t n = readable_ - next_ < capacity ? readable_ - next_ : capacity;
    if (n == 0) return std::size_t(0);
    std::memcpy(dst, bytes.data() + next_, n);
    next_ += n;
    // the arrival of the message holding the last byte handed out
    std::size_t m = 0;
    while (m + 1 < ends.size() && ends[m] < next_) ++m;
    arrivalNs = arrivals[m];
    stats_.bytesRead += n;
    return n;
  }
  void close() override {}
  hal::ImuLinkStats stats() const override { return stats_; }

 private:
  std::size_t next_ = 0, readable_ = 0, message_ = 0;
  hal::ImuLinkStats stats_;
};

/// The listed frames, read from their files one at a time.
class ReplayCamera final : public hal::Camera {
 public:
  std::vector<ListedFrame> frames;
  ReplayImu* imu = nullptr;
  bool failed = false;

  Status<hal::CameraError> start() override { return Status<hal::CameraError>::ok(); }
  Result<hal::CameraFrame, hal::CameraError> nextFrame(uint32_t) override {
    if (next_ >= frames.size()) return hal::CameraError::kEndOfStream;
    io::ErrorText msg;
    if (!io::readGreyImage(frames[next_].path.c_str(), image_, msg)) {
      std::fprintf(stderr, "fused_replay: %s\n", msg.c_str());
      failed = true;
      return hal::CameraError::kEndOfStream;
    }
    hal::CameraFrame f;
    f.pixels = static_cast<const GreyFrame&>(image_).view();
    f.captureNs = frames[next_].captureNs;
    f.sequence = uint32_t(next_++);
    f.bufferIndex = 0;
    imu->nowNs = f.captureNs;
    return f;
  }
  void release(const hal::CameraFrame&) override {}
  void stop() override {}
  hal::CameraStats stats() const override { return {}; }

 private:
  std::size_t next_ = 0;
  GreyFrame image_;
};

bool readInputs(char** argv, ReplayCamera& camera, ReplayImu& imu) {
  FILE* x = std::fopen(argv[3], "rb");
  if (x == nullptr) return false;
  uint8_t buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, x)) > 0;) imu.bytes.insert(imu.bytes.end(), buf, buf + n);
  std::fclose(x);
  FILE* a = std::fopen(argv[4], "r");
  if (a == nullptr) return false;
  uint64_t ns = 0;
  std::size_t size = 0, end = 0;
  while (std::fscanf(a, "%" SCNu64 " %zu", &ns, &size) == 2) {
    end += size;
    imu.arrivals.push_back(ns);
    imu.ends.push_back(end);
  }
  std::fclose(a);
  FILE* l = std::fopen(argv[5], "r");
  if (l == nullptr) return false;
  char path[4096];
  while (std::fscanf(l, "%" SCNu64 " %4095s", &ns, path) == 2) camera.frames.push_back({ns, path});
  std::fclose(l);
  return end == imu.bytes.size() && !camera.frames.empty();
}

void printFrame(const app::FrameRecord& r, uint32_t sequence) {
  std::printf("frame %u capture %" PRIu64 " status %s targets %zu drawn %zu imu %u gaps %u\n", sequence, r.captureNs,
              app::statusName(r.status), r.targetCount, r.drawnCount(), r.imuSamples, r.predictionGaps);
  for (std::size_t i = 0; i < r.drawnCount(); ++i) {
    const app::DrawnTarget& d = r.targets[i];
    std::printf("target %zu pattern %u source %s inertial %d bound %016" PRIx64 " R", i,
                unsigned(d.measured.patternIndex), app::sourceName(d.source), d.inertial ? 1 : 0,
                uint64_t(d.boundPx.raw()));
    for (const auto& row : d.drawn.R)
      for (const Q32& v : row) std::printf(" %016" PRIx64, uint64_t(v.raw()));
    std::printf(" t");
    for (const Q32& v : d.drawn.tMm) std::printf(" %016" PRIx64, uint64_t(v.raw()));
    std::printf("\n");
  }
}

app::FrameLoop gLoop;  // ~5 MB of buffers: static, as on the board
io::ConfigScratch gScratch;
TargetModel gModel;
overlay::OverlayLibrary gOverlays;

int run(char** argv) {
  ReplayCamera camera;
  ReplayImu imu;
  camera.imu = &imu;
  if (!readInputs(argv, camera, imu)) {
    std::fprintf(stderr, "fused_replay: cannot read the IMU files or the frame list\n");
    return 1;
  }
  app::FrameLoopConfig c;
  io::ErrorText msg;
  if (!io::readCameraFile(argv[1], c.camera, gScratch, msg) || !io::readTargetFile(argv[2], gModel, gScratch, msg)) {
    std::fprintf(stderr, "fused_replay: %s\n", msg.c_str());
    return 1;
  }
  if (!overlay::buildPcMaintenanceLibrary(gOverlays)) return 1;
  c.target = &gModel;
  c.overlays = &gOverlays;
  c.stereo = overlay::makeStereo(overlay::HeadModel{}, overlay::DisplayParams{}).value();
  c.inertialPrediction = true;
  test::NullOutput led, trigger;
  test::BufferDisplay display;
  test::StepClock clock, profiling;
  hal::Platform platform{camera, imu, led, trigger, display, clock, profiling};
  if (!gLoop.init(platform, c)) {
    std::fprintf(stderr, "fused_replay: FrameLoop::init failed\n");
    return 1;
  }
  for (uint32_t k = 0;; ++k) {
    const Status<app::FrameLoopError> s = gLoop.step();
    if (!s && s.error() == app::FrameLoopError::kEndOfStream) break;
    if (!s) {
      std::fprintf(stderr, "fused_replay: frame %u: step failed\n", k);
      return 1;
    }
    printFrame(gLoop.last(), k);
  }
  gLoop.shutdown();
  return camera.failed ? 1 : 0;
}

}  // namespace
}  // namespace arreg

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: fused_replay CAMERA_JSON TARGET_JSON IMU_XBUS IMU_ARRIVALS FRAME_LIST\n");
    return 2;
  }
  return arreg::run(argv);
}
