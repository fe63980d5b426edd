// SPDX-License-Identifier: MIT
// Seed index for the online motif method of "Mining Motifs from Human Motion" (Meng, Yuan,
// Hans, Wu; Eurographics 2008): p-stable LSH (Datar et al. 2004) with multi-probe (Lv et al.
// 2007), made dynamic, early-stopping and redundancy-aware.
#include "motif/index/lsh_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <Eigen/Core>

#include "motif/util/check.h"

namespace motif {

namespace {

std::uint64_t Mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x | 1;  // 0 marks an empty KeyMap cell
}

}  // namespace

// ---- KeyMap ---------------------------------------------------------------------------------

std::int64_t LshIndex::KeyMap::Find(std::uint64_t key) const {
  if (cells.empty()) return -1;
  const std::size_t mask = cells.size() - 1;
  for (std::size_t i = key & mask;; i = (i + 1) & mask) {
    if (cells[i].key == key) return cells[i].value;
    if (cells[i].key == 0) return -1;
  }
}

void LshIndex::KeyMap::Grow() {
  LargeVector<Cell> old = std::move(cells);
  cells.assign(std::max<std::size_t>(64, old.size() * 2), Cell{});
  used = 0;
  for (const Cell& c : old) {
    if (c.key != 0) Put(c.key, c.value);
  }
}

void LshIndex::KeyMap::Put(std::uint64_t key, std::uint32_t value) {
  if ((used + 1) * 4 > cells.size() * 3) Grow();  // load <= 3/4
  const std::size_t mask = cells.size() - 1;
  std::size_t i = key & mask;
  while (cells[i].key != 0 && cells[i].key != key) i = (i + 1) & mask;
  if (cells[i].key == 0) ++used;
  cells[i] = {key, value};
}

void LshIndex::KeyMap::Erase(std::uint64_t key) {
  if (cells.empty()) return;
  const std::size_t mask = cells.size() - 1;
  std::size_t i = key & mask;
  while (cells[i].key != key) {
    if (cells[i].key == 0) return;
    i = (i + 1) & mask;
  }
  // Backward-shift deletion keeps probe chains intact without tombstones.
  std::size_t hole = i;
  for (std::size_t j = (i + 1) & mask; cells[j].key != 0; j = (j + 1) & mask) {
    const std::size_t home = cells[j].key & mask;
    const bool movable = hole <= j ? (home <= hole || home > j) : (home <= hole && home > j);
    if (movable) {
      cells[hole] = cells[j];
      hole = j;
    }
  }
  cells[hole] = Cell{};
  --used;
}

// ---- LshIndex -------------------------------------------------------------------------------

LshIndex::LshIndex(const FeatureEncoder& encoder, float epsilon, const LshParams& params,
                   std::uint64_t seed, const FeatureStore* timeline)
    : params_(params),
      dims_(encoder.dims()),
      lift_dims_(encoder.lift_dims()),
      epsilon_(epsilon),
      weights_sq_(encoder.weights_squared()),
      encoder_(encoder),
      timeline_(timeline) {
  MOTIF_CHECK(dims_ > 0, "LshIndex needs at least one weighted joint");
  MOTIF_CHECK(epsilon > 0, "LshIndex needs eps > 0");
  // Defaults, measured on CMU and Bandai-Namco streams (see README, tuning): lift distances of
  // eps-neighbours are well under eps, so buckets of width ~eps keep them together while far
  // frames spread out.
  if (params_.tables <= 0) params_.tables = 6;
  if (params_.projections <= 0) params_.projections = lift_dims_ >= 80 ? 6 : 4;
  if (params_.bucket_width <= 0) params_.bucket_width = 0.7f;
  if (params_.probes < 0) params_.probes = 16;
  if (params_.max_candidates <= 0) params_.max_candidates = 96;
  if (params_.redundancy == 0) params_.redundancy = 6;
  if (!(params_.redundancy_radius > 0)) params_.redundancy_radius = 0.5f;
  params_.projections = std::min(params_.projections, 16);  // 2k boundary bits fit a mask
  projections_ = params_.tables * params_.projections;

  std::mt19937_64 rng(seed ^ 0x6c73682d696e6465ULL);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  const float inv_w = 1.0f / (params_.bucket_width * epsilon_);
  proj_.resize(static_cast<std::size_t>(projections_) * static_cast<std::size_t>(lift_dims_));
  for (float& a : proj_) a = normal(rng) * inv_w;
  offset_.resize(static_cast<std::size_t>(projections_));
  for (float& b : offset_) b = uniform(rng);
  mult_.resize(static_cast<std::size_t>(projections_));
  for (auto& m : mult_) m = rng() | 1;
  maps_.resize(static_cast<std::size_t>(params_.tables));

  lift_.resize(static_cast<std::size_t>(lift_dims_));
  h_.resize(static_cast<std::size_t>(projections_));
  keys_.resize(static_cast<std::size_t>(params_.tables));
  bounds_.resize(static_cast<std::size_t>(2 * projections_));
  heap_.reserve(static_cast<std::size_t>(2 * params_.probes + 2 * params_.tables + 8));
  probe_keys_.resize(static_cast<std::size_t>(std::max(0, params_.probes)));
  probe_tables_.resize(probe_keys_.size());
  hit_cap_ = 0;
  cache_digest_.assign(kKeyCache, 0);
  cache_keys_.assign(kKeyCache * static_cast<std::size_t>(params_.tables), 0);
}

std::uint32_t LshIndex::NextStamp() {
  if (++stamp_ == 0) {  // wrapped: clear so no slot looks seen
    for (SlotInfo& si : slots_) si.stamp = 0;
    stamp_ = 1;
  }
  return stamp_;
}

const float* LshIndex::Feature(std::int64_t slot) const {
  if (timeline_ != nullptr) return timeline_->Get(slots_[static_cast<std::size_t>(slot & mask_)].id);
  return features_.data() + static_cast<std::size_t>(slot & mask_) * static_cast<std::size_t>(dims_);
}

void LshIndex::Hash(const float* feature, bool with_bounds) {
  encoder_.Lift(std::span<const float>(feature, static_cast<std::size_t>(dims_)), lift_);
  const int k = params_.projections;
  // One matrix-vector product (vectorised) for all tables' projections.
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> a(proj_.data(), projections_, lift_dims_);
  const Eigen::Map<const Eigen::VectorXf> x(lift_.data(), lift_dims_);
  Eigen::Map<Eigen::VectorXf> h(h_.data(), projections_);
  h.noalias() = a * x;
  h += Eigen::Map<const Eigen::VectorXf>(offset_.data(), projections_);
  for (int t = 0; t < params_.tables; ++t) {
    std::uint64_t key = 0;
    for (int i = 0; i < k; ++i) {
      const std::size_t p = static_cast<std::size_t>(t * k + i);
      const float v = h_[p];
      const float fl = std::floor(v);
      key += static_cast<std::uint64_t>(static_cast<std::int64_t>(fl)) * mult_[p];
      if (with_bounds) {
        const float frac = v - fl;  // distance to the lower boundary, in bucket widths
        Bound* b = bounds_.data() + static_cast<std::size_t>(2 * (t * k + i));
        b[0] = {frac * frac, i, -1};
        b[1] = {(1.0f - frac) * (1.0f - frac), i, +1};
      }
    }
    keys_[static_cast<std::size_t>(t)] = key;
    if (with_bounds) {
      Bound* b = bounds_.data() + static_cast<std::size_t>(2 * t * k);
      std::sort(b, b + 2 * k, [](const Bound& u, const Bound& v) { return u.score < v.score; });
    }
  }
}

void LshIndex::GrowSlots() {
  const std::int64_t cap = std::max<std::int64_t>(1024, capacity_ * 2);
  const std::size_t tables = static_cast<std::size_t>(params_.tables);
  LargeVector<SlotInfo> slots(static_cast<std::size_t>(cap));
  LargeVector<std::uint32_t> sb(static_cast<std::size_t>(cap) * tables);
  LargeVector<float> feats(timeline_ != nullptr ? 0 : static_cast<std::size_t>(cap) * static_cast<std::size_t>(dims_));
  const std::int64_t new_mask = cap - 1;
  for (std::int64_t s = begin_; s < end_; ++s) {
    const std::size_t from = static_cast<std::size_t>(s & mask_);
    const std::size_t to = static_cast<std::size_t>(s & new_mask);
    slots[to] = slots_[from];
    std::copy_n(slot_buckets_.begin() + static_cast<std::ptrdiff_t>(from * tables), tables,
                sb.begin() + static_cast<std::ptrdiff_t>(to * tables));
    if (timeline_ == nullptr) {
      const std::size_t d = static_cast<std::size_t>(dims_);
      std::copy_n(features_.begin() + static_cast<std::ptrdiff_t>(from * d), d,
                  feats.begin() + static_cast<std::ptrdiff_t>(to * d));
    }
  }
  slots_ = std::move(slots);
  slot_buckets_ = std::move(sb);
  features_ = std::move(feats);
  capacity_ = cap;
  mask_ = new_mask;
}

std::uint32_t LshIndex::NewChunk() {
  std::uint32_t c;
  if (free_chunk_ != kNone) {
    c = free_chunk_;
    free_chunk_ = chunks_[c].next;
  } else {
    c = static_cast<std::uint32_t>(chunks_.size());
    chunks_.emplace_back();
  }
  chunks_[c].prev = chunks_[c].next = kNone;
  return c;
}

void LshIndex::FreeChunk(std::uint32_t c) {
  chunks_[c].prev = kNone;
  chunks_[c].next = free_chunk_;
  free_chunk_ = c;
}

std::uint32_t LshIndex::BucketFor(int table, std::uint64_t key) {
  KeyMap& map = maps_[static_cast<std::size_t>(table)];
  const std::int64_t found = map.Find(Mix(key));
  if (found >= 0) return static_cast<std::uint32_t>(found);
  std::uint32_t b;
  if (!free_buckets_.empty()) {
    b = free_buckets_.back();
    free_buckets_.pop_back();
  } else {
    b = static_cast<std::uint32_t>(buckets_.size());
    buckets_.emplace_back();
  }
  Bucket& bk = buckets_[b];
  bk = Bucket{};
  bk.key = Mix(key);
  bk.table = table;
  map.Put(bk.key, b);
  return b;
}

void LshIndex::ReleaseBucket(std::uint32_t b) {
  Bucket& bk = buckets_[b];
  maps_[static_cast<std::size_t>(bk.table)].Erase(bk.key);
  for (std::uint32_t c = bk.first; c != kNone;) {
    const std::uint32_t next = chunks_[c].next;
    FreeChunk(c);
    c = next;
  }
  bk = Bucket{};
  free_buckets_.push_back(b);
}

std::uint64_t LshIndex::Digest(const float* feature) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (int i = 0; i < dims_; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, feature + i, sizeof bits);
    h = (h ^ bits) * 0x100000001b3ULL;
  }
  return Mix(h);
}

void LshIndex::Insert(FrameId id, const float* feature) {
  MOTIF_DCHECK(end_ == begin_ || slots_[static_cast<std::size_t>((end_ - 1) & mask_)].id < id,
               "ids must increase");
  // A stream frame is queried first and inserted E frames later: reuse its keys when cached.
  const std::uint64_t digest = Digest(feature);
  const std::size_t line = static_cast<std::size_t>(digest & (kKeyCache - 1));
  const std::size_t tables = static_cast<std::size_t>(params_.tables);
  if (cache_digest_[line] == digest) {
    std::copy_n(cache_keys_.begin() + static_cast<std::ptrdiff_t>(line * tables), tables, keys_.begin());
  } else {
    Hash(feature, false);
  }
  if (params_.redundancy > 0) {
    // Count stored frames within r * eps in this frame's own buckets, newest first, with a
    // bounded number of checks: the count only needs to reach `redundancy`.
    const float r = params_.redundancy_radius * epsilon_;
    const std::uint32_t stamp = NextStamp();
    int close = 0;
    int checks = 0;
    const int max_checks = 2 * params_.redundancy + 4;
    for (int t = 0; t < params_.tables; ++t) {
      maps_[static_cast<std::size_t>(t)].Prefetch(Mix(keys_[static_cast<std::size_t>(t)]));
    }
    for (int t = 0; t < params_.tables && close < params_.redundancy && checks < max_checks; ++t) {
      const std::int64_t found = maps_[static_cast<std::size_t>(t)].Find(Mix(keys_[static_cast<std::size_t>(t)]));
      if (found < 0) continue;
      ForEachNewest(buckets_[static_cast<std::size_t>(found)], [&](std::uint32_t s32) {
        const std::int64_t slot = SlotOf(s32);
        std::uint32_t& seen = slots_[static_cast<std::size_t>(slot & mask_)].stamp;
        if (seen == stamp) return true;
        seen = stamp;
        ++checks;
        if (PoseDistanceBounded(feature, Feature(slot), weights_sq_, r) <= r) ++close;
        return close < params_.redundancy && checks < max_checks;
      });
    }
    if (close >= params_.redundancy) {
      ++skipped_;
      return;
    }
  }
  if (end_ - begin_ == capacity_) GrowSlots();
  const std::int64_t slot = end_++;
  const std::size_t phys = static_cast<std::size_t>(slot & mask_);
  slots_[phys] = {id, 0};
  if (timeline_ == nullptr) {
    std::copy_n(feature, dims_, features_.begin() + static_cast<std::ptrdiff_t>(phys * static_cast<std::size_t>(dims_)));
  }
  for (int t = 0; t < params_.tables; ++t) {
    const std::uint32_t b = BucketFor(t, keys_[static_cast<std::size_t>(t)]);
    if (buckets_[b].last == kNone || buckets_[b].tail == kChunk) {
      const std::uint32_t c = NewChunk();  // may grow chunks_: take the bucket reference after
      Bucket& bk = buckets_[b];
      if (bk.last == kNone) {
        bk.first = c;
      } else {
        chunks_[bk.last].next = c;
        chunks_[c].prev = bk.last;
      }
      bk.last = c;
      bk.tail = 0;
    }
    Bucket& bk = buckets_[b];
    chunks_[bk.last].slots[bk.tail++] = static_cast<std::uint32_t>(slot);
    slot_buckets_[phys * tables + static_cast<std::size_t>(t)] = b;
  }
}

void LshIndex::EvictBefore(FrameId id) {
  const std::size_t tables = static_cast<std::size_t>(params_.tables);
  while (begin_ < end_ && slots_[static_cast<std::size_t>(begin_ & mask_)].id < id) {
    const std::size_t phys = static_cast<std::size_t>(begin_ & mask_);
    for (std::size_t t = 0; t < tables; ++t) {
      const std::uint32_t b = slot_buckets_[phys * tables + t];
      Bucket& bk = buckets_[b];
      // Ids arrive in order, so the oldest slot of the index is the oldest of each bucket.
      MOTIF_DCHECK(bk.first != kNone && chunks_[bk.first].slots[bk.head] == static_cast<std::uint32_t>(begin_),
                   "bucket FIFO order");
      ++bk.head;
      if (bk.first == bk.last && bk.head == bk.tail) {
        ReleaseBucket(b);
      } else if (bk.head == kChunk) {
        const std::uint32_t c = bk.first;
        bk.first = chunks_[c].next;
        chunks_[bk.first].prev = kNone;
        bk.head = 0;
        FreeChunk(c);
      }
    }
    ++begin_;
  }
}

bool LshIndex::Scan(const Bucket& b, const float* feature, float radius, std::uint32_t stamp,
                    QueryStats* st) {
  // Candidates are random frames of a long timeline, so each costs cache misses (its stamp, id
  // and feature). Per chunk, start all loads first, then verify: the misses overlap.
  for (std::uint32_t c = b.last; c != kNone; c = chunks_[c].prev) {
    const Chunk& ch = chunks_[c];
    if (ch.prev != kNone) __builtin_prefetch(&chunks_[ch.prev]);
    const int lo = c == b.first ? b.head : 0;
    const int hi = c == b.last ? b.tail : kChunk;
    for (int i = lo; i < hi; ++i) {
      const std::size_t phys = static_cast<std::size_t>(SlotOf(ch.slots[i]) & mask_);
      __builtin_prefetch(&slots_[phys]);
    }
    for (int i = lo; i < hi; ++i) {
      const float* f = Feature(SlotOf(ch.slots[i]));
      __builtin_prefetch(f);
      __builtin_prefetch(f + 16);
      __builtin_prefetch(f + 32);
    }
    for (int i = hi; i > lo; --i) {
      const std::int64_t slot = SlotOf(ch.slots[i - 1]);
      SlotInfo& si = slots_[static_cast<std::size_t>(slot & mask_)];
      if (si.stamp == stamp) continue;
      si.stamp = stamp;
      if (st != nullptr) ++st->candidates;
      ++verified_in_query_;
      const float d = PoseDistanceBounded(feature, Feature(slot), weights_sq_, radius);
      if (d <= radius) {
        found_.push_back({si.id, d});
        if (static_cast<int>(found_.size()) >= hit_cap_) return false;
      }
      if (verified_in_query_ >= params_.max_candidates) return false;
    }
  }
  return true;
}

int LshIndex::MakeProbes() {
  const int k = params_.projections;
  heap_.clear();
  auto cmp = [](const Perturbation& a, const Perturbation& b) { return a.score > b.score; };
  if (params_.probes > 0) {
    for (int t = 0; t < params_.tables; ++t) {
      heap_.push_back({bounds_[static_cast<std::size_t>(2 * t * k)].score, t, 1u});
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    }
  }
  int probed = 0;
  while (probed < params_.probes && !heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const Perturbation p = heap_.back();
    heap_.pop_back();
    const Bound* bd = bounds_.data() + static_cast<std::size_t>(2 * p.table * k);
    const int top = 31 - __builtin_clz(p.mask);
    if (top + 1 < 2 * k && heap_.size() + 2 <= heap_.capacity()) {
      const std::uint32_t shifted = (p.mask & ~(1u << top)) | (1u << (top + 1));
      const std::uint32_t expanded = p.mask | (1u << (top + 1));
      const float next = bd[top + 1].score;
      heap_.push_back({p.score - bd[top].score + next, p.table, shifted});
      std::push_heap(heap_.begin(), heap_.end(), cmp);
      heap_.push_back({p.score + next, p.table, expanded});
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    }
    // Valid when no coordinate is moved both ways.
    std::uint32_t coords = 0;
    bool valid = true;
    std::uint64_t key = keys_[static_cast<std::size_t>(p.table)];
    for (std::uint32_t m = p.mask; m != 0; m &= m - 1) {
      const Bound& b = bd[__builtin_ctz(m)];
      const std::uint32_t bit = 1u << b.coord;
      if (coords & bit) {
        valid = false;
        break;
      }
      coords |= bit;
      key += static_cast<std::uint64_t>(static_cast<std::int64_t>(b.dir)) *
             mult_[static_cast<std::size_t>(p.table * k + b.coord)];
    }
    if (!valid) continue;
    probe_tables_[static_cast<std::size_t>(probed)] = p.table;
    probe_keys_[static_cast<std::size_t>(probed)] = Mix(key);
    ++probed;
  }
  return probed;
}

int LshIndex::Query(const float* feature, float radius, int run_gap, std::span<Neighbor> out,
                    QueryStats* stats) {
  found_.clear();
  verified_in_query_ = 0;
  // Enough hits to fill K slots with distinct runs most of the time, without verifying a ball
  // of thousands.
  hit_cap_ = std::max<int>(8, 4 * static_cast<int>(out.size()));
  if (found_.capacity() < static_cast<std::size_t>(hit_cap_)) found_.reserve(static_cast<std::size_t>(hit_cap_));
  if (stats != nullptr) ++stats->queries;
  if (end_ > begin_ && !out.empty()) {
    Hash(feature, params_.probes > 0);
    const std::uint64_t digest = Digest(feature);
    const std::size_t line = static_cast<std::size_t>(digest & (kKeyCache - 1));
    cache_digest_[line] = digest;
    std::copy_n(keys_.begin(), params_.tables,
                cache_keys_.begin() + static_cast<std::ptrdiff_t>(line * static_cast<std::size_t>(params_.tables)));
    const std::uint32_t stamp = NextStamp();
    // Multi-probe: neighbouring buckets in order of the query's distance to their boundaries,
    // over all tables (Lv et al.: shift / expand over each table's sorted boundary list). The
    // probe keys are made first so that their map cells (cache misses on a long stream) load
    // while the base buckets are verified.
    const int probes = MakeProbes();
    for (int t = 0; t < params_.tables; ++t) {
      maps_[static_cast<std::size_t>(t)].Prefetch(Mix(keys_[static_cast<std::size_t>(t)]));
    }
    for (int i = 0; i < probes; ++i) {
      maps_[static_cast<std::size_t>(probe_tables_[static_cast<std::size_t>(i)])].Prefetch(probe_keys_[static_cast<std::size_t>(i)]);
    }
    bool go = true;
    for (int t = 0; t < params_.tables && go; ++t) {
      const std::int64_t found = maps_[static_cast<std::size_t>(t)].Find(Mix(keys_[static_cast<std::size_t>(t)]));
      if (stats != nullptr) ++stats->buckets;
      if (found >= 0) go = Scan(buckets_[static_cast<std::size_t>(found)], feature, radius, stamp, stats);
    }
    for (int i = 0; i < probes && go; ++i) {
      if (stats != nullptr) ++stats->buckets;
      const std::int64_t found = maps_[static_cast<std::size_t>(probe_tables_[static_cast<std::size_t>(i)])].Find(
          probe_keys_[static_cast<std::size_t>(i)]);
      if (found >= 0) go = Scan(buckets_[static_cast<std::size_t>(found)], feature, radius, stamp, stats);
    }
  }
  if (stats != nullptr) stats->verified += verified_in_query_;
  // One frame per run of adjacent ids (distinct earlier occurrences), nearest first.
  std::sort(found_.begin(), found_.end(), [](const Neighbor& a, const Neighbor& b) { return a.id < b.id; });
  std::size_t kept = 0;
  if (run_gap > 0) {
    for (std::size_t i = 0; i < found_.size();) {
      std::size_t j = i + 1;
      Neighbor best = found_[i];
      while (j < found_.size() && found_[j].id - found_[j - 1].id <= run_gap) {
        if (found_[j].distance < best.distance) best = found_[j];
        ++j;
      }
      found_[kept++] = best;
      i = j;
    }
    found_.resize(kept);
  }
  const std::size_t n = std::min(out.size(), found_.size());
  auto by_distance = [](const Neighbor& a, const Neighbor& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  };
  std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(n), found_.end(), by_distance);
  std::copy_n(found_.begin(), n, out.begin());
  if (stats != nullptr) stats->returned += static_cast<std::int64_t>(n);
  return static_cast<int>(n);
}

std::size_t LshIndex::memory_bytes() const {
  std::size_t bytes = slots_.capacity() * sizeof(SlotInfo) + slot_buckets_.capacity() * sizeof(std::uint32_t) +
                      features_.capacity() * sizeof(float) +
                      proj_.capacity() * sizeof(float) + buckets_.capacity() * sizeof(Bucket) +
                      free_buckets_.capacity() * sizeof(std::uint32_t) + chunks_.capacity() * sizeof(Chunk);
  for (const KeyMap& m : maps_) bytes += m.cells.capacity() * sizeof(KeyMap::Cell);
  return bytes;
}

}  // namespace motif
