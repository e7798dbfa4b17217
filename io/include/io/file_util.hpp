#pragma once
/// @file file_util.hpp
/// Opening input files safely: only regular files are read, so a FIFO, a device or a directory given as a frame or
/// a config file is rejected at once instead of blocking. errno is turned into a message here, in one place.
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "core/result.hpp"
#include "io/error_text.hpp"

namespace arreg::io {

enum class FileError : uint8_t {
  kOpenFailed,      ///< missing, no permission, ... (message carries strerror)
  kNotRegularFile,  ///< a directory, FIFO, socket or device
  kReadFailed,      ///< an I/O error while reading
  kTooLarge,        ///< the file does not fit the caller's buffer
  kWriteFailed,     ///< creating or writing an output file failed
  kNotDirectory,    ///< a path that must be a directory is something else
};

/// An open stdio stream that is closed when the handle goes out of scope.
class FileHandle {
 public:
  FileHandle() = default;
  explicit FileHandle(std::FILE* f) : file_(f) {}
  FileHandle(const FileHandle&) = delete;
  FileHandle& operator=(const FileHandle&) = delete;
  ~FileHandle() { close(); }
  std::FILE* get() const { return file_; }
  /// Takes ownership of `f`, closing the stream held before.
  void reset(std::FILE* f) {
    close();
    file_ = f;
  }
  /// Closes the stream; false when fclose reports an error (for written files: data may be lost).
  bool close();

 private:
  std::FILE* file_ = nullptr;
};

/// Opens `path` for binary reading if it is a regular file, and reports its size in bytes.
/// The open is non-blocking and the type is checked on the open descriptor (no race with a path swap).
/// Errors: kOpenFailed, kNotRegularFile; `msg` is "<path>: <problem>". Init-time and per-frame use (host tool).
[[nodiscard]] Status<FileError> openRegularFile(const char* path, FileHandle& out, uint64_t& sizeBytes, ErrorText& msg);

/// Reads the whole regular file `path` into buf[0..capacity), sets `length`. Errors: those of openRegularFile,
/// kTooLarge (file longer than `capacity`), kReadFailed.
[[nodiscard]] Status<FileError> readWholeFile(const char* path, char* buf, std::size_t capacity, std::size_t& length,
                                              ErrorText& msg);

/// Creates `path` for binary writing (truncating). Errors: kWriteFailed.
[[nodiscard]] Status<FileError> createOutputFile(const char* path, FileHandle& out, ErrorText& msg);

/// Makes sure `path` is a directory, creating it (one level) when it does not exist.
/// Errors: kNotDirectory (exists but is not a directory), kWriteFailed (mkdir failed).
[[nodiscard]] Status<FileError> ensureDirectory(const char* path, ErrorText& msg);

}  // namespace arreg::io
