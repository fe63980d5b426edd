// SPDX-License-Identifier: MIT
// The occurrence tracker's pieces: the alignment against a naive twin, and the motif-set
// invariants (no overlap within a group, nothing shorter than lambda, the bound, the events
// rebuilding the result) over many seeded streams.
#include "motif/motif/motif_sets.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "motif/motif/miner.h"
#include "motif/motion/features.h"
#include "support/motion_gen.h"

namespace motif {
namespace {

using testing::MotionGen;

// Textbook DTW with the same step weights (diagonal 2, sideways 1) over every frame.
double NaiveMean(const std::vector<std::vector<float>>& a, const std::vector<std::vector<float>>& b,
                 std::span<const float> w) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<double>> acc(n, std::vector<double>(m, 0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      const double d = PoseDistance(a[i].data(), b[j].data(), w);
      if (i == 0 && j == 0) {
        acc[i][j] = 2 * d;
      } else if (i == 0) {
        acc[i][j] = acc[i][j - 1] + d;
      } else if (j == 0) {
        acc[i][j] = acc[i - 1][j] + d;
      } else {
        acc[i][j] = std::min({acc[i - 1][j] + d, acc[i][j - 1] + d, acc[i - 1][j - 1] + 2 * d});
      }
    }
  }
  return acc[n - 1][m - 1] / static_cast<double>(n + m);
}

std::vector<std::vector<float>> RandomRows(std::mt19937& rng, int n, int joints) {
  std::normal_distribution<float> g(0, 1);
  std::vector<std::vector<float>> rows(static_cast<std::size_t>(n), std::vector<float>(static_cast<std::size_t>(4 * joints)));
  for (auto& r : rows) {
    for (int k = 0; k < joints; ++k) {
      float q[4] = {g(rng), g(rng), g(rng), g(rng)};
      const float norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      for (int c = 0; c < 4; ++c) r[static_cast<std::size_t>(4 * k + c)] = q[c] / norm;
    }
  }
  return rows;
}

std::vector<float> Flat(const std::vector<std::vector<float>>& rows) {
  std::vector<float> f;
  for (const auto& r : rows) f.insert(f.end(), r.begin(), r.end());
  return f;
}

TEST(AlignSegments, EqualsNaiveDtwWhenEveryFrameIsSampled) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    const int joints = 1 + static_cast<int>(seed % 7);
    const int n = 1 + static_cast<int>(rng() % 30), m = 1 + static_cast<int>(rng() % 30);
    const auto a = RandomRows(rng, n, joints), b = RandomRows(rng, m, joints);
    const std::vector<float> w(static_cast<std::size_t>(joints), 1.0f);
    const auto fa = Flat(a), fb = Flat(b);
    AlignOptions o;
    o.max_samples = 64;
    std::vector<float> scratch;
    const Alignment got = AlignSegments(SegmentView::Of(fa, 4 * joints), SegmentView::Of(fb, 4 * joints), w, o, &scratch);
    EXPECT_NEAR(got.mean, NaiveMean(a, b, w), 1e-4 * (1 + NaiveMean(a, b, w))) << "seed " << seed;
    EXPECT_FLOAT_EQ(got.ref_end, 1.0f);
  }
}

TEST(AlignSegments, ZeroOnItselfAndSmallAtAnotherTempo) {
  const MotionGen gen(4, 60);
  const auto poses = gen.Move(2.0, 11, 1.0);
  const auto slow = gen.Move(2.0, 11, 0.5);  // the same move, twice as long
  std::vector<float> w(4, 1.0f);
  auto rows = [&](const auto& ps) {
    std::vector<float> f;
    for (const auto& p : ps) {
      for (const auto& q : p) {
        const Eigen::Quaternionf c = q.w() < 0 ? Eigen::Quaternionf(-q.w(), -q.x(), -q.y(), -q.z()) : q;
        f.insert(f.end(), {c.x(), c.y(), c.z(), c.w()});
      }
    }
    return f;
  };
  const auto fa = rows(poses), fb = rows(slow);
  std::vector<float> scratch;
  const AlignOptions o;
  // The kernel works from dot products, so identical poses give a rounding-size distance.
  EXPECT_NEAR(AlignSegments(SegmentView::Of(fa, 16), SegmentView::Of(fa, 16), w, o, &scratch).mean, 0.0f, 1e-3f);
  const float tempo = AlignSegments(SegmentView::Of(fb, 16), SegmentView::Of(fa, 16), w, o, &scratch).mean;
  const auto other = rows(gen.Move(2.0, 12, 1.0));
  const float different = AlignSegments(SegmentView::Of(other, 16), SegmentView::Of(fa, 16), w, o, &scratch).mean;
  EXPECT_LT(tempo, 0.2f * different) << tempo << " vs " << different;
  // A repetition cut short aligns to a prefix of the exemplar.
  const std::vector<float> half(fa.begin(), fa.begin() + static_cast<std::ptrdiff_t>(fa.size() / 2 / 16 * 16));
  AlignOptions open;
  open.open_end = true;
  const Alignment p = AlignSegments(SegmentView::Of(half, 16), SegmentView::Of(fa, 16), w, open, &scratch);
  EXPECT_LT(p.mean, 0.05f);
  EXPECT_NEAR(p.ref_end, 0.5f, 0.1f);
}

// A random stream of wandering motion with moves repeated at random tempi and cyclic bouts.
Clip RandomStream(unsigned seed, double fps) {
  const int joints = testing::CmuLikeSkeleton().joint_count();
  MotionGen gen(joints, fps);
  std::mt19937 rng(seed);
  Clip c;
  c.skeleton = testing::CmuLikeSkeleton();
  c.fps = fps;
  auto add = [&](const std::vector<std::vector<Eigen::Quaternionf>>& ps) {
    for (const auto& p : ps) {
      c.root_positions.emplace_back(0.f, 0.f, 0.f);
      c.rotations.insert(c.rotations.end(), p.begin(), p.end());
    }
  };
  std::uniform_real_distribution<double> tempo(0.6, 1.6);
  for (int r = 0; r < 6; ++r) {
    add(gen.Wander(1.5, seed * 100 + static_cast<unsigned>(r)));
    add(gen.Move(1.2, seed % 3 + 1, tempo(rng)));
    if (r % 2 == 0) add(gen.Cyclic(0.7, 3 + r % 3, seed + 5));
    add(gen.Move(0.9, seed % 3 + 7, tempo(rng)));
  }
  return c;
}

class MotifSetInvariants : public ::testing::TestWithParam<unsigned> {};

TEST_P(MotifSetInvariants, NoOverlapWithinAGroupBoundRespectedAndEventsRebuildTheResult) {
  const double fps = 60;
  // Two inputs: no occurrence may run over the break between them.
  const Clip clips[] = {RandomStream(GetParam(), fps), RandomStream(GetParam() + 100, fps)};
  DetectorConfig cfg = DefaultDetectorConfig(fps);
  std::vector<MotifEvent> events;
  auto r = Mine(clips, cfg, &events);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const int lambda = cfg.lambda_frames();
  ASSERT_FALSE(r->groups.empty()) << "the stream repeats moves: something must be found";
  for (const MinedGroup& g : r->groups) {
    for (std::size_t i = 0; i < g.instances.size(); ++i) {
      const MinedInstance& a = g.instances[i];
      EXPECT_GE(a.end - a.start, lambda);
      EXPECT_LE(a.distance, cfg.occurrence_bound + 1e-6);
      EXPECT_GE(a.score, 0.0);
      EXPECT_LE(a.score, 1.0);
      for (std::size_t j = i + 1; j < g.instances.size(); ++j) {
        const MinedInstance& b = g.instances[j];
        const FrameId ov = std::min(a.end, b.end) - std::max(a.start, b.start);
        EXPECT_LE(static_cast<double>(ov), 0.1 * static_cast<double>(std::min(a.end - a.start, b.end - b.start)))
            << "group " << g.id << " occurrences " << a.id << " and " << b.id;
      }
    }
  }
  // The event stream alone: the last kInstance of each id not retracted, in groups of >= 2.
  std::map<std::int64_t, MotifEvent> live;
  for (const MotifEvent& e : events) {
    if (e.type == MotifEvent::Type::kInstance) live[e.instance] = e;
    if (e.type == MotifEvent::Type::kRetracted) {
      ASSERT_EQ(live.count(e.instance), 1u) << "retract of an unknown occurrence";
      live.erase(e.instance);
    }
  }
  std::map<int, std::vector<std::tuple<std::int64_t, FrameId, FrameId>>> rebuilt, final_result;
  for (const auto& [id, e] : live) rebuilt[e.group].emplace_back(id, e.start, e.end);
  for (auto it = rebuilt.begin(); it != rebuilt.end();) it = it->second.size() < 2 ? rebuilt.erase(it) : std::next(it);
  for (const MinedGroup& g : r->groups) {
    for (const MinedInstance& m : g.instances) final_result[g.id].emplace_back(m.id, m.global_start, m.global_end);
  }
  for (auto& [g, v] : rebuilt) std::sort(v.begin(), v.end());
  for (auto& [g, v] : final_result) std::sort(v.begin(), v.end());
  EXPECT_EQ(rebuilt, final_result);
  const FrameId split = static_cast<FrameId>(clips[0].frame_count());
  for (const MotifEvent& e : events) {
    if (e.type != MotifEvent::Type::kInstance) continue;
    EXPECT_TRUE(e.end <= split || e.start >= split) << "occurrence " << e.instance << " spans the inputs";
  }
  // Every event carries the engine's time.
  for (const MotifEvent& e : events) EXPECT_NEAR(e.t, static_cast<double>(e.frame) / fps, 1e-9) << ToString(e.type);
}

INSTANTIATE_TEST_SUITE_P(Seeds, MotifSetInvariants, ::testing::Range(1u, 13u));

}  // namespace
}  // namespace motif
