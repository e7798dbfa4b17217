// hal/linux against real kernel drivers, for the VMs of the hil tests (vivid, gpio-sim or PL061, a DRM fbdev):
// each test skips when its device is absent, and the program exits 77 ("skipped") when every test skipped, so a
// harness without the device never counts it as a pass. Devices are chosen by environment variables:
//   ARREG_TEST_VIDEO        capture node (default /dev/video0); ARREG_TEST_VIDEO_INPUT: S_INPUT index (default -1)
//   ARREG_TEST_VIDEO_FORMAT auto | grey | yuyv (default auto); ARREG_TEST_VIDEO_FPS (default 25, vivid's 640x480 top)
//   ARREG_TEST_GPIOCHIP     chip for the output line (default gpiochip0); ARREG_TEST_GPIO_OUT offset (default 1)
//   ARREG_TEST_FB           framebuffer (default /dev/fb0)
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/linux/fb_display.hpp"
#include "hal/linux/gpiod_line.hpp"
#include "hal/linux/v4l2_camera.hpp"

namespace arreg::hal::linux_backend {
namespace {

std::string env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && v[0] != '\0' ? v : fallback;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

TEST(DeviceCamera, StreamsFramesInPlaceWithSequenceAndMonotonicTime) {
  const std::string dev = env("ARREG_TEST_VIDEO", "/dev/video0");
  if (!exists(dev)) GTEST_SKIP() << dev << " absent";
  CameraSpec spec;
  std::snprintf(spec.device.data(), spec.device.size(), "%s", dev.c_str());
  spec.input = std::atoi(env("ARREG_TEST_VIDEO_INPUT", "-1").c_str());
  const std::string format = env("ARREG_TEST_VIDEO_FORMAT", "auto");
  spec.format = format == "grey"   ? CameraFormatChoice::kGrey
                : format == "yuyv" ? CameraFormatChoice::kYuyv
                                   : CameraFormatChoice::kAuto;
  spec.fps = std::atoi(env("ARREG_TEST_VIDEO_FPS", "25").c_str());
  V4l2Camera cam;
  cam.configure(spec, nullptr);
  for (int round = 0; round < 2; ++round) {  // stop and start again: buffers are released and mapped anew
    ASSERT_TRUE(cam.start().isOk()) << cam.lastStep() << ": " << std::strerror(cam.lastErrno());
    const int bpp = cam.format() == PixelFormat::kYuyv ? 2 : 1;
    EXPECT_GE(cam.strideBytes(), spec.width * bpp);
    uint32_t lastSeq = 0;
    uint64_t lastNs = 0;
    for (int i = 0; i < 20; ++i) {
      Result<CameraFrame, CameraError> f = cam.nextFrame(2000);
      ASSERT_TRUE(f.isOk()) << "frame " << i << ": error " << int(f.error());
      const CameraFrame& fr = f.value();
      EXPECT_EQ(fr.pixels.width, spec.width);
      EXPECT_EQ(fr.pixels.height, spec.height);
      if (i > 0) {
        EXPECT_GT(fr.sequence, lastSeq);
        EXPECT_GE(fr.captureNs, lastNs);
      }
      EXPECT_GT(fr.captureNs, 0u);
      lastSeq = fr.sequence;
      lastNs = fr.captureNs;
      // The pixels are readable in place (the driver's mmap'd buffer).
      volatile uint8_t sink = fr.pixels.row(spec.height - 1)[spec.width * bpp - 1];
      (void)sink;
      cam.release(fr);
    }
    EXPECT_EQ(cam.stats().framesDelivered, uint32_t(20 * (round + 1)));
    cam.stop();
  }
}

TEST(DeviceGpio, OutputReadsBackAndASecondRequestIsBusy) {
  const std::string chip = env("ARREG_TEST_GPIOCHIP", "gpiochip0");
  if (!exists("/dev/" + chip) && !exists(chip)) GTEST_SKIP() << chip << " absent";
  GpioLineSpec spec;
  spec.used = true;
  std::snprintf(spec.chip.data(), spec.chip.size(), "%s", chip.c_str());
  spec.line = std::atoi(env("ARREG_TEST_GPIO_OUT", "1").c_str());
  GpiodOutput out;
  out.configure(spec);
  ASSERT_TRUE(out.open().isOk()) << std::strerror(out.lastErrno());
  for (bool level : {true, false, true, false}) {
    ASSERT_TRUE(out.set(level).isOk());
    const Result<bool, GpioError> v = out.readBack();
    ASSERT_TRUE(v.isOk());
    EXPECT_EQ(v.value(), level);
  }
  GpiodOutput second;
  second.configure(spec);
  const Status<GpioError> busy = second.open();
  ASSERT_FALSE(busy.isOk());
  EXPECT_EQ(busy.error(), GpioError::kLineBusy);
  out.close();
  EXPECT_TRUE(second.open().isOk());  // released: free again
}

TEST(DeviceFb, PresentConvertsBothEyesIntoTheVisiblePage) {
  const std::string dev = env("ARREG_TEST_FB", "/dev/fb0");
  if (!exists(dev)) GTEST_SKIP() << dev << " absent";
  DisplaySpec spec;
  spec.used = true;
  spec.deviceCount = 1;
  std::snprintf(spec.devices[0].data(), spec.devices[0].size(), "%s", dev.c_str());
  spec.eyeWidth = 64;
  spec.eyeHeight = 48;
  FbDisplay fb;
  ASSERT_TRUE(fb.configure(spec));
  ASSERT_TRUE(fb.open().isOk()) << fb.lastStep() << ": " << std::strerror(fb.lastErrno());
  for (int frame = 0; frame < 3; ++frame) {  // more than two presents: both pages of a panning driver are used
    GreyView left = fb.backBuffer(Eye::kLeft), right = fb.backBuffer(Eye::kRight);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        left.at(x, y) = 255;
        right.at(x, y) = uint8_t(frame % 2 == 0 ? 0 : 255);
      }
    ASSERT_TRUE(fb.present().isOk()) << fb.lastStep();
    const FbDisplay::Geometry g = fb.geometry(0);
    // Read the shown page back through the device node, independently of the mapping.
    const int fd = ::open(dev.c_str(), O_RDONLY);
    ASSERT_GE(fd, 0);
    const off_t page = off_t(g.page) * off_t(g.lineLength) * g.yres;
    std::vector<uint8_t> px(std::size_t(g.bytesPerPixel));
    ASSERT_EQ(::pread(fd, px.data(), px.size(), page + off_t(10) * off_t(g.lineLength) + 10 * g.bytesPerPixel),
              ssize_t(px.size()));
    uint32_t leftValue = 0;
    std::memcpy(&leftValue, px.data(), px.size());
    ASSERT_EQ(::pread(fd, px.data(), px.size(),
                      page + off_t(10) * off_t(g.lineLength) + off_t(g.xres / 2 + 10) * g.bytesPerPixel),
              ssize_t(px.size()));
    uint32_t rightValue = 0;
    std::memcpy(&rightValue, px.data(), px.size());
    ::close(fd);
    const uint32_t mask = g.bytesPerPixel == 4 ? 0xFFFFFFFFu : (1u << (8 * g.bytesPerPixel)) - 1;
    EXPECT_EQ(leftValue, g.white & mask);
    EXPECT_EQ(rightValue, frame % 2 == 0 ? 0u : g.white & mask);
  }
  fb.close();
}

}  // namespace
}  // namespace arreg::hal::linux_backend

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  const ::testing::UnitTest& u = *::testing::UnitTest::GetInstance();
  if (rc == 0 && u.test_to_run_count() > 0 && u.skipped_test_count() == u.test_to_run_count()) return 77;
  return rc;
}
