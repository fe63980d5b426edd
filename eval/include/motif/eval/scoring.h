// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace motif::eval {

// A labelled or reported occurrence: frames [start, end).
struct Interval {
  std::int64_t start = 0, end = 0;
  int label = -1;        // truth: the motif; reported: the group
  bool neutral = false;  // reported: lies on real but unplanted recurrence; unmatched, it is no error
};

struct OneToOneScore {
  int truth = 0, reported = 0, matched = 0;
  double precision = 0, recall = 0, f1 = 0;
  double median_start_error = 0, median_end_error = 0;  // frames, over matched pairs
  std::vector<std::pair<int, int>> pairs;               // (truth index, reported index)
};

// The rule of DESIGN.md §Evaluation: a truth and a reported occurrence match when they overlap by
// at least `min_fraction` of the shorter; the matching is one-to-one, greedy by overlap, so a
// duplicate or one long occurrence spanning several true ones scores once. Unmatched neutral
// reports count neither way.
OneToOneScore ScoreOneToOne(std::span<const Interval> truth, std::span<const Interval> reported,
                            double min_fraction = 0.5);

// The held-out protocol: each of the first `top` groups (in rank order) scored alone against the
// truth; the best F1 wins.
OneToOneScore BestGroupScore(std::span<const Interval> truth, std::span<const std::vector<Interval>> groups,
                             int top = 3);

}  // namespace motif::eval
