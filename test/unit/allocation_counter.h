// Heap allocation counter for the "does not allocate" tests: malloc, calloc and realloc are
// replaced for the test binary and forward to glibc; operator new ends in malloc on glibc, and so
// does Eigen's aligned allocation. Include from exactly one translation unit of a test binary.
// Under the address sanitizer the sanitizer owns malloc, counting is off and the tests skip.
#pragma once

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define SCA_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SCA_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef SCA_COUNT_ALLOCATIONS
#define SCA_COUNT_ALLOCATIONS 1
#endif

namespace sca_test
{
// Constant-initialised: usable from the first malloc of the process, before any constructor.
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};

// True when the counter is active in this build (false under the address sanitizer).
constexpr bool allocationCountingAvailable() { return SCA_COUNT_ALLOCATIONS != 0; }

// Resets the count and starts counting every allocation of the process (any thread).
inline void startCountingAllocations()
{
  g_allocations.store(0);
  g_counting.store(true);
}

// Stops counting; returns the allocations since startCountingAllocations().
inline long stopCountingAllocations()
{
  g_counting.store(false);
  return g_allocations.load();
}

inline void countAllocation()
{
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace sca_test

#if SCA_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* malloc(std::size_t size) noexcept
{
  sca_test::countAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept
{
  sca_test::countAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept
{
  sca_test::countAllocation();
  return __libc_realloc(pointer, size);
}
}
#endif
