// SPDX-License-Identifier: MIT
// Exact eps-radius search under the pose distance of "Mining Motifs from Human Motion" (Meng,
// Yuan, Hans, Wu; Eurographics 2008): the reference for the trellis columns of step 1.
#include "motif/index/exact_index.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "motif/util/check.h"

namespace motif {
namespace {
constexpr std::int64_t kBlock = 512;
}

ExactIndex::ExactIndex(std::span<const float> weights_sq)
    : weights_sq_(weights_sq.begin(), weights_sq.end()),
      dims_(4 * static_cast<int>(weights_sq.size())) {
  MOTIF_CHECK(dims_ > 0, "ExactIndex needs at least one weighted joint");
  dist_.resize(kBlock);
}

void ExactIndex::Grow() {
  const std::int64_t new_cap = std::max<std::int64_t>(1024, capacity_ * 2);
  std::vector<float> soa(static_cast<std::size_t>(new_cap * dims_));
  std::vector<FrameId> ids(static_cast<std::size_t>(new_cap));
  for (std::int64_t s = begin_; s < end_; ++s) {
    const std::int64_t src = s % capacity_;
    const std::int64_t dst = s - begin_;
    for (int c = 0; c < dims_; ++c) {
      soa[static_cast<std::size_t>(c * new_cap + dst)] = soa_[static_cast<std::size_t>(c * capacity_ + src)];
    }
    ids[static_cast<std::size_t>(dst)] = ids_[static_cast<std::size_t>(src)];
  }
  end_ -= begin_;
  begin_ = 0;
  capacity_ = new_cap;
  soa_ = std::move(soa);
  ids_ = std::move(ids);
}

void ExactIndex::Insert(FrameId id, const float* feature) {
  MOTIF_DCHECK(end_ == begin_ || id > ids_[static_cast<std::size_t>((end_ - 1) % capacity_)],
               "ids must increase");
  if (end_ - begin_ == capacity_) Grow();
  const std::int64_t slot = end_ % capacity_;
  for (int c = 0; c < dims_; ++c) soa_[static_cast<std::size_t>(c * capacity_ + slot)] = feature[c];
  ids_[static_cast<std::size_t>(slot)] = id;
  ++end_;
}

void ExactIndex::EvictBefore(FrameId id) {
  while (begin_ < end_ && ids_[static_cast<std::size_t>(begin_ % capacity_)] < id) ++begin_;
}

int ExactIndex::Query(const float* feature, float radius, int run_gap, std::span<Neighbor> out,
                      QueryStats* stats) {
  found_.clear();
  // Hits arrive in id order, so runs are cut on the fly: the nearest of each run is kept.
  Neighbor run_best{-1, 0};
  FrameId run_last = -1;
  const int joints = dims_ / 4;
  // Scan contiguous runs of the ring in blocks; per block accumulate D joint by joint over all
  // slots (vectorised), then collect the hits.
  std::int64_t s = begin_;
  while (s < end_) {
    const std::int64_t phys = s % capacity_;
    const std::int64_t run = std::min({end_ - s, capacity_ - phys, kBlock});
    Eigen::Map<Eigen::ArrayXf> d(dist_.data(), run);
    d.setZero();
    for (int k = 0; k < joints; ++k) {
      const float* base = soa_.data() + static_cast<std::size_t>(4 * k) * static_cast<std::size_t>(capacity_) + phys;
      const std::size_t stride = static_cast<std::size_t>(capacity_);
      Eigen::Map<const Eigen::ArrayXf> c0(base, run), c1(base + stride, run),
          c2(base + 2 * stride, run), c3(base + 3 * stride, run);
      const float* q = feature + 4 * k;
      const float two_w2 = 2.0f * weights_sq_[static_cast<std::size_t>(k)];
      d += (two_w2 - 2.0f * (q[0] * c0 + q[1] * c1 + q[2] * c2 + q[3] * c3).abs()).max(0.0f).sqrt();
    }
    for (std::int64_t i = 0; i < run; ++i) {
      const float dist = dist_[static_cast<std::size_t>(i)];
      if (dist > radius) continue;
      const FrameId id = ids_[static_cast<std::size_t>(phys + i)];
      if (run_gap <= 0) {
        found_.push_back({id, dist});
        continue;
      }
      if (run_best.id >= 0 && id - run_last > run_gap) {
        found_.push_back(run_best);
        run_best.id = -1;
      }
      if (run_best.id < 0 || dist < run_best.distance) run_best = {id, dist};
      run_last = id;
    }
    s += run;
  }
  if (run_best.id >= 0) found_.push_back(run_best);
  const std::size_t k = std::min(out.size(), found_.size());
  auto by_distance = [](const Neighbor& a, const Neighbor& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  };
  std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(k), found_.end(), by_distance);
  std::copy(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(k), out.begin());
  if (stats != nullptr) {
    ++stats->queries;
    stats->candidates += end_ - begin_;
    stats->verified += end_ - begin_;
    stats->returned += static_cast<std::int64_t>(k);
  }
  return static_cast<int>(k);
}

std::size_t ExactIndex::memory_bytes() const {
  return soa_.capacity() * sizeof(float) + ids_.capacity() * sizeof(FrameId) +
         dist_.capacity() * sizeof(float) + found_.capacity() * sizeof(Neighbor);
}

}  // namespace motif
