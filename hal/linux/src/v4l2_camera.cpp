#include "hal/linux/v4l2_camera.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "sys_io.hpp"

namespace arreg::hal::linux_backend {
namespace {

constexpr uint32_t kFirstBackoffMs = 200;
constexpr uint32_t kMaxBackoffMs = 3200;

/// A vanished device: unplugged USB (ENODEV), a driver that gave up (EIO), or a descriptor the kernel revoked.
bool isDeviceLost(int err) { return err == ENODEV || err == EIO || err == ENXIO || err == EBADF; }

}  // namespace

void V4l2Camera::configure(const CameraSpec& spec, LogSink log) {
  stop();
  spec_ = spec;
  log_ = log;
  stats_ = {};
  lost_ = false;
}

void V4l2Camera::log(LogLevel level, const char* fmt, ...) {
  if (log_ == nullptr) return;
  char text[512];
  va_list ap;
  va_start(ap, fmt);
  (void)vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  log_(level, text);
}

Status<CameraError> V4l2Camera::fail(CameraError e, const char* step, int err) {
  lastErrno_ = err;
  lastStep_ = step;
  teardown();
  return e;
}

Status<CameraError> V4l2Camera::openDevice() {
  const int fd = sysOpen(spec_.device.data(), O_RDWR | O_NONBLOCK);
  if (fd < 0)
    return fail(isDeviceLost(-fd) || -fd == ENOENT ? CameraError::kDeviceLost : CameraError::kIo, "open", -fd);
  fd_ = fd;
  v4l2_capability cap{};
  if (const int r = sysIoctl(fd_, VIDIOC_QUERYCAP, &cap); r < 0) return fail(CameraError::kIo, "VIDIOC_QUERYCAP", -r);
  const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0 || (caps & V4L2_CAP_STREAMING) == 0)
    return fail(CameraError::kFormatUnsupported, "VIDIOC_QUERYCAP (no streaming video capture)", ENOTTY);
  if (spec_.input >= 0) {
    int input = spec_.input;
    if (const int r = sysIoctl(fd_, VIDIOC_S_INPUT, &input); r < 0) return fail(CameraError::kIo, "VIDIOC_S_INPUT", -r);
  }
  return Status<CameraError>::ok();
}

Status<CameraError> V4l2Camera::trySetFormat(uint32_t fourcc) {
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  f.fmt.pix.width = uint32_t(spec_.width);
  f.fmt.pix.height = uint32_t(spec_.height);
  f.fmt.pix.pixelformat = fourcc;
  f.fmt.pix.field = V4L2_FIELD_NONE;
  // Zero, so the driver computes them for this format: vivid otherwise keeps a larger bytesperline from before.
  f.fmt.pix.bytesperline = 0;
  f.fmt.pix.sizeimage = 0;
  if (const int r = sysIoctl(fd_, VIDIOC_S_FMT, &f); r < 0) {
    lastErrno_ = -r;
    lastStep_ = "VIDIOC_S_FMT";
    return -r == EINVAL ? CameraError::kFormatUnsupported : CameraError::kIo;
  }
  const int bytesPerPixel = fourcc == V4L2_PIX_FMT_YUYV ? 2 : 1;
  // The driver may substitute a format or size: the intrinsics are for exactly this size, so anything else fails.
  if (f.fmt.pix.pixelformat != fourcc || int(f.fmt.pix.width) != spec_.width || int(f.fmt.pix.height) != spec_.height ||
      int(f.fmt.pix.bytesperline) < spec_.width * bytesPerPixel) {
    lastErrno_ = EINVAL;
    lastStep_ = "VIDIOC_S_FMT (driver chose another format or size)";
    return CameraError::kFormatUnsupported;
  }
  format_ = fourcc == V4L2_PIX_FMT_YUYV ? PixelFormat::kYuyv : PixelFormat::kGrey8;
  strideBytes_ = int(f.fmt.pix.bytesperline);
  return Status<CameraError>::ok();
}

Status<CameraError> V4l2Camera::setFormat() {
  Status<CameraError> s = CameraError::kFormatUnsupported;
  if (spec_.format != CameraFormatChoice::kYuyv) s = trySetFormat(V4L2_PIX_FMT_GREY);
  if (!s && s.error() == CameraError::kFormatUnsupported && spec_.format != CameraFormatChoice::kGrey)
    s = trySetFormat(V4L2_PIX_FMT_YUYV);
  if (!s) return fail(s.error(), lastStep_, lastErrno_);
  return s;
}

Status<CameraError> V4l2Camera::setFrameRate() {
  v4l2_streamparm p{};
  p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (const int r = sysIoctl(fd_, VIDIOC_G_PARM, &p); r < 0 || (p.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) == 0)
    return Status<CameraError>::ok();  // the driver has a fixed rate: nothing to set
  p.parm.capture.timeperframe.numerator = 1;
  p.parm.capture.timeperframe.denominator = uint32_t(spec_.fps);
  if (const int r = sysIoctl(fd_, VIDIOC_S_PARM, &p); r < 0) return fail(CameraError::kIo, "VIDIOC_S_PARM", -r);
  return Status<CameraError>::ok();
}

Status<CameraError> V4l2Camera::mapBuffers() {
  v4l2_requestbuffers req{};
  req.count = uint32_t(spec_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (const int r = sysIoctl(fd_, VIDIOC_REQBUFS, &req); r < 0) return fail(CameraError::kIo, "VIDIOC_REQBUFS", -r);
  if (req.count < 2 || req.count > uint32_t(kMaxCameraBuffers))
    return fail(CameraError::kIo, "VIDIOC_REQBUFS (buffer count)", ENOMEM);
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (const int r = sysIoctl(fd_, VIDIOC_QUERYBUF, &b); r < 0) return fail(CameraError::kIo, "VIDIOC_QUERYBUF", -r);
    int err = 0;
    void* p = sysMapShared(fd_, b.length, long(b.m.offset), true, err);
    if (p == nullptr) return fail(CameraError::kIo, "mmap", err);
    buffers_[i] = Buffer{p, b.length};
    bufferCount_ = int(i + 1);
    if (const int r = sysIoctl(fd_, VIDIOC_QBUF, &b); r < 0) return fail(CameraError::kIo, "VIDIOC_QBUF", -r);
  }
  return Status<CameraError>::ok();
}

Status<CameraError> V4l2Camera::start() {
  if (streaming_) return Status<CameraError>::ok();
  if (auto s = openDevice(); !s) return s;
  if (auto s = setFormat(); !s) return s;
  if (auto s = setFrameRate(); !s) return s;
  if (auto s = mapBuffers(); !s) return s;
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (const int r = sysIoctl(fd_, VIDIOC_STREAMON, &type); r < 0) return fail(CameraError::kIo, "VIDIOC_STREAMON", -r);
  streaming_ = true;
  haveSequence_ = false;
  lastErrno_ = 0;
  lastStep_ = "";
  return Status<CameraError>::ok();
}

void V4l2Camera::teardown() {
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)sysIoctl(fd_, VIDIOC_STREAMOFF, &type);  // fails on a vanished device; the close below still frees it
  }
  streaming_ = false;
  for (int i = 0; i < bufferCount_; ++i) sysUnmap(buffers_[std::size_t(i)].start, buffers_[std::size_t(i)].length);
  buffers_ = {};
  bufferCount_ = 0;
  sysClose(fd_);
}

void V4l2Camera::stop() {
  teardown();
  lost_ = false;
}

Result<CameraFrame, CameraError> V4l2Camera::lose(int err, const char* step) {
  teardown();
  lastErrno_ = err;
  lastStep_ = step;
  lost_ = true;
  backoffMs_ = kFirstBackoffMs;
  retryAtNs_ = monotonicNs() + uint64_t(backoffMs_) * 1000000u;
  log(LogLevel::kWarn, "camera %s: device lost (%s), reopening in %u ms", spec_.device.data(), errnoText(err),
      unsigned(backoffMs_));
  return CameraError::kDeviceLost;
}

Result<CameraFrame, CameraError> V4l2Camera::retryLost(uint32_t timeoutMs) {
  const uint64_t now = monotonicNs();
  if (now < retryAtNs_) {
    const uint64_t waitMs = (retryAtNs_ - now + 999999) / 1000000;
    sysSleepMs(uint32_t(waitMs < timeoutMs ? waitMs : timeoutMs));
    return CameraError::kDeviceLost;
  }
  if (!start()) {
    backoffMs_ = backoffMs_ * 2 > kMaxBackoffMs ? kMaxBackoffMs : backoffMs_ * 2;
    retryAtNs_ = monotonicNs() + uint64_t(backoffMs_) * 1000000u;
    return CameraError::kDeviceLost;
  }
  lost_ = false;
  ++stats_.reopens;
  log(LogLevel::kInfo, "camera %s: reopened", spec_.device.data());
  return CameraError::kTimeout;  // streaming again; the next call waits for a frame
}

Result<CameraFrame, CameraError> V4l2Camera::dequeue() {
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (const int r = sysIoctl(fd_, VIDIOC_DQBUF, &b); r < 0) {
    if (-r == EAGAIN) return CameraError::kTimeout;
    if (isDeviceLost(-r)) return lose(-r, "VIDIOC_DQBUF");
    lastErrno_ = -r;
    lastStep_ = "VIDIOC_DQBUF";
    return CameraError::kIo;
  }
  const std::size_t needed = std::size_t(strideBytes_) * std::size_t(spec_.height);
  if (b.index >= uint32_t(bufferCount_) || (b.flags & V4L2_BUF_FLAG_ERROR) != 0 ||
      (b.bytesused != 0 && b.bytesused < needed) || buffers_[b.index].length < needed) {
    (void)sysIoctl(fd_, VIDIOC_QBUF, &b);  // a corrupt or short frame: hand it straight back
    lastErrno_ = EIO;
    lastStep_ = "VIDIOC_DQBUF (corrupt or short frame)";
    return CameraError::kIo;
  }
  if (haveSequence_ && b.sequence > lastSequence_ + 1) stats_.framesDropped += b.sequence - lastSequence_ - 1;
  haveSequence_ = true;
  lastSequence_ = b.sequence;
  ++stats_.framesDelivered;
  CameraFrame f;
  const auto* data = static_cast<const uint8_t*>(buffers_[b.index].start);
  f.pixels = ImageView<const uint8_t>{data, spec_.width, spec_.height, strideBytes_};
  f.format = format_;
  f.sequence = b.sequence;
  f.bufferIndex = int(b.index);
  const bool monotonic = (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  f.captureNs =
      monotonic ? uint64_t(b.timestamp.tv_sec) * 1000000000u + uint64_t(b.timestamp.tv_usec) * 1000u : monotonicNs();
  return f;
}

Result<CameraFrame, CameraError> V4l2Camera::nextFrame(uint32_t timeoutMs) {
  if (lost_) return retryLost(timeoutMs);
  if (!streaming_) return CameraError::kNotStarted;
  const int r = sysPollOne(fd_, POLLIN, int(timeoutMs));
  if (r == -EINTR) return CameraError::kTimeout;  // a signal: let the caller look at its stop flag
  if (r < 0) return lose(-r, "poll");
  if (r == 0) {
    ++stats_.timeouts;
    return CameraError::kTimeout;
  }
  // POLLERR without a buffer also lands in DQBUF, which says what happened (ENODEV when unplugged).
  return dequeue();
}

void V4l2Camera::release(const CameraFrame& frame) {
  if (!streaming_ || frame.bufferIndex < 0 || frame.bufferIndex >= bufferCount_) return;
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = uint32_t(frame.bufferIndex);
  if (const int r = sysIoctl(fd_, VIDIOC_QBUF, &b); r < 0 && isDeviceLost(-r)) (void)lose(-r, "VIDIOC_QBUF");
}

}  // namespace arreg::hal::linux_backend
