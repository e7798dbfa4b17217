#include "hal/linux/serial_link.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <termios.h>

#include "sys_io.hpp"

namespace arreg::hal::linux_backend {
namespace {

struct BaudEntry {
  uint32_t baud;
  speed_t constant;
};
constexpr BaudEntry kBauds[] = {{9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
                                {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
                                {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1500000, B1500000},
                                {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000}};

bool baudConstant(uint32_t baud, speed_t& out) {
  for (const BaudEntry& e : kBauds)
    if (e.baud == baud) {
      out = e.constant;
      return true;
    }
  return false;
}

/// Raw 8N1, receiver on, modem lines ignored, no flow control, reads return at once (VMIN = VTIME = 0).
int configureTty(int fd, speed_t speed) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return errno;
  ::cfmakeraw(&t);
  t.c_cflag &= ~tcflag_t(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~tcflag_t(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0) return errno;
  if (::tcsetattr(fd, TCSANOW, &t) != 0) return errno;
  return 0;
}

bool isLost(int err) { return err == EIO || err == ENODEV || err == ENXIO || err == EBADF; }

}  // namespace

bool serialBaudSupported(uint32_t baud) {
  speed_t s{};
  return baudConstant(baud, s);
}

void SerialLink::configure(const char* path, uint32_t baud, uint32_t retryPeriodMs) {
  close();
  (void)snprintf(path_.data(), path_.size(), "%s", path);
  baud_ = baud;
  retryPeriodMs_ = retryPeriodMs;
  stats_ = {};
  reopens_ = 0;
}

Status<ImuLinkError> SerialLink::open() {
  wanted_ = true;
  if (fd_ >= 0) return Status<ImuLinkError>::ok();
  speed_t speed{};
  if (!baudConstant(baud_, speed)) {
    lastErrno_ = EINVAL;
    return ImuLinkError::kIo;
  }
  const int fd = sysOpen(path_.data(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  retryAtNs_ = monotonicNs() + uint64_t(retryPeriodMs_) * 1000000u;
  if (fd < 0) {
    lastErrno_ = -fd;
    return ImuLinkError::kNotOpen;
  }
  if (const int err = configureTty(fd, speed); err != 0) {
    int f = fd;
    sysClose(f);
    lastErrno_ = err;
    return ImuLinkError::kIo;
  }
  fd_ = fd;
  haveIcount_ = false;
  readIcount();
  lastErrno_ = 0;
  return Status<ImuLinkError>::ok();
}

void SerialLink::close() {
  wanted_ = false;
  sysClose(fd_);
  ring_.clear();
  gapBytes_ = 0;
}

Status<ImuLinkError> SerialLink::lose(int err) {
  lastErrno_ = err;
  sysClose(fd_);
  retryAtNs_ = monotonicNs() + uint64_t(retryPeriodMs_) * 1000000u;
  return ImuLinkError::kDeviceLost;
}

void SerialLink::readIcount() {
  serial_icounter_struct c{};
  if (sysIoctl(fd_, TIOCGICOUNT, &c) < 0) return;  // ptys, USB adapters without counters: ring overruns only
  const uint32_t hw = uint32_t(c.overrun) + uint32_t(c.buf_overrun);
  if (haveIcount_) stats_.overruns += hw - lastHwOverruns_;
  haveIcount_ = true;
  lastHwOverruns_ = hw;
}

Status<ImuLinkError> SerialLink::pump() {
  if (fd_ < 0) return ImuLinkError::kNotOpen;
  // A hung-up tty (the far end closed a pty, USB unplugged) polls POLLHUP/POLLERR and reads 0 forever.
  const int ev = sysPollOne(fd_, POLLIN, 0);
  if (ev > 0 && (ev & (POLLHUP | POLLERR | POLLNVAL)) != 0) return lose((ev & POLLNVAL) != 0 ? EBADF : EIO);
  std::array<uint8_t, 512> chunk{};
  for (;;) {
    const long n = sysRead(fd_, chunk.data(), chunk.size());
    if (n == -EAGAIN || n == 0) break;
    if (n < 0) return isLost(int(-n)) ? lose(int(-n)) : Status<ImuLinkError>(ImuLinkError::kIo);
    stats_.bytesRead += uint64_t(n);
    for (long i = 0; i < n; ++i) {
      if (ring_.push(chunk[std::size_t(i)])) continue;
      if (gapBytes_ == 0) gapAt_ = ring_.size();
      ++gapBytes_;
    }
    if (std::size_t(n) < chunk.size()) break;
  }
  readIcount();
  return Status<ImuLinkError>::ok();
}

Result<std::size_t, ImuLinkError> SerialLink::read(uint8_t* dst, std::size_t capacity, uint64_t& arrivalNs) {
  if (fd_ < 0) {
    if (!wanted_) return ImuLinkError::kNotOpen;
    if (monotonicNs() < retryAtNs_ || !open()) return ImuLinkError::kNotOpen;
    ++reopens_;
  }
  if (const auto s = pump(); !s) return s.error();
  arrivalNs = monotonicNs();
  const std::size_t limit = gapBytes_ > 0 && gapAt_ < capacity ? gapAt_ : capacity;
  std::size_t n = 0;
  while (n < limit && ring_.pop(dst[n])) ++n;
  if (gapBytes_ > 0) {
    gapAt_ -= n;
    if (gapAt_ == 0) {  // everything before the gap is out: report it now
      stats_.overruns += gapBytes_;
      gapBytes_ = 0;
    }
  }
  return n;
}

}  // namespace arreg::hal::linux_backend
