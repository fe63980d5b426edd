// SPDX-License-Identifier: MIT
#include "motif/motif/detector.h"

#include <algorithm>
#include <array>
#include <thread>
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
      {"occurrence_bound", [](DetectorConfig& c) { c.occurrence_bound = 0; }},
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

// Each round plays a move of its own twice, a few seconds apart: every motif fits in a short
// window, so window mode must report exactly what the unbounded detector reports.
Clip PairedRounds(int rounds, double fps) {
  MotionGen gen(CmuLikeSkeleton().joint_count(), fps);
  StreamBuilder b(fps);
  for (int r = 0; r < rounds; ++r) {
    const auto move = gen.Move(1.5, 300 + static_cast<unsigned>(r), 1.0);
    b.Add(gen.Wander(2.0, 400 + static_cast<unsigned>(r)));
    b.Add(move);
    b.Add(gen.Wander(1.5, 500 + static_cast<unsigned>(r)));
    b.Add(move);
  }
  b.Add(gen.Wander(2.0, 999));
  return b.clip();
}

std::vector<MotifEvent> RunDetector(const Clip& clip, const DetectorConfig& cfg, DetectorStats* last,
                                    std::vector<std::size_t>* memory = nullptr, int memory_every = 0) {
  auto det = Detector::Create(clip.skeleton, cfg);
  EXPECT_TRUE(det.ok()) << det.error().ToString();
  std::vector<MotifEvent> events;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    det->Push({static_cast<double>(f) / clip.fps, clip.Pose(f)}, &events);
    if (memory != nullptr && memory_every > 0 && (f + 1) % static_cast<std::size_t>(memory_every) == 0) {
      memory->push_back(det->stats().memory_bytes);
    }
  }
  det->Finish(&events);
  *last = det->stats();
  return events;
}

TEST(Detector, WindowModeMatchesUnboundedForMotifsInsideTheWindow) {
  const double fps = 60;
  const Clip clip = PairedRounds(14, fps);  // about 100 s
  DetectorConfig cfg = DefaultDetectorConfig(fps);
  cfg.epsilon = 1.0;
  DetectorStats unbounded_stats, window_stats;
  const auto unbounded = RunDetector(clip, cfg, &unbounded_stats);
  cfg.window_s = 20;
  const auto windowed = RunDetector(clip, cfg, &window_stats);
  auto instances = [](const std::vector<MotifEvent>& ev) {
    std::vector<std::array<FrameId, 4>> out;
    for (const auto& e : ev) {
      if (e.type == MotifEvent::Type::kInstance) out.push_back({e.start, e.end, e.match_start, e.match_end});
    }
    return out;
  };
  const auto a = instances(unbounded), b = instances(windowed);
  ASSERT_GE(a.size(), 14u) << "each round's repeat is an instance";
  EXPECT_EQ(a, b);
  auto onsets = [](const std::vector<MotifEvent>& ev) {
    std::vector<FrameId> out;
    for (const auto& e : ev) {
      if (e.type == MotifEvent::Type::kOnset) out.push_back(e.frame);
    }
    return out;
  };
  EXPECT_EQ(onsets(unbounded), onsets(windowed));
  EXPECT_LT(window_stats.memory_bytes, unbounded_stats.memory_bytes);
}

TEST(Detector, WindowModeMemoryIsFlatOnALongStream) {
  for (IndexKind kind : {IndexKind::kExact, IndexKind::kLsh}) {
    const double fps = 60;
    const Clip clip = PairedRounds(60, fps);  // about 7 minutes
    DetectorConfig cfg = DefaultDetectorConfig(fps);
    cfg.epsilon = 1.0;
    cfg.window_s = 30;
    cfg.index = kind;
    DetectorStats st;
    std::vector<std::size_t> memory;
    const int every = static_cast<int>(30 * fps);
    RunDetector(clip, cfg, &st, &memory, every);
    ASSERT_GE(memory.size(), 10u);
    EXPECT_GE(st.instances, 50) << ToString(kind);
    // Containers reach their working size within the first half (one-time doublings); the
    // second half must not grow beyond it.
    const auto half = memory.begin() + static_cast<std::ptrdiff_t>(memory.size() / 2);
    const std::size_t settled = *std::max_element(memory.begin() + 1, half);
    const std::size_t peak = *std::max_element(half, memory.end());
    EXPECT_LE(static_cast<double>(peak), 1.05 * static_cast<double>(settled)) << ToString(kind);
  }
}

TEST(Detector, ReclusteringOffThreadEqualsInline) {
  const double fps = 60;
  const Clip clip = PairedRounds(8, fps);
  DetectorConfig cfg = DefaultDetectorConfig(fps);
  cfg.epsilon = 1.0;
  auto a = Detector::Create(clip.skeleton, cfg);
  auto b = Detector::Create(clip.skeleton, cfg);
  ASSERT_TRUE(a.ok() && b.ok());
  std::vector<MotifEvent> ea, eb;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    a->Push({static_cast<double>(f) / fps, clip.Pose(f)}, &ea);
    b->Push({static_cast<double>(f) / fps, clip.Pose(f)}, &eb);
  }
  a->Recluster(&ea);
  ReclusterJobPtr job = b->PrepareRecluster();
  ASSERT_NE(job, nullptr);
  // Frames keep flowing while the job runs elsewhere; the job only touches its own copy.
  std::thread worker([&] { Detector::RunRecluster(job.get()); });
  worker.join();
  b->ApplyRecluster(*job, &eb);
  const auto ia = a->instances(), ib = b->instances();
  ASSERT_EQ(ia.size(), ib.size());
  ASSERT_GE(ia.size(), 8u);
  for (std::size_t i = 0; i < ia.size(); ++i) {
    EXPECT_EQ(ia[i].start, ib[i].start);
    EXPECT_EQ(ia[i].group, ib[i].group);
  }
  EXPECT_EQ(ea.back().type, MotifEvent::Type::kGroupsUpdated);
  EXPECT_EQ(eb.back().type, MotifEvent::Type::kGroupsUpdated);
  EXPECT_EQ(ea.back().changed, eb.back().changed);
}

}  // namespace
}  // namespace motif
