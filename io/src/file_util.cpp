#include "io/file_util.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace arreg::io {

namespace {
const char* describeType(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "not a regular file";
}
}  // namespace

bool FileHandle::close() {
  if (file_ == nullptr) return true;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  return ok;
}

Status<FileError> openRegularFile(const char* path, FileHandle& out, uint64_t& sizeBytes, ErrorText& msg) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  const int fd = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    msg.set("%s: cannot open: %s", path, std::strerror(errno));
    return FileError::kOpenFailed;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    msg.set("%s: cannot stat: %s", path, std::strerror(errno));
    ::close(fd);
    return FileError::kOpenFailed;
  }
  if (!S_ISREG(st.st_mode)) {
    msg.set("%s: is %s, expected a regular file", path, describeType(st.st_mode));
    ::close(fd);
    return FileError::kNotRegularFile;
  }
  // Regular files never block; drop O_NONBLOCK anyway so stdio sees ordinary semantics.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::FILE* f = ::fdopen(fd, "rb");
  if (f == nullptr) {
    msg.set("%s: cannot open: %s", path, std::strerror(errno));
    ::close(fd);
    return FileError::kOpenFailed;
  }
  out.reset(f);
  sizeBytes = uint64_t(st.st_size);
  return Status<FileError>::ok();
}

Status<FileError> readWholeFile(const char* path, char* buf, std::size_t capacity, std::size_t& length,
                                ErrorText& msg) {
  FileHandle file;
  uint64_t size = 0;
  if (const auto s = openRegularFile(path, file, size, msg); !s) return s;
  if (size > capacity) {
    msg.set("%s: file is %llu bytes, larger than the %zu bytes allowed", path, (unsigned long long)size, capacity);
    return FileError::kTooLarge;
  }
  length = std::fread(buf, 1, capacity, file.get());
  if (std::ferror(file.get())) {
    msg.set("%s: read error: %s", path, std::strerror(errno));
    return FileError::kReadFailed;
  }
  if (length == capacity && std::fgetc(file.get()) != EOF) {
    // The file grew after fstat.
    msg.set("%s: file is larger than the %zu bytes allowed", path, capacity);
    return FileError::kTooLarge;
  }
  return Status<FileError>::ok();
}

Status<FileError> createOutputFile(const char* path, FileHandle& out, ErrorText& msg) {
  std::FILE* f = std::fopen(path, "wb");
  if (f == nullptr) {
    msg.set("%s: cannot create: %s", path, std::strerror(errno));
    return FileError::kWriteFailed;
  }
  out.reset(f);
  return Status<FileError>::ok();
}

Status<FileError> ensureDirectory(const char* path, ErrorText& msg) {
  struct stat st {};
  if (::stat(path, &st) == 0) {
    if (S_ISDIR(st.st_mode)) return Status<FileError>::ok();
    msg.set("%s: exists and is not a directory", path);
    return FileError::kNotDirectory;
  }
  if (::mkdir(path, 0777) != 0 && errno != EEXIST) {
    msg.set("%s: cannot create directory: %s", path, std::strerror(errno));
    return FileError::kWriteFailed;
  }
  return Status<FileError>::ok();
}

}  // namespace arreg::io
