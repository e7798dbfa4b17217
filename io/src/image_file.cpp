#include "io/image_file.hpp"

#include <png.h>

#include <array>
#include <cerrno>
#include <csetjmp>
#include <cstring>

#include "io/file_util.hpp"

namespace arreg::io {

namespace {

constexpr int kMaxW = limits::kMaxFrameWidth;
constexpr int kMaxH = limits::kMaxFrameHeight;
constexpr std::array<uint8_t, 8> kPngSignature = {137, 80, 78, 71, 13, 10, 26, 10};

ImageError fromFileError(FileError e) {
  switch (e) {
    case FileError::kNotRegularFile: return ImageError::kNotRegularFile;
    case FileError::kReadFailed: return ImageError::kReadFailed;
    case FileError::kWriteFailed: return ImageError::kWriteFailed;
    default: return ImageError::kOpenFailed;
  }
}

Status<ImageError> checkSize(const char* path, uint64_t w, uint64_t h, ErrorText& msg) {
  if (w == 0 || h == 0) {
    msg.set("%s: image size %llux%llu is empty", path, (unsigned long long)w, (unsigned long long)h);
    return ImageError::kMalformed;
  }
  if (w > uint64_t(kMaxW) || h > uint64_t(kMaxH)) {
    msg.set("%s: image size %llux%llu exceeds the maximum frame size %dx%d", path, (unsigned long long)w,
            (unsigned long long)h, kMaxW, kMaxH);
    return ImageError::kTooLarge;
  }
  return Status<ImageError>::ok();
}

// ---- PGM ----------------------------------------------------------------------------------------------------------

/// A PGM header longer than this is rejected; real ones are a few dozen bytes plus comments.
constexpr std::size_t kMaxPgmHeaderBytes = 4096;

struct PgmHeader {
  uint64_t width = 0, height = 0, maxval = 0;
  std::size_t dataOffset = 0;  ///< first pixel byte
};

/// A pure parser over the first bytes of the file. `atEof`: the buffer holds the whole file.
class PgmHeaderParser {
 public:
  PgmHeaderParser(const uint8_t* data, std::size_t n, bool atEof) : d_(data), n_(n), atEof_(atEof) {}

  /// Returns nullptr on success, else the problem; `offset()` is then the byte where it was found.
  const char* parse(PgmHeader& h) {
    pos_ = 2;  // "P5" checked by the caller
    if (const char* e = number(h.width, "width")) return e;
    if (const char* e = number(h.height, "height")) return e;
    if (const char* e = number(h.maxval, "maxval")) return e;
    // Exactly one whitespace byte separates maxval from the pixels (netpbm spec).
    if (pos_ >= n_) return atEof_ ? "truncated header: no pixel data after maxval" : "header too long";
    if (!isSpace(d_[pos_])) return "expected one whitespace byte after maxval";
    h.dataOffset = ++pos_;
    return nullptr;
  }
  std::size_t offset() const { return pos_; }
  /// The problem was the end of the file inside the header.
  bool truncated() const { return atEof_ && pos_ >= n_; }

 private:
  static bool isSpace(uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

  /// Skips whitespace and '#' comments (which run to the end of the line), then reads one decimal number.
  const char* number(uint64_t& out, const char* field) {
    while (pos_ < n_ && (isSpace(d_[pos_]) || d_[pos_] == '#')) {
      if (d_[pos_] == '#') {
        while (pos_ < n_ && d_[pos_] != '\n' && d_[pos_] != '\r') ++pos_;
      } else {
        ++pos_;
      }
    }
    if (pos_ >= n_) return atEof_ ? "truncated header" : "header too long";
    if (d_[pos_] < '0' || d_[pos_] > '9') {
      std::snprintf(problem_.data(), problem_.size(), "expected a decimal %s", field);
      return problem_.data();
    }
    out = 0;
    while (pos_ < n_ && d_[pos_] >= '0' && d_[pos_] <= '9') {
      out = out * 10 + uint64_t(d_[pos_] - '0');
      // 10^9 is far beyond any legal width, height or maxval; stop before uint64_t could overflow.
      if (out > 1000000000u) {
        std::snprintf(problem_.data(), problem_.size(), "%s is too large", field);
        return problem_.data();
      }
      ++pos_;
    }
    return nullptr;
  }

  const uint8_t* d_;
  std::size_t n_;
  bool atEof_;
  std::size_t pos_ = 0;
  std::array<char, 64> problem_{};
};

Status<ImageError> readPgm(std::FILE* f, uint64_t fileSize, const char* path, GreyFrame& out, ErrorText& msg) {
  std::array<uint8_t, kMaxPgmHeaderBytes> head{};
  const std::size_t n = std::fread(head.data(), 1, head.size(), f);
  PgmHeader h;
  PgmHeaderParser parser(head.data(), n, n < head.size());
  if (const char* problem = parser.parse(h)) {
    msg.set("%s: malformed PGM header at byte %zu: %s", path, parser.offset(), problem);
    return parser.truncated() ? ImageError::kTruncated : ImageError::kMalformed;
  }
  if (h.maxval == 0 || h.maxval > 65535) {
    msg.set("%s: malformed PGM header: maxval %llu is outside 1..65535", path, (unsigned long long)h.maxval);
    return ImageError::kMalformed;
  }
  if (h.maxval > 255) {
    msg.set("%s: 16-bit PGM (maxval %llu) is not supported; 8-bit (maxval <= 255) expected", path,
            (unsigned long long)h.maxval);
    return ImageError::kUnsupportedDepth;
  }
  if (const auto s = checkSize(path, h.width, h.height, msg); !s) return s;
  const uint64_t expected = h.width * h.height;
  const uint64_t available = fileSize > h.dataOffset ? fileSize - h.dataOffset : 0;
  if (available < expected) {
    msg.set("%s: truncated pixel data at byte %llu: expected %llu bytes, got %llu", path,
            (unsigned long long)(h.dataOffset + available), (unsigned long long)expected,
            (unsigned long long)available);
    return ImageError::kTruncated;
  }
  if (!out.resize(int(h.width), int(h.height))) return ImageError::kTooLarge;  // checked above
  const GreyView v = out.view();
  if (std::fseek(f, long(h.dataOffset), SEEK_SET) != 0 ||
      std::fread(v.data, 1, std::size_t(expected), f) != std::size_t(expected)) {
    msg.set("%s: read error in pixel data: %s", path, std::ferror(f) ? std::strerror(errno) : "file shrank");
    return ImageError::kReadFailed;
  }
  if (h.maxval != 255) {
    // Rescale 0..maxval to 0..255 (rounded); samples above maxval are clamped.
    std::array<uint8_t, 256> lut{};
    for (uint32_t i = 0; i < 256; ++i) {
      const uint32_t s = i < h.maxval ? i : uint32_t(h.maxval);
      lut[i] = uint8_t((s * 255u + uint32_t(h.maxval) / 2) / uint32_t(h.maxval));
    }
    for (std::size_t i = 0; i < std::size_t(expected); ++i) v.data[i] = lut[v.data[i]];
  }
  return Status<ImageError>::ok();
}

// ---- PNG reading --------------------------------------------------------------------------------------------------

/// Everything the libpng callbacks and the error path share. Lives in the frame that calls setjmp and is only
/// reached through pointers, so its contents survive the longjmp.
struct PngReadContext {
  std::FILE* file = nullptr;
  const char* path = nullptr;
  GreyFrame* out = nullptr;
  ErrorText* msg = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  uint64_t offset = 0;     ///< bytes consumed so far
  bool truncated = false;  ///< the read callback hit the end of the file
  std::array<char, 160> libpngText{};
};

void pngReadError(png_structp png, png_const_charp text) {
  auto* ctx = static_cast<PngReadContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->libpngText.data(), ctx->libpngText.size(), "%s", text != nullptr ? text : "?");
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}  // warnings (e.g. bad sRGB chunk) do not change the pixels

void pngRead(png_structp png, png_bytep data, png_size_t length) {
  auto* ctx = static_cast<PngReadContext*>(png_get_io_ptr(png));
  const std::size_t got = std::fread(data, 1, length, ctx->file);
  ctx->offset += got;
  if (got != length) {
    ctx->truncated = !std::ferror(ctx->file);
    png_error(png, ctx->truncated ? "unexpected end of file" : "read error");
  }
}

/// All libpng calls after the setjmp. Returns a status for problems we detect ourselves; libpng's own errors
/// longjmp back to readPng.
Status<ImageError> decodePng(PngReadContext& c) {
  png_set_read_fn(c.png, &c, pngRead);
  png_read_info(c.png, c.info);
  png_uint_32 w = 0, h = 0;
  int depth = 0, colour = 0, interlace = 0;
  png_get_IHDR(c.png, c.info, &w, &h, &depth, &colour, &interlace, nullptr, nullptr);
  if (depth == 16) {
    c.msg->set("%s: 16-bit PNG is not supported; 8-bit expected", c.path);
    return ImageError::kUnsupportedDepth;
  }
  if (const auto s = checkSize(c.path, w, h, *c.msg); !s) return s;
  if (interlace != PNG_INTERLACE_NONE) {
    c.msg->set("%s: interlaced PNG is not supported", c.path);
    return ImageError::kUnsupported;
  }
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(c.png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(c.png);
  // Alpha is ignored; a tRNS chunk would become an alpha channel once expanded (palette images), so strip that too.
  if ((colour & PNG_COLOR_MASK_ALPHA) != 0 || png_get_valid(c.png, c.info, PNG_INFO_tRNS) != 0)
    png_set_strip_alpha(c.png);
  png_read_update_info(c.png, c.info);
  const int channels = png_get_channels(c.png, c.info);
  std::array<uint8_t, std::size_t(kMaxW) * 4> row{};
  if ((channels != 1 && channels != 3) || png_get_rowbytes(c.png, c.info) > row.size()) {
    c.msg->set("%s: unexpected PNG layout (%d channels)", c.path, channels);
    return ImageError::kUnsupported;
  }
  if (!c.out->resize(int(w), int(h))) return ImageError::kTooLarge;  // checked above
  const GreyView v = c.out->view();
  for (int y = 0; y < v.height; ++y) {
    if (channels == 1) {
      png_read_row(c.png, v.row(y), nullptr);
      continue;
    }
    png_read_row(c.png, row.data(), nullptr);
    uint8_t* dst = v.row(y);
    for (int x = 0; x < v.width; ++x) {
      const uint8_t* p = &row[std::size_t(x) * 3];
      // BT.601 luma, weights 0.299/0.587/0.114 scaled to 256 (77 + 150 + 29 = 256), rounded.
      dst[x] = uint8_t((77u * p[0] + 150u * p[1] + 29u * p[2] + 128u) >> 8);
    }
  }
  return Status<ImageError>::ok();
}

Status<ImageError> readPng(std::FILE* f, const char* path, GreyFrame& out, ErrorText& msg) {
  PngReadContext c;
  c.file = f;
  c.path = path;
  c.out = &out;
  c.msg = &msg;
  c.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &c, pngReadError, pngWarning);
  if (c.png != nullptr) c.info = png_create_info_struct(c.png);
  if (c.png == nullptr || c.info == nullptr) {
    png_destroy_read_struct(&c.png, &c.info, nullptr);
    msg.set("%s: cannot initialise libpng", path);
    return ImageError::kDecodeFailed;
  }
  if (setjmp(png_jmpbuf(c.png)) != 0) {
    png_destroy_read_struct(&c.png, &c.info, nullptr);
    if (c.truncated) {
      msg.set("%s: truncated PNG at byte %llu", path, (unsigned long long)c.offset);
      return ImageError::kTruncated;
    }
    msg.set("%s: corrupt PNG near byte %llu: %s", path, (unsigned long long)c.offset, c.libpngText.data());
    return ImageError::kDecodeFailed;
  }
  const Status<ImageError> s = decodePng(c);
  png_destroy_read_struct(&c.png, &c.info, nullptr);
  return s;
}

// ---- PNG writing --------------------------------------------------------------------------------------------------

struct PngWriteContext {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::array<char, 160> libpngText{};
};

void pngWriteError(png_structp png, png_const_charp text) {
  auto* ctx = static_cast<PngWriteContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->libpngText.data(), ctx->libpngText.size(), "%s", text != nullptr ? text : "?");
  png_longjmp(png, 1);
}

Status<ImageError> writePng(const char* path, const uint8_t* data, int width, int height, std::ptrdiff_t stride,
                            bool rgb, ErrorText& msg) {
  if (data == nullptr || width <= 0 || height <= 0) {
    msg.set("%s: nothing to write (empty image)", path);
    return ImageError::kWriteFailed;
  }
  FileHandle file;
  if (const auto s = createOutputFile(path, file, msg); !s) return ImageError::kWriteFailed;
  PngWriteContext c;
  c.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &c, pngWriteError, pngWarning);
  if (c.png != nullptr) c.info = png_create_info_struct(c.png);
  if (c.png == nullptr || c.info == nullptr) {
    png_destroy_write_struct(&c.png, &c.info);
    msg.set("%s: cannot initialise libpng", path);
    return ImageError::kWriteFailed;
  }
  if (setjmp(png_jmpbuf(c.png)) != 0) {
    png_destroy_write_struct(&c.png, &c.info);
    msg.set("%s: cannot write PNG: %s", path, c.libpngText.data());
    return ImageError::kWriteFailed;
  }
  png_init_io(c.png, file.get());
  // Debug images: fast compression matters more than size.
  png_set_compression_level(c.png, 3);
  png_set_IHDR(c.png, c.info, png_uint_32(width), png_uint_32(height), 8,
               rgb ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(c.png, c.info);
  for (int y = 0; y < height; ++y) png_write_row(c.png, data + std::ptrdiff_t(y) * stride);
  png_write_end(c.png, nullptr);
  png_destroy_write_struct(&c.png, &c.info);
  if (!file.close()) {
    msg.set("%s: cannot write PNG: %s", path, std::strerror(errno));
    return ImageError::kWriteFailed;
  }
  return Status<ImageError>::ok();
}

}  // namespace

const char* imageErrorName(ImageError e) {
  switch (e) {
    case ImageError::kOpenFailed: return "open";
    case ImageError::kNotRegularFile: return "not-regular-file";
    case ImageError::kReadFailed: return "read";
    case ImageError::kEmpty: return "empty";
    case ImageError::kUnknownFormat: return "unknown-format";
    case ImageError::kMalformed: return "malformed";
    case ImageError::kUnsupportedDepth: return "16-bit";
    case ImageError::kUnsupported: return "unsupported";
    case ImageError::kTooLarge: return "too-large";
    case ImageError::kTruncated: return "truncated";
    case ImageError::kDecodeFailed: return "corrupt";
    case ImageError::kWriteFailed: return "write";
  }
  return "unknown";
}

Status<ImageError> readGreyImage(const char* path, GreyFrame& out, ErrorText& msg) {
  FileHandle file;
  uint64_t size = 0;
  if (const auto s = openRegularFile(path, file, size, msg); !s) return fromFileError(s.error());
  std::array<uint8_t, 8> magic{};
  const std::size_t n = std::fread(magic.data(), 1, magic.size(), file.get());
  if (n == 0) {
    if (std::ferror(file.get())) {
      msg.set("%s: read error: %s", path, std::strerror(errno));
      return ImageError::kReadFailed;
    }
    msg.set("%s: empty file", path);
    return ImageError::kEmpty;
  }
  std::rewind(file.get());
  if (n == magic.size() && magic == kPngSignature) return readPng(file.get(), path, out, msg);
  if (n >= 2 && magic[0] == 'P' && magic[1] == '5') return readPgm(file.get(), size, path, out, msg);
  if (n >= 2 && magic[0] == 'P' && magic[1] >= '1' && magic[1] <= '7') {
    msg.set("%s: Netpbm type P%c is not supported; binary grey PGM (P5) or PNG expected", path, char(magic[1]));
    return ImageError::kUnsupported;
  }
  if (n < magic.size() && std::memcmp(magic.data(), kPngSignature.data(), n) == 0) {
    msg.set("%s: truncated PNG signature at byte %zu", path, n);
    return ImageError::kTruncated;
  }
  msg.set("%s: not a PGM (P5) or PNG file (unrecognised first bytes)", path);
  return ImageError::kUnknownFormat;
}

Status<ImageError> writeGreyPng(const char* path, ConstGreyView image, ErrorText& msg) {
  return writePng(path, image.data, image.width, image.height, image.stride, false, msg);
}

Status<ImageError> writeRgbPng(const char* path, const uint8_t* rgb, int width, int height, std::ptrdiff_t strideBytes,
                               ErrorText& msg) {
  return writePng(path, rgb, width, height, strideBytes, true, msg);
}

}  // namespace arreg::io
