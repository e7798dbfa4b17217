#pragma once
/// @file camera.hpp
/// A frame source: a V4L2 frame grabber on the board, a renderer in the simulation.
#include <cstdint>

#include "core/image_view.hpp"
#include "core/result.hpp"

namespace arreg::hal {

enum class PixelFormat : uint8_t { kGrey8, kYuyv };

/// One captured frame, owned by the camera until release(). `pixels` views the driver's buffer in place.
struct CameraFrame {
  ImageView<const uint8_t> pixels;  ///< kGrey8: one byte a pixel; kYuyv: width counts pixels, stride bytes (2/px)
  PixelFormat format = PixelFormat::kGrey8;
  uint64_t captureNs = 0;  ///< capture time on the hal::Clock time base (driver timestamp on the board)
  uint32_t sequence = 0;   ///< the driver's frame counter; a gap means dropped frames
  int bufferIndex = -1;    ///< the backend's handle for release()
};

struct CameraStats {
  uint32_t framesDelivered = 0;
  uint32_t framesDropped = 0;  ///< counted from gaps in the sequence numbers
  uint32_t timeouts = 0;
  uint32_t reopens = 0;  ///< times the device vanished and was opened again
};

enum class CameraError : uint8_t { kNotStarted, kTimeout, kDeviceLost, kFormatUnsupported, kIo, kEndOfStream };

/// Lifecycle: constructed stopped. start() opens and starts streaming; then nextFrame() / release() alternate, with at
/// most one frame held at a time; stop() ends streaming (legal in any state). nextFrame() and release() are allowed in
/// the frame loop and never allocate; start() and stop() are not frame-loop calls.
class Camera {
 public:
  virtual ~Camera() = default;
  virtual Status<CameraError> start() = 0;
  /// Waits up to timeoutMs for the next frame.
  virtual Result<CameraFrame, CameraError> nextFrame(uint32_t timeoutMs) = 0;
  /// Hands the frame's buffer back to the driver; the view is invalid afterwards.
  virtual void release(const CameraFrame& frame) = 0;
  virtual void stop() = 0;
  virtual CameraStats stats() const = 0;
};

}  // namespace arreg::hal
