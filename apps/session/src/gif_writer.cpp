#include "session/gif_writer.hpp"

#include <fcntl.h>
#include <gif_lib.h>
#include <unistd.h>

namespace arreg::session {

GifWriter::~GifWriter() { (void)close(); }

bool GifWriter::open(const std::string& path, int width, int height, const Palette& palette) {
  int err = 0;
  // Opened here rather than with EGifOpenFileName, which creates the file with mode 0600: the GIF gets the usual
  // permissions of a new file, 0666 less the umask, as the session's other outputs.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return false;
  GifFileType* g = EGifOpenFileHandle(fd, &err);
  if (g == nullptr) {
    ::close(fd);
    return false;
  }
  GifColorType colours[256];
  for (int i = 0; i < 256; ++i)
    colours[i] = {palette[std::size_t(i)][0], palette[std::size_t(i)][1], palette[std::size_t(i)][2]};
  ColorMapObject* map = GifMakeMapObject(256, colours);
  EGifSetGifVersion(g, true);
  if (EGifPutScreenDesc(g, width, height, 8, 0, map) == GIF_ERROR) {
    GifFreeMapObject(map);
    EGifCloseFile(g, &err);
    return false;
  }
  GifFreeMapObject(map);
  // NETSCAPE2.0 application extension: loop forever.
  unsigned char app[11] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  unsigned char loop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(g, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(g, 11, app) == GIF_ERROR || EGifPutExtensionBlock(g, 3, loop) == GIF_ERROR ||
      EGifPutExtensionTrailer(g) == GIF_ERROR) {
    EGifCloseFile(g, &err);
    return false;
  }
  gif_ = g;
  width_ = width;
  height_ = height;
  frames_ = 0;
  return true;
}

bool GifWriter::addFrame(const std::vector<std::uint8_t>& indices, int delayCs) {
  auto* g = static_cast<GifFileType*>(gif_);
  if (g == nullptr || indices.size() != std::size_t(width_) * std::size_t(height_)) return false;
  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSAL_UNSPECIFIED;
  gcb.DelayTime = delayCs;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  EGifGCBToExtension(&gcb, ext);
  if (EGifPutExtension(g, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_ERROR) return false;
  if (EGifPutImageDesc(g, 0, 0, width_, height_, false, nullptr) == GIF_ERROR) return false;
  for (int y = 0; y < height_; ++y) {
    auto* row = const_cast<GifPixelType*>(indices.data() + std::size_t(y) * std::size_t(width_));
    if (EGifPutLine(g, row, width_) == GIF_ERROR) return false;
  }
  ++frames_;
  return true;
}

bool GifWriter::close() {
  auto* g = static_cast<GifFileType*>(gif_);
  if (g == nullptr) return true;
  int err = 0;
  gif_ = nullptr;
  return EGifCloseFile(g, &err) != GIF_ERROR;
}

}  // namespace arreg::session
