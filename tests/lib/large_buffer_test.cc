// SPDX-License-Identifier: MIT
#include "motif/util/large_buffer.h"

#include <cstdint>

#include <gtest/gtest.h>

namespace motif {
namespace {

TEST(LargeVector, SmallAndLargeBlocksHoldTheirValuesAcrossGrowth) {
  LargeVector<std::uint32_t> v;
  for (std::uint32_t i = 0; i < (3u << 20); ++i) v.push_back(i * 7u);  // 12 MiB: large blocks
  for (std::uint32_t i = 0; i < v.size(); i += 4099) ASSERT_EQ(v[i], i * 7u);
  // Large blocks start on a block boundary (so whole huge pages back them).
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % detail::kLargeBlock, 0u);
  LargeVector<float> small(10, 1.5f);
  EXPECT_EQ(small[9], 1.5f);
  v.clear();
  v.shrink_to_fit();
  EXPECT_EQ(v.capacity(), 0u);
}

}  // namespace
}  // namespace motif
