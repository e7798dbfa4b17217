// hal/linux on the host, without hardware: the termios link over a pty pair (order, ring overrun, reopen after the
// far end closes), and the failure reports of the GPIO, display and camera drivers when their device is absent or
// is not what it claims to be. The hardware paths themselves run in the VMs (hal_linux_device_test).
#include <errno.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "hal/board.hpp"
#include "hal/linux/fb_display.hpp"
#include "hal/linux/gpiod_line.hpp"
#include "hal/linux/serial_link.hpp"
#include "hal/linux/v4l2_camera.hpp"
#include "temp_dir.hpp"

namespace arreg::hal::linux_backend {
namespace {

/// A pty pair: the test writes the master, the link reads the slave (a tty, like a UART).
struct Pty {
  int master = -1;
  std::string slavePath;
  Pty() {
    int slave = -1;
    char name[128] = {};
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) return;
    slavePath = name;
    ::close(slave);  // the link opens it by path
  }
  ~Pty() { closeMaster(); }
  void closeMaster() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  void send(const std::vector<uint8_t>& bytes) const {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(master, bytes.data() + done, bytes.size() - done);
      ASSERT_GT(n, 0) << "pty write: " << strerror(errno);
      done += std::size_t(n);
    }
  }
};

std::vector<uint8_t> pattern(std::size_t n, uint32_t seed) {
  std::vector<uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = uint8_t((i * 131u + seed * 7u + (i >> 8)) & 0xFF);
  return v;
}

/// Reads from the link until `n` bytes came or 2000 polls passed (the pty delivers asynchronously).
std::vector<uint8_t> readAll(SerialLink& link, std::size_t n) {
  std::vector<uint8_t> got;
  std::array<uint8_t, 100> chunk{};
  for (int tries = 0; got.size() < n && tries < 2000; ++tries) {
    uint64_t at = 0;
    const auto r = link.read(chunk.data(), chunk.size(), at);
    if (!r) break;
    got.insert(got.end(), chunk.begin(), chunk.begin() + long(r.value()));
    if (r.value() == 0) ::usleep(1000);
  }
  return got;
}

TEST(SerialLink, BytesArriveInOrderThroughTermiosRaw) {
  Pty pty;
  ASSERT_GE(pty.master, 0);
  SerialLink link;
  link.configure(pty.slavePath.c_str(), 115200, 1000);
  ASSERT_TRUE(link.open().isOk()) << strerror(link.lastErrno());
  // Raw mode: CR, LF, ^C, ^S, 0x00 and 0xFF pass unchanged.
  std::vector<uint8_t> sent = pattern(3000, 1);
  sent[0] = '\r';
  sent[1] = '\n';
  sent[2] = 0x03;
  sent[3] = 0x13;
  sent[4] = 0x00;
  sent[5] = 0xFF;
  pty.send(sent);
  EXPECT_EQ(readAll(link, sent.size()), sent);
  EXPECT_EQ(link.stats().bytesRead, sent.size());
  EXPECT_EQ(link.stats().overruns, 0u);
}

TEST(SerialLink, RingOverrunIsCountedWhenTheProducerOutrunsTheReader) {
  Pty pty;
  ASSERT_GE(pty.master, 0);
  SerialLink link;
  link.configure(pty.slavePath.c_str(), 115200, 1000);
  ASSERT_TRUE(link.open().isOk());
  constexpr long kBurst = 3000;
  constexpr int kBursts = int(kSerialRingBytes / kBurst) + 2;
  const std::vector<uint8_t> sent = pattern(std::size_t(kBursts * kBurst), 2);
  // Bursts of 3000 with the ring never drained: everything past kSerialRingBytes does not fit.
  for (int burst = 0; burst < kBursts; ++burst) {
    pty.send(std::vector<uint8_t>(sent.begin() + burst * kBurst, sent.begin() + (burst + 1) * kBurst));
    for (int tries = 0; link.stats().bytesRead < uint64_t(burst + 1) * kBurst && tries < 2000; ++tries) {
      ASSERT_TRUE(link.pump().isOk());
      if (link.stats().bytesRead < uint64_t(burst + 1) * kBurst) ::usleep(1000);
    }
  }
  ASSERT_EQ(link.stats().bytesRead, sent.size());
  EXPECT_EQ(link.buffered(), kSerialRingBytes);
  // The gap is reported only once the bytes before it are out, and read() stops at it.
  EXPECT_EQ(link.stats().overruns, 0u);
  std::vector<uint8_t> kept(kSerialRingBytes + 100);
  uint64_t at = 0;
  const auto r = link.read(kept.data(), kept.size(), at);
  ASSERT_TRUE(r.isOk());
  ASSERT_EQ(r.value(), kSerialRingBytes);
  kept.resize(r.value());
  EXPECT_EQ(link.stats().overruns, sent.size() - kSerialRingBytes);
  // The oldest bytes are the ones kept, in order.
  EXPECT_EQ(kept, std::vector<uint8_t>(sent.begin(), sent.begin() + long(kSerialRingBytes)));
  // After the gap the stream continues with what arrives next.
  pty.send({9, 8, 7});
  EXPECT_EQ(readAll(link, 3), (std::vector<uint8_t>{9, 8, 7}));
}

TEST(SerialLink, ReopensAfterTheFarEndClosesAndThePortReturns) {
  test::TempDir dir;
  const std::string path = dir.file("ttyIMU");  // a stable name, like /dev/ttyUSB0 coming back
  auto first = std::make_unique<Pty>();
  ASSERT_EQ(::symlink(first->slavePath.c_str(), path.c_str()), 0);
  SerialLink link;
  link.configure(path.c_str(), 115200, 0);  // retry on every read
  ASSERT_TRUE(link.open().isOk());
  first->send({1, 2, 3});
  EXPECT_EQ(readAll(link, 3), (std::vector<uint8_t>{1, 2, 3}));
  first->closeMaster();  // the slave hangs up
  uint64_t at = 0;
  std::array<uint8_t, 16> buf{};
  Result<std::size_t, ImuLinkError> r = link.read(buf.data(), buf.size(), at);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.error(), ImuLinkError::kDeviceLost);
  EXPECT_FALSE(link.isOpen());
  // While the name is gone the link keeps reporting it is not open.
  ASSERT_EQ(::unlink(path.c_str()), 0);
  r = link.read(buf.data(), buf.size(), at);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.error(), ImuLinkError::kNotOpen);
  Pty second;
  ASSERT_EQ(::symlink(second.slavePath.c_str(), path.c_str()), 0);
  // The next read reopens (and sets raw mode: bytes sent before it would meet the cooked line discipline).
  r = link.read(buf.data(), buf.size(), at);
  ASSERT_TRUE(r.isOk());
  EXPECT_TRUE(link.isOpen());
  second.send({4, 5, 6, 7});
  EXPECT_EQ(readAll(link, 4), (std::vector<uint8_t>{4, 5, 6, 7}));
  EXPECT_EQ(link.reopens(), 1u);
}

TEST(SerialLink, MissingPortAndUnsupportedBaudAreReported) {
  SerialLink link;
  link.configure("/dev/arreg-no-such-tty", 115200, 1000);
  const auto missing = link.open();
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.error(), ImuLinkError::kNotOpen);
  EXPECT_EQ(link.lastErrno(), ENOENT);
  Pty pty;
  link.configure(pty.slavePath.c_str(), 12345, 1000);
  const auto baud = link.open();
  ASSERT_FALSE(baud.isOk());
  EXPECT_EQ(baud.error(), ImuLinkError::kIo);
  EXPECT_FALSE(serialBaudSupported(12345));
  for (uint32_t b : kSerialBauds) EXPECT_TRUE(serialBaudSupported(b)) << b;
  // A regular file is not a tty: tcgetattr fails.
  test::TempDir dir;
  link.configure(dir.write("notatty", "x").c_str(), 115200, 1000);
  const auto notTty = link.open();
  ASSERT_FALSE(notTty.isOk());
  EXPECT_EQ(notTty.error(), ImuLinkError::kIo);
  EXPECT_EQ(link.lastErrno(), ENOTTY);
}

GpioLineSpec chipLine(const char* chip, int line) {
  GpioLineSpec s;
  s.used = true;
  std::snprintf(s.chip.data(), s.chip.size(), "%s", chip);
  s.line = line;
  return s;
}

TEST(GpiodLine, AbsentChipAndUnknownLineNameAreChipAbsent) {
  GpiodOutput out;
  EXPECT_EQ(out.set(true).error(), GpioError::kNotOpen);
  out.configure(chipLine("arreg-no-such-chip", 1));
  const auto s = out.open();
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), GpioError::kChipAbsent);
  EXPECT_EQ(out.set(true).error(), GpioError::kNotOpen);
  GpiodInput in;
  GpioLineSpec byName;
  byName.used = true;
  std::snprintf(byName.name.data(), byName.name.size(), "arreg-no-such-line");
  in.configure(byName);
  const auto n = in.open();
  ASSERT_FALSE(n.isOk());
  EXPECT_EQ(n.error(), GpioError::kChipAbsent);
  EXPECT_EQ(in.waitEdge(0).error(), GpioError::kNotOpen);
  char desc[96];
  EXPECT_STREQ(in.describe(desc, sizeof desc), "line \"arreg-no-such-line\"");
  EXPECT_STREQ(std::string(gpiodVersion()).substr(0, 2).c_str(), "1.");
}

DisplaySpec fbSpec(const std::string& dev) {
  DisplaySpec d;
  d.used = true;
  d.deviceCount = 1;
  std::snprintf(d.devices[0].data(), d.devices[0].size(), "%s", dev.c_str());
  d.eyeWidth = 64;
  d.eyeHeight = 48;
  return d;
}

TEST(FbDisplay, OpenFailuresAreReportedAndTheEyeBuffersStillWork) {
  FbDisplay fb;
  ASSERT_TRUE(fb.configure(fbSpec("/dev/arreg-no-such-fb")));
  const auto missing = fb.open();
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.error(), DisplayError::kNotOpen);
  EXPECT_EQ(fb.lastErrno(), ENOENT);
  EXPECT_STREQ(fb.lastDevice(), "/dev/arreg-no-such-fb");
  EXPECT_EQ(fb.present().error(), DisplayError::kNotOpen);
  const GreyView eye = fb.backBuffer(Eye::kRight);
  ASSERT_EQ(eye.width, 64);
  ASSERT_EQ(eye.height, 48);
  eye.at(63, 47) = 200;  // writable, in bounds
  EXPECT_EQ(fb.info().eyeWidth, 64);
  // A regular file has no screen info.
  test::TempDir dir;
  ASSERT_TRUE(fb.configure(fbSpec(dir.write("fb", std::string(4096, '\0')))));
  const auto notFb = fb.open();
  ASSERT_FALSE(notFb.isOk());
  EXPECT_EQ(notFb.error(), DisplayError::kIo);
  EXPECT_EQ(fb.lastErrno(), ENOTTY);
  EXPECT_STREQ(fb.lastStep(), "FBIOGET_VSCREENINFO");
  DisplaySpec bad = fbSpec("/dev/fb0");
  bad.eyeWidth = limits::kMaxDisplayWidth + 1;
  EXPECT_FALSE(fb.configure(bad));
}

CameraSpec cameraSpec(const char* dev) {
  CameraSpec c;
  std::snprintf(c.device.data(), c.device.size(), "%s", dev);
  return c;
}

TEST(V4l2Camera, NonexistentDeviceAndNonVideoDeviceAreReported) {
  V4l2Camera cam;
  EXPECT_EQ(cam.nextFrame(0).error(), CameraError::kNotStarted);
  cam.configure(cameraSpec("/dev/arreg-no-such-video"), nullptr);
  const auto missing = cam.start();
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.error(), CameraError::kDeviceLost);
  EXPECT_EQ(cam.lastErrno(), ENOENT);
  EXPECT_STREQ(cam.lastStep(), "open");
  EXPECT_EQ(cam.nextFrame(0).error(), CameraError::kNotStarted);
  cam.configure(cameraSpec("/dev/null"), nullptr);  // opens, but answers no V4L2 ioctl
  const auto notVideo = cam.start();
  ASSERT_FALSE(notVideo.isOk());
  EXPECT_EQ(notVideo.error(), CameraError::kIo);
  EXPECT_STREQ(cam.lastStep(), "VIDIOC_QUERYCAP");
  EXPECT_EQ(cam.stats().framesDelivered, 0u);
}

std::vector<std::string> gLogged;
void collect(LogLevel level, const char* message) {
  gLogged.push_back(std::string(level == LogLevel::kWarn   ? "warn "
                                : level == LogLevel::kInfo ? "info "
                                                           : "error ") +
                    message);
}

TEST(LinuxBoard, AbsentOptionalDevicesAreReportedOnceAndTheLoopSeesWorkingStandIns) {
  BoardSpec spec;
  spec.camera = cameraSpec("/dev/arreg-no-such-video");
  spec.imu.used = true;
  std::snprintf(spec.imu.port.data(), spec.imu.port.size(), "/dev/arreg-no-such-tty");
  spec.statusLed = chipLine("arreg-no-such-chip", 1);
  spec.display = fbSpec("/dev/arreg-no-such-fb");
  spec.retryPeriodMs = 0;  // retry on every call: the report must still come only once
  gLogged.clear();
  Board& board = configureBoard(spec, collect);
  Platform& p = board.platform();
  EXPECT_TRUE(p.imu.open().isOk());
  EXPECT_TRUE(p.statusLed.open().isOk());
  EXPECT_TRUE(p.cameraTrigger.open().isOk());  // not configured: never opened, always fine
  EXPECT_TRUE(p.display.open().isOk());
  for (int frame = 0; frame < 5; ++frame) {
    uint64_t at = 0;
    std::array<uint8_t, 8> buf{};
    const auto r = p.imu.read(buf.data(), buf.size(), at);
    ASSERT_TRUE(r.isOk());
    EXPECT_EQ(r.value(), 0u);
    EXPECT_TRUE(p.statusLed.set(frame % 2 == 0).isOk());
    EXPECT_TRUE(p.display.present().isOk());
    EXPECT_EQ(p.display.backBuffer(Eye::kLeft).width, 64);
    board.service();
  }
  ASSERT_EQ(gLogged.size(), 3u);
  EXPECT_EQ(gLogged[0],
            "warn imu /dev/arreg-no-such-tty: cannot open (No such file or directory), retrying every 0 ms");
  EXPECT_EQ(gLogged[1].rfind("warn gpio status_led arreg-no-such-chip line 1: cannot open (", 0), 0u) << gLogged[1];
  EXPECT_EQ(gLogged[2],
            "warn display /dev/arreg-no-such-fb: cannot open: open (No such file or directory), retrying every 0 ms");
  EXPECT_EQ(board.stats().presents, 0u);
  EXPECT_EQ(board.stats().presentErrors, 0u);
  EXPECT_FALSE(p.camera.start().isOk());  // the camera is required: its failure is the caller's to report
  char why[128];
  EXPECT_STREQ(board.cameraProblem(why, sizeof why), "open: No such file or directory");
  p.camera.stop();
}

}  // namespace
}  // namespace arreg::hal::linux_backend
