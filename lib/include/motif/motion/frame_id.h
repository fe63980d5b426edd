// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

namespace motif {

// A frame of the stream: 0-based, increasing by one per pushed frame (over every input).
using FrameId = std::int64_t;

}  // namespace motif
