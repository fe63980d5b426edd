// SPDX-License-Identifier: MIT
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "motif/motif/detector.h"
#include "motif/motion/skeleton.h"
#include "motif/stream/event_sink.h"
#include "motif/stream/frame_decoder.h"
#include "motif/stream/frame_ring.h"
#include "motif/stream/udp.h"
#include "motif/util/result.h"

namespace motif::stream {

struct LiveRunnerOptions {
  // Detector settings; `detector.fps` is replaced by the stream's frame rate (below) and
  // `detector.recluster_every_s` by the runner's own off-thread schedule.
  DetectorConfig detector;
  // > 0: the stream's frame rate (Hz). 0: estimated from the first `fps_probe_s` seconds of
  // frames, by the sender's time stamps when every probe frame has one (so a replay sent faster
  // than real time is still measured at its own rate), else by arrival times; snapped to a
  // common rate (24, 25, 30, 48, 50, 60, 72, 90, 100, 120, 144, 240 Hz) within 3%.
  double fps = 0;
  double fps_probe_s = 1.0;
  double fallback_fps = 60;     // a stream that ends before the probe has 2 frames
  double recluster_every_s = 10;  // stream seconds between re-clusterings; 0 = never
  std::size_t ring_frames = 4096;  // queued frames before the oldest are dropped
  std::int64_t max_frames = 0;     // done (see WaitDone) after this many frames; 0 = no limit
  double idle_exit_s = 0;          // done after this long without a frame, once one came
  // UDP input: when the receiver is caught up (no datagram waiting in the socket, no frame
  // queued) and the detector is idle, the receiver thread runs the frame itself instead of
  // handing it to the detector thread. That saves a thread wake-up per frame, which is most of
  // the event latency on a loaded machine. Under load frames still queue (and drop) as above.
  bool inline_when_idle = true;
  // Test hook: runs on the re-clustering worker before each job (e.g. to hold it).
  std::function<void()> recluster_hook;
};

// Latencies in microseconds, from a histogram (1 us resolution below 1 ms, 10 us to 10 ms,
// 1 ms above; percentiles report the bucket's upper bound).
struct LatencySummary {
  std::int64_t count = 0;
  double p50_us = 0, p90_us = 0, p99_us = 0, max_us = 0;
};

struct LiveStats {
  UdpReceiverStats udp;          // datagrams received (UDP input only)
  DecoderStats decoder;          // bad packets, ignored messages, gaps, ... (UDP input only)
  std::int64_t frames_in = 0;    // frames received (queued into the ring, or run inline)
  std::int64_t inline_frames = 0;  // of those, frames run on the receiver thread (see above)
  std::int64_t dropped = 0;      // oldest queued frames dropped because the ring was full
  std::int64_t queued = 0;       // frames waiting now
  std::int64_t frames = 0;       // frames pushed into the detector
  std::int64_t ignored_after_max = 0;  // frames past max_frames
  double fps = 0;                // the detector's frame rate (0 while it is being estimated)
  bool fps_estimated = false;
  double epsilon = 0;            // 0 during the epsilon warm-up
  std::int64_t events = 0, onsets = 0, instances = 0, group_updates = 0;
  int groups = 0;                // the last re-clustering's count plus new groups since
  std::int64_t reclusterings = 0;
  bool recluster_running = false;
  LatencySummary frame_latency;  // datagram in -> frame pushed and its events sent
  LatencySummary event_latency;  // datagram in -> event handed to every sink (events that fire
                                 // in the frame being pushed; warm-up catch-up excluded)
  std::string error;             // e.g. the detector could not be made at the estimated fps
};

// The threaded live pipeline:
//   receiver thread (UDP, decoder) -> FrameRing (bounded, drop-oldest) -> detector thread
//   (Detector::Push, event sinks) <-> re-clustering worker (PrepareRecluster on the detector
//   thread, RunRecluster on the worker, ApplyRecluster back on the detector thread).
// Frames never wait for a re-clustering; the socket reader never waits for the detector (it
// runs a frame itself only when caught up and the detector is idle: `inline_when_idle`).
// Sinks are called by one thread at a time, in stream order: the detector thread, or the
// receiver thread for inline frames. Frames get stream time frame_id / fps.
class LiveRunner {
 public:
  // Checks the config (with fps or fallback_fps) and the skeleton's weights. Sinks are not
  // owned and must outlive the runner.
  static Result<std::unique_ptr<LiveRunner>> Create(const Skeleton& skeleton,
                                                    const LiveRunnerOptions& options,
                                                    std::vector<EventSink*> sinks);
  ~LiveRunner();  // Stop()s

  // Input 1: UDP, bound now (so local_port() is known before Start). Call before Start, once.
  // The decoder's skeleton must have the runner's joint count.
  Status ListenUdp(const Endpoint& endpoint, std::unique_ptr<FrameDecoder> decoder);
  std::uint16_t local_port() const;
  std::string local_address() const;
  // Input 2: frames offered directly by ONE producer thread (file replay, tests).
  void Offer(const LiveFrame& frame, SteadyTime arrival = std::chrono::steady_clock::now());

  void Start();
  // True once max_frames frames were pushed or the input was idle for idle_exit_s (or an error
  // stopped the detector); waits up to `timeout`.
  bool WaitDone(std::chrono::milliseconds timeout);
  // Stops the receiver, pushes the frames still queued, waits for a running re-clustering and
  // applies it, ends the stream (Detector::Finish: the last instances), flushes the sinks and
  // joins every thread. Idempotent.
  void Stop();

  LiveStats stats() const;  // thread-safe snapshot

 private:
  struct Impl;
  explicit LiveRunner(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace motif::stream
