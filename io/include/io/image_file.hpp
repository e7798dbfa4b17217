#pragma once
/// @file image_file.hpp
/// Reading frames from files into a caller-owned GreyFrame, and writing debug images.
///
/// Input formats, recognised by their first bytes (never by the file name):
/// - PGM "P5" (binary), comments allowed in the header, maxval 1..255; maxval < 255 is rescaled to 0..255.
///   maxval 256..65535 (16-bit samples) is rejected with kUnsupportedDepth.
/// - PNG through libpng: 8-bit grey is copied; grey below 8 bits is expanded; RGB, palette and the alpha variants
///   are converted to grey with the integer BT.601 luma Y = (77 R + 150 G + 29 B + 128) >> 8 (alpha is ignored).
///   16-bit PNG is rejected with kUnsupportedDepth, interlaced PNG with kUnsupported.
/// Frames larger than limits::kMaxFrameWidth x kMaxFrameHeight are rejected with kTooLarge before any pixel is read.
/// Every failure fills `msg` with "<path>: <problem>" (with the byte offset where it means something).
/// The readers use stdio and a stack row buffer of kMaxFrameWidth * 4 bytes; no heap (libpng allocates its own
/// state per call). Writers are for debug output only, not for the frame loop of the board.
#include <cstddef>
#include <cstdint>

#include "core/image_view.hpp"
#include "core/result.hpp"
#include "io/error_text.hpp"

namespace arreg::io {

enum class ImageError : uint8_t {
  kOpenFailed,        ///< missing file, no permission
  kNotRegularFile,    ///< a directory, FIFO, device
  kReadFailed,        ///< an I/O error
  kEmpty,             ///< zero-byte file
  kUnknownFormat,     ///< neither PGM P5 nor PNG
  kMalformed,         ///< a header that does not parse (bad number, missing field, zero size)
  kUnsupportedDepth,  ///< 16-bit samples (PGM maxval > 255, PNG bit depth 16)
  kUnsupported,       ///< a valid file we do not read (ASCII PGM, interlaced PNG)
  kTooLarge,          ///< larger than the maximum frame
  kTruncated,         ///< the file ends before the pixel data does
  kDecodeFailed,      ///< libpng reported corrupt data (CRC, zlib)
  kWriteFailed,       ///< writing a debug image failed
};

/// A short stable name for the error, used in the CLI's "status" field: "error: <name>" (e.g. "truncated", "16-bit").
const char* imageErrorName(ImageError e);

/// Reads the PGM or PNG file `path` into `out` (resized to the file's size). On error `out`'s contents are
/// unspecified and `msg` names the file and the problem.
[[nodiscard]] Status<ImageError> readGreyImage(const char* path, GreyFrame& out, ErrorText& msg);

/// Writes `image` as an 8-bit grey PNG. Errors: kWriteFailed (message names the file).
[[nodiscard]] Status<ImageError> writeGreyPng(const char* path, ConstGreyView image, ErrorText& msg);

/// Writes an 8-bit RGB image (3 bytes per pixel, rows `strideBytes` apart) as PNG. Errors: kWriteFailed.
[[nodiscard]] Status<ImageError> writeRgbPng(const char* path, const uint8_t* rgb, int width, int height,
                                             std::ptrdiff_t strideBytes, ErrorText& msg);

}  // namespace arreg::io
