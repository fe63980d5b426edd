// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "motif/motion/frame_id.h"
#include "motif/util/result.h"

namespace motif {

using TreeId = std::int64_t;

struct PathTrackerConfig {
  int branching = 3;    // B: a path at matched frame i may continue to i .. i+B-1
  int min_length = 60;  // lambda in frames: both spans must reach it for a path to be valid
  int max_column = 64;  // most nodes per trellis column (larger columns are truncated)
  Status Validate() const;
};

// A tree's state as seen by the caller. All live paths of a tree share the root (t0, j0) and the
// top-row length t - t0; `j` is the largest matched frame among its live nodes (the longest
// matched span), so the tree's longest path runs from (t0, j0) to (t, j).
struct PathTree {
  TreeId id = -1;
  FrameId t0 = 0, j0 = 0;  // root: top-row frame and its matched frame
  FrameId t = 0, j = 0;    // end of the longest path so far
  int nodes = 0;           // live nodes in the current column
  bool valid = false;      // t - t0 >= lambda and j - j0 >= lambda reached at some step
  FrameId valid_t = 0, valid_j = 0;  // end of the longest valid path so far
};

struct PathEvent {
  enum class Kind { kValid, kEnded };
  Kind kind = Kind::kValid;
  // kValid: the state in the frame the tree became valid. kEnded: the tree's longest valid path,
  // (t0, j0) to (t, j): a branch with a longer matched span may have died before the last one.
  PathTree tree;
};

// Tree growing over the matching trellis ("Mining Motifs from Human Motion", step 2), online:
// Step(t, C_t) grows every live path of column t-1 into C_t. Each node of C_{t-1} passes its path
// to every untaken node j of C_t with j in [i, i+B-1] (a node has one ancestor); nodes are served
// longest path first (older trees first; within a tree by ascending matched frame); untaken nodes
// of C_t start new trees; a tree whose nodes all fail to grow has ended. The paper's auxiliary
// array over frame ids is a small open-addressing table over the column, cleared in O(K) after
// each step, so memory does not grow with the stream. Step is O(K * B) and allocates nothing.
class PathTracker {
 public:
  static Result<PathTracker> Create(const PathTrackerConfig& config);

  // Grows the trellis by column `t` (matched frame ids, any order, duplicates ignored). Appends
  // kValid events for trees that become valid at t and kEnded events for valid trees that ended
  // (their last node was at t-1). Invalid trees end silently. `t` must increase by 1 per call
  // unless EndAll() was called in between.
  void Step(FrameId t, std::span<const FrameId> column, std::vector<PathEvent>* events);
  // Ends every tree (end of stream, or a discontinuity in the top row).
  void EndAll(std::vector<PathEvent>* events);

  struct Node {
    FrameId j;
    int tree;  // index into live()
  };
  // Trees with nodes in the current column, oldest first, and the column's nodes in serving
  // order (longest path first).
  std::span<const PathTree> live() const { return live_; }
  std::span<const Node> nodes() const { return prev_; }
  const PathTrackerConfig& config() const { return config_; }
  // Heap bytes held (the column buffers and the lookup table; fixed after warm-up).
  std::size_t memory_bytes() const;

 private:
  struct Slot {
    FrameId j;
    int node;  // index into cur_ or -1
    bool taken;
  };

  explicit PathTracker(const PathTrackerConfig& config);
  int Lookup(FrameId j) const;
  void InsertSlot(FrameId j, int node);

  PathTrackerConfig config_;
  std::vector<Node> prev_, cur_;
  std::vector<PathTree> live_, next_live_;
  std::vector<int> tree_map_;  // previous tree index -> next tree index (or -1)
  std::vector<Slot> table_;
  std::vector<int> used_slots_;
  std::vector<FrameId> untaken_;
  std::size_t mask_ = 0;
  TreeId next_tree_id_ = 0;
  FrameId last_t_ = -1;
};

}  // namespace motif
