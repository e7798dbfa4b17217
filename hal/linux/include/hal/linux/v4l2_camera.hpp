#pragma once
/// @file v4l2_camera.hpp
/// hal::Camera over V4L2 memory-mapped streaming (Linux media API, "Streaming I/O (Memory Mapping)").
///
/// Lifecycle (Camera's contract, plus fault handling):
///   stopped --start()--> streaming: open, QUERYCAP, S_INPUT (optional), S_FMT (GREY, else YUYV), S_PARM, REQBUFS,
///   QUERYBUF + mmap per buffer, QBUF all, STREAMON. A failing start() leaves it stopped, nothing held.
///   streaming: nextFrame() polls and DQBUFs; release() QBUFs. At most one frame is held.
///   streaming --ENODEV/EIO--> lost: buffers unmapped, device closed, kDeviceLost returned and logged once; every
///   later nextFrame() retries start() when the backoff (200 ms, doubling to 3.2 s) has passed, otherwise waits;
///   a successful retry counts a reopen and is logged.
///   any --stop()--> stopped (STREAMOFF, munmap, close).
/// nextFrame() and release() never allocate; the frame views the mmap'd buffer in place.
#include <array>
#include <cstdint>

#include "hal/board.hpp"
#include "hal/camera.hpp"

namespace arreg::hal::linux_backend {

class V4l2Camera final : public Camera {
 public:
  V4l2Camera() = default;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;
  ~V4l2Camera() override { stop(); }

  /// Init time, while stopped. `log` may be nullptr (silent).
  void configure(const CameraSpec& spec, LogSink log);
  Status<CameraError> start() override;
  Result<CameraFrame, CameraError> nextFrame(uint32_t timeoutMs) override;
  void release(const CameraFrame& frame) override;
  void stop() override;
  CameraStats stats() const override { return stats_; }

  /// errno of the last failure (0 if none) and what was being done ("VIDIOC_S_FMT", "open", ...).
  int lastErrno() const { return lastErrno_; }
  const char* lastStep() const { return lastStep_; }
  PixelFormat format() const { return format_; }
  int strideBytes() const { return strideBytes_; }

 private:
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  Status<CameraError> fail(CameraError e, const char* step, int err);
  Status<CameraError> openDevice();
  Status<CameraError> setFormat();
  Status<CameraError> trySetFormat(uint32_t fourcc);
  Status<CameraError> setFrameRate();
  Status<CameraError> mapBuffers();
  void teardown();
  Result<CameraFrame, CameraError> lose(int err, const char* step);
  Result<CameraFrame, CameraError> retryLost(uint32_t timeoutMs);
  Result<CameraFrame, CameraError> dequeue();
  void log(LogLevel level, const char* fmt, ...) __attribute__((format(printf, 3, 4)));

  CameraSpec spec_{};
  LogSink log_ = nullptr;
  int fd_ = -1;
  bool streaming_ = false;
  bool lost_ = false;
  uint32_t backoffMs_ = 0;
  uint64_t retryAtNs_ = 0;
  std::array<Buffer, kMaxCameraBuffers> buffers_{};
  int bufferCount_ = 0;
  PixelFormat format_ = PixelFormat::kGrey8;
  int strideBytes_ = 0;
  bool haveSequence_ = false;
  uint32_t lastSequence_ = 0;
  CameraStats stats_{};
  int lastErrno_ = 0;
  const char* lastStep_ = "";
};

}  // namespace arreg::hal::linux_backend
