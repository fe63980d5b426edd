// SPDX-License-Identifier: MIT
// Acceptance on real motion: segments of real CMU clips planted into other real clips at tempo
// 0.5x .. 2x, with joint noise and a heading rotation, must be found and grouped.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <gtest/gtest.h>

#include "motif/motif/miner.h"
#include "motif/motion/features.h"
#include "motif/eval/planted.h"
#include "motif/stream/motion_file.h"
#include "support/test_data.h"

namespace motif {
namespace {

std::vector<Clip> Load(const std::vector<std::string>& rel) {
  std::vector<Clip> out;
  for (const auto& r : rel) {
    auto c = stream::ReadMotionFile(testing::SharedPath(r));
    EXPECT_TRUE(c.ok()) << r << ": " << (c.ok() ? "" : c.error().ToString());
    if (c.ok()) out.push_back(std::move(c).value());
  }
  return out;
}

struct Score {
  double recall = 0;
  double purity = 0;
  int copies = 0;
};

Score Evaluate(const PlantedStream& ps, const MineResult& r) {
  Score s;
  std::map<int, std::map<int, int>> groups_of_segment;  // segment -> group -> found copies
  int found = 0;
  for (const PlantedCopy& c : ps.copies) {
    int best_group = -1;
    FrameId best = 0;
    for (const MinedGroup& g : r.groups) {
      for (const MinedInstance& m : g.instances) {
        const FrameId ov = std::min(c.end, m.global_end) - std::max(c.start, m.global_start);
        if (ov > best) {
          best = ov;
          best_group = g.id;
        }
      }
    }
    if (std::getenv("MOTIF_VERBOSE") != nullptr) {
      std::printf("  segment %d tempo %.2f frames %lld..%lld (%lld): best overlap %lld group %d\n", c.segment, c.tempo,
                  static_cast<long long>(c.start), static_cast<long long>(c.end), static_cast<long long>(c.end - c.start),
                  static_cast<long long>(best), best_group);
    }
    if (2 * best >= c.end - c.start) {
      ++found;
      ++groups_of_segment[c.segment][best_group];
    }
  }
  s.copies = static_cast<int>(ps.copies.size());
  s.recall = static_cast<double>(found) / std::max(1, s.copies);
  int modal = 0, total = 0;
  for (const auto& [seg, groups] : groups_of_segment) {
    int m = 0;
    for (const auto& [g, n] : groups) {
      m = std::max(m, n);
      total += n;
    }
    modal += m;
  }
  s.purity = total > 0 ? static_cast<double>(modal) / total : 0;
  return s;
}

class PlantedMotifs : public ::testing::TestWithParam<int> {};

TEST_P(PlantedMotifs, FoundAtEveryTempoAndGrouped) {
  MOTIF_REQUIRE_SHARED_DATA();
  const auto sources = Load({"cmu-amc/55/55_12.amc", "cmu-amc/55/55_25.amc",
                             "cmu-amc/gsimchoni/lambada.amc", "cmu-amc/gsimchoni/zombie.amc",
                             "cmu-amc/60/60_03.amc"});
  const auto background = Load({"cmu-amc/05/05_02.amc", "cmu-amc/05/05_04.amc",
                                "cmu-amc/05/05_06.amc", "cmu-amc/05/05_08.amc",
                                "cmu-amc/05/05_12.amc", "cmu-amc/05/05_01.amc"});
  ASSERT_EQ(sources.size(), 5u);
  ASSERT_EQ(background.size(), 6u);
  PlantOptions po;
  po.seed = static_cast<std::uint64_t>(GetParam());
  po.tempos = {1.0, 0.5, 0.8, 1.25, 2.0};
  const PlantedStream ps = BuildPlantedStream(sources, background, po);
  const Clip clips[] = {ps.clip};
  std::vector<MotifEvent> events;
  auto r = Mine(clips, DefaultDetectorConfig(ps.clip.fps), &events);
  if (std::getenv("MOTIF_VERBOSE") != nullptr) {
    for (const MotifEvent& e : events) {
      if (e.type == MotifEvent::Type::kGroupsUpdated) continue;
      std::printf("  event %s frame %lld group %d [%lld,%lld) <- [%lld,%lld) cycle %d\n", ToString(e.type),
                  static_cast<long long>(e.frame), e.group, static_cast<long long>(e.start),
                  static_cast<long long>(e.end), static_cast<long long>(e.match_start),
                  static_cast<long long>(e.match_end), e.cycle);
    }
    std::printf("  static dropped %lld\n", static_cast<long long>(r->stats.static_dropped));
  }
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const Score s = Evaluate(ps, *r);
  if (std::getenv("MOTIF_VERBOSE") != nullptr) {
    auto enc = FeatureEncoder::Create(ps.clip.skeleton, {});
    const int d = enc->dims();
    std::vector<float> f(ps.clip.frame_count() * static_cast<std::size_t>(d));
    for (std::size_t i = 0; i < ps.clip.frame_count(); ++i)
      enc->Encode(ps.clip.Pose(i), std::span<float>(f.data() + i * static_cast<std::size_t>(d), static_cast<std::size_t>(d)));
    for (const PlantedCopy& a : ps.copies) {
      if (a.tempo != 1.0) continue;
      for (const PlantedCopy& b : ps.copies) {
        if (b.segment != a.segment || b.tempo == 1.0) continue;
        float worst = 0, sum = 0, motion = 0;
        for (FrameId i = b.start; i < b.end; ++i) {
          float best = 1e9f;
          for (FrameId j = a.start; j < a.end; ++j)
            best = std::min(best, PoseDistance(f.data() + i * d, f.data() + j * d, enc->weights_squared()));
          worst = std::max(worst, best);
          sum += best;
          if (i > b.start) motion += PoseDistance(f.data() + i * d, f.data() + (i - 1) * d, enc->weights_squared());
        }
        std::printf("  seg %d tempo %.2f vs 1.0: NN mean %.3f max %.3f motion/frame %.4f span D(first,last) %.3f\n", a.segment, b.tempo,
                    sum / static_cast<float>(b.end - b.start), worst, motion / static_cast<float>(b.end - b.start),
                    PoseDistance(f.data() + b.start * d, f.data() + (b.end - 1) * d, enc->weights_squared()));
      }
    }
  }
  std::printf("seed %d: %lld frames, %d copies, recall %.3f, purity %.3f, epsilon %.3f, %zu groups\n",
              GetParam(), static_cast<long long>(ps.clip.frame_count()), s.copies, s.recall,
              s.purity, r->epsilon, r->groups.size());
  // Periodic sources (lambada, salsa, a zombie walk): a planted segment holds several repetitions
  // of a shorter step, which the motif sets report as their own motif, and the steps of these
  // dances resemble each other. Guards at the level measured when the motif sets landed (README
  // "Motif sets" has the figures, before and after); tests/eval scores the same one-to-one.
  EXPECT_GE(s.recall, 0.85);
  EXPECT_GE(s.purity, 0.55);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PlantedMotifs, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace motif
