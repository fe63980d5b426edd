// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace motif {

namespace detail {
// Blocks of kLargeBlock bytes or more are aligned to kLargeBlock, rounded up to a multiple of it
// and, on Linux, marked for transparent huge pages.
inline constexpr std::size_t kLargeBlock = std::size_t{2} << 20;
void* AllocateLarge(std::size_t bytes);
void FreeLarge(void* p, std::size_t bytes) noexcept;
}  // namespace detail

// Allocator for the stream-sized arrays that are read at random (the timeline, the index's slot
// and bucket arrays): with 4 KiB pages almost every random access at 1M frames also misses the
// TLB; 2 MiB pages make those accesses cheaper and growth takes far fewer page faults.
template <typename T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <typename U>
  LargeAllocator(const LargeAllocator<U>&) noexcept {}  // NOLINT: allocator conversion
  T* allocate(std::size_t n) { return static_cast<T*>(detail::AllocateLarge(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { detail::FreeLarge(p, n * sizeof(T)); }
  // Default-initialises: growing the timeline does not zero what it is about to overwrite.
  template <typename U>
  void construct(U* p) noexcept(noexcept(U())) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <typename U>
  bool operator==(const LargeAllocator<U>&) const noexcept { return true; }
};

template <typename T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

}  // namespace motif
