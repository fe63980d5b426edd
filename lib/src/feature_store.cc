// SPDX-License-Identifier: MIT
#include "motif/match/feature_store.h"

#include <algorithm>

namespace motif {

FeatureStore::FeatureStore(int dims, std::int64_t window_frames)
    : dims_(dims), window_(std::max<std::int64_t>(0, window_frames)) {
  MOTIF_CHECK(dims > 0, "FeatureStore dims");
  std::int64_t cap = 1024;
  while (window_ > 0 && cap < window_) cap *= 2;
  capacity_ = cap;
  mask_ = cap - 1;
  data_.resize(static_cast<std::size_t>(capacity_ * dims_));
}

void FeatureStore::Grow() {
  const std::int64_t new_cap = capacity_ * 2;
  LargeVector<float> data(static_cast<std::size_t>(new_cap * dims_));
  for (FrameId id = begin_; id < end_; ++id) {
    const auto src = static_cast<std::size_t>(id & mask_);
    const auto dst = static_cast<std::size_t>(id & (new_cap - 1));
    std::copy_n(data_.data() + src * static_cast<std::size_t>(dims_), dims_,
                data.data() + dst * static_cast<std::size_t>(dims_));
  }
  capacity_ = new_cap;
  mask_ = new_cap - 1;
  data_ = std::move(data);
}

float* FeatureStore::Append() {
  if (window_ > 0 && end_ - begin_ >= window_) ++begin_;
  if (end_ - begin_ >= capacity_) Grow();
  const auto slot = static_cast<std::size_t>(end_ & mask_);
  ++end_;
  return data_.data() + slot * static_cast<std::size_t>(dims_);
}

}  // namespace motif
