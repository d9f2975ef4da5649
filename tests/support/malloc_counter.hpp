#pragma once
// A heap-allocation counter for the allocation tests: malloc, calloc, realloc and aligned_alloc
// are interposed in the test executable and counted while `counting` is set, so allocations
// anywhere (the code under test, Eigen, CHOLMOD, the standard library) are seen. Include it in
// exactly one source file of a test binary. Under AddressSanitizer, which owns malloc, nothing is
// interposed and MBOBS_COUNT_ALLOCATIONS is 0: tests skip their count.
#include <atomic>
#include <cstddef>

#include "address_sanitizer.hpp"

#if MBOBS_ADDRESS_SANITIZER
#define MBOBS_COUNT_ALLOCATIONS 0
#else
#define MBOBS_COUNT_ALLOCATIONS 1
#endif

namespace mbobs_test {
inline std::atomic<bool> counting{false};
inline std::atomic<long> allocations{0};
}  // namespace mbobs_test

#if MBOBS_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t size) {
  if (mbobs_test::counting.load(std::memory_order_relaxed)) mbobs_test::allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (mbobs_test::counting.load(std::memory_order_relaxed)) mbobs_test::allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  if (mbobs_test::counting.load(std::memory_order_relaxed)) mbobs_test::allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  if (mbobs_test::counting.load(std::memory_order_relaxed)) mbobs_test::allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
}
#endif
