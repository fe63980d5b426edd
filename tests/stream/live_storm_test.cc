// SPDX-License-Identifier: MIT
// The live runner over real UDP with the VMC decoder: a clean feed, and a storm of 100,000
// malformed datagrams interleaved with it. Loopback, ephemeral ports, bounded waits.
#include <cmath>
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

// Malformed datagrams of several kinds; none of them is valid VMC.
class Storm {
 public:
  explicit Storm(std::vector<std::uint8_t> valid) : valid_(std::move(valid)), rng_(42) {}
  const std::vector<std::uint8_t>& Next() {
    out_.clear();
    int kind = static_cast<int>(n_ % 6);
    if (kind == 5 && (n_ / 6) % 10 != 0) kind = 0;  // 60 KB datagrams: one in 60
    ++n_;
    std::uniform_int_distribution<int> byte(0, 255);
    switch (kind) {
      case 0: {  // random bytes, never starting like a message ('/') or a bundle ('#')
        const std::size_t len = std::uniform_int_distribution<std::size_t>(1, 300)(rng_);
        for (std::size_t i = 0; i < len; ++i) out_.push_back(static_cast<std::uint8_t>(byte(rng_)));
        if (out_[0] == '/' || out_[0] == '#') out_[0] = 0x7f;
        break;
      }
      case 1: {  // a real frame bundle cut short (never on a 4-byte boundary)
        std::size_t len = std::uniform_int_distribution<std::size_t>(1, valid_.size() - 1)(rng_);
        if (len % 4 == 0) --len;
        out_.assign(valid_.begin(), valid_.begin() + static_cast<std::ptrdiff_t>(len));
        break;
      }
      case 2: {  // wrong type tags: ints where VMC sends floats
        osc::Writer w(&out_);
        w.BeginMessage("/VMC/Ext/Bone/Pos").String("Hips");
        for (int i = 0; i < 7; ++i) w.Int(i);
        w.EndMessage();
        break;
      }
      case 3: {  // too few arguments
        osc::Writer(&out_).BeginMessage("/VMC/Ext/Root/Pos").String("root").Float(1).Float(2).EndMessage();
        break;
      }
      case 4: {  // absurd element size inside a bundle
        osc::Writer(&out_).BeginBundle(1).BeginMessage("/VMC/Ext/T").Float(1).EndMessage().EndBundle();
        out_[16] = 0x7f;  // the element's int32 size -> ~2 GB
        out_[17] = 0xff;
        break;
      }
      case 5: {  // a huge datagram: a bundle header then 60 KB of garbage
        osc::Writer(&out_).BeginBundle(1).EndBundle();
        for (int i = 0; i < 60000; ++i) out_.push_back(static_cast<std::uint8_t>(byte(rng_)));
        break;
      }
    }
    return out_;
  }

 private:
  std::vector<std::uint8_t> valid_, out_;
  std::mt19937 rng_;
  std::int64_t n_ = 0;
};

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

TEST(LiveVmc, StormOfMalformedDatagramsIsCountedAndTheMotifStillFound) {
  constexpr std::int64_t kStorm = 100000;
  const std::vector<Clip> takes = Takes();
  auto enc = VmcEncoder::Create(takes[0].skeleton);
  ASSERT_TRUE(enc.ok());
  Collector c;
  auto runner = StartVmcRunner(&c);
  const std::uint16_t port = runner->local_port();
  auto tx = UdpSender::Open(Endpoint{"127.0.0.1", port});
  ASSERT_TRUE(tx.ok());
  std::vector<std::uint8_t> d;
  enc->EncodeFrame(takes[0], 0, 0, &d);
  Storm storm(d);
  std::int64_t k = 0, bad_sent = 0, sent = 0;
  for (const Clip& clip : takes) {
    for (std::size_t f = 0; f < clip.frame_count(); ++f, ++k) {
      enc->EncodeFrame(clip, f, static_cast<double>(k) / 120, &d);
      ASSERT_TRUE((*tx)->Send(d));
      ++sent;
      const std::int64_t until = (k + 1) * kStorm / kTotal;  // ~95 bad datagrams per frame
      for (; bad_sent < until; ++bad_sent, ++sent) ASSERT_TRUE((*tx)->Send(storm.Next()));
      ASSERT_TRUE(WaitFor([&] { return runner->stats().udp.datagrams >= sent - 2000 ||
                                       runner->stats().udp.datagrams + KernelDrops(port) >= sent - 500; }, 10s))
          << "receiver stalled at " << runner->stats().udp.datagrams << " of " << sent;
    }
  }
  ASSERT_EQ(bad_sent, kStorm);
  ASSERT_TRUE(WaitFor([&] { return runner->stats().udp.datagrams + KernelDrops(port) >= sent; }, 10s));
  const std::int64_t drops = KernelDrops(port);
  runner->Stop();
  const LiveStats s = runner->stats();
  std::printf("storm: %lld datagrams received, %lld bad, %lld kernel drops, %lld frames, %lld onsets\n",
              static_cast<long long>(s.udp.datagrams), static_cast<long long>(s.decoder.bad_packets),
              static_cast<long long>(drops), static_cast<long long>(s.frames), static_cast<long long>(s.onsets));
  EXPECT_GE(s.decoder.bad_packets, kStorm - drops);
  EXPECT_LE(s.decoder.bad_packets, kStorm);
  EXPECT_GE(s.frames, kTotal - drops);
  EXPECT_EQ(s.dropped, 0);
  EXPECT_TRUE(c.OnsetInTake2());
}

}  // namespace
}  // namespace motif::stream
