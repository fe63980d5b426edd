// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <vector>

#include "motif/index/neighbor_index.h"

namespace motif {

// Brute-force eps-radius search under D: every stored frame is verified. The oracle every other
// backend is judged against. Features are kept component-major (structure of arrays) in blocks
// so the scan vectorises. Query is O(size * dims); insert and eviction amortised O(dims).
class ExactIndex final : public NeighborIndex {
 public:
  // `weights_sq` per weighted joint (FeatureEncoder::weights_squared()); dims = 4 * its size.
  explicit ExactIndex(std::span<const float> weights_sq);

  void Insert(FrameId id, const float* feature) override;
  void EvictBefore(FrameId id) override;
  int Query(const float* feature, float radius, int run_gap, std::span<Neighbor> out,
            QueryStats* stats) override;
  std::size_t size() const override { return static_cast<std::size_t>(end_ - begin_); }
  std::size_t memory_bytes() const override;
  const char* name() const override { return "exact"; }

 private:
  void Grow();

  std::vector<float> weights_sq_;
  int dims_ = 0;
  // Slot s of component c at soa_[c * capacity_ + (s % capacity_)]; slots [begin_, end_) live.
  std::vector<float> soa_;
  std::vector<FrameId> ids_;
  std::int64_t capacity_ = 0;
  std::int64_t begin_ = 0;
  std::int64_t end_ = 0;
  std::vector<float> dist_;        // scratch, one per slot of a block
  std::vector<Neighbor> found_;    // scratch, hits before selection
};

}  // namespace motif
