// SPDX-License-Identifier: MIT
// `motif listen`: a live feed (VMC or BVH text over UDP) through the threaded live runner, with
// events as OSC and/or JSON lines.
#include "listen.h"

#include <unistd.h>

#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "motif/stream/bvh_text.h"
#include "motif/stream/event_sink.h"
#include "motif/stream/live_runner.h"
#include "motif/stream/motion_file.h"
#include "motif/stream/udp.h"
#include "motif/stream/vmc.h"

namespace motif::cli {
namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void OnSignal(int sig) { g_signal = sig; }

// Default host for a bare PORT: every IPv4 interface, as VMC marionettes listen.
constexpr const char* kListenHost = "0.0.0.0";

void PrintSummary(const stream::LiveStats& s, double seconds) {
  std::fprintf(stderr,
               "motif listen: %lld frames in %.2f s (%g fps%s), %lld dropped, %lld datagrams, "
               "%lld bad packets, %lld ignored messages, %lld duplicates, %lld reordered, %lld gaps\n",
               static_cast<long long>(s.frames), seconds, s.fps, s.fps_estimated ? ", estimated" : "",
               static_cast<long long>(s.dropped), static_cast<long long>(s.udp.datagrams),
               static_cast<long long>(s.decoder.bad_packets), static_cast<long long>(s.decoder.ignored_messages),
               static_cast<long long>(s.decoder.duplicates), static_cast<long long>(s.decoder.reordered),
               static_cast<long long>(s.decoder.gaps));
  std::fprintf(stderr, "events: %lld onsets, %lld instances, %lld group updates, %d groups, epsilon %.3f\n",
               static_cast<long long>(s.onsets), static_cast<long long>(s.instances),
               static_cast<long long>(s.group_updates), s.groups, s.epsilon);
  std::fprintf(stderr,
               "latency datagram in -> event out: p50 %.0f us, p99 %.0f us, max %.0f us (%lld events); "
               "per frame: p50 %.0f us, p99 %.0f us, max %.0f us\n",
               s.event_latency.p50_us, s.event_latency.p99_us, s.event_latency.max_us,
               static_cast<long long>(s.event_latency.count), s.frame_latency.p50_us, s.frame_latency.p99_us,
               s.frame_latency.max_us);
}

}  // namespace

CLI::App* AddListenCommand(CLI::App& app, ListenOptions* o) {
  CLI::App* cmd = app.add_subcommand(
      "listen",
      "Detect motifs in a live feed (UDP: VMC or BVH text); events as OSC and/or JSON lines.\n"
      "A bare PORT listens on every IPv4 interface (0.0.0.0); use 127.0.0.1:PORT or [::1]:PORT for\n"
      "loopback only. Port 0 picks a free port (printed at start). Defaults differ from mine:\n"
      "--window 300 (bounded memory) and --index lsh.");
  auto* vmc = cmd->add_option("--vmc", o->vmc, "Receive VMC (OSC) on [HOST:]PORT (VMC's default port is 39539)");
  auto* bvh = cmd->add_option("--bvh-udp", o->bvh_udp, "Receive Axis-Neuron-style BVH text lines on [HOST:]PORT");
  vmc->excludes(bvh);
  cmd->add_option("--skeleton", o->skeleton, "BVH file with the skeleton of --bvh-udp frames");
  cmd->add_option("--osc-out", o->osc_out, "Send events as OSC messages to HOST:PORT");
  cmd->add_option("--osc-prefix", o->osc_prefix, "OSC address prefix (default /motif)");
  cmd->add_option("--jsonl", o->jsonl, "Write events as JSON lines to PATH ('-' = stdout)");
  cmd->add_option("--fps", o->fps,
                  "Stream frame rate: auto (from the sender's time stamps during the first second, else "
                  "arrival times; BVH text: the skeleton file's Frame Time) or a value");
  cmd->add_option("--warmup", o->warmup_s, "Automatic epsilon: estimated on the first SECONDS (default 10)")
      ->check(CLI::Range(0.1, 3600.0));
  cmd->add_option("--recluster", o->recluster_s, "Re-cluster groups every SECONDS of stream, off the frame path (default 10; 0 = never)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--ring", o->ring, "Frames queued before the oldest are dropped (default 4096)")
      ->check(CLI::Range(1, 1 << 22));
  cmd->add_option("--duration", o->duration_s, "Stop after SECONDS of wall time (0 = until SIGINT)")
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--max-frames", o->max_frames, "Stop after N frames (0 = no limit)")->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 50));
  cmd->add_option("--idle-exit", o->idle_exit_s, "Stop once no frame came for SECONDS, after the first (0 = never)")
      ->check(CLI::Range(0.0, 1e6));
  o->detector.window_s = 300;
  o->detector.index = "lsh";  // bounded per-frame cost at any stream length
  AddDetectorOptions(cmd, &o->detector);
  return cmd;
}

int RunListen(const ListenOptions& o) {
  if (o.vmc.empty() && o.bvh_udp.empty()) return ReportError("listen: give --vmc [HOST:]PORT or --bvh-udp [HOST:]PORT");
  if (!o.bvh_udp.empty() && o.skeleton.empty()) return ReportError("--bvh-udp needs --skeleton FILE.bvh");
  if (!o.vmc.empty() && !o.skeleton.empty()) return ReportError("--skeleton is for --bvh-udp (VMC has a fixed humanoid skeleton)");
  double fps = 0;
  if (o.fps != "auto") {
    char* end = nullptr;
    fps = std::strtod(o.fps.c_str(), &end);
    if (o.fps.empty() || end != o.fps.c_str() + o.fps.size() || !std::isfinite(fps) || fps <= 0 || fps > 10000) {
      return ReportError("--fps: expected 'auto' or a rate in (0, 10000], got '" + o.fps + "'");
    }
  }
  auto endpoint = stream::ParseEndpoint(o.vmc.empty() ? o.bvh_udp : o.vmc, kListenHost, true);
  if (!endpoint.ok()) return ReportError((o.vmc.empty() ? "--bvh-udp: " : "--vmc: ") + endpoint.error().message);

  std::unique_ptr<FrameDecoder> decoder;
  if (!o.vmc.empty()) {
    decoder = MakeVmcDecoder();
  } else {
    auto d = MakeBvhTextDecoder(o.skeleton);
    if (!d.ok()) return ReportError(d.error());
    decoder = std::move(d).value();
    if (fps == 0) {
      // Axis lines carry no time stamps: the skeleton file's Frame Time is the best rate.
      auto clip = stream::ReadMotionFile(o.skeleton);
      if (clip.ok() && clip->fps > 0 && clip->fps <= 10000) fps = clip->fps;
    }
  }
  auto cfg = MakeDetectorConfig(o.detector, fps > 0 ? fps : 120);
  if (!cfg.ok()) return ReportError(cfg.error());
  cfg->warmup_s = o.warmup_s;
  if (Status st = cfg->Validate(); !st.ok()) return ReportError(st.error());

  std::vector<std::unique_ptr<stream::EventSink>> owned;
  if (!o.jsonl.empty()) {
    auto s = stream::JsonLinesSink::Open(o.jsonl);
    if (!s.ok()) return ReportError("--jsonl: " + s.error().ToString());
    owned.push_back(std::move(s).value());
  }
  if (!o.osc_out.empty()) {
    auto s = stream::OscSink::Open(o.osc_out, o.osc_prefix);
    if (!s.ok()) return ReportError("--osc-out: " + s.error().ToString());
    owned.push_back(std::move(s).value());
  }
  std::vector<stream::EventSink*> sinks;
  for (auto& s : owned) sinks.push_back(s.get());

  stream::LiveRunnerOptions ro;
  ro.detector = *cfg;
  ro.fps = fps;
  ro.recluster_every_s = o.recluster_s;
  ro.ring_frames = o.ring;
  ro.max_frames = o.max_frames;
  ro.idle_exit_s = o.idle_exit_s;
  const Skeleton skeleton = decoder->skeleton();
  auto runner = stream::LiveRunner::Create(skeleton, ro, sinks);
  if (!runner.ok()) return ReportError(runner.error());
  if (Status st = (*runner)->ListenUdp(*endpoint, std::move(decoder)); !st.ok()) return ReportError(st.error());

  if (o.jsonl.empty() && o.osc_out.empty()) {
    std::fprintf(stderr, "motif listen: no --osc-out or --jsonl: events are only counted\n");
  }
  OnInterrupt(OnSignal);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  (*runner)->Start();
  std::fprintf(stderr, "motif listen: listening on %s (%s)\n", (*runner)->local_address().c_str(),
               o.vmc.empty() ? "bvh text" : "vmc");
  std::fflush(stderr);

  const bool tty = isatty(STDERR_FILENO) == 1;
  std::int64_t last_frames = 0;
  auto last_tick = t0;
  while (true) {
    const bool done = (*runner)->WaitDone(std::chrono::milliseconds(100));
    if (done || g_signal != 0) break;
    const auto now = Clock::now();
    if (o.duration_s > 0 && std::chrono::duration<double>(now - t0).count() >= o.duration_s) break;
    if (tty && now - last_tick >= std::chrono::milliseconds(500)) {
      const stream::LiveStats s = (*runner)->stats();
      const double dt = std::chrono::duration<double>(now - last_tick).count();
      std::fprintf(stderr, "\r%7.1f frames/s  %lld frames  %lld dropped  %lld bad packets  %d groups  %lld onsets\x1b[K",
                   static_cast<double>(s.frames - last_frames) / dt, static_cast<long long>(s.frames),
                   static_cast<long long>(s.dropped), static_cast<long long>(s.decoder.bad_packets), s.groups,
                   static_cast<long long>(s.onsets));
      std::fflush(stderr);
      last_frames = s.frames;
      last_tick = now;
    }
  }
  if (tty) std::fputc('\n', stderr);
  if (g_signal != 0) {
    std::fprintf(stderr, "motif listen: %s, stopping\n", g_signal == SIGINT ? "interrupted" : "terminated");
  }
  (*runner)->Stop();  // drains the ring, ends the stream, flushes the sinks
  const stream::LiveStats s = (*runner)->stats();
  PrintSummary(s, std::chrono::duration<double>(Clock::now() - t0).count());
  if (!s.error.empty()) {
    std::fprintf(stderr, "error: %s\n", s.error.c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace motif::cli
