// The board program's pose line equals the host reference's for the same pixels: rendered golden frames are served
// to the FrameLoop (as arreg-fw runs it: hashFrames on, a camera handing out frames in place, GREY and YUYV) and
// its record formatted with formatPoseLine must be byte-identical to what `arreg poses` computes over the same grey
// frame (DetectPipelineImpl + lumaHash). This is the in-process half of the hil helper's VM comparison.
#include "core/fixed_eigen.hpp"  // before any Eigen header (it defines eigen_assert)

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/frame_loop.hpp"
#include "app/pose_line.hpp"
#include "cli/detect_pipeline_impl.hpp"
#include "golden_scenes.hpp"
#include "loop_test_devices.hpp"
#include "overlay/pc_models.hpp"
#include "synth_target.hpp"

namespace arreg {
namespace {

/// Serves a list of frames, each once, in the chosen format; then kEndOfStream.
class ListCamera final : public hal::Camera {
 public:
  std::vector<std::vector<uint8_t>> frames;
  int width = 0, height = 0;
  hal::PixelFormat format = hal::PixelFormat::kGrey8;
  std::size_t next = 0;
  Status<hal::CameraError> start() override { return Status<hal::CameraError>::ok(); }
  Result<hal::CameraFrame, hal::CameraError> nextFrame(uint32_t) override {
    if (next == frames.size()) return hal::CameraError::kEndOfStream;
    hal::CameraFrame f;
    const int bpp = format == hal::PixelFormat::kYuyv ? 2 : 1;
    f.pixels = ImageView<const uint8_t>{frames[next].data(), width, height, std::ptrdiff_t(width) * bpp};
    f.format = format;
    f.sequence = uint32_t(next);
    f.captureNs = uint64_t(next) * 16666667u;
    f.bufferIndex = int(next++);
    return f;
  }
  void release(const hal::CameraFrame&) override {}
  void stop() override {}
  hal::CameraStats stats() const override { return {}; }
};

struct NullImu final : hal::ImuLink {
  Status<hal::ImuLinkError> open() override { return Status<hal::ImuLinkError>::ok(); }
  Result<std::size_t, hal::ImuLinkError> read(uint8_t*, std::size_t, uint64_t&) override { return std::size_t(0); }
  void close() override {}
  hal::ImuLinkStats stats() const override { return {}; }
};
using test::BufferDisplay;
using test::NullOutput;
using test::StepClock;

app::FrameLoop gLoop;
cli::DetectPipelineImpl gPipeline;

std::string lineOf(uint64_t hash, uint32_t cccs, IVector<app::PoseLineTarget>& targets) {
  std::array<char, app::kPoseLineBytes> buf{};
  std::size_t n = 0;
  EXPECT_TRUE(app::formatPoseLine(hash, cccs, targets, buf.data(), buf.size(), n).isOk());
  return std::string(buf.data(), n);
}

TEST(FwParity, FrameLoopPoseLinesEqualTheHostReferenceForGreyAndYuyv) {
  const uint64_t seed = 20261214;
  std::printf("seed %llu\n", (unsigned long long)seed);
  std::vector<std::vector<uint8_t>> grey;
  for (int i = 0; grey.size() < 12 && i < 40; ++i)
    if (auto f = test::renderGoldenFrame(seed, i, i % 6 != 5)) grey.push_back(f->render.image.pixels);
  ASSERT_EQ(grey.size(), 12u);
  TargetModel model;
  test::fillDefaultModel(model);
  const CameraIntrinsics intrinsics = test::DCamera{}.toFixed();
  ASSERT_TRUE(gPipeline.init(intrinsics, model).isOk());
  std::vector<std::string> reference;
  int posed = 0;
  for (const auto& px : grey) {
    const ConstGreyView view{px.data(), intrinsics.width, intrinsics.height, intrinsics.width};
    StaticVector<vision::Ccc, limits::kMaxReportedCccs> cccs;
    StaticVector<cli::TargetJson, limits::kMaxReportedTargets> targets;
    ASSERT_TRUE(gPipeline.run(view, cccs, targets).isOk());
    StaticVector<app::PoseLineTarget, limits::kMaxReportedTargets> lineTargets;
    for (const cli::TargetJson& t : targets) (void)lineTargets.push_back({t.pattern, t.rotation, t.translationMm});
    posed += int(targets.size());
    reference.push_back(lineOf(app::lumaHash(view, 1), uint32_t(cccs.size()), lineTargets));
  }
  EXPECT_GE(posed, 6);  // 7 with this seed:  // the comparison must cover real poses, not only empty lines

  static overlay::OverlayLibrary overlays;
  ASSERT_TRUE(overlay::buildPcMaintenanceLibrary(overlays).isOk());
  for (hal::PixelFormat format : {hal::PixelFormat::kGrey8, hal::PixelFormat::kYuyv}) {
    ListCamera camera;
    camera.width = intrinsics.width;
    camera.height = intrinsics.height;
    camera.format = format;
    for (const auto& px : grey) {
      if (format == hal::PixelFormat::kGrey8) {
        camera.frames.push_back(px);
        continue;
      }
      std::vector<uint8_t> yuyv(px.size() * 2, 128);  // Y U Y V ...: chroma is neutral
      for (std::size_t k = 0; k < px.size(); ++k) yuyv[2 * k] = px[k];
      camera.frames.push_back(yuyv);
    }
    NullImu imu;
    NullOutput led, trigger;
    BufferDisplay display;
    StepClock clock, prof;
    hal::Platform platform{camera, imu, led, trigger, display, clock, prof};
    app::FrameLoopConfig cfg;
    cfg.camera = intrinsics;
    cfg.target = &model;
    cfg.overlays = &overlays;
    cfg.hashFrames = true;
    cfg.roiTracking = false;  // as arreg-fw runs it
    cfg.stereo = overlay::makeStereo(overlay::HeadModel{}, overlay::DisplayParams{}).value();
    ASSERT_TRUE(gLoop.init(platform, cfg).isOk());
    for (std::size_t i = 0; i < grey.size(); ++i) {
      ASSERT_TRUE(gLoop.step().isOk()) << i;
      const app::FrameRecord& r = gLoop.last();
      StaticVector<app::PoseLineTarget, limits::kMaxReportedTargets> lineTargets;
      for (std::size_t k = 0; k < r.targetCount; ++k) {
        const pose::TargetPose& m = r.targets[k].measured;
        (void)lineTargets.push_back({m.id, m.R, m.tMm});
      }
      EXPECT_EQ(lineOf(r.frameHash, r.cccs, lineTargets), reference[i])
          << "frame " << i << (format == hal::PixelFormat::kYuyv ? " (YUYV)" : " (GREY)");
    }
    EXPECT_EQ(gLoop.step().error(), app::FrameLoopError::kEndOfStream);
    gLoop.shutdown();
  }
}

}  // namespace
}  // namespace arreg
