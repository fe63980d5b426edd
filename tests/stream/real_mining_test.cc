// SPDX-License-Identifier: MIT
// `Mine` on real recordings with default settings.
#include <set>

#include <gtest/gtest.h>

#include "motif/motif/miner.h"
#include "motif/stream/motion_file.h"
#include "support/test_data.h"

namespace motif {
namespace {

std::vector<Clip> Load(const std::vector<std::string>& paths) {
  std::vector<Clip> out;
  for (const auto& p : paths) {
    auto c = stream::ReadMotionFile(p);
    EXPECT_TRUE(c.ok()) << p;
    if (c.ok()) out.push_back(std::move(c).value());
  }
  return out;
}

// Inputs that share one group.
std::set<int> InputsOfBestSharedGroup(const MineResult& r) {
  std::set<int> best;
  for (const auto& g : r.groups) {
    std::set<int> in;
    for (const auto& m : g.instances) in.insert(m.input);
    if (in.size() > best.size()) best = in;
  }
  return best;
}

TEST(RealMining, ExactDuplicateTakesShareAGroup) {
  MOTIF_REQUIRE_SHARED_DATA();
  // pirouette.amc holds the same numbers as CMU 05_11 (data README): every move recurs.
  const auto clips = Load({testing::SharedPath("cmu-amc/gsimchoni/pirouette.amc"),
                           testing::SharedPath("cmu-amc/05/05_11.amc")});
  auto r = Mine(clips, DefaultDetectorConfig(120));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(InputsOfBestSharedGroup(*r).size(), 2u);
  // Most of the take is covered by instances in input 1 that have a twin in input 0.
  FrameId covered = 0;
  for (const auto& g : r->groups) {
    for (const auto& m : g.instances) covered += m.input == 1 ? m.end - m.start : 0;
  }
  EXPECT_GT(covered, 591 / 2);
}

TEST(RealMining, CharlestonBasicStepRecursInEachTake) {
  const auto clips = Load({testing::TestDataDir() + "/charleston1.amc",
                           testing::TestDataDir() + "/charleston2.amc"});
  auto r = Mine(clips, DefaultDetectorConfig(120));
  ASSERT_TRUE(r.ok());
  std::set<int> inputs;
  for (const auto& g : r->groups) {
    for (const auto& m : g.instances) inputs.insert(m.input);
  }
  EXPECT_EQ(inputs.size(), 2u) << "recurrences expected in both takes";
  // The basic step lasts about 1.2-1.4 s: instances are of that order, not frame-long blips.
  for (const auto& g : r->groups) {
    for (const auto& m : g.instances) EXPECT_GE(m.end_s - m.start_s, 0.5);
  }
}

TEST(RealMining, WalkCyclesOf131_02FormOneGroup) {
  const auto clips = Load({testing::TestDataDir() + "/131_01.bvh", testing::TestDataDir() + "/131_02.bvh"});
  auto r = Mine(clips, DefaultDetectorConfig(120));
  ASSERT_TRUE(r.ok());
  ASSERT_FALSE(r->groups.empty());
  int walk = 0;
  for (const auto& m : r->groups.front().instances) walk += m.input == 1 && m.start_s > 3.0 && m.end_s < 9.0;
  EXPECT_GE(walk, 3) << "walk cycles of 131_02 (about 3.8-8 s)";
}

TEST(RealMining, TwoTakesOf131ShareAGroupAtTheirCrossTakeRadius) {
  // The takes' arm styling differs (nearest cross-take distance ~1.2-1.7 under the paper's D,
  // against ~0.4 within a take), so the automatic radius keeps them apart; at the radius of
  // their cross-take distances the shared start/stop moves group together.
  const auto clips = Load({testing::TestDataDir() + "/131_01.bvh", testing::TestDataDir() + "/131_02.bvh"});
  DetectorConfig cfg = DefaultDetectorConfig(120);
  cfg.epsilon = 1.2;
  auto r = Mine(clips, cfg);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(InputsOfBestSharedGroup(*r).size(), 2u);
}

TEST(RealMining, DifferentRigsAreRejected) {
  const auto clips = Load({testing::TestDataDir() + "/131_01.bvh", testing::TestDataDir() + "/charleston1.amc"});
  auto r = Mine(clips, DefaultDetectorConfig(120));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("skeleton"), std::string::npos);
}

}  // namespace
}  // namespace motif
