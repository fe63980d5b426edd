// SPDX-License-Identifier: MIT
#include "motif/eval/scoring.h"

#include <algorithm>
#include <tuple>

namespace motif::eval {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

OneToOneScore ScoreOneToOne(std::span<const Interval> truth, std::span<const Interval> reported,
                            double min_fraction) {
  OneToOneScore s;
  s.truth = static_cast<int>(truth.size());
  // Candidate pairs by overlap, largest first (ties: lower indices first, so it is deterministic).
  std::vector<std::tuple<std::int64_t, int, int>> cand;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    for (std::size_t j = 0; j < reported.size(); ++j) {
      const std::int64_t ov = std::min(truth[i].end, reported[j].end) - std::max(truth[i].start, reported[j].start);
      const std::int64_t shorter = std::min(truth[i].end - truth[i].start, reported[j].end - reported[j].start);
      if (ov > 0 && static_cast<double>(ov) >= min_fraction * static_cast<double>(shorter)) {
        cand.emplace_back(-ov, static_cast<int>(i), static_cast<int>(j));
      }
    }
  }
  std::sort(cand.begin(), cand.end());
  std::vector<char> t_used(truth.size(), 0), r_used(reported.size(), 0);
  std::vector<double> start_err, end_err;
  for (const auto& [neg_ov, i, j] : cand) {
    if (t_used[static_cast<std::size_t>(i)] || r_used[static_cast<std::size_t>(j)]) continue;
    t_used[static_cast<std::size_t>(i)] = r_used[static_cast<std::size_t>(j)] = 1;
    s.pairs.emplace_back(i, j);
    start_err.push_back(static_cast<double>(std::abs(truth[static_cast<std::size_t>(i)].start - reported[static_cast<std::size_t>(j)].start)));
    end_err.push_back(static_cast<double>(std::abs(truth[static_cast<std::size_t>(i)].end - reported[static_cast<std::size_t>(j)].end)));
  }
  s.matched = static_cast<int>(s.pairs.size());
  for (std::size_t j = 0; j < reported.size(); ++j) s.reported += r_used[j] || !reported[j].neutral ? 1 : 0;
  s.precision = s.reported > 0 ? static_cast<double>(s.matched) / s.reported : 0;
  s.recall = s.truth > 0 ? static_cast<double>(s.matched) / s.truth : 0;
  s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  s.median_start_error = Median(start_err);
  s.median_end_error = Median(end_err);
  return s;
}

OneToOneScore BestGroupScore(std::span<const Interval> truth, std::span<const std::vector<Interval>> groups,
                             int top) {
  OneToOneScore best;
  best.truth = static_cast<int>(truth.size());
  const std::size_t n = std::min(groups.size(), static_cast<std::size_t>(std::max(0, top)));
  for (std::size_t g = 0; g < n; ++g) {
    OneToOneScore s = ScoreOneToOne(truth, groups[g]);
    if (g == 0 || s.f1 > best.f1) best = std::move(s);
  }
  return best;
}

}  // namespace motif::eval
