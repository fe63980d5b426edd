// SPDX-License-Identifier: MIT
#include "motif/stream/live_runner.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "motif/util/check.h"

namespace motif::stream {
namespace {

using Clock = std::chrono::steady_clock;

// Fixed buckets, no allocation after construction: 1 us up to 1 ms, 10 us up to 10 ms, 1 ms up
// to 10 s, then one overflow bucket.
class LatencyHistogram {
 public:
  LatencyHistogram() : counts_(kBuckets, 0) {}
  void Add(std::chrono::nanoseconds d) {
    const double us = std::max(0.0, static_cast<double>(d.count()) / 1000.0);
    ++counts_[Bucket(us)];
    ++count_;
    max_us_ = std::max(max_us_, us);
  }
  LatencySummary Summary() const {
    LatencySummary s;
    s.count = count_;
    s.max_us = max_us_;
    if (count_ == 0) return s;
    s.p50_us = std::min(Quantile(0.50), max_us_);
    s.p90_us = std::min(Quantile(0.90), max_us_);
    s.p99_us = std::min(Quantile(0.99), max_us_);
    return s;
  }

 private:
  static constexpr std::size_t kFine = 1000, kMid = 900, kCoarse = 9990;
  static constexpr std::size_t kBuckets = kFine + kMid + kCoarse + 1;
  static std::size_t Bucket(double us) {
    if (us < 1000) return static_cast<std::size_t>(us);
    if (us < 10000) return kFine + static_cast<std::size_t>((us - 1000) / 10);
    if (us < 1e7) return kFine + kMid + static_cast<std::size_t>((us - 10000) / 1000);
    return kBuckets - 1;
  }
  static double UpperBound(std::size_t b) {
    if (b < kFine) return static_cast<double>(b + 1);
    if (b < kFine + kMid) return 1000.0 + 10.0 * static_cast<double>(b - kFine + 1);
    if (b < kBuckets - 1) return 10000.0 + 1000.0 * static_cast<double>(b - kFine - kMid + 1);
    return 1e300;
  }
  double Quantile(double q) const {
    const auto need = static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count_)));
    std::int64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      seen += counts_[b];
      if (seen >= need) return UpperBound(b);
    }
    return max_us_;
  }
  std::vector<std::int64_t> counts_;
  std::int64_t count_ = 0;
  double max_us_ = 0;
};

double SnapFps(double fps) {
  static constexpr std::array<double, 12> kRates = {24, 25, 30, 48, 50, 60, 72, 90, 100, 120, 144, 240};
  for (double r : kRates) {
    if (std::abs(fps - r) <= 0.03 * r) return r;
  }
  return std::clamp(fps, 1.0, 10000.0);
}

}  // namespace

struct LiveRunner::Impl : FrameSink {
  Skeleton skeleton;
  LiveRunnerOptions options;
  std::vector<EventSink*> sinks;
  FrameRing ring;

  // Input.
  std::unique_ptr<UdpReceiver> receiver;
  std::unique_ptr<FrameDecoder> decoder;  // used on the receiver thread only
  SteadyTime current_arrival{};
  mutable std::mutex decoder_stats_mu;
  DecoderStats decoder_stats;

  // Detector state, used by one thread at a time under detector_mu: the detector thread, or
  // the receiver thread for an inline frame.
  std::mutex detector_mu;
  RingFrame inline_frame;
  std::atomic<std::int64_t> inline_count{0};
  std::optional<Detector> detector;
  double fps = 0;
  bool fps_estimated = false;
  std::vector<RingFrame> probe;  // frames held while the fps is estimated
  std::vector<MotifEvent> events;
  FrameId next_recluster = 0;
  SteadyTime last_frame{};
  bool had_frame = false;
  bool failed = false;
  std::int64_t frames_seen = 0;
  LatencyHistogram frame_latency, event_latency;

  // Re-clustering worker.
  std::mutex job_mu;
  std::condition_variable job_cv;
  ReclusterJobPtr job;        // owned by the worker while job_running
  bool job_running = false;   // handed to the worker, not yet applied
  bool job_done = false;
  bool worker_stop = false;
  std::thread worker;

  // Shared stats and completion.
  mutable std::mutex stats_mu;
  LiveStats st;
  std::mutex done_mu;
  std::condition_variable done_cv;
  bool done = false;

  std::thread detector_thread;
  bool started = false;
  bool stopped = false;

  Impl(const Skeleton& s, const LiveRunnerOptions& o, std::vector<EventSink*> k)
      : skeleton(s), options(o), sinks(std::move(k)), ring(o.ring_frames, s.joint_count()) {
    inline_frame.rotations.resize(static_cast<std::size_t>(s.joint_count()));
  }

  // FrameSink (receiver thread): frames completed by the decoder go into the ring, or run here
  // when the receiver is caught up and the detector idle (see inline_when_idle). The ring is
  // checked again under detector_mu: the detector thread pops only while holding it, so an
  // empty ring then means every earlier frame is done, and stream order holds.
  void OnFrame(const LiveFrame& frame) override {
    if (options.inline_when_idle && ring.size() == 0 && !receiver->backlog() && detector_mu.try_lock()) {
      std::unique_lock lock(detector_mu, std::adopt_lock);
      if (ring.size() == 0) {
        CopyFrame(frame, current_arrival, &inline_frame);
        inline_count.fetch_add(1, std::memory_order_relaxed);
        if (!failed) HandleFrame(inline_frame);
        if (detector) PollRecluster(false);
        return;
      }
    }
    ring.Push(frame, current_arrival);
  }

  void OnDatagram(std::span<const std::uint8_t> datagram, SteadyTime arrival) {
    current_arrival = arrival;
    decoder->Feed(datagram, *this);
    std::lock_guard lock(decoder_stats_mu);
    decoder_stats = decoder->stats();
  }

  void SignalDone() {
    {
      std::lock_guard lock(done_mu);
      done = true;
    }
    done_cv.notify_all();
  }

  void SetError(const std::string& message) {
    failed = true;
    {
      std::lock_guard lock(stats_mu);
      st.error = message;
    }
    SignalDone();
  }

  DetectorConfig ConfigAt(double f) const {
    DetectorConfig c = options.detector;
    c.fps = f;
    c.recluster_every_s = 0;  // the runner re-clusters off-thread
    return c;
  }

  // --- detector thread ----------------------------------------------------------------------

  void Emit(FrameId current, SteadyTime arrival) {
    std::int64_t onsets = 0, instances = 0, updates = 0;
    int groups_delta = 0, groups_set = -1;
    for (const MotifEvent& e : events) {
      for (EventSink* s : sinks) s->OnEvent(e, fps);
      switch (e.type) {
        case MotifEvent::Type::kOnset:
          ++onsets;
          if (e.new_group) ++groups_delta;
          break;
        case MotifEvent::Type::kInstance:
          ++instances;
          break;
        case MotifEvent::Type::kRetracted:
          break;
        case MotifEvent::Type::kGroupsUpdated:
          ++updates;
          groups_set = e.group;
          groups_delta = 0;
          break;
      }
    }
    const SteadyTime sent = Clock::now();
    std::lock_guard lock(stats_mu);
    if (current >= 0) {
      for (const MotifEvent& e : events) {
        if (e.frame == current && e.type != MotifEvent::Type::kGroupsUpdated) event_latency.Add(sent - arrival);
      }
    }
    st.events += static_cast<std::int64_t>(events.size());
    st.onsets += onsets;
    st.instances += instances;
    st.group_updates += updates;
    if (groups_set >= 0) st.groups = groups_set;
    st.groups += groups_delta;
  }

  bool MakeDetector(double f) {
    auto d = Detector::Create(skeleton, ConfigAt(f));
    if (!d.ok()) {
      SetError("cannot start the detector at " + std::to_string(f) + " fps: " + d.error().ToString());
      return false;
    }
    detector.emplace(std::move(d).value());
    fps = f;
    if (options.recluster_every_s > 0) {
      next_recluster = std::max<FrameId>(1, static_cast<FrameId>(std::llround(options.recluster_every_s * f)));
    }
    std::lock_guard lock(stats_mu);
    st.fps = f;
    st.fps_estimated = fps_estimated;
    return true;
  }

  double EstimateFps() const {
    if (probe.size() < 2) return options.fallback_fps;
    bool sender = true;
    for (std::size_t i = 0; i < probe.size(); ++i) {
      if (probe[i].sender_t < 0 || (i > 0 && probe[i].sender_t < probe[i - 1].sender_t)) sender = false;
    }
    const double n = static_cast<double>(probe.size() - 1);
    double span = sender ? probe.back().sender_t - probe.front().sender_t : 0;
    if (!(span > 0)) span = std::chrono::duration<double>(probe.back().arrival - probe.front().arrival).count();
    if (!(span > 0)) return options.fallback_fps;
    return SnapFps(n / span);
  }

  bool ProbeComplete() const {
    if (probe.size() < 2) return false;
    if (probe.size() >= 4096) return true;
    const bool sender = probe.front().sender_t >= 0 && probe.back().sender_t >= 0;
    const double span = sender ? probe.back().sender_t - probe.front().sender_t
                               : std::chrono::duration<double>(probe.back().arrival - probe.front().arrival).count();
    return span >= options.fps_probe_s;
  }

  // Ends the fps probe: makes the detector and pushes the held frames.
  bool EndProbe() {
    fps_estimated = true;
    if (!MakeDetector(EstimateFps())) return false;
    for (RingFrame& f : probe) PushToDetector(f, /*measure=*/false);
    probe.clear();
    probe.shrink_to_fit();
    return true;
  }

  void PushToDetector(const RingFrame& f, bool measure) {
    const FrameId id = detector->frames();
    events.clear();
    detector->Push(Frame{static_cast<double>(id) / fps, f.rotations}, &events);
    Emit(id, f.arrival);
    MaybeStartRecluster();
    const SteadyTime end = Clock::now();
    std::lock_guard lock(stats_mu);
    ++st.frames;
    st.epsilon = detector->epsilon();
    if (measure) frame_latency.Add(end - f.arrival);
  }

  void HandleFrame(const RingFrame& f) {
    last_frame = Clock::now();
    had_frame = true;
    const std::int64_t seen = frames_seen++;
    const bool limited = options.max_frames > 0;
    if (limited && seen >= options.max_frames) {
      std::lock_guard lock(stats_mu);
      ++st.ignored_after_max;
      return;
    }
    const bool last = limited && seen + 1 >= options.max_frames;
    if (!detector && options.fps > 0 && !MakeDetector(options.fps)) return;
    if (detector) {
      PushToDetector(f, /*measure=*/true);
    } else {
      probe.push_back(f);  // warm-up only: the probe holds about fps_probe_s of frames
      if ((ProbeComplete() || last) && !EndProbe()) return;
    }
    if (last) SignalDone();
  }

  void MaybeStartRecluster() {
    if (next_recluster <= 0 || detector->frames() < next_recluster) return;
    {
      std::lock_guard lock(job_mu);
      if (job_running) return;  // try again next frame; the schedule does not pile up
    }
    const auto every = std::max<FrameId>(1, static_cast<FrameId>(std::llround(options.recluster_every_s * fps)));
    while (next_recluster <= detector->frames()) next_recluster += every;
    ReclusterJobPtr j = detector->PrepareRecluster();
    if (!j) return;
    {
      std::lock_guard lock(job_mu);
      job = std::move(j);
      job_running = true;
      job_done = false;
    }
    job_cv.notify_all();
    std::lock_guard lock(stats_mu);
    st.recluster_running = true;
  }

  // Applies a finished job; with `wait`, first waits for a running one.
  void PollRecluster(bool wait) {
    ReclusterJobPtr finished;
    {
      std::unique_lock lock(job_mu);
      if (!job_running) return;
      if (wait) job_cv.wait(lock, [&] { return job_done; });
      if (!job_done) return;
      finished = std::move(job);
      job_running = false;
      job_done = false;
    }
    events.clear();
    detector->ApplyRecluster(*finished, &events);
    Emit(-1, SteadyTime{});
    std::lock_guard lock(stats_mu);
    st.recluster_running = false;
    st.reclusterings = detector->stats().reclusterings;
  }

  void WorkerLoop() {
    std::unique_lock lock(job_mu);
    while (true) {
      job_cv.wait(lock, [&] { return worker_stop || (job_running && !job_done); });
      if (job_running && !job_done) {
        ReclusterJob* j = job.get();
        lock.unlock();
        if (options.recluster_hook) options.recluster_hook();
        Detector::RunRecluster(j);
        lock.lock();
        job_done = true;
        job_cv.notify_all();
        continue;
      }
      if (worker_stop) return;
    }
  }

  void DetectorLoop() {
    RingFrame f;
    f.rotations.resize(static_cast<std::size_t>(skeleton.joint_count()));
    events.reserve(64);
    while (true) {
      ring.WaitReady(std::chrono::milliseconds(10));
      std::lock_guard lock(detector_mu);
      bool got = false;
      while (ring.Pop(&f, std::chrono::nanoseconds(0))) {
        got = true;
        if (!failed) HandleFrame(f);
        if (detector) PollRecluster(false);
      }
      if (detector) PollRecluster(false);
      if (!got) {
        if (ring.closed()) break;
        if (options.idle_exit_s > 0 && had_frame &&
            std::chrono::duration<double>(Clock::now() - last_frame).count() >= options.idle_exit_s) {
          SignalDone();
        }
      }
    }
    // End of stream (the receiver is stopped: nothing runs inline any more).
    std::lock_guard detector_lock(detector_mu);
    if (failed) return;
    if (!detector) {
      if (probe.empty()) return;  // no frame ever came
      if (!EndProbe()) return;
    }
    PollRecluster(true);
    events.clear();
    detector->Finish(&events);
    Emit(-1, SteadyTime{});
    for (EventSink* s : sinks) s->Flush();
    std::lock_guard lock(stats_mu);
    st.epsilon = detector->epsilon();
  }
};

LiveRunner::LiveRunner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

LiveRunner::~LiveRunner() { Stop(); }

Result<std::unique_ptr<LiveRunner>> LiveRunner::Create(const Skeleton& skeleton,
                                                       const LiveRunnerOptions& options,
                                                       std::vector<EventSink*> sinks) {
  if (options.ring_frames < 1) return InvalidArgument("ring must hold at least 1 frame");
  if (!(options.fps >= 0 && options.fps <= 10000)) return InvalidArgument("fps must be in [0, 10000] (0 = estimate)");
  if (!(options.fallback_fps > 0 && options.fallback_fps <= 10000)) return InvalidArgument("fallback fps must be in (0, 10000]");
  if (!(options.fps_probe_s > 0 && options.fps_probe_s <= 60)) return InvalidArgument("fps probe must be in (0, 60] s");
  if (!(options.recluster_every_s >= 0)) return InvalidArgument("re-clustering interval must be >= 0 s");
  if (!(options.idle_exit_s >= 0)) return InvalidArgument("idle exit must be >= 0 s");
  if (options.max_frames < 0) return InvalidArgument("max frames must be >= 0");
  for (EventSink* s : sinks) MOTIF_CHECK(s != nullptr, "LiveRunner: null sink");
  auto impl = std::make_unique<Impl>(skeleton, options, std::move(sinks));
  // Everything that can fail fails here: the config and the skeleton's weights.
  auto probe = Detector::Create(skeleton, impl->ConfigAt(options.fps > 0 ? options.fps : options.fallback_fps));
  if (!probe.ok()) return probe.error();
  return std::unique_ptr<LiveRunner>(new LiveRunner(std::move(impl)));
}

Status LiveRunner::ListenUdp(const Endpoint& endpoint, std::unique_ptr<FrameDecoder> decoder) {
  Impl& m = *impl_;
  MOTIF_CHECK(!m.started && !m.receiver, "ListenUdp: once, before Start");
  MOTIF_CHECK(decoder != nullptr, "ListenUdp: null decoder");
  if (decoder->skeleton().joint_count() != m.skeleton.joint_count()) {
    return InvalidArgument(std::string("decoder '") + decoder->name() + "' has " +
                           std::to_string(decoder->skeleton().joint_count()) + " joints, the runner " +
                           std::to_string(m.skeleton.joint_count()));
  }
  auto r = UdpReceiver::Bind(endpoint);
  if (!r.ok()) return r.error();
  m.receiver = std::move(r).value();
  m.decoder = std::move(decoder);
  return Status::Ok();
}

std::uint16_t LiveRunner::local_port() const { return impl_->receiver ? impl_->receiver->local_port() : 0; }

std::string LiveRunner::local_address() const {
  return impl_->receiver ? impl_->receiver->local_address() : std::string();
}

void LiveRunner::Offer(const LiveFrame& frame, SteadyTime arrival) { impl_->ring.Push(frame, arrival); }

void LiveRunner::Start() {
  Impl& m = *impl_;
  MOTIF_CHECK(!m.started, "LiveRunner::Start called twice");
  m.started = true;
  m.worker = std::thread([&m] { m.WorkerLoop(); });
  m.detector_thread = std::thread([&m] { m.DetectorLoop(); });
  if (m.receiver) {
    m.receiver->Start([&m](std::span<const std::uint8_t> d, SteadyTime arrival) { m.OnDatagram(d, arrival); });
  }
}

bool LiveRunner::WaitDone(std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->done_mu);
  return impl_->done_cv.wait_for(lock, timeout, [&] { return impl_->done; });
}

void LiveRunner::Stop() {
  Impl& m = *impl_;
  if (m.stopped) return;
  m.stopped = true;
  if (m.receiver) m.receiver->Stop();  // no more frames from the socket
  m.ring.Close();
  if (m.detector_thread.joinable()) m.detector_thread.join();  // drains, finishes, flushes
  {
    std::lock_guard lock(m.job_mu);
    m.worker_stop = true;
  }
  m.job_cv.notify_all();
  if (m.worker.joinable()) m.worker.join();
  m.SignalDone();
}

LiveStats LiveRunner::stats() const {
  const Impl& m = *impl_;
  LiveStats s;
  {
    std::lock_guard lock(m.stats_mu);
    s = m.st;
    s.frame_latency = m.frame_latency.Summary();
    s.event_latency = m.event_latency.Summary();
  }
  if (m.receiver) s.udp = m.receiver->stats();
  {
    std::lock_guard lock(m.decoder_stats_mu);
    s.decoder = m.decoder_stats;
  }
  s.inline_frames = m.inline_count.load(std::memory_order_relaxed);
  s.frames_in = m.ring.pushed() + s.inline_frames;
  s.dropped = m.ring.dropped();
  s.queued = static_cast<std::int64_t>(m.ring.size());
  return s;
}

}  // namespace motif::stream
