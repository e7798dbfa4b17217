// The one wiring file of the Linux backend (ArduPilot AP_HAL_Linux style): every driver object is static here, and
// configureBoard() sets them up from the board program's config. The optional devices are wrapped so that the
// frame loop always sees a working device: while the real one is absent the wrapper does nothing, reports the
// absence once, and retries opening it every retryPeriodMs.
#include <stdarg.h>
#include <stdio.h>

#include "hal/board.hpp"
#include "hal/linux/fb_display.hpp"
#include "hal/linux/gpiod_line.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/serial_link.hpp"
#include "hal/linux/v4l2_camera.hpp"
#include "hal/system_clock.hpp"
#include "sys_io.hpp"

namespace arreg::hal::linux_backend {
namespace {

LogSink gLog = nullptr;
uint32_t gRetryMs = 1000;

void logf(LogLevel level, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void logf(LogLevel level, const char* fmt, ...) {
  if (gLog == nullptr) return;
  char text[640];
  va_list ap;
  va_start(ap, fmt);
  (void)vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  gLog(level, text);
}

/// When an absent device may be tried again.
struct Retry {
  uint64_t atNs = 0;
  bool due() const { return monotonicNs() >= atNs; }
  void arm() { atNs = monotonicNs() + uint64_t(gRetryMs) * 1000000u; }
};

/// An output line that may be absent (or not configured: then it is never opened).
class OptionalOutput final : public GpioOutput {
 public:
  OptionalOutput(const char* role) : role_(role) {}
  void configure(const GpioLineSpec& spec) {
    line_.close();
    line_.configure(spec);
    used_ = spec.used;
    reported_ = false;
  }
  Status<GpioError> open() override {
    if (used_) tryOpen();
    return Status<GpioError>::ok();
  }
  Status<GpioError> set(bool high) override {
    if (!used_) return Status<GpioError>::ok();
    if (!line_.isOpen() && (!retry_.due() || !tryOpen())) return Status<GpioError>::ok();
    if (line_.set(high)) return Status<GpioError>::ok();
    absent("lost");
    return GpioError::kIo;
  }
  void close() override { line_.close(); }

 private:
  bool tryOpen() {
    if (line_.open()) {
      if (reported_) logf(LogLevel::kInfo, "gpio %s %s: open", role_, line_.describe(desc_, sizeof desc_));
      reported_ = false;
      return true;
    }
    absent("cannot open");
    return false;
  }
  void absent(const char* what) {
    retry_.arm();
    if (reported_) return;  // once per episode
    reported_ = true;
    logf(LogLevel::kWarn, "gpio %s %s: %s (%s), retrying every %u ms", role_, line_.describe(desc_, sizeof desc_), what,
         errnoText(line_.lastErrno()), unsigned(gRetryMs));
  }
  const char* role_;
  GpiodOutput line_;
  bool used_ = false;
  bool reported_ = false;
  Retry retry_;
  char desc_[160] = {};
};

/// The IMU port; SerialLink reopens a lost port itself, this reports the transitions.
class OptionalImu final : public ImuLink {
 public:
  /// `spec` must outlive the object (the board's own copy).
  void configure(const ImuSpec& spec) {
    path_ = spec.port.data();
    link_.configure(path_, spec.baud, gRetryMs);
    used_ = spec.used;
    reported_ = false;
  }
  Status<ImuLinkError> open() override {
    if (used_ && !link_.open()) report("cannot open");
    return Status<ImuLinkError>::ok();
  }
  Result<std::size_t, ImuLinkError> read(uint8_t* dst, std::size_t capacity, uint64_t& arrivalNs) override {
    if (!used_) return std::size_t(0);
    const Result<std::size_t, ImuLinkError> r = link_.read(dst, capacity, arrivalNs);
    if (r) {
      if (reported_) logf(LogLevel::kInfo, "imu %s: open", path_);
      reported_ = false;
      return r;
    }
    if (r.error() == ImuLinkError::kDeviceLost) report("device lost");
    return std::size_t(0);
  }
  void close() override { link_.close(); }
  ImuLinkStats stats() const override { return link_.stats(); }

 private:
  void report(const char* what) {
    if (reported_) return;
    reported_ = true;
    logf(LogLevel::kWarn, "imu %s: %s (%s), retrying every %u ms", path_, what, errnoText(link_.lastErrno()),
         unsigned(gRetryMs));
  }
  SerialLink link_;
  bool used_ = false;
  bool reported_ = false;
  const char* path_ = "";
};

/// The framebuffer(s); when absent the frame loop still draws into the eye buffers and nothing is shown.
class OptionalDisplay final : public Display {
 public:
  bool configure(const DisplaySpec& spec) {
    used_ = spec.used;
    reported_ = false;
    return fb_.configure(spec);
  }
  Status<DisplayError> open() override {
    if (used_) tryOpen();
    return Status<DisplayError>::ok();
  }
  DisplayInfo info() const override { return fb_.info(); }
  GreyView backBuffer(Eye eye) override { return fb_.backBuffer(eye); }
  Status<DisplayError> present() override {
    if (!used_ || (!fb_.isOpen() && (!retry_.due() || !tryOpen()))) return Status<DisplayError>::ok();
    if (const auto s = fb_.present(); !s) {
      ++stats_.presentErrors;
      absent("present failed");
      return s;
    }
    ++stats_.presents;
    return Status<DisplayError>::ok();
  }
  void close() override { fb_.close(); }
  BoardStats& stats() { return stats_; }

 private:
  bool tryOpen() {
    if (fb_.open()) {
      if (reported_) logf(LogLevel::kInfo, "display %s: open", fb_.lastDevice());
      reported_ = false;
      return true;
    }
    absent("cannot open");
    return false;
  }
  void absent(const char* what) {
    retry_.arm();
    if (reported_) return;
    reported_ = true;
    logf(LogLevel::kWarn, "display %s: %s: %s (%s), retrying every %u ms", fb_.lastDevice(), what, fb_.lastStep(),
         errnoText(fb_.lastErrno()), unsigned(gRetryMs));
  }
  FbDisplay fb_;
  bool used_ = false;
  bool reported_ = false;
  Retry retry_;
  BoardStats stats_;
};

class LinuxBoard final : public Board {
 public:
  void configure(const BoardSpec& spec);
  Platform& platform() override { return platform_; }
  void service() override;
  BoardStats stats() const override {
    BoardStats s = const_cast<OptionalDisplay&>(display_).stats();
    s.gpioEdges = edges_;
    return s;
  }
  void sleepMs(uint32_t ms) override { sysSleepMs(ms); }
  const char* cameraProblem(char* buf, std::size_t capacity) const override {
    (void)snprintf(buf, capacity, "%s: %s", camera_.lastStep(), errnoText(camera_.lastErrno()));
    return buf;
  }

 private:
  void serviceInput();
  BoardSpec spec_{};
  V4l2Camera camera_;
  OptionalImu imu_;
  OptionalOutput statusLed_{"status_led"};
  OptionalOutput cameraTrigger_{"camera_trigger"};
  OptionalDisplay display_;
  GpiodInput input_;
  Retry inputRetry_;
  bool inputReported_ = false;
  uint32_t edges_ = 0;
  Platform platform_{camera_, imu_, statusLed_, cameraTrigger_, display_, systemClock(), systemClock()};
};

void LinuxBoard::configure(const BoardSpec& spec) {
  spec_ = spec;
  camera_.configure(spec_.camera, gLog);
  imu_.configure(spec_.imu);
  statusLed_.configure(spec.statusLed);
  cameraTrigger_.configure(spec.cameraTrigger);
  if (!display_.configure(spec.display)) {
    DisplaySpec none = spec.display;  // checked by the config reader; a bad size here is a programmer error
    none.used = false;
    none.deviceCount = 1;
    none.eyeWidth = none.eyeWidth < 1 ? 1 : none.eyeWidth;
    none.eyeHeight = none.eyeHeight < 1 ? 1 : none.eyeHeight;
    (void)display_.configure(none);
  }
  input_.close();
  input_.configure(spec.input);
  inputReported_ = false;
  edges_ = 0;
}

void LinuxBoard::serviceInput() {
  if (!spec_.input.used) return;
  char desc[160];
  if (!input_.isOpen()) {
    if (!inputRetry_.due()) return;
    if (!input_.open()) {
      inputRetry_.arm();
      if (!inputReported_)
        logf(LogLevel::kWarn, "gpio input %s: cannot open (%s), retrying every %u ms",
             input_.describe(desc, sizeof desc), errnoText(input_.lastErrno()), unsigned(gRetryMs));
      inputReported_ = true;
      return;
    }
    if (inputReported_) logf(LogLevel::kInfo, "gpio input %s: open", input_.describe(desc, sizeof desc));
    inputReported_ = false;
  }
  // Drain what is pending; a burst is bounded so a chattering input cannot stall the frame.
  for (int k = 0; k < 64; ++k) {
    const Result<GpioEdge, GpioError> e = input_.waitEdge(0);
    if (e) {
      ++edges_;
      continue;
    }
    if (e.error() != GpioError::kTimeout) {
      inputRetry_.arm();
      logf(LogLevel::kWarn, "gpio input %s: lost (%s), retrying every %u ms", input_.describe(desc, sizeof desc),
           errnoText(input_.lastErrno()), unsigned(gRetryMs));
      inputReported_ = true;
    }
    break;
  }
}

void LinuxBoard::service() { serviceInput(); }

LinuxBoard gBoard;

}  // namespace
}  // namespace arreg::hal::linux_backend

namespace arreg::hal {

Board& configureBoard(const BoardSpec& spec, LogSink log) {
  linux_backend::gLog = log;
  linux_backend::gRetryMs = spec.retryPeriodMs;
  linux_backend::gBoard.configure(spec);
  return linux_backend::gBoard;
}

}  // namespace arreg::hal
