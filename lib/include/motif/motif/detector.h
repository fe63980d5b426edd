// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "motif/index/index_factory.h"
#include "motif/index/neighbor_index.h"
#include "motif/match/feature_store.h"
#include "motif/match/path_tracker.h"
#include "motif/motif/motif_sets.h"
#include "motif/motif/motif_event.h"
#include "motif/motion/features.h"
#include "motif/motion/skeleton.h"
#include "motif/util/result.h"

namespace motif {

// The online engine's settings. Lengths are in seconds and converted with `fps`, so one config
// serves 30, 60 and 120 Hz streams alike.
struct DetectorConfig {
  double fps = 120;              // frame rate of the stream (Hz)
  double min_length_s = 0.5;     // lambda: shortest motif (the paper: 60 frames at 120 fps)
  int branching = 3;             // B: tempo tolerance, 0.5x ... 2x at B = 3
  double exclusion_s = -1;       // E: a frame never matches the last E seconds; < 0 = lambda
  int k = 32;                    // K: matches per frame taken from the index
  double epsilon = 0;            // match radius under D; 0 = automatic (see epsilon_rule)
  EpsilonRule epsilon_rule = EpsilonRule::kQuantile;  // automatic rule
  double warmup_s = 10;          // automatic epsilon: estimated on the first seconds
  int epsilon_pairs = 20000;     // pairs sampled for the estimate
  std::uint64_t seed = 1;        // for every random choice (reproducible runs)
  bool continuation_probes = true;  // false = the paper's columns only (no direct probes)
  double continue_factor = 1.5;  // a live path continues within continue_factor * eps (hysteresis:
                                 // seeds need eps, so one noisy frame does not break a path)
  bool drop_static = true;       // drop occurrences that hold one pose (no motion)
  double static_fraction = 0.5;  // ... i.e. whose every frame stays within this fraction of eps
                                 // of its first frame
  double window_s = 0;           // keep the last window_s seconds; 0 = unbounded (offline)
  double recluster_every_s = 0;  // periodic re-clustering in stream seconds; 0 = on demand
  int groups = 0;                // mining reports at most this many groups (most significant); 0 = all
  double occurrence_bound = 1.5; // an occurrence's mean distance to its motif's exemplar, at most
                                 // this many eps (keeps chains of matches from gluing moves)
  IndexKind index = IndexKind::kLsh;
  IndexParams index_params;      // backend settings (derived from eps and dims by default)
  FeatureConfig features;

  Status Validate() const;
  // Derived sizes in frames.
  int lambda_frames() const;
  int exclusion_frames() const;
  std::int64_t window_frames() const;
};

DetectorConfig DefaultDetectorConfig(double fps);
// The occurrence tracker's settings derived from a detector config.
MotifSetConfig MotifSetConfigOf(const DetectorConfig& config);

// One incoming frame: every skeleton joint's local rotation (as in Clip), and its stream time.
struct Frame {
  double t = 0;
  std::span<const Eigen::Quaternionf> rotations;
};

struct DetectorStats {
  std::int64_t frames = 0;
  std::int64_t onsets = 0;
  std::int64_t instances = 0;
  std::int64_t static_dropped = 0;
  std::int64_t reclusterings = 0;
  int groups = 0;
  double epsilon = 0;
  double epsilon_mean = 0, epsilon_stddev = 0;
  QueryStats index;
  std::int64_t probes = 0;       // continuation probes evaluated
  std::int64_t column_nodes = 0; // trellis nodes over all frames
  std::size_t memory_bytes = 0;  // features + index + tracker + instances
};

// A re-clustering snapshot (instances, similarity graph) that can run off the detector's thread.
struct ReclusterJob;
struct ReclusterJobDeleter {
  void operator()(ReclusterJob* job) const;
};
using ReclusterJobPtr = std::unique_ptr<ReclusterJob, ReclusterJobDeleter>;

// The online motif engine: Push(frame) runs the method of "Mining Motifs from Human Motion"
// (features, eps-NN column, tree growing, instances, groups) on one frame and appends events to a
// caller-owned vector. Per-frame work is O(K * B + index query); nothing is allocated per frame
// after warm-up except when an instance or re-clustering happens. Not thread-safe.
class Detector {
 public:
  static Result<Detector> Create(const Skeleton& skeleton, const DetectorConfig& config);
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;
  ~Detector();

  // Processes one frame (rotations.size() == skeleton joint count).
  void Push(const Frame& frame, std::vector<MotifEvent>* events);
  // A discontinuity (e.g. the next input file starts): ends every live path.
  void Break(std::vector<MotifEvent>* events);
  // End of stream: processes frames still held for the epsilon warm-up and ends every path.
  void Finish(std::vector<MotifEvent>* events);
  // Consolidates the motif sets: groups whose exemplars align within the occurrence bound are
  // merged (the larger keeps its id; moved occurrences keep theirs, duplicates are retracted);
  // appends kInstance/kRetracted events per occurrence and one kGroupsUpdated.
  void Recluster(std::vector<MotifEvent>* events);
  // The same in three steps, so a live runner keeps frames flowing meanwhile: PrepareRecluster
  // copies the exemplars of candidate pairs (detector's thread; null before eps is known),
  // RunRecluster aligns them on any thread (touches only the job), and ApplyRecluster
  // (detector's thread) merges.
  ReclusterJobPtr PrepareRecluster() const;
  static void RunRecluster(ReclusterJob* job);
  void ApplyRecluster(const ReclusterJob& job, std::vector<MotifEvent>* events);

  // Live occurrences (ordered by start) and their groups.
  std::vector<Instance> instances() const;
  const MotifSets& motif_sets() const;
  DetectorStats stats() const;
  const DetectorConfig& config() const;
  const FeatureEncoder& encoder() const;
  double epsilon() const;  // 0 until estimated
  FrameId frames() const;

 private:
  struct State;
  explicit Detector(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

}  // namespace motif
