// SPDX-License-Identifier: MIT
#include "motif/util/large_buffer.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace motif::detail {

void* AllocateLarge(std::size_t bytes) {
  if (bytes < kLargeBlock) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kLargeBlock - 1) / kLargeBlock * kLargeBlock;
  void* p = ::operator new(rounded, std::align_val_t{kLargeBlock});
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  (void)madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without THP the pages stay small
#endif
  return p;
}

void FreeLarge(void* p, std::size_t bytes) noexcept {
  if (bytes < kLargeBlock) {
    ::operator delete(p);
  } else {
    ::operator delete(p, std::align_val_t{kLargeBlock});
  }
}

}  // namespace motif::detail
