// SPDX-License-Identifier: MIT
// The live runner over real UDP with the VMC decoder: a clean feed, and a storm of junk
// datagrams of every kind interleaved with it (20,000 in ctest; MOTIF_STORM_JUNK=100000 for the
// README's run). Loopback, ephemeral ports, bounded waits.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "motif/stream/live_runner.h"
#include "motif/stream/motion_file.h"
#include "motif/stream/osc.h"
#include "motif/stream/vmc.h"
#include "support/test_data.h"

namespace motif::stream {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kTake1 = 506, kTotal = 1052;

std::vector<Clip> Takes() {
  std::vector<Clip> out;
  for (const char* name : {"/charleston1.amc", "/charleston2.amc"}) {
    auto c = ReadMotionFile(motif::testing::TestDataDir() + name);
    MOTIF_CHECK(c.ok(), "tests/data charleston");
    out.push_back(std::move(c).value());
  }
  return out;
}

// Datagrams the kernel dropped on our socket (last column of /proc/net/udp), or 0.
std::int64_t KernelDrops(std::uint16_t port) {
  std::ifstream in("/proc/net/udp");
  std::string line;
  char want[8];
  std::snprintf(want, sizeof want, ":%04X", port);
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string sl, local, tok, last;
    if (!(f >> sl >> local)) continue;
    if (local.size() < 5 || local.substr(local.size() - 5) != want) continue;
    while (f >> tok) last = tok;
    return std::stoll(last);
  }
  return 0;
}

// Polls `pred` with a deadline (the work happens on other threads).
template <typename Pred>
bool WaitFor(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(200us);
  }
  return true;
}

struct Collector {
  std::vector<MotifEvent> events;
  CallbackSink sink{[this](const MotifEvent& e, double) { events.push_back(e); }};
  bool OnsetInTake2() const {
    for (const MotifEvent& e : events) {
      if (e.type == MotifEvent::Type::kOnset && e.frame >= kTake1 && e.start >= kTake1 && e.frame < kTotal) return true;
    }
    return false;
  }
};

std::unique_ptr<LiveRunner> StartVmcRunner(Collector* c, bool inline_when_idle = true) {
  LiveRunnerOptions o;
  o.detector = DefaultDetectorConfig(120);
  o.detector.warmup_s = 4;
  o.ring_frames = 8192;
  o.inline_when_idle = inline_when_idle;
  auto r = LiveRunner::Create(VmcHumanoidSkeleton(), o, {&c->sink});
  MOTIF_CHECK(r.ok(), "runner");
  auto st = (*r)->ListenUdp(Endpoint{"127.0.0.1", 0}, MakeVmcDecoder());
  MOTIF_CHECK(st.ok(), "bind");
  (*r)->Start();
  return std::move(r).value();
}

bool SameEvent(const MotifEvent& a, const MotifEvent& b) {
  return a.type == b.type && a.frame == b.frame && a.group == b.group && a.start == b.start &&
         a.end == b.end && a.match_start == b.match_start && a.match_end == b.match_end &&
         a.instance == b.instance && a.cycle == b.cycle && a.new_group == b.new_group;
}

// Sends both takes over UDP in bursts of `burst` frames: a burst's first frame alone, once the
// runner has pushed every frame so far, then the rest at once. Burst 1 keeps the receiver caught
// up at every datagram; in longer bursts the rest pile up in the socket and queue in the ring.
Collector RunOverUdp(bool inline_when_idle, std::int64_t burst, LiveStats* stats) {
  const std::vector<Clip> takes = Takes();
  auto enc = VmcEncoder::Create(takes[0].skeleton);
  MOTIF_CHECK(enc.ok(), "encoder");
  Collector c;
  auto runner = StartVmcRunner(&c, inline_when_idle);
  auto tx = UdpSender::Open(Endpoint{"127.0.0.1", runner->local_port()});
  MOTIF_CHECK(tx.ok(), "sender");
  auto caught_up = [&](std::int64_t n) {  // received, and pushed unless the fps probe holds them
    const LiveStats s = runner->stats();
    return s.frames_in >= n && s.queued == 0 && (s.fps == 0 || s.frames == s.frames_in);
  };
  std::vector<std::uint8_t> d;
  std::int64_t k = 0;
  for (const Clip& clip : takes) {
    for (std::size_t f = 0; f < clip.frame_count(); ++f, ++k) {
      enc->EncodeFrame(clip, f, static_cast<double>(k) / 120, &d);
      (*tx)->Send(d);
      // Wait after a burst's first frame (sent alone) and after its last.
      if (k % burst == 0 || (k + 1) % burst == 0) MOTIF_CHECK(WaitFor([&] { return caught_up(k + 1); }, 10s), "receiver stalled");
    }
  }
  MOTIF_CHECK(WaitFor([&] { return caught_up(kTotal); }, 10s), "frames missing");
  runner->Stop();
  *stats = runner->stats();
  return c;
}

// Frames run on the receiver thread when it is caught up, queued when not; the events are the
// same either way and in stream order.
TEST(LiveVmc, InlineAndQueuedFramesGiveTheSameEvents) {
  LiveStats queued_stats, lockstep_stats, mixed_stats;
  const Collector queued = RunOverUdp(/*inline_when_idle=*/false, 50, &queued_stats);
  const Collector lockstep = RunOverUdp(true, 1, &lockstep_stats);
  const Collector mixed = RunOverUdp(true, 50, &mixed_stats);
  std::printf("inline frames: %lld lockstep, %lld mixed, of %lld\n", static_cast<long long>(lockstep_stats.inline_frames),
              static_cast<long long>(mixed_stats.inline_frames), static_cast<long long>(kTotal));
  for (const LiveStats* s : {&queued_stats, &lockstep_stats, &mixed_stats}) {
    EXPECT_EQ(s->frames, kTotal);
    EXPECT_EQ(s->dropped, 0);
  }
  EXPECT_EQ(queued_stats.inline_frames, 0);
  // Lockstep: nearly every frame runs inline (the detector thread holds the detector for its
  // periodic poll now and then). Mixed: a burst's first frame runs inline, most of the rest queue.
  EXPECT_GT(lockstep_stats.inline_frames, kTotal / 2);
  EXPECT_GT(mixed_stats.inline_frames, 0);
  EXPECT_LT(mixed_stats.inline_frames, kTotal / 2);
  ASSERT_FALSE(queued.events.empty());
  EXPECT_TRUE(queued.OnsetInTake2());
  for (const Collector* c : {&lockstep, &mixed}) {
    ASSERT_EQ(c->events.size(), queued.events.size());
    for (std::size_t i = 0; i < queued.events.size(); ++i) EXPECT_TRUE(SameEvent(c->events[i], queued.events[i])) << i;
  }
}

TEST(LiveVmc, ReplayOverUdpFindsAnOnsetInTake2) {
  LiveStats s;
  const Collector c = RunOverUdp(/*inline_when_idle=*/true, /*burst=*/50, &s);
  EXPECT_EQ(s.frames, kTotal);
  EXPECT_EQ(s.decoder.bad_packets, 0);
  EXPECT_EQ(s.fps, 120);  // from /VMC/Ext/T
  EXPECT_TRUE(c.OnsetInTake2());
}

// Junk datagrams of every kind the issue lists, each with the counter it must land in.
class Junk {
 public:
  enum Counter { kBad, kIgnored, kDuplicate, kReordered };
  struct Datagram {
    const std::vector<std::uint8_t>* bytes;
    Counter counter;
  };
  static constexpr int kKinds = 14;

  // `frame` = the valid frame datagrams sent so far (the last one is frame.back()).
  Datagram Next(const std::vector<std::vector<std::uint8_t>>& frames, double t) {
    out_.clear();
    const int kind = NextKind(frames.size());
    std::uniform_int_distribution<int> byte(0, 255);
    const std::vector<std::uint8_t>& last = frames.back();
    auto bone = [&](float px, float qx, float qw) {  // a bundle that would be a frame, stamped t + half a step
      osc::Writer w(&out_);
      w.BeginBundle(1).BeginMessage("/VMC/Ext/Bone/Pos").String("Hips").Float(px).Float(1).Float(0);
      w.Float(qx).Float(0).Float(0).Float(qw).EndMessage();
      w.BeginMessage("/VMC/Ext/T").Float(static_cast<float>(t + 0.5 / 120)).EndMessage().EndBundle();
    };
    switch (kind) {
      case 0: {  // random bytes, never starting like a message ('/') or a bundle ('#')
        const std::size_t len = std::uniform_int_distribution<std::size_t>(1, 300)(rng_);
        for (std::size_t i = 0; i < len; ++i) out_.push_back(static_cast<std::uint8_t>(byte(rng_)));
        if (out_[0] == '/' || out_[0] == '#') out_[0] = 0x7f;
        break;
      }
      case 1: {  // a real frame bundle cut short (never on a 4-byte boundary)
        std::size_t len = std::uniform_int_distribution<std::size_t>(1, last.size() - 1)(rng_);
        if (len % 4 == 0) --len;
        out_.assign(last.begin(), last.begin() + static_cast<std::ptrdiff_t>(len));
        break;
      }
      case 2: {  // wrong type tags: ints where VMC sends floats
        osc::Writer w(&out_);
        w.BeginBundle(1).BeginMessage("/VMC/Ext/Bone/Pos").String("Hips");
        for (int i = 0; i < 7; ++i) w.Int(i);
        w.EndMessage().EndBundle();
        break;
      }
      case 3:  // too few arguments
        osc::Writer(&out_).BeginMessage("/VMC/Ext/Root/Pos").String("root").Float(1).Float(2).EndMessage();
        break;
      case 4:  // oversized: an element claiming ~2 GB inside a bundle
        osc::Writer(&out_).BeginBundle(1).BeginMessage("/VMC/Ext/T").Float(1).EndMessage().EndBundle();
        out_[16] = 0x7f;
        out_[17] = 0xff;
        break;
      case 5:  // oversized: a bundle header then 60 KB of garbage
        osc::Writer(&out_).BeginBundle(1).EndBundle();
        for (int i = 0; i < 60000; ++i) out_.push_back(static_cast<std::uint8_t>(byte(rng_)));
        break;
      case 6:  // oversized: a type tag string of 4,000 floats and no data for them
        osc::Writer(&out_).BeginMessage("/VMC/Ext/Bone/Pos").EndMessage();
        out_.resize(20);  // "/VMC/Ext/Bone/Pos\0\0\0" then the tags
        out_.push_back(',');
        out_.insert(out_.end(), 4000, 'f');
        out_.resize((out_.size() + 4) / 4 * 4, 0);
        break;
      case 7:
        bone(0, std::nanf(""), 1);  // NaN
        break;
      case 8:
        bone(std::numeric_limits<float>::infinity(), 0, 1);  // inf
        break;
      case 9:  // huge: a position of 1e30 m, or a quaternion whose norm overflows
        if (rng_() % 2) {
          bone(1e30f, 0, 1);
        } else {
          bone(0, 3e38f, 3e38f);
        }
        break;
      case 10: {  // bundles nested 9 to 40 deep around a valid bone message
        osc::Writer(&out_).BeginMessage("/VMC/Ext/Bone/Pos").String("Hips").Float(0).Float(1).Float(0)
            .Float(0).Float(0).Float(0).Float(1).EndMessage();
        const int depth = std::uniform_int_distribution<int>(osc::kMaxBundleDepth + 1, 40)(rng_);
        for (int d = 0; d < depth; ++d) {
          std::vector<std::uint8_t> outer = {'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
          const auto n = static_cast<std::uint32_t>(out_.size());
          for (int sh = 24; sh >= 0; sh -= 8) outer.push_back(static_cast<std::uint8_t>(n >> sh));
          outer.insert(outer.end(), out_.begin(), out_.end());
          out_.swap(outer);
        }
        break;
      }
      case 11:  // well-formed, unknown address: ignored, not bad
        osc::Writer(&out_).BeginMessage("/VMC/Ext/Blend/Val").String("Joy").Float(1).EndMessage();
        return {&out_, kIgnored};
      case 12:  // the last frame again: same time stamp
        return {&last, kDuplicate};
      case 13:  // a frame from two steps back: an older time stamp
        return {&frames[frames.size() - 3], kReordered};
    }
    return {&out_, kBad};
  }

 private:
  int NextKind(std::size_t frames_sent) {
    for (;;) {
      int kind = static_cast<int>(n_++ % kKinds);
      if (kind == 5 && (n_ / kKinds) % 10 != 0) kind = 0;  // 60 KB datagrams: one in 140
      if (kind == 13 && frames_sent < 3) continue;
      return kind;
    }
  }

  std::vector<std::uint8_t> out_;
  std::mt19937 rng_{42};
  std::int64_t n_ = 0;
};

struct StormRun {
  Collector collector;
  LiveStats stats;
  std::int64_t junk[4] = {0, 0, 0, 0};  // sent, per Junk::Counter
  std::int64_t kernel_drops = 0;
  double seconds = 0;
};

// Both takes as VMC frames at 120 Hz stream time with `junk` junk datagrams spread between them,
// at most 20,000 junk datagrams/s. Flow control (at most 256 datagrams or 1 MB in flight, from the
// receiver's own counters) keeps the socket buffer from overflowing, so no valid frame is lost.
void RunStorm(std::int64_t junk, StormRun* run) {
  const std::vector<Clip> takes = Takes();
  auto enc = VmcEncoder::Create(takes[0].skeleton);
  MOTIF_CHECK(enc.ok(), "encoder");
  auto runner = StartVmcRunner(&run->collector);
  const std::uint16_t port = runner->local_port();
  auto tx = UdpSender::Open(Endpoint{"127.0.0.1", port});
  MOTIF_CHECK(tx.ok(), "sender");
  std::int64_t sent = 0, sent_bytes = 0;
  auto send = [&](const std::vector<std::uint8_t>& d) {
    MOTIF_CHECK((*tx)->Send(d), "send");
    ++sent;
    sent_bytes += static_cast<std::int64_t>(d.size());
    if (sent % 64 != 0) return;
    const bool in_time = WaitFor([&] {
      const UdpReceiverStats u = runner->stats().udp;
      return sent - u.datagrams <= 256 && sent_bytes - u.bytes <= (1 << 20);
    }, 10s);
    MOTIF_CHECK(in_time, "receiver stalled");
  };
  Junk gen;
  std::vector<std::vector<std::uint8_t>> frames;
  const auto start = std::chrono::steady_clock::now();
  std::int64_t k = 0, junk_sent = 0;
  for (const Clip& clip : takes) {
    for (std::size_t f = 0; f < clip.frame_count(); ++f, ++k) {
      const double t = static_cast<double>(k) / 120;
      frames.emplace_back();
      enc->EncodeFrame(clip, f, t, &frames.back());
      send(frames.back());
      for (const std::int64_t until = (k + 1) * junk / kTotal; junk_sent < until; ++junk_sent) {
        // Rate cap, not synchronisation: nothing depends on the timing.
        std::this_thread::sleep_until(start + std::chrono::microseconds(junk_sent * 50));
        const Junk::Datagram d = gen.Next(frames, t);
        send(*d.bytes);
        ++run->junk[d.counter];
      }
    }
  }
  MOTIF_CHECK(WaitFor([&] {
    const LiveStats s = runner->stats();
    return s.udp.datagrams + s.udp.truncated >= sent && s.queued == 0 && s.frames == s.frames_in;
  }, 20s), "datagrams missing");
  run->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run->kernel_drops = KernelDrops(port);
  runner->Stop();
  run->stats = runner->stats();
}

std::int64_t StormSize() {
  const char* env = std::getenv("MOTIF_STORM_JUNK");  // the README's run: 100000
  return env != nullptr ? std::atoll(env) : 20000;
}

// A valid feed mixed with junk of every kind: no valid frame lost, each junk datagram in its
// own counter, and the very events of the clean feed.
TEST(LiveVmc, StormOfJunkLosesNoFrameCountsEveryPacketAndChangesNoEvent) {
  StormRun clean, storm;
  RunStorm(0, &clean);
  const std::int64_t junk = StormSize();
  RunStorm(junk, &storm);
  const LiveStats& c = clean.stats;
  const LiveStats& s = storm.stats;
  std::printf("storm: %lld junk datagrams in %.2f s (%.0f/s; bad %lld, ignored %lld, duplicate %lld, "
              "reordered %lld), %lld frames, %lld events, kernel drops %lld\n",
              static_cast<long long>(junk), storm.seconds, static_cast<double>(junk) / storm.seconds,
              static_cast<long long>(storm.junk[Junk::kBad]), static_cast<long long>(storm.junk[Junk::kIgnored]),
              static_cast<long long>(storm.junk[Junk::kDuplicate]), static_cast<long long>(storm.junk[Junk::kReordered]),
              static_cast<long long>(s.frames), static_cast<long long>(storm.collector.events.size()),
              static_cast<long long>(storm.kernel_drops));
  EXPECT_EQ(storm.junk[0] + storm.junk[1] + storm.junk[2] + storm.junk[3], junk);
  for (int counter = 0; counter < 4; ++counter) EXPECT_GT(storm.junk[counter], 0) << counter;
  // Nothing lost on the way, nothing lost in the runner.
  EXPECT_EQ(storm.kernel_drops, 0);
  EXPECT_EQ(s.udp.truncated, 0);
  EXPECT_EQ(s.udp.datagrams, kTotal + junk);
  EXPECT_EQ(s.frames, kTotal);
  EXPECT_EQ(s.dropped, 0);
  // Every junk datagram in its counter.
  EXPECT_EQ(c.decoder.bad_packets, 0);
  EXPECT_EQ(s.decoder.bad_packets, storm.junk[Junk::kBad]);
  EXPECT_EQ(s.decoder.ignored_messages, c.decoder.ignored_messages + storm.junk[Junk::kIgnored]);
  EXPECT_EQ(s.decoder.duplicates, c.decoder.duplicates + storm.junk[Junk::kDuplicate]);
  EXPECT_EQ(s.decoder.reordered, c.decoder.reordered + storm.junk[Junk::kReordered]);
  EXPECT_EQ(s.decoder.gaps, c.decoder.gaps);
  EXPECT_EQ(s.decoder.frames, kTotal);
  EXPECT_EQ(s.fps, 120);
  // The same events, in the same order.
  ASSERT_FALSE(clean.collector.events.empty());
  EXPECT_TRUE(clean.collector.OnsetInTake2());
  ASSERT_EQ(storm.collector.events.size(), clean.collector.events.size());
  for (std::size_t i = 0; i < clean.collector.events.size(); ++i) {
    EXPECT_TRUE(SameEvent(storm.collector.events[i], clean.collector.events[i])) << i;
  }
}

}  // namespace
}  // namespace motif::stream
