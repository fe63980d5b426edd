// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "motif/motion/frame_id.h"

namespace motif {

struct Neighbor {
  FrameId id = -1;
  float distance = 0;  // the paper's D
};

// Per-query statistics, filled by the index (never by ad-hoc timers at call sites).
struct QueryStats {
  std::int64_t queries = 0;
  std::int64_t buckets = 0;     // hash buckets probed (LSH)
  std::int64_t candidates = 0;  // frames looked at
  std::int64_t verified = 0;    // frames whose D was evaluated
  std::int64_t returned = 0;
  void Add(const QueryStats& o) {
    queries += o.queries;
    buckets += o.buckets;
    candidates += o.candidates;
    verified += o.verified;
    returned += o.returned;
  }
};

// The neighbour-search seam: every backend stores weighted pose features (see FeatureEncoder) by
// frame id and answers eps-radius queries under the pose distance D. Ids are inserted in
// increasing order; eviction removes the oldest. Not thread-safe.
class NeighborIndex {
 public:
  virtual ~NeighborIndex() = default;

  // Adds frame `id` (greater than every id inserted before) with its feature (dims() floats).
  virtual void Insert(FrameId id, const float* feature) = 0;
  // Removes every frame with id < `id`.
  virtual void EvictBefore(FrameId id) = 0;
  // Writes up to `out.size()` frames with D <= radius into `out`, nearest first, and returns how
  // many. With run_gap > 0 the hits are first split into runs (consecutive hit ids at most
  // run_gap apart: one earlier occurrence of the move) and only the nearest frame of each run is
  // returned, so K slots name K distinct earlier occurrences. `stats` may be null.
  virtual int Query(const float* feature, float radius, int run_gap, std::span<Neighbor> out,
                    QueryStats* stats) = 0;

  virtual std::size_t size() const = 0;
  // Heap bytes held by the index.
  virtual std::size_t memory_bytes() const = 0;
  virtual const char* name() const = 0;
};

}  // namespace motif
