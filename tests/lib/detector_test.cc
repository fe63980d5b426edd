// SPDX-License-Identifier: MIT
#include "motif/motif/detector.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "motif/motif/miner.h"
#include "support/motion_gen.h"

namespace motif {
namespace {

using testing::CmuLikeSkeleton;
using testing::MotionGen;
using Poses = std::vector<std::vector<Eigen::Quaternionf>>;

struct Segment {
  FrameId start, end;
};

// Builds a clip by concatenating parts; records where each part starts.
class StreamBuilder {
 public:
  explicit StreamBuilder(double fps) {
    clip_.skeleton = CmuLikeSkeleton();
    clip_.fps = fps;
  }
  Segment Add(const Poses& poses) {
    const FrameId start = static_cast<FrameId>(clip_.frame_count());
    for (const auto& p : poses) {
      clip_.root_positions.emplace_back(0.f, 0.f, 0.f);
      clip_.rotations.insert(clip_.rotations.end(), p.begin(), p.end());
    }
    return {start, static_cast<FrameId>(clip_.frame_count())};
  }
  const Clip& clip() const { return clip_; }

 private:
  Clip clip_;
};

FrameId Overlap(FrameId a0, FrameId a1, FrameId b0, FrameId b1) {
  return std::max<FrameId>(0, std::min(a1, b1) - std::max(a0, b0));
}

// The instance overlapping `s` by >= 50% of its length, or nullptr.
const Instance* Found(const std::vector<Instance>& all, Segment s) {
  for (const Instance& in : all) {
    if (2 * Overlap(in.start, in.end, s.start, s.end) >= s.end - s.start) return &in;
  }
  return nullptr;
}

TEST(Detector, FindsRepeatsAtThreeTemposAndIgnoresStaticPose) {
  const double fps = 120;
  const int joints = CmuLikeSkeleton().joint_count();
  MotionGen gen(joints, fps);
  StreamBuilder b(fps);
  unsigned seed = 100;
  b.Add(gen.Wander(2.0, seed++));
  const Segment first = b.Add(gen.Move(1.5, 7, 1.0));
  b.Add(gen.Wander(2.0, seed++));
  const Segment exact = b.Add(gen.Move(1.5, 7, 1.0));
  b.Add(gen.Wander(2.0, seed++));
  const Segment slow = b.Add(gen.Move(1.5, 7, 0.5));
  b.Add(gen.Wander(2.0, seed++));
  const Segment fast = b.Add(gen.Move(1.5, 7, 2.0));
  b.Add(gen.Wander(2.0, seed++));
  const Segment hold1 = b.Add(gen.Hold(2.0, 55));
  b.Add(gen.Wander(2.0, seed++));
  const Segment hold2 = b.Add(gen.Hold(2.0, 55));
  b.Add(gen.Wander(2.0, seed++));

  std::vector<MotifEvent> events;
  const Clip clips[] = {b.clip()};
  auto r = Mine(clips, DefaultDetectorConfig(fps), &events);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  RecordProperty("epsilon", std::to_string(r->epsilon));
  std::printf("epsilon %.3f (mean pair distance %.3f)\n", r->epsilon, r->stats.epsilon_mean);
  std::vector<Instance> all;
  for (const auto& g : r->groups) {
    for (const auto& m : g.instances) all.push_back({0, m.global_start, m.global_end, g.id});
  }
  for (const Segment s : {first, exact, slow, fast}) {
    const Instance* in = Found(all, s);
    ASSERT_NE(in, nullptr) << "move at " << s.start << ".." << s.end << " not found; epsilon "
                           << r->epsilon;
    EXPECT_EQ(in->group, Found(all, first)->group) << "move at " << s.start;
  }
  for (const Segment s : {hold1, hold2}) {
    for (const Instance& in : all) {
      EXPECT_LT(2 * Overlap(in.start, in.end, s.start, s.end), s.end - s.start)
          << "static pose reported at " << in.start << ".." << in.end;
    }
  }
  // Onsets fire for the repeats while they play, not for the first occurrence.
  int onsets_in_repeats = 0;
  for (const MotifEvent& e : events) {
    if (e.type != MotifEvent::Type::kOnset) continue;
    EXPECT_FALSE(e.frame >= first.start && e.frame < first.end);
    for (const Segment s : {exact, slow, fast}) onsets_in_repeats += e.frame >= s.start && e.frame < s.end + 10;
  }
  EXPECT_GE(onsets_in_repeats, 3);
}

TEST(Detector, StaticPoseIsReportedWhenKept) {
  // The counter-test of the static filter: with drop_static off, a held pose that comes back is
  // an instance, so the filter above is what hides it.
  const double fps = 120;
  MotionGen gen(CmuLikeSkeleton().joint_count(), fps);
  StreamBuilder b(fps);
  b.Add(gen.Wander(3.0, 1));
  const Segment hold1 = b.Add(gen.Hold(2.0, 55));
  b.Add(gen.Wander(3.0, 2));
  const Segment hold2 = b.Add(gen.Hold(2.0, 55));
  b.Add(gen.Wander(3.0, 3));
  DetectorConfig cfg = DefaultDetectorConfig(fps);
  cfg.drop_static = false;
  const Clip clips[] = {b.clip()};
  auto r = Mine(clips, cfg);
  ASSERT_TRUE(r.ok());
  std::vector<Instance> all;
  for (const auto& g : r->groups) {
    for (const auto& m : g.instances) all.push_back({0, m.global_start, m.global_end, g.id});
  }
  EXPECT_NE(Found(all, hold2), nullptr);
  EXPECT_NE(Found(all, hold1), nullptr);
}

TEST(Detector, PeriodicMotionGivesOneInstanceAndOneOnsetPerCycle) {
  const double fps = 120;
  const int joints = CmuLikeSkeleton().joint_count();
  MotionGen gen(joints, fps);
  StreamBuilder b(fps);
  b.Add(gen.Wander(3.0, 1));
  const Segment cyc = b.Add(gen.Cyclic(1.0, 6, 9));
  b.Add(gen.Wander(3.0, 2));
  std::vector<MotifEvent> events;
  const Clip clips[] = {b.clip()};
  auto r = Mine(clips, DefaultDetectorConfig(fps), &events);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  std::map<int, int> per_group;
  int inside = 0;
  for (const auto& g : r->groups) {
    for (const auto& m : g.instances) {
      if (2 * Overlap(m.global_start, m.global_end, cyc.start, cyc.end) >= m.global_end - m.global_start) {
        ++per_group[g.id];
        ++inside;
      }
    }
  }
  ASSERT_FALSE(per_group.empty());
  EXPECT_EQ(per_group.size(), 1u) << "cycles split over groups";
  EXPECT_NEAR(inside, 6, 1);
  int onsets = 0;
  for (const MotifEvent& e : events) {
    onsets += e.type == MotifEvent::Type::kOnset && e.frame >= cyc.start && e.frame < cyc.end + 10;
  }
  EXPECT_NEAR(onsets, 6, 1);
}

TEST(Detector, LiveOnsetFiresInTheFrameThePathReachesLambda) {
  const double fps = 60;
  MotionGen gen(CmuLikeSkeleton().joint_count(), fps);
  StreamBuilder b(fps);
  b.Add(gen.Wander(12.0, 3));  // covers the epsilon warm-up
  b.Add(gen.Move(2.0, 5, 1.0));
  b.Add(gen.Wander(2.0, 4));
  const Segment rep = b.Add(gen.Move(2.0, 5, 1.0));
  b.Add(gen.Wander(2.0, 6));
  DetectorConfig cfg = DefaultDetectorConfig(fps);
  auto det = Detector::Create(b.clip().skeleton, cfg);
  ASSERT_TRUE(det.ok());
  std::vector<MotifEvent> events;
  FrameId onset = -1;
  for (std::size_t f = 0; f < b.clip().frame_count(); ++f) {
    events.clear();
    det->Push({static_cast<double>(f) / fps, b.clip().Pose(f)}, &events);
    for (const auto& e : events) {
      if (e.type == MotifEvent::Type::kOnset && onset < 0 && e.frame >= rep.start) {
        onset = e.frame;
        EXPECT_EQ(e.frame, static_cast<FrameId>(f)) << "onset must fire in the frame it refers to";
        EXPECT_GE(e.frame - e.start, cfg.lambda_frames());
        EXPECT_GE(e.match_end - 1 - e.match_start, cfg.lambda_frames());
      }
    }
  }
  ASSERT_GE(onset, 0);
  EXPECT_LE(onset, rep.start + cfg.lambda_frames() + 6) << "epsilon " << det->epsilon() << " rep " << rep.start << ".." << rep.end;
}

TEST(Detector, EmptyAndTinyStreams) {
  const Skeleton s = CmuLikeSkeleton();
  auto det = Detector::Create(s, DefaultDetectorConfig(120));
  ASSERT_TRUE(det.ok());
  std::vector<MotifEvent> ev;
  det->Finish(&ev);
  EXPECT_TRUE(ev.empty());
  MotionGen gen(s.joint_count(), 120);
  auto one = gen.Hold(1.0 / 120, 1);
  det->Push({0, one[0]}, &ev);
  det->Finish(&ev);
  EXPECT_TRUE(ev.empty());
}

TEST(DetectorConfig, ValidityTable) {
  struct Case {
    const char* name;
    void (*edit)(DetectorConfig&);
  };
  const Case cases[] = {
      {"fps", [](DetectorConfig& c) { c.fps = 0; }},
      {"lambda", [](DetectorConfig& c) { c.min_length_s = 0; }},
      {"branching", [](DetectorConfig& c) { c.branching = 0; }},
      {"k", [](DetectorConfig& c) { c.k = 0; }},
      {"epsilon", [](DetectorConfig& c) { c.epsilon = -1; }},
      {"warmup", [](DetectorConfig& c) { c.warmup_s = 0; }},
      {"window", [](DetectorConfig& c) { c.window_s = 0.1; }},
      {"groups", [](DetectorConfig& c) { c.groups = -1; }},
      {"max_groups", [](DetectorConfig& c) { c.max_groups = 0; }},
      {"continue", [](DetectorConfig& c) { c.continue_factor = 0.5; }},
  };
  EXPECT_TRUE(DefaultDetectorConfig(120).Validate().ok());
  for (const Case& c : cases) {
    DetectorConfig cfg = DefaultDetectorConfig(120);
    c.edit(cfg);
    EXPECT_FALSE(cfg.Validate().ok()) << c.name;
    EXPECT_FALSE(Detector::Create(CmuLikeSkeleton(), cfg).ok()) << c.name;
  }
}

}  // namespace
}  // namespace motif

namespace motif {
namespace {

TEST(Detector, ReclusteringUnchangedDataKeepsEveryIdAndRunsPeriodically) {
  const double fps = 120;
  MotionGen gen(CmuLikeSkeleton().joint_count(), fps);
  StreamBuilder b(fps);
  for (int round = 0; round < 3; ++round) {
    b.Add(gen.Wander(2.0, 10 + static_cast<unsigned>(round)));
    b.Add(gen.Move(1.5, 7, 1.0));
    b.Add(gen.Wander(2.0, 20 + static_cast<unsigned>(round)));
    b.Add(gen.Move(1.2, 8, 1.0));
  }
  DetectorConfig cfg = DefaultDetectorConfig(fps);
  cfg.epsilon = 1.0;
  cfg.recluster_every_s = 5.0;
  auto det = Detector::Create(b.clip().skeleton, cfg);
  ASSERT_TRUE(det.ok());
  std::vector<MotifEvent> events;
  for (std::size_t f = 0; f < b.clip().frame_count(); ++f) {
    det->Push({static_cast<double>(f) / fps, b.clip().Pose(f)}, &events);
  }
  det->Finish(&events);
  int periodic = 0;
  for (const auto& e : events) periodic += e.type == MotifEvent::Type::kGroupsUpdated;
  // Every 5 s once there are instances to cluster (none in the first seconds).
  EXPECT_GE(periodic, 2);
  events.clear();
  det->Recluster(&events);
  const auto before = det->instances();
  ASSERT_GE(before.size(), 4u);
  events.clear();
  det->Recluster(&events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, MotifEvent::Type::kGroupsUpdated);
  EXPECT_EQ(events[0].changed, 0);
  const auto after = det->instances();
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(before[i].group, after[i].group);
  // The two planted moves end up in two different groups.
  std::set<int> groups;
  for (const auto& in : after) groups.insert(in.group);
  EXPECT_GE(groups.size(), 2u);
}

}  // namespace
}  // namespace motif
