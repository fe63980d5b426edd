// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <unordered_map>
#include <vector>

#include "motif/match/feature_store.h"
#include "motif/motif/alignment.h"
#include "motif/motif/motif_event.h"
#include "motif/util/result.h"

namespace motif {

using InstanceId = std::int64_t;

struct MotifSetConfig {
  int lambda = 60;            // nothing shorter is reported (frames)
  float bound = 1.5f;         // an occurrence's mean distance to its exemplar is at most bound * eps
  int max_samples = 48;       // alignment resolution (samples per segment)
  double same_fraction = 0.5; // candidates of one group overlapping by this share of the shorter
                              // are one occurrence
  double max_overlap = 0.1;   // occurrences of one group never overlap by more of the shorter
  bool drop_static = true;    // occurrences that hold one pose are dropped
  double static_fraction = 0.5;  // ... i.e. whose frames all stay within this share of eps
  Status Validate() const;
};

// One occurrence of a motif: frames [start, end), its group, and how close it is to the group's
// exemplar (mean D along their alignment, in units of eps; score = 1 - distance / bound).
struct Instance {
  InstanceId id = -1;
  FrameId start = 0, end = 0;
  int group = -1;
  float distance = 0;
  float score = 0;
  int evidence = 1;  // path candidates that confirmed it
  bool partial = false;  // cut short (by the stream or a path's end): aligned to an exemplar prefix
};

// A motif: the exemplar (frames copied out of the stream, so it outlives a window) and the
// occurrences aligned to it.
struct MotifGroup {
  int id = -1;
  InstanceId exemplar = -1;  // the occurrence the exemplar was taken from
  FrameId exemplar_start = 0, exemplar_end = 0;
  std::vector<float> features;  // exemplar rows, length() x dims
  std::map<FrameId, InstanceId> members;  // by start
  int length() const { return static_cast<int>(exemplar_end - exemplar_start); }
};

// A pair of matching segments found by one path of the trellis: the current [c0, c1) and the
// earlier [m0, m1) (half-open). They overlap when the motion is periodic (lag < length).
struct PathMatch {
  FrameId c0 = 0, c1 = 0;
  FrameId m0 = 0, m1 = 0;
};

// The occurrence tracker's grouping half: turns path matches into motif sets as DESIGN.md
// describes. Every occurrence maps onto its group's exemplar through the path that found it;
// periodic bouts are cut where the motion passes the exemplar's start pose; candidates of one
// group that overlap are one occurrence; nothing farther than `bound` from the exemplar joins.
// Allocates only when an occurrence is found. Not thread-safe.
class MotifSets {
 public:
  MotifSets(const MotifSetConfig& config, int dims, std::span<const float> weights_sq);

  void SetEpsilon(float epsilon) { epsilon_ = epsilon; }
  // A discontinuity before frame `frame` (next input): no occurrence spans it.
  void AddBreak(FrameId frame);
  // A new group id, e.g. for an onset whose group is not formed yet.
  int ReserveGroup() { return next_group_++; }
  // Mean distance of [a0, a1) to [b0, b1) along their alignment, in units of eps (open_end: to a
  // prefix of the second); infinity when a frame is not stored.
  float PairDistance(const FeatureStore& store, FrameId a0, FrameId a1, FrameId b0, FrameId b1, bool open_end);
  float bound() const { return config_.bound; }
  // Whether [a, b) holds one pose: every sampled frame within static_fraction * eps of the first.
  bool IsStatic(const FeatureStore& store, FrameId a, FrameId b) const;
  // The group of the occurrence covering at least half of [start, end) the most, or -1.
  int GroupOf(FrameId start, FrameId end) const;
  // Turns one path match into occurrences; `group_hint` names a new group (a reserved id, or -1).
  // Appends kInstance events (new or changed occurrences) at frame `frame`, time `time`.
  void AddMatch(const FeatureStore& store, const PathMatch& match, int group_hint, FrameId frame,
                double time, std::vector<MotifEvent>* events);
  // An occurrence mapped past the present is held until the stream reaches its end: call once per
  // frame (cheap when nothing is held). Flush settles every held one (end of stream).
  void Advance(const FeatureStore& store, FrameId frame, double time, std::vector<MotifEvent>* events) {
    if (!pending_.empty()) Settle(store, frame, time, false, events);
  }
  void Flush(const FeatureStore& store, FrameId frame, double time, std::vector<MotifEvent>* events) {
    if (!pending_.empty()) Settle(store, frame, time, true, events);
  }

  // Consolidation (DESIGN.md "Groups", with motif sets): two groups whose exemplars align within
  // `bound` are one motif; the smaller joins the larger, duplicates are retracted, and every
  // moved occurrence is reported by id. Returns how many occurrences changed group.
  struct MergePlan;
  MergePlan PlanMerges() const;                 // cheap: copies exemplars of linked groups
  static void ScorePlan(MergePlan* plan, std::span<const float> weights_sq, float epsilon, float bound,
                        int max_samples);       // any thread
  int ApplyPlan(const MergePlan& plan, const FeatureStore& store, FrameId frame, double time,
                std::vector<MotifEvent>* events);

  // Forgets occurrences that end at or before `frame`, and groups left without any.
  void EvictBefore(FrameId frame);

  std::vector<Instance> instances() const;  // by start
  const Instance* Get(InstanceId id) const;
  const MotifGroup* group(int id) const;
  std::vector<int> group_ids() const;
  std::size_t size() const { return instances_.size(); }
  std::int64_t created() const { return created_; }
  std::int64_t static_dropped() const { return static_dropped_; }
  std::size_t memory_bytes() const;

 private:
  struct Candidate {
    FrameId start, end;
    bool open_end;  // cut short by the stream or the path: aligns to a prefix of the exemplar
  };
  struct Pending {
    int group;
    FrameId start, end;  // end as predicted by the path's tempo
    FrameId radius;
    PathMatch match;
  };
  void Settle(const FeatureStore& store, FrameId frame, double time, bool all, std::vector<MotifEvent>* events);
  const Instance* BestCovering(FrameId start, FrameId end, int group) const;
  FrameId SegmentBegin(FrameId f) const;
  FrameId SegmentEnd(FrameId f) const;
  float Distance(const float* a, const float* b) const;
  FrameId Refine(const FeatureStore& store, const float* target, FrameId predicted, FrameId lo,
                 FrameId hi, FrameId radius) const;
  float AlignToExemplar(const FeatureStore& store, const MotifGroup& g, const Candidate& c);
  MotifGroup& NewGroup(const FeatureStore& store, int id, FrameId start, FrameId end);
  // Adds an aligned candidate to group `g`; returns the occurrence that holds it or -1.
  // `keep_id` >= 0: an occurrence moving from another group keeps its id.
  InstanceId Insert(MotifGroup& g, FrameId start, FrameId end, float distance, bool partial, FrameId frame,
                    double time, const PathMatch& match, int cycle, std::vector<MotifEvent>* events,
                    InstanceId keep_id = -1);
  bool TryAdd(const FeatureStore& store, MotifGroup& g, Candidate c, FrameId frame, double time,
              const PathMatch& match, int cycle, std::vector<MotifEvent>* events);
  void AddPair(const FeatureStore& store, const PathMatch& m, int group_hint, FrameId frame, double time,
               std::vector<MotifEvent>* events);
  void AddBout(const FeatureStore& store, const PathMatch& m, int group_hint, FrameId frame, double time,
               std::vector<MotifEvent>* events);
  void Emit(MotifEvent::Type type, const Instance& in, FrameId frame, double time, const PathMatch& match,
            int cycle, std::vector<MotifEvent>* events) const;
  void Link(int a, int b);
  double Significance(const MotifGroup& g) const;
  void RetractExplained(FrameId frame, double time, std::vector<MotifEvent>* events);
  void Remove(InstanceId id);
  void SetBounds(Instance* in, FrameId start, FrameId end);

  static constexpr std::size_t kMaxPending = 64;
  static constexpr std::size_t kMaxLinks = 1024;

  MotifSetConfig config_;
  int dims_;
  std::vector<float> weights_sq_;
  float epsilon_ = 0;
  std::unordered_map<InstanceId, Instance> instances_;
  std::multimap<FrameId, InstanceId> by_start_;  // every group
  FrameId max_length_ = 0;
  std::map<int, MotifGroup> groups_;
  std::vector<std::pair<int, int>> links_;  // groups a path joined (merge candidates)
  std::vector<FrameId> breaks_;             // ascending
  std::vector<float> scratch_;
  std::vector<Pending> pending_;
  InstanceId next_id_ = 0;
  int next_group_ = 0;
  std::int64_t created_ = 0;
  std::int64_t static_dropped_ = 0;
};

struct MotifSets::MergePlan {
  struct Pair {
    int a, b;
    std::vector<float> ea, eb;
    float distance = 0;  // exemplar to exemplar, units of eps
  };
  std::vector<Pair> pairs;
  int dims = 0;
  bool scored = false;
};

}  // namespace motif
