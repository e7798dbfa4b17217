#include "hal/linux/fb_display.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/fb.h>
#include <string.h>

#include "sys_io.hpp"

namespace arreg::hal::linux_backend {
namespace {

/// The channel's top `length` bits of the 8-bit intensity, at `offset`.
uint32_t channel(uint8_t v, const fb_bitfield& f) {
  if (f.length == 0) return 0;
  const uint32_t len = f.length > 8 ? 8 : f.length;
  return (uint32_t(v) >> (8 - len)) << (f.offset + (f.length - len));
}

}  // namespace

bool FbDisplay::configure(const DisplaySpec& spec) {
  close();
  if (spec.eyeWidth < 1 || spec.eyeWidth > limits::kMaxDisplayWidth || spec.eyeHeight < 1 ||
      spec.eyeHeight > limits::kMaxDisplayHeight || spec.deviceCount < 1 || spec.deviceCount > 2)
    return false;
  spec_ = spec;
  return true;
}

GreyView FbDisplay::backBuffer(Eye eye) {
  return GreyView{eyes_[std::size_t(eye)].data(), spec_.eyeWidth, spec_.eyeHeight, spec_.eyeWidth};
}

Status<DisplayError> FbDisplay::fail(DisplayError e, int i, const char* step, int err) {
  lastErrno_ = err;
  lastDevice_ = spec_.devices[std::size_t(i)].data();
  lastStep_ = step;
  close();
  return e;
}

Status<DisplayError> FbDisplay::openDevice(int i) {
  Device& d = devices_[std::size_t(i)];
  const int fd = sysOpen(spec_.devices[std::size_t(i)].data(), O_RDWR);
  if (fd < 0) return fail(DisplayError::kNotOpen, i, "open", -fd);
  d.fd = fd;
  fb_var_screeninfo var{};
  fb_fix_screeninfo fix{};
  if (const int r = sysIoctl(fd, FBIOGET_VSCREENINFO, &var); r < 0)
    return fail(DisplayError::kIo, i, "FBIOGET_VSCREENINFO", -r);
  if (var.yres_virtual < 2 * var.yres) {  // ask for a second page to pan to; many drivers refuse, which is fine
    fb_var_screeninfo want = var;
    want.yres_virtual = 2 * var.yres;
    want.yoffset = 0;
    if (sysIoctl(fd, FBIOPUT_VSCREENINFO, &want) < 0 || sysIoctl(fd, FBIOGET_VSCREENINFO, &var) < 0)
      (void)sysIoctl(fd, FBIOGET_VSCREENINFO, &var);
  }
  if (const int r = sysIoctl(fd, FBIOGET_FSCREENINFO, &fix); r < 0)
    return fail(DisplayError::kIo, i, "FBIOGET_FSCREENINFO", -r);
  const bool truecolour = fix.visual == FB_VISUAL_TRUECOLOR || fix.visual == FB_VISUAL_DIRECTCOLOR;
  if (fix.type != FB_TYPE_PACKED_PIXELS || !truecolour ||
      (var.bits_per_pixel != 16 && var.bits_per_pixel != 24 && var.bits_per_pixel != 32))
    return fail(DisplayError::kUnsupportedFormat, i, "pixel format (need 16, 24 or 32 bpp truecolour)", EINVAL);
  d.xres = int(var.xres);
  d.yres = int(var.yres);
  d.bytesPerPixel = int(var.bits_per_pixel / 8);
  d.lineLength = fix.line_length;
  d.pan = var.yres_virtual >= 2 * var.yres && fix.ypanstep != 0 && fix.smem_len >= 2 * fix.line_length * var.yres;
  d.page = int(var.yoffset >= var.yres && d.pan);
  d.mapBytes = d.pan ? 2 * d.lineLength * var.yres : d.lineLength * var.yres;
  if (d.mapBytes > fix.smem_len) return fail(DisplayError::kIo, i, "screen size (smem_len too small)", EINVAL);
  int err = 0;
  d.map = static_cast<uint8_t*>(sysMapShared(fd, d.mapBytes, 0, true, err));
  if (d.map == nullptr) return fail(DisplayError::kIo, i, "mmap", err);
  for (int v = 0; v < 256; ++v)
    d.lut[std::size_t(v)] =
        channel(uint8_t(v), var.red) | channel(uint8_t(v), var.green) | channel(uint8_t(v), var.blue);
  return Status<DisplayError>::ok();
}

Status<DisplayError> FbDisplay::open() {
  if (open_) return Status<DisplayError>::ok();
  for (int i = 0; i < spec_.deviceCount; ++i)
    if (auto s = openDevice(i); !s) return s;
  open_ = true;
  lastErrno_ = 0;
  return Status<DisplayError>::ok();
}

void FbDisplay::blit(Device& d, int page, const uint8_t* eye, int x0) {
  const int width = spec_.layout == DisplayLayout::kSideBySide ? d.xres / 2 : d.xres;
  const int w = spec_.eyeWidth < width ? spec_.eyeWidth : width;
  const int h = spec_.eyeHeight < d.yres ? spec_.eyeHeight : d.yres;
  uint8_t* base = d.map + std::size_t(page) * d.lineLength * std::size_t(d.yres);
  for (int y = 0; y < h; ++y) {
    const uint8_t* src = eye + std::size_t(y) * std::size_t(spec_.eyeWidth);
    uint8_t* dst = base + std::size_t(y) * d.lineLength + std::size_t(x0) * std::size_t(d.bytesPerPixel);
    switch (d.bytesPerPixel) {
      case 2:
        for (int x = 0; x < w; ++x) {
          const uint16_t p = uint16_t(d.lut[src[x]]);
          memcpy(dst + 2 * x, &p, 2);  // framebuffers are in CPU byte order
        }
        break;
      case 3:
        for (int x = 0; x < w; ++x) {
          const uint32_t p = d.lut[src[x]];
          dst[3 * x] = uint8_t(p);
          dst[3 * x + 1] = uint8_t(p >> 8);
          dst[3 * x + 2] = uint8_t(p >> 16);
        }
        break;
      default:
        for (int x = 0; x < w; ++x) memcpy(dst + 4 * x, &d.lut[src[x]], 4);
        break;
    }
  }
}

Status<DisplayError> FbDisplay::present() {
  if (!open_) return DisplayError::kNotOpen;
  for (int i = 0; i < spec_.deviceCount; ++i) {
    Device& d = devices_[std::size_t(i)];
    const int page = d.pan ? 1 - d.page : 0;
    if (spec_.layout == DisplayLayout::kSideBySide && spec_.deviceCount == 1) {
      blit(d, page, eyes_[0].data(), 0);
      blit(d, page, eyes_[1].data(), d.xres / 2);
    } else {
      blit(d, page, eyes_[std::size_t(i)].data(), 0);
    }
    if (!d.pan) continue;
    fb_var_screeninfo var{};
    if (const int r = sysIoctl(d.fd, FBIOGET_VSCREENINFO, &var); r < 0)
      return fail(DisplayError::kIo, i, "FBIOGET_VSCREENINFO", -r);
    var.xoffset = 0;
    var.yoffset = uint32_t(page * d.yres);
    if (const int r = sysIoctl(d.fd, FBIOPAN_DISPLAY, &var); r < 0)
      return fail(DisplayError::kIo, i, "FBIOPAN_DISPLAY", -r);
    d.page = page;
  }
  return Status<DisplayError>::ok();
}

void FbDisplay::closeDevice(Device& d) {
  sysUnmap(d.map, d.mapBytes);
  sysClose(d.fd);
  d = Device{};
}

void FbDisplay::close() {
  for (Device& d : devices_) closeDevice(d);
  open_ = false;
}

}  // namespace arreg::hal::linux_backend
