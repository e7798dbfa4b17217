#pragma once
/// @file sys_io.hpp
/// The syscall wrappers of hal/linux: each turns a failure into a negative errno value in one place and never logs
/// (libcamera style: the caller logs once, with the device and what it was doing). EINTR is retried where the call
/// is idempotent (ioctl, open); poll reports it so a signal can stop the program.
#include <cstddef>
#include <cstdint>

namespace arreg::hal::linux_backend {

/// 0 or a positive value on success, -errno on failure.
using SysResult = int;

/// ioctl(fd, request, arg), retried on EINTR.
SysResult sysIoctl(int fd, unsigned long request, void* arg);
/// open(path, flags | O_CLOEXEC), retried on EINTR; the descriptor or -errno.
SysResult sysOpen(const char* path, int flags);
/// close(fd) for fd >= 0, and fd = -1.
void sysClose(int& fd);
/// poll() on one descriptor for `events`; returns revents (0 on timeout) or -errno (-EINTR on a signal).
SysResult sysPollOne(int fd, short events, int timeoutMs);
/// read(); bytes read (0 = nothing or end of file) or -errno (-EAGAIN when nothing is pending).
long sysRead(int fd, void* dst, std::size_t n);
/// mmap(nullptr, length, PROT_READ|PROT_WRITE, MAP_SHARED, fd, offset); nullptr with `err` = errno on failure.
void* sysMapShared(int fd, std::size_t length, long offset, bool writable, int& err);
void sysUnmap(void* p, std::size_t length);
/// Sleeps ms milliseconds; returns early on a signal.
void sysSleepMs(uint32_t ms);
/// CLOCK_MONOTONIC, ns.
uint64_t monotonicNs();
/// strerror text for a positive errno value.
const char* errnoText(int err);

}  // namespace arreg::hal::linux_backend
