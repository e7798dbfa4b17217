#pragma once
/// @file board.hpp
/// The board program's devices as its config file names them, behind the HAL interfaces. The Linux backend
/// (hal/linux/src/linux_platform.cpp, the wiring file) implements configureBoard() with every driver object static;
/// firmware/board/src/arreg_fw_main.cpp uses only this declaration, so firmware/ never sees a kernel header.
///
/// Optional devices (IMU, GPIO lines, display) that cannot be opened are reported once through the log sink, the
/// frame loop gets a stand-in that reports success and does nothing, and service() retries opening them every
/// BoardSpec::retryPeriodMs until they appear. The camera is required: its faults are reported as errors of
/// Camera::nextFrame() and the camera reopens itself with backoff.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/platform.hpp"

namespace arreg::hal {

/// Bytes of a device path or GPIO name held by the config, NUL included.
inline constexpr std::size_t kDevicePathBytes = 256;
inline constexpr std::size_t kGpioNameBytes = 64;
/// Capture buffers the V4L2 driver may be given (REQBUFS count); 2..kMaxCameraBuffers.
inline constexpr int kMaxCameraBuffers = 8;

/// The serial rates the IMU link accepts: the termios standard rates a UART driver maps (9600 .. 4000000 baud).
inline constexpr std::array<uint32_t, 15> kSerialBauds = {9600,    19200,   38400,   57600,   115200,
                                                          230400,  460800,  500000,  576000,  921600,
                                                          1000000, 1500000, 2000000, 3000000, 4000000};

enum class CameraFormatChoice : uint8_t { kAuto, kGrey, kYuyv };

struct CameraSpec {
  std::array<char, kDevicePathBytes> device{};            ///< e.g. "/dev/video0"
  int input = -1;                                         ///< VIDIOC_S_INPUT index; -1 leaves the input as it is
  CameraFormatChoice format = CameraFormatChoice::kAuto;  ///< kAuto: GREY preferred, YUYV accepted
  int width = 640;                                        ///< px; must equal the intrinsics' size
  int height = 480;
  int fps = 60;                    ///< requested with VIDIOC_S_PARM
  int buffers = 4;                 ///< mmap buffers, 2..kMaxCameraBuffers
  uint32_t openTimeoutMs = 10000;  ///< start-up retry window (arreg-fw exits 3 after it)
};

struct ImuSpec {
  bool used = false;
  std::array<char, kDevicePathBytes> port{};  ///< e.g. "/dev/ttyS1"
  uint32_t baud = 115200;                     ///< one of kSerialBauds
};

/// A GPIO line by chip and offset, or by line name (looked up over all chips).
struct GpioLineSpec {
  bool used = false;
  std::array<char, kGpioNameBytes> chip{};  ///< "gpiochip0", "/dev/gpiochip0" or "0"; empty when by name
  int line = -1;                            ///< offset on the chip
  std::array<char, kGpioNameBytes> name{};  ///< line name; empty when by chip and offset
};

enum class DisplayLayout : uint8_t { kSideBySide, kTwoDevices };

struct DisplaySpec {
  bool used = false;
  int deviceCount = 0;  ///< 1 (side by side) or 2 (one eye each)
  std::array<std::array<char, kDevicePathBytes>, 2> devices{};
  DisplayLayout layout = DisplayLayout::kSideBySide;
  int eyeWidth = 640;  ///< px: the eye buffers the overlays are drawn into
  int eyeHeight = 480;
};

struct BoardSpec {
  CameraSpec camera;
  ImuSpec imu;
  GpioLineSpec statusLed;
  GpioLineSpec cameraTrigger;
  GpioLineSpec input;  ///< edge events counted (IMU data-ready or a button)
  DisplaySpec display;
  uint32_t retryPeriodMs = 1000;  ///< optional devices: time between open attempts
};

enum class LogLevel : uint8_t { kInfo, kWarn, kError };
/// Receives one complete message (no prefix, no newline), e.g. "camera /dev/video0: device lost (No such device),
/// reopening in 200 ms". Called from the frame loop only on state changes (once per fault episode).
using LogSink = void (*)(LogLevel level, const char* message);

struct BoardStats {
  uint32_t gpioEdges = 0;      ///< edge events read from the input line
  uint32_t presents = 0;       ///< frames shown on the display
  uint32_t presentErrors = 0;  ///< presents that failed on an open display
};

/// Lifecycle: configureBoard() once at init; platform() is handed to the FrameLoop; service() once per frame
/// (allocation free except while reopening a device); the FrameLoop's shutdown() closes the devices.
class Board {
 public:
  virtual Platform& platform() = 0;
  /// Retries absent optional devices whose retry period has passed and drains the input line's edge events.
  virtual void service() = 0;
  virtual BoardStats stats() const = 0;
  /// Why the camera's last start() failed, e.g. "open: No such file or directory" (into buf, NUL-terminated).
  virtual const char* cameraProblem(char* buf, std::size_t capacity) const = 0;
  /// Sleeps (start-up retries), returning early when a signal arrives.
  virtual void sleepMs(uint32_t ms) = 0;

 protected:
  ~Board() = default;  // statically allocated by the backend, never deleted through the interface
};

/// The backend's board, configured from `spec` (copied); `log` receives its messages. Init time, once per process.
Board& configureBoard(const BoardSpec& spec, LogSink log);

}  // namespace arreg::hal
