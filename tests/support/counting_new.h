// SPDX-License-Identifier: MIT
// Replaces the global operator new with a counting, malloc-backed one. Include from exactly one
// translation unit of a test binary; motif::testing::Allocations() reads the count.
// Under AddressSanitizer the replacement is left out (ASan's own operator new does the
// new/delete mismatch checks), and MOTIF_COUNTING_NEW is 0 so tests can skip.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace motif::testing {
inline std::atomic<long> g_allocations{0};
inline long Allocations() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace motif::testing

#if defined(__SANITIZE_ADDRESS__)
#define MOTIF_COUNTING_NEW 0
#else
#define MOTIF_COUNTING_NEW 1
// GCC 12 sees malloc'd memory freed by the replaced delete as a mismatch (false positive).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  motif::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// Aligned forms too (large buffers use them), so no allocation escapes the count.
void* operator new(std::size_t n, std::align_val_t al) {
  motif::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a + (n == 0 ? a : 0))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
#endif

#define MOTIF_REQUIRE_COUNTING_NEW() \
  if (!MOTIF_COUNTING_NEW) GTEST_SKIP() << "allocation counting is off under AddressSanitizer"
