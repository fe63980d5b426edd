// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <vector>

#include "motif/motion/frame_id.h"
#include "motif/util/check.h"
#include "motif/util/large_buffer.h"

namespace motif {

// The timeline of weighted pose features by frame id, as a ring: with a window of W frames the
// oldest frames are evicted and memory is fixed; with W = 0 it grows (amortised doubling).
class FeatureStore {
 public:
  FeatureStore(int dims, std::int64_t window_frames);

  // Appends frame end_id(); evicts the oldest when the window is full.
  float* Append();
  const float* Get(FrameId id) const {
    MOTIF_DCHECK(Contains(id), "frame not stored");
    return data_.data() + static_cast<std::size_t>(id & mask_) * static_cast<std::size_t>(dims_);
  }
  bool Contains(FrameId id) const { return id >= begin_ && id < end_; }
  FrameId begin_id() const { return begin_; }
  FrameId end_id() const { return end_; }
  int dims() const { return dims_; }
  std::size_t memory_bytes() const {
    return data_.capacity() * sizeof(float);
  }

 private:
  void Grow();

  int dims_;
  std::int64_t window_;
  std::int64_t capacity_ = 0;  // power of two
  std::int64_t mask_ = 0;
  FrameId begin_ = 0;
  FrameId end_ = 0;
  LargeVector<float> data_;
};

}  // namespace motif
