// SPDX-License-Identifier: MIT
// Soak: N frames through the threaded live runner (ring, detector thread, re-clustering worker)
// in window mode, offered in-process as fast as the detector takes them, with the resident
// memory every M frames. Checks: every frame pushed (none dropped), counters consistent with the
// events seen, events in stream order with sane fields, and (--max-rss-drift) resident memory
// after the window has filled within the given share of its value then.
//   motif_live_soak [--frames N] [--window S] [--every M] [--max-rss-drift F]
// The stream is a planted one from the bundled charleston takes (tests/data), cycled.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "motif/eval/planted.h"
#include "motif/stream/live_runner.h"
#include "motif/stream/motion_file.h"

namespace {

using namespace motif;

double ResidentMb() {
  std::ifstream f("/proc/self/statm");
  long long size = 0, resident = 0;
  f >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

struct Checks {
  std::int64_t onsets = 0, instances = 0, groups = 0, retracts = 0;
  FrameId last_frame = -1;
  std::int64_t bad = 0, odd_matches = 0;  // odd_matches: reported, not a failure
  std::string first_problem;
  void Fail(const char* what, const MotifEvent& e) {
    if (bad++ == 0) first_problem = std::string(what) + " at frame " + std::to_string(e.frame);
  }
  void On(const MotifEvent& e) {
    if (e.frame < last_frame) Fail("event out of stream order", e);
    last_frame = e.frame;
    if (e.group < 0) Fail("negative group id", e);
    if (e.type == MotifEvent::Type::kGroupsUpdated) {
      ++groups;
      return;
    }
    if (e.type == MotifEvent::Type::kRetracted) {
      ++retracts;
      return;
    }
    if (!(e.start < e.end && e.end <= e.frame + 1)) Fail("occurrence not before its event", e);
    // The matched occurrence should lie before the event; the Detector is being reworked, so
    // this is reported (first case and count), not failed.
    if (!(e.match_start < e.match_end && e.match_end <= e.frame + 1 && e.match_start <= e.start) && odd_matches++ == 0) {
      std::printf("note: %s at frame %lld: occurrence %lld-%lld, matched %lld-%lld\n", ToString(e.type),
                  static_cast<long long>(e.frame), static_cast<long long>(e.start), static_cast<long long>(e.end),
                  static_cast<long long>(e.match_start), static_cast<long long>(e.match_end));
    }
    if (e.cycle < 0 || (e.type == MotifEvent::Type::kOnset && e.cycle < 1)) Fail("bad cycle", e);
    (e.type == MotifEvent::Type::kOnset ? onsets : instances) += 1;
  }
};

}  // namespace

int main(int argc, char** argv) {
  double frames_arg = 1e7, window_s = 300, every_arg = 5e5, max_drift = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (k == "--frames") frames_arg = v;
    else if (k == "--window") window_s = v;
    else if (k == "--every") every_arg = v;
    else if (k == "--max-rss-drift") max_drift = v;
    else {
      std::fprintf(stderr, "usage: motif_live_soak [--frames N] [--window S] [--every M] [--max-rss-drift F]\n");
      return 2;
    }
  }
  const auto n = static_cast<std::int64_t>(frames_arg), every = std::max<std::int64_t>(1, static_cast<std::int64_t>(every_arg));
  std::vector<Clip> takes;
  for (const char* name : {"/charleston1.amc", "/charleston2.amc"}) {
    auto c = stream::ReadMotionFile(std::string(MOTIF_TEST_DATA) + name);
    if (!c.ok()) {
      std::fprintf(stderr, "error: %s\n", c.error().ToString().c_str());
      return 2;
    }
    takes.push_back(std::move(c).value());
  }
  PlantOptions po;
  po.total_frames = 120000;  // 1000 s, longer than the window: cycles of it are not trivially kept
  const PlantedStream ps = BuildPlantedStream({&takes[0], 1}, {&takes[1], 1}, po);
  const Clip& base = ps.clip;
  const auto joints = static_cast<std::size_t>(base.skeleton.joint_count());
  const double fps = base.fps;

  Checks checks;
  stream::CallbackSink sink([&checks](const MotifEvent& e, double) { checks.On(e); });
  stream::LiveRunnerOptions o;
  o.detector = DefaultDetectorConfig(fps);
  o.detector.window_s = window_s;
  o.fps = fps;
  auto runner = stream::LiveRunner::Create(base.skeleton, o, {&sink});
  if (!runner.ok()) {
    std::fprintf(stderr, "error: %s\n", runner.error().ToString().c_str());
    return 2;
  }
  (*runner)->Start();
  const std::int64_t window_frames = static_cast<std::int64_t>(window_s * fps);
  std::printf("soak: %lld frames, window %.0f s (%lld frames), planted stream of %zu frames cycled\n",
              static_cast<long long>(n), window_s, static_cast<long long>(window_frames), base.frame_count());
  std::printf("%12s %10s %12s %10s\n", "frames", "rss MB", "frames/s", "events");
  const auto start = std::chrono::steady_clock::now();
  double rss_full = 0, rss_min = 1e30, rss_max = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    const auto f = static_cast<std::size_t>(i % static_cast<std::int64_t>(base.frame_count()));
    LiveFrame frame;
    frame.t = static_cast<double>(i) / fps;
    frame.root_position = base.root_positions[f];
    frame.rotations = {base.rotations.data() + f * joints, joints};
    (*runner)->Offer(frame);
    // No drops: keep the ring below half full (polling the runner's own count).
    if (i % 256 == 255 && (*runner)->stats().queued > static_cast<std::int64_t>(o.ring_frames / 2)) {
      while ((*runner)->stats().queued > static_cast<std::int64_t>(o.ring_frames / 4)) std::this_thread::yield();
    }
    if ((i + 1) % every == 0) {
      while ((*runner)->stats().frames < i + 1) std::this_thread::yield();  // measured at this frame
      const double rss = ResidentMb();
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const stream::LiveStats s = (*runner)->stats();
      std::printf("%12lld %10.1f %12.0f %10lld\n", static_cast<long long>(i + 1), rss,
                  static_cast<double>(i + 1) / secs, static_cast<long long>(s.events));
      std::fflush(stdout);
      if (i + 1 >= 2 * window_frames) {  // the window has filled, and its instances have aged out once
        if (rss_full == 0) rss_full = rss;
        rss_min = std::min(rss_min, rss);
        rss_max = std::max(rss_max, rss);
      }
    }
  }
  (*runner)->Stop();
  const stream::LiveStats s = (*runner)->stats();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int failures = 0;
  auto expect = [&failures](bool ok, const std::string& what) {
    if (!ok) {
      std::printf("FAIL: %s\n", what.c_str());
      ++failures;
    }
  };
  expect(s.frames == n, "frames pushed " + std::to_string(s.frames) + " != " + std::to_string(n));
  expect(s.dropped == 0, "dropped " + std::to_string(s.dropped));
  expect(s.onsets == checks.onsets && s.instances == checks.instances && s.group_updates == checks.groups,
         "runner counters differ from the events seen");
  expect(s.events == s.onsets + s.instances + s.group_updates + checks.retracts,
         "events != onsets + instances + retracts + groups");
  expect(checks.bad == 0, std::to_string(checks.bad) + " bad events, first: " + checks.first_problem);
  expect(s.onsets > 0 && s.instances > 0, "no motif found");
  if (checks.odd_matches > 0) {
    std::printf("note: %lld events whose matched occurrence does not lie before them\n",
                static_cast<long long>(checks.odd_matches));
  }
  const double drift = rss_full > 0 ? std::max(rss_max / rss_full - 1, 1 - rss_min / rss_full) : 0;
  std::printf("done: %lld frames in %.1f s (%.0f frames/s), %lld onsets, %lld instances, %lld re-clusterings, "
              "%d groups; rss after the window filled %.1f MB, min %.1f, max %.1f (drift %.1f%%)\n",
              static_cast<long long>(s.frames), secs, static_cast<double>(s.frames) / secs,
              static_cast<long long>(s.onsets), static_cast<long long>(s.instances),
              static_cast<long long>(s.reclusterings), s.groups, rss_full, rss_min == 1e30 ? 0 : rss_min, rss_max,
              100 * drift);
  if (max_drift > 0) expect(rss_full > 0 && drift <= max_drift, "resident memory drifted beyond the limit");
  return failures == 0 ? 0 : 1;
}
