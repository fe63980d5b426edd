// SPDX-License-Identifier: MIT
#include "motif/match/path_tracker.h"

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

namespace motif {
namespace {

// An obviously correct re-statement of the tree-growing rules with ordered containers and an
// explicit sort every step: one ancestor per node, longest path (older tree) first, then by
// ascending matched frame; a node of column t-1 passes to every untaken j in [i, i+B-1].
class ReferenceTracker {
 public:
  explicit ReferenceTracker(const PathTrackerConfig& c) : c_(c) {}

  void Step(FrameId t, const std::vector<FrameId>& column, std::vector<PathEvent>* events) {
    std::vector<FrameId> order;
    std::set<FrameId> s;
    for (FrameId j : column) {
      if (static_cast<int>(order.size()) >= c_.max_column) break;
      if (s.insert(j).second) order.push_back(j);
    }
    std::vector<std::pair<FrameId, TreeId>> prev = nodes_;
    std::sort(prev.begin(), prev.end(), [&](const auto& a, const auto& b) {
      const PathTree& ta = trees_.at(a.second);
      const PathTree& tb = trees_.at(b.second);
      return std::tie(ta.t0, ta.id, a.first) < std::tie(tb.t0, tb.id, b.first);
    });
    std::set<FrameId> taken;
    std::map<TreeId, std::vector<FrameId>> children;
    for (const auto& [i, tree] : prev) {
      for (int d = 0; d < c_.branching; ++d) {
        const FrameId j = i + d;
        if (s.count(j) && !taken.count(j)) {
          taken.insert(j);
          children[tree].push_back(j);
        }
      }
    }
    std::vector<TreeId> ended;
    std::set<TreeId> seen;
    for (const auto& [i, tree] : prev) {
      if (seen.insert(tree).second && !children.count(tree)) ended.push_back(tree);
    }
    std::sort(ended.begin(), ended.end(), [&](TreeId a, TreeId b) {
      return std::tie(trees_[a].t0, a) < std::tie(trees_[b].t0, b);
    });
    for (TreeId id : ended) {
      if (trees_[id].valid) events->push_back({PathEvent::Kind::kEnded, Final(trees_[id])});
      trees_.erase(id);
    }
    nodes_.clear();
    std::vector<TreeId> live_order;
    for (const auto& [i, tree] : prev) {
      if (children.count(tree) && std::find(live_order.begin(), live_order.end(), tree) == live_order.end()) {
        live_order.push_back(tree);
      }
    }
    for (TreeId id : live_order) {
      PathTree& tr = trees_[id];
      tr.t = t;
      tr.j = *std::max_element(children[id].begin(), children[id].end());
      tr.nodes = static_cast<int>(children[id].size());
      for (FrameId j : children[id]) nodes_.push_back({j, id});
    }
    std::vector<FrameId> fresh;
    for (FrameId j : order) {
      if (!taken.count(j)) fresh.push_back(j);
    }
    std::sort(fresh.begin(), fresh.end());
    for (FrameId j : fresh) {
      const TreeId id = next_id_++;
      trees_[id] = PathTree{id, t, j, t, j, 1, false, 0, 0};
      live_order.push_back(id);
      nodes_.push_back({j, id});
    }
    for (TreeId id : live_order) {
      PathTree& tr = trees_[id];
      if (tr.t - tr.t0 >= c_.min_length && tr.j - tr.j0 >= c_.min_length) {
        tr.valid_t = tr.t;
        tr.valid_j = tr.j;
        if (!tr.valid) {
          tr.valid = true;
          events->push_back({PathEvent::Kind::kValid, tr});
        }
      }
    }
  }

  void EndAll(std::vector<PathEvent>* events) {
    std::vector<TreeId> ids;
    for (const auto& [i, tree] : nodes_) {
      if (std::find(ids.begin(), ids.end(), tree) == ids.end()) ids.push_back(tree);
    }
    for (TreeId id : ids) {
      if (trees_[id].valid) events->push_back({PathEvent::Kind::kEnded, Final(trees_[id])});
    }
    trees_.clear();
    nodes_.clear();
  }

 private:
  static PathTree Final(PathTree tr) {
    tr.t = tr.valid_t;
    tr.j = tr.valid_j;
    return tr;
  }
  PathTrackerConfig c_;
  std::map<TreeId, PathTree> trees_;
  std::vector<std::pair<FrameId, TreeId>> nodes_;
  TreeId next_id_ = 0;
};

bool SamePath(const PathEvent& a, const PathEvent& b) {
  return a.kind == b.kind && a.tree.id == b.tree.id && a.tree.t0 == b.tree.t0 &&
         a.tree.j0 == b.tree.j0 && a.tree.t == b.tree.t && a.tree.j == b.tree.j &&
         a.tree.nodes == b.tree.nodes;
}

// A random trellis: planted diagonal runs with tempo changes (steps of 0..B-1), random gaps,
// and noise nodes; frame ids stay below t - exclusion.
std::vector<std::vector<FrameId>> RandomTrellis(std::mt19937& rng, int frames, int branching) {
  const int exclusion = 5;
  std::vector<std::vector<FrameId>> cols(static_cast<std::size_t>(frames));
  std::uniform_int_distribution<int> coin(0, 99);
  std::uniform_int_distribution<int> step(0, branching - 1);
  const int runs = 3 + coin(rng) % 6;
  for (int r = 0; r < runs; ++r) {
    int t = exclusion + 1 + coin(rng) % std::max(1, frames - exclusion - 1);
    FrameId j = coin(rng) % std::max(1, t - exclusion);
    const int len = 5 + coin(rng) % 40;
    for (int k = 0; k < len && t < frames; ++k, ++t) {
      if (j <= t - exclusion && coin(rng) < 95) cols[static_cast<std::size_t>(t)].push_back(j);
      j += step(rng);
    }
  }
  for (int t = exclusion + 1; t < frames; ++t) {
    const int noise = coin(rng) % 4;
    for (int k = 0; k < noise; ++k) {
      cols[static_cast<std::size_t>(t)].push_back(coin(rng) % (t - exclusion));
    }
    std::shuffle(cols[static_cast<std::size_t>(t)].begin(), cols[static_cast<std::size_t>(t)].end(), rng);
  }
  return cols;
}

// Brute-force path existence: is there a chain (t0, j0) -> ... -> (t, j) through the columns
// with steps in [0, B-1]?
bool PathExists(const std::vector<std::vector<FrameId>>& cols, const PathTree& tr, int branching) {
  std::set<FrameId> reach = {tr.j0};
  for (FrameId t = tr.t0 + 1; t <= tr.t; ++t) {
    std::set<FrameId> next;
    for (FrameId j : cols[static_cast<std::size_t>(t)]) {
      for (FrameId i : reach) {
        if (j - i >= 0 && j - i < branching) next.insert(j);
      }
    }
    reach = next;
  }
  return reach.count(tr.j) > 0;
}

class PathTrackerVsReference : public ::testing::TestWithParam<int> {};

TEST_P(PathTrackerVsReference, IdenticalPaths) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()));
  PathTrackerConfig cfg;
  cfg.branching = 1 + GetParam() % 4;
  cfg.min_length = 3 + GetParam() % 8;
  cfg.max_column = GetParam() % 3 == 0 ? 4 : 32;
  const int frames = 60 + GetParam() % 90;
  const auto cols = RandomTrellis(rng, frames, cfg.branching);
  auto tracker = PathTracker::Create(cfg);
  ASSERT_TRUE(tracker.ok());
  ReferenceTracker ref(cfg);
  std::vector<PathEvent> got, want;
  for (int t = 0; t < frames; ++t) {
    tracker->Step(t, cols[static_cast<std::size_t>(t)], &got);
    ref.Step(t, cols[static_cast<std::size_t>(t)], &want);
  }
  tracker->EndAll(&got);
  ref.EndAll(&want);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(SamePath(got[i], want[i])) << "event " << i << " tree " << got[i].tree.id << " vs "
                                           << want[i].tree.id;
  }
  int valid = 0;
  for (const PathEvent& e : got) {
    if (e.kind != PathEvent::Kind::kEnded) continue;
    ++valid;
    EXPECT_GE(e.tree.t - e.tree.t0, cfg.min_length);
    EXPECT_GE(e.tree.j - e.tree.j0, cfg.min_length);
    EXPECT_TRUE(PathExists(cols, e.tree, cfg.branching));
  }
  RecordProperty("valid_paths", valid);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PathTrackerVsReference, ::testing::Range(1, 201));

TEST(PathTracker, PlantedDiagonalBecomesValidAtLambda) {
  PathTrackerConfig cfg;
  cfg.min_length = 10;
  auto tr = PathTracker::Create(cfg);
  ASSERT_TRUE(tr.ok());
  std::vector<PathEvent> ev;
  for (FrameId t = 100; t < 130; ++t) {
    const std::vector<FrameId> col = {t - 50};
    tr->Step(t, col, &ev);
    if (t < 110) {
      EXPECT_TRUE(ev.empty()) << t;
    }
    if (t == 110) {
      ASSERT_EQ(ev.size(), 1u);
      EXPECT_EQ(ev[0].kind, PathEvent::Kind::kValid);
      EXPECT_EQ(ev[0].tree.t0, 100);
      EXPECT_EQ(ev[0].tree.j0, 50);
    }
  }
  ev.clear();
  tr->Step(130, {}, &ev);  // the path dies
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, PathEvent::Kind::kEnded);
  EXPECT_EQ(ev[0].tree.t, 129);
  EXPECT_EQ(ev[0].tree.j, 79);
}

TEST(PathTracker, HalfAndDoubleTempoStayOnePath) {
  for (int speed : {0, 2}) {  // matched frame advances 0/1 alternately (0.5x) or by 2 (2x)
    PathTrackerConfig cfg;
    cfg.min_length = 20;
    auto tr = PathTracker::Create(cfg);
    ASSERT_TRUE(tr.ok());
    std::vector<PathEvent> ev;
    FrameId j = 0;
    for (FrameId t = 200; t < 260; ++t) {
      tr->Step(t, std::vector<FrameId>{j}, &ev);
      j += speed == 0 ? (t % 2) : 2;
    }
    tr->EndAll(&ev);
    int ended = 0;
    for (const auto& e : ev) ended += e.kind == PathEvent::Kind::kEnded;
    EXPECT_EQ(ended, 1) << "speed " << speed;
  }
}

TEST(PathTracker, ValidatesConfig) {
  PathTrackerConfig c;
  c.branching = 0;
  EXPECT_FALSE(PathTracker::Create(c).ok());
  c = {};
  c.min_length = 0;
  EXPECT_FALSE(PathTracker::Create(c).ok());
  c = {};
  c.max_column = 0;
  EXPECT_FALSE(PathTracker::Create(c).ok());
}

}  // namespace
}  // namespace motif
