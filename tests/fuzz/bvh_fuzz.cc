// SPDX-License-Identifier: MIT
// libFuzzer target for the BVH reader: any bytes must give a Clip or an Error, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "motif/stream/bvh_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto clip = motif::stream::ParseBvh(text, "fuzz.bvh");
  if (clip.ok()) {
    for (const auto& q : clip->rotations) {
      if (!(q.norm() > 0.99f && q.norm() < 1.01f)) __builtin_trap();
    }
  }
  return 0;
}
