// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "motif/match/feature_store.h"

namespace motif {

// A run of feature rows: frames [begin, begin + length) of a FeatureStore, or `length`
// contiguous rows of store-dims floats (an exemplar copied out of the stream).
struct SegmentView {
  const FeatureStore* store = nullptr;
  const float* rows = nullptr;
  FrameId begin = 0;
  int length = 0;
  int dims = 0;

  static SegmentView Of(const FeatureStore& s, FrameId begin, FrameId end) {
    return {&s, nullptr, begin, static_cast<int>(end - begin), s.dims()};
  }
  static SegmentView Of(std::span<const float> rows, int dims) {
    return {nullptr, rows.data(), 0, static_cast<int>(rows.size() / static_cast<std::size_t>(dims)), dims};
  }
  const float* Row(int i) const {
    return store != nullptr ? store->Get(begin + i) : rows + static_cast<std::size_t>(i) * static_cast<std::size_t>(dims);
  }
};

struct AlignOptions {
  int max_samples = 48;   // each segment is sampled at most this many times (evenly)
  bool open_end = false;  // `a` may align to a prefix of `ref` only (a repetition cut short)
};

struct Alignment {
  float mean = 0;       // mean D along the best monotone alignment (DTW, steps (1,0) (0,1) (1,1))
  float ref_end = 1;    // fraction of `ref` the alignment reaches (1 unless open_end)
};

// Mean pose distance between `a` and `ref` along their best alignment: the distance of an
// occurrence to its motif's exemplar whatever the tempo. O(max_samples^2) distances; `scratch`
// is reused between calls.
Alignment AlignSegments(const SegmentView& a, const SegmentView& ref, std::span<const float> weights_sq,
                        const AlignOptions& options, std::vector<float>* scratch);

}  // namespace motif
