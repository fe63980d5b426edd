// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "motif/index/index_factory.h"
#include "motif/index/neighbor_index.h"
#include "motif/match/feature_store.h"
#include "motif/motion/features.h"
#include "motif/util/large_buffer.h"

namespace motif {

// Dynamic p-stable E2LSH (Datar et al. 2004) with query-directed multi-probe (Lv et al. 2007),
// built to propose seeds for the path tracker (DESIGN.md, "Scaling on repetitive streams"):
//  - it hashes the sign-invariant lift of a feature (FeatureEncoder::Lift), whose L2 distance
//    never exceeds D, so a frame with D <= eps is a near neighbour in the hashed space too, and
//    every candidate is verified with D: results are always a subset of the exact eps-ball;
//  - a query stops early (max_candidates verified, or enough hits) and returns the nearest frame
//    of each run of adjacent ids, so K slots name distinct earlier occurrences;
//  - insertion is redundancy-aware: a frame whose buckets already hold `redundancy` frames within
//    redundancy_radius * eps is not inserted (it stays in the timeline; its neighbours stand for
//    it), so the index follows the diversity of the motion, not its length;
//  - ids arrive in increasing order, so every bucket is a FIFO and evicting the oldest frame is
//    amortised O(L).
// With a `timeline` the index reads features from it instead of keeping copies; every frame in
// the index must then stay in the timeline until evicted here. Not thread-safe.
class LshIndex final : public NeighborIndex {
 public:
  LshIndex(const FeatureEncoder& encoder, float epsilon, const LshParams& params, std::uint64_t seed,
           const FeatureStore* timeline = nullptr);

  void Insert(FrameId id, const float* feature) override;
  void EvictBefore(FrameId id) override;
  int Query(const float* feature, float radius, int run_gap, std::span<Neighbor> out,
            QueryStats* stats) override;
  std::size_t size() const override { return static_cast<std::size_t>(end_ - begin_); }
  std::size_t memory_bytes() const override;
  const char* name() const override { return "lsh"; }

  // The settings in use (defaults resolved).
  const LshParams& params() const { return params_; }
  // Frames offered to Insert but left out as redundant.
  std::int64_t skipped() const { return skipped_; }
  std::size_t bucket_count() const { return buckets_.size() - free_buckets_.size(); }

 private:
  // Bucket entries live in fixed-size chunks from one pool (a free list), so steady-state
  // insertion and eviction never allocate: a bucket is a doubly linked list of chunks.
  static constexpr std::uint32_t kNone = 0xffffffffu;
  static constexpr int kChunk = 6;
  struct Chunk {
    std::uint32_t slots[kChunk];  // slot numbers (mod 2^32), oldest first
    std::uint32_t prev = kNone, next = kNone;
  };
  struct Bucket {
    std::uint32_t first = kNone, last = kNone;  // chunks
    std::uint16_t head = 0;                     // first live entry in `first`
    std::uint16_t tail = 0;                     // entries used in `last`
    int table = 0;
    std::uint64_t key = 0;
  };
  // Open addressing (linear probing, backward-shift deletion): key -> bucket index.
  struct KeyMap {
    struct Cell {
      std::uint64_t key = 0;  // 0 = empty
      std::uint32_t value = 0;
    };
    LargeVector<Cell> cells;  // key and value side by side: one cache miss per lookup
    std::size_t used = 0;
    void Prefetch(std::uint64_t key) const {
      if (!cells.empty()) __builtin_prefetch(&cells[key & (cells.size() - 1)]);
    }
    std::int64_t Find(std::uint64_t key) const;
    void Put(std::uint64_t key, std::uint32_t value);
    void Erase(std::uint64_t key);
    void Grow();
  };
  struct Perturbation {
    float score;
    int table;
    std::uint32_t mask;  // bits into the table's sorted boundary list
  };

  // Projects `feature`: base keys per table into keys_, boundary scores into bounds_.
  void Hash(const float* feature, bool with_bounds);
  const float* Feature(std::int64_t slot) const;
  std::uint32_t NextStamp();
  std::uint64_t Digest(const float* feature) const;
  std::int64_t SlotOf(std::uint32_t s) const {
    return begin_ + static_cast<std::int64_t>(static_cast<std::uint32_t>(s - static_cast<std::uint32_t>(begin_)));
  }
  void GrowSlots();
  std::uint32_t BucketFor(int table, std::uint64_t key);
  void ReleaseBucket(std::uint32_t b);
  // Verifies the live slots of bucket b (newest first); returns false once the query should stop.
  bool Scan(const Bucket& b, const float* feature, float radius, std::uint32_t stamp, QueryStats* st);
  // The query's multi-probe buckets, best first, into probe_keys_ (map keys) and probe_tables_;
  // returns how many.
  int MakeProbes();
  // Calls f(slot number) for the bucket's entries, newest first, while f returns true.
  template <typename F>
  void ForEachNewest(const Bucket& b, F&& f) const {
    for (std::uint32_t c = b.last; c != kNone; c = chunks_[c].prev) {
      const int lo = c == b.first ? b.head : 0;
      const int hi = c == b.last ? b.tail : kChunk;
      for (int i = hi; i > lo; --i) {
        if (!f(chunks_[c].slots[i - 1])) return;
      }
    }
  }
  std::uint32_t NewChunk();
  void FreeChunk(std::uint32_t c);

  LshParams params_;
  int dims_ = 0;       // feature floats
  int lift_dims_ = 0;  // hashed floats
  int projections_ = 0;  // tables * k
  float epsilon_ = 0;
  std::vector<float> weights_sq_;
  FeatureEncoder encoder_;  // for Lift
  const FeatureStore* timeline_ = nullptr;

  std::vector<float> proj_;     // projections_ x lift_dims_, row-major, scaled by 1 / w
  std::vector<float> offset_;   // projections_, uniform in [0, 1)
  std::vector<std::uint64_t> mult_;  // per projection: odd multiplier for the key
  std::vector<KeyMap> maps_;    // per table
  LargeVector<Bucket> buckets_;
  std::vector<std::uint32_t> free_buckets_;
  LargeVector<Chunk> chunks_;
  std::uint32_t free_chunk_ = kNone;  // free list through Chunk::next

  // Ring of inserted frames by slot number [begin_, end_): capacity a power of two.
  std::int64_t begin_ = 0, end_ = 0, capacity_ = 0, mask_ = 0;
  // A candidate's id and its stamp (the query generation that last saw it) side by side: one
  // cache miss per candidate.
  struct SlotInfo {
    FrameId id;
    std::uint32_t stamp;
  };
  LargeVector<SlotInfo> slots_;
  LargeVector<std::uint32_t> slot_buckets_;  // capacity_ x tables
  LargeVector<float> features_;              // capacity_ x dims_ (no timeline only)
  std::uint32_t stamp_ = 0;

  // Scratch (sized once).
  std::vector<float> lift_, h_;
  std::vector<std::uint64_t> keys_;
  struct Bound {
    float score;
    int coord;
    int dir;
  };
  std::vector<Bound> bounds_;  // tables x 2k, sorted per table
  std::vector<Perturbation> heap_;
  std::vector<std::uint64_t> probe_keys_;
  std::vector<int> probe_tables_;
  std::vector<Neighbor> found_;
  // Keys of recent query features by content digest (direct-mapped), reused at insertion.
  static constexpr std::size_t kKeyCache = 512;
  std::vector<std::uint64_t> cache_digest_;
  std::vector<std::uint64_t> cache_keys_;
  int hit_cap_ = 0;
  std::int64_t verified_in_query_ = 0;
  std::int64_t skipped_ = 0;
};

}  // namespace motif
