#include "sys_io.hpp"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

namespace arreg::hal::linux_backend {

SysResult sysIoctl(int fd, unsigned long request, void* arg) {
  for (;;) {
    const int r = ::ioctl(fd, request, arg);
    if (r >= 0) return r;
    if (errno != EINTR) return -errno;
  }
}

SysResult sysOpen(const char* path, int flags) {
  for (;;) {
    const int fd = ::open(path, flags | O_CLOEXEC);
    if (fd >= 0) return fd;
    if (errno != EINTR) return -errno;
  }
}

void sysClose(int& fd) {
  if (fd >= 0) (void)::close(fd);  // an error on close leaves nothing to retry (the descriptor is gone anyway)
  fd = -1;
}

SysResult sysPollOne(int fd, short events, int timeoutMs) {
  pollfd p{fd, events, 0};
  const int r = ::poll(&p, 1, timeoutMs);
  if (r < 0) return -errno;
  return r == 0 ? 0 : int(p.revents);
}

long sysRead(int fd, void* dst, std::size_t n) {
  for (;;) {
    const ssize_t r = ::read(fd, dst, n);
    if (r >= 0) return long(r);
    if (errno != EINTR) return -long(errno);
  }
}

void* sysMapShared(int fd, std::size_t length, long offset, bool writable, int& err) {
  const int prot = writable ? PROT_READ | PROT_WRITE : PROT_READ;
  void* p = ::mmap(nullptr, length, prot, MAP_SHARED, fd, off_t(offset));
  if (p == MAP_FAILED) {
    err = errno;
    return nullptr;
  }
  err = 0;
  return p;
}

void sysUnmap(void* p, std::size_t length) {
  if (p != nullptr) (void)::munmap(p, length);
}

void sysSleepMs(uint32_t ms) {
  timespec ts{time_t(ms / 1000), long(ms % 1000) * 1000000L};
  (void)::nanosleep(&ts, nullptr);  // EINTR: return early, the caller re-checks its stop flag
}

uint64_t monotonicNs() {
  timespec ts{};
  if (::clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;
  return uint64_t(ts.tv_sec) * 1000000000u + uint64_t(ts.tv_nsec);
}

const char* errnoText(int err) { return ::strerror(err); }

}  // namespace arreg::hal::linux_backend
