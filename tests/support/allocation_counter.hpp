// An allocation counter for a whole test executable: every malloc / calloc /
// realloc of the process passes through here (glibc lets the executable
// interpose them; the real allocator is glibc's __libc_* entry), counted
// only while g_counting is set. Include it in ONE source of an executable
// (it defines malloc). Off under AddressSanitizer, which owns malloc:
// NAVMC_COUNT_ALLOCATIONS says whether it is on.
#pragma once

#include <atomic>
#include <cstddef>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define NAVMC_COUNT_ALLOCATIONS 1
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
extern "C" void* malloc(std::size_t n) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t s) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, std::size_t n) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
/// The counter's self-check: the allocations it counts for one malloc (1 when it works).
inline long allocations_of_one_malloc() {
  g_allocations.store(0);
  g_counting.store(true);
  void* volatile probe = __builtin_malloc(64);
  g_counting.store(false);
  __builtin_free(probe);
  return g_allocations.load();
}
#endif
