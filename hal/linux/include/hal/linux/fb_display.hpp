#pragma once
/// @file fb_display.hpp
/// hal::Display over the Linux framebuffer (/dev/fbN, "The Frame Buffer Device API"): both eyes side by side on one
/// framebuffer, or one eye on each of two.
///
/// The frame loop draws into two 8-bit intensity eye buffers held here (statically, eyeWidth x eyeHeight each).
/// present() converts them into the framebuffer's pixel format (16 bpp RGB565-style, 24 or 32 bpp: any truecolour
/// layout, from the bitfields of FBIOGET_VSCREENINFO) as grey light, each eye at the top left of its half (or of its
/// own framebuffer), clipped, honouring line_length. Double buffering: when yres_virtual can hold two screens
/// (FBIOPUT_VSCREENINFO is asked for it) and the driver pans (ypanstep != 0), present() writes the hidden page and
/// pans to it with FBIOPAN_DISPLAY; otherwise it writes the visible page directly (the eye buffers are the
/// off-screen copy, so a frame is still drawn completely before it is written out).
///
/// Lifecycle: configure() at init; open() maps every device (kNotOpen if one cannot be opened, kUnsupportedFormat
/// for non-truecolour or other bpp, kIo otherwise; lastErrno() and lastDevice() say more); backBuffer() is valid
/// from configure() on, open or not; present() kNotOpen when closed, kIo when a device failed (it is then closed).
#include <array>
#include <cstdint>

#include "core/limits.hpp"
#include "hal/board.hpp"
#include "hal/display.hpp"

namespace arreg::hal::linux_backend {

class FbDisplay final : public Display {
 public:
  FbDisplay() = default;
  FbDisplay(const FbDisplay&) = delete;
  FbDisplay& operator=(const FbDisplay&) = delete;
  ~FbDisplay() override { close(); }

  /// Init time. False when the eye size is outside 1..limits::kMaxDisplay* or there are not 1 or 2 devices.
  [[nodiscard]] bool configure(const DisplaySpec& spec);
  Status<DisplayError> open() override;
  DisplayInfo info() const override { return DisplayInfo{spec_.eyeWidth, spec_.eyeHeight}; }
  GreyView backBuffer(Eye eye) override;
  Status<DisplayError> present() override;
  void close() override;

  bool isOpen() const { return open_; }
  int lastErrno() const { return lastErrno_; }
  const char* lastDevice() const { return lastDevice_; }
  const char* lastStep() const { return lastStep_; }
  /// Whether device i pans between two pages (after open()).
  bool pans(int i) const { return devices_[std::size_t(i)].pan; }
  /// Device i's geometry after open(): visible size, bytes per pixel and per line, the page shown (0 or 1).
  struct Geometry {
    int xres = 0, yres = 0, bytesPerPixel = 0, page = 0;
    std::size_t lineLength = 0;
    uint32_t white = 0;  ///< the pixel value of intensity 255
  };
  Geometry geometry(int i) const {
    const Device& d = devices_[std::size_t(i)];
    return Geometry{d.xres, d.yres, d.bytesPerPixel, d.page, d.lineLength, d.lut[255]};
  }

 private:
  struct Device {
    int fd = -1;
    uint8_t* map = nullptr;
    std::size_t mapBytes = 0;
    int xres = 0, yres = 0, bytesPerPixel = 0;
    std::size_t lineLength = 0;
    bool pan = false;
    int page = 0;                     ///< the page being shown (0 or 1)
    std::array<uint32_t, 256> lut{};  ///< intensity -> pixel value
  };
  Status<DisplayError> openDevice(int i);
  Status<DisplayError> fail(DisplayError e, int i, const char* step, int err);
  void blit(Device& d, int page, const uint8_t* eye, int x0);
  static void closeDevice(Device& d);

  DisplaySpec spec_{};
  std::array<Device, 2> devices_{};
  bool open_ = false;
  int lastErrno_ = 0;
  const char* lastDevice_ = "";
  const char* lastStep_ = "";
  static constexpr std::size_t kEyeBytes = std::size_t(limits::kMaxDisplayWidth) * limits::kMaxDisplayHeight;
  std::array<std::array<uint8_t, kEyeBytes>, 2> eyes_{};
};

}  // namespace arreg::hal::linux_backend
