#pragma once
/// @file alloc_counter.hpp
/// Counts heap allocations for the allocation tests: malloc, calloc and realloc wrapped (link the test with
/// -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc) and operator new replaced; while gCounting is set each call adds
/// one to gAllocations. Include it in one file of a test program only (it defines the wrappers).
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" {
void* __real_malloc(std::size_t n);
void* __real_calloc(std::size_t n, std::size_t m);
void* __real_realloc(void* p, std::size_t n);
}

namespace {
std::atomic<bool> gCounting{false};
std::atomic<long> gAllocations{0};
void count() {
  if (gCounting.load(std::memory_order_relaxed)) gAllocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __wrap_malloc(std::size_t n) {
  count();
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t m) {
  count();
  return __real_calloc(n, m);
}
void* __wrap_realloc(void* p, std::size_t n) {
  count();
  return __real_realloc(p, n);
}
}

void* operator new(std::size_t n) {
  count();
  if (void* p = __real_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
