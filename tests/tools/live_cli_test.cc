// SPDX-License-Identifier: MIT
// End-to-end loopback tests of `motif replay` -> `motif listen` -> liblo's oscdump, and of
// liblo's oscsendfile -> `motif listen`. Processes are spawned with posix_spawn; every wait is a
// poll() with a deadline, every process is stopped by its pid.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "motif/stream/udp.h"
#include "process.h"

namespace {

using namespace std::chrono_literals;
using motif::testing::NumberAfter;
using motif::testing::Process;

const std::string kMotif = MOTIF_BIN;
const std::string kData = MOTIF_TEST_DATA;
constexpr std::int64_t kTake1 = 506, kTotal = 1052;  // charleston1 + charleston2 frames

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("motif_live_" + std::to_string(getpid()) + "_" + name);
}

// A free UDP port for oscdump (which cannot report an ephemeral one): bind port 0, close.
std::uint16_t FreePort() {
  auto rx = motif::stream::UdpReceiver::Bind(motif::stream::Endpoint{"127.0.0.1", 0});
  return rx.ok() ? (*rx)->local_port() : 0;
}

// Starts `oscdump -L PORT` and waits until it demonstrably receives (it prints nothing when
// it is ready, so probe messages are sent until one shows up).
std::unique_ptr<Process> StartOscdump(std::uint16_t* port) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    *port = FreePort();
    auto p = std::make_unique<Process>(std::vector<std::string>{"oscdump", "-L", std::to_string(*port)});
    if (!p->ok()) return nullptr;
    auto tx = motif::stream::UdpSender::Open(motif::stream::Endpoint{"127.0.0.1", *port});
    if (!tx.ok()) return nullptr;
    // "/probe" ",i" 1
    const std::vector<std::uint8_t> probe = {'/', 'p', 'r', 'o', 'b', 'e', 0, 0, ',', 'i', 0, 0, 0, 0, 0, 1};
    const bool ready = p->ReadUntil(
        [&] {
          (*tx)->Send(probe);
          return p->out().find("/probe") != std::string::npos;
        },
        5s);
    if (ready) return p;
  }
  return nullptr;
}

std::uint16_t ListeningPort(Process& listen) {
  const std::string prefix = "listening on 127.0.0.1:";
  if (!listen.ReadUntil([&] { return NumberAfter(listen.err(), prefix) > 0 && listen.err().find(" (", listen.err().find(prefix)) != std::string::npos; }, 10s)) return 0;
  return static_cast<std::uint16_t>(NumberAfter(listen.err(), prefix));
}

std::vector<nlohmann::json> ReadJsonLines(const std::filesystem::path& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));  // throws if malformed
  return out;
}

struct OscOnset {
  int group = -1;
  std::int64_t frame = -1;
  double t = 0;
};

// oscdump lines: "<timetag> /motif/onset isfffiiii G "motif-G" score t duration occ frame cycle new".
std::vector<OscOnset> ParseOscdumpOnsets(const std::string& text) {
  std::vector<OscOnset> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string tt, addr, types, label;
    OscOnset o;
    double score = 0, duration = 0;
    int occ = 0, cycle = 0, fresh = 0;
    if (!(f >> tt >> addr >> types) || addr != "/motif/onset") continue;
    if (types != "isfffiiii") continue;
    if (f >> o.group >> label >> score >> o.t >> duration >> occ >> o.frame >> cycle >> fresh) out.push_back(o);
  }
  return out;
}

struct ListenRun {
  std::vector<nlohmann::json> events;
  std::vector<OscOnset> osc_onsets;
  std::string listen_err;
  std::int64_t onsets_reported = -1;
};

// Runs oscdump and `motif listen`, calls send(port) to feed it, waits for listen to end (it
// stops at kTotal frames or after 3 s idle) and for oscdump to show every onset listen sent.
void RunListen(const std::function<void(std::uint16_t)>& send, ListenRun* run,
               const std::vector<std::string>& extra = {}) {
  std::uint16_t osc_port = 0;
  auto dump = StartOscdump(&osc_port);
  ASSERT_TRUE(dump) << "oscdump did not start";
  const auto jsonl = TempPath("events.jsonl");
  std::vector<std::string> args = {kMotif, "listen", "--vmc", "127.0.0.1:0", "--osc-out",
                                   "127.0.0.1:" + std::to_string(osc_port), "--jsonl", jsonl.string(),
                                   "--warmup", "4", "--max-frames", std::to_string(kTotal), "--idle-exit", "3"};
  args.insert(args.end(), extra.begin(), extra.end());
  Process listen(args);
  ASSERT_TRUE(listen.ok());
  const std::uint16_t port = ListeningPort(listen);
  ASSERT_NE(port, 0) << listen.err();
  send(port);
  ASSERT_EQ(listen.Wait(20s), 0) << listen.err();
  run->listen_err = listen.err();
  run->onsets_reported = NumberAfter(run->listen_err, "events: ");
  ASSERT_GE(run->onsets_reported, 0) << run->listen_err;
  const auto count = [&] { return static_cast<std::int64_t>(ParseOscdumpOnsets(dump->out()).size()); };
  dump->ReadUntil([&] { return count() >= run->onsets_reported; }, 5s);
  run->osc_onsets = ParseOscdumpOnsets(dump->out());
  kill(dump->pid(), SIGTERM);
  dump->Wait(5s);
  run->events = ReadJsonLines(jsonl);
  std::filesystem::remove(jsonl);
}

// What we can honestly claim for charleston1 + charleston2 under default settings: while take 2
// plays, the listener fires an onset (take 2 repeats its own basic step; whether it also
// matches take 1 depends on the arm poses, a known open point). So: at least one onset whose
// frame lies in take 2 and whose current occurrence starts in take 2, received by oscdump.
void ExpectOnsetInTake2(const ListenRun& run) {
  EXPECT_NE(run.listen_err.find("motif listen: 1052 frames"), std::string::npos) << run.listen_err;
  EXPECT_NE(run.listen_err.find(" 0 dropped"), std::string::npos) << run.listen_err;
  bool json_onset = false;
  for (const auto& e : run.events) {
    if (e["type"] == "onset" && e["frame"].get<std::int64_t>() >= kTake1 &&
        e["start"].get<std::int64_t>() >= kTake1 && e["frame"].get<std::int64_t>() < kTotal) {
      json_onset = true;
    }
  }
  EXPECT_TRUE(json_onset) << "no onset in take 2 in the JSON lines";
  EXPECT_EQ(static_cast<std::int64_t>(run.osc_onsets.size()), run.onsets_reported);
  bool osc_onset = false;
  for (const OscOnset& o : run.osc_onsets) {
    osc_onset |= o.frame >= kTake1 && o.frame < kTotal && o.group >= 0 &&
                 std::abs(o.t - static_cast<double>(o.frame) / 120.0) < 1e-3;
  }
  EXPECT_TRUE(osc_onset) << "oscdump saw no /motif/onset in take 2";
}

TEST(LiveCli, ReplayIntoListenGivesAnOnsetInTake2AtOscdump) {
  ListenRun run;
  RunListen(
      [](std::uint16_t port) {
        Process replay({kMotif, "replay", kData + "/charleston1.amc", kData + "/charleston2.amc", "--to",
                        "127.0.0.1:" + std::to_string(port), "--format", "vmc", "--speed", "20"});
        ASSERT_EQ(replay.Wait(20s), 0) << replay.err();
        EXPECT_NE(replay.err().find("sent 1052 frames"), std::string::npos) << replay.err();
      },
      &run);
  ExpectOnsetInTake2(run);
}

// A VMC capture written in oscdump/oscsendfile text by our encoder, replayed by liblo's
// oscsendfile as bare messages (one datagram per message; /VMC/Ext/OK ends a frame).
TEST(LiveCli, OscsendfileOfARecordedCaptureGivesTheSameOnset) {
  const auto capture = TempPath("capture.txt");
  Process rec({kMotif, "replay", kData + "/charleston1.amc", kData + "/charleston2.amc", "--format", "vmc",
               "--osc-file", capture.string()});
  ASSERT_EQ(rec.Wait(20s), 0) << rec.err();
  ListenRun run;
  RunListen(
      [&](std::uint16_t port) {
        Process send({"oscsendfile", "127.0.0.1", std::to_string(port), capture.string(), "10"});
        ASSERT_EQ(send.Wait(25s), 0) << send.err();
      },
      &run);
  std::filesystem::remove(capture);
  ExpectOnsetInTake2(run);
}

TEST(LiveCli, SigintEndsListenCleanlyWithASummary) {
  const auto jsonl = TempPath("sigint.jsonl");
  Process listen({kMotif, "listen", "--vmc", "127.0.0.1:0", "--jsonl", jsonl.string(), "--warmup", "2"});
  ASSERT_TRUE(listen.ok());
  const std::uint16_t port = ListeningPort(listen);
  ASSERT_NE(port, 0) << listen.err();
  Process replay({kMotif, "replay", kData + "/charleston1.amc", "--to", "127.0.0.1:" + std::to_string(port),
                  "--format", "vmc", "--speed", "0"});
  ASSERT_EQ(replay.Wait(20s), 0) << replay.err();
  kill(listen.pid(), SIGINT);
  ASSERT_EQ(listen.Wait(10s), 0) << listen.err();
  EXPECT_NE(listen.err().find("interrupted"), std::string::npos) << listen.err();
  EXPECT_GT(NumberAfter(listen.err(), "interrupted, stopping\nmotif listen: "), 0) << listen.err();  // frames
  EXPECT_NE(listen.err().find("latency datagram in -> event out"), std::string::npos);
  EXPECT_NO_THROW(ReadJsonLines(jsonl));  // every line whole: flushed per event
  std::filesystem::remove(jsonl);
}

TEST(LiveCli, SigtermToo) {
  Process listen({kMotif, "listen", "--vmc", "127.0.0.1:0"});
  ASSERT_NE(ListeningPort(listen), 0) << listen.err();
  kill(listen.pid(), SIGTERM);
  ASSERT_EQ(listen.Wait(10s), 0) << listen.err();
  EXPECT_NE(listen.err().find("terminated"), std::string::npos) << listen.err();
  EXPECT_NE(listen.err().find("motif listen: 0 frames"), std::string::npos) << listen.err();
}

}  // namespace

namespace {

// BVH text (Axis-Neuron style, one frame per datagram): the skeleton comes from the file replay
// writes, and so does the frame rate (lines carry no time stamps).
TEST(LiveCli, BvhTextReplayIntoListen) {
  const auto skeleton = TempPath("skeleton.bvh");
  const auto jsonl = TempPath("bvh.jsonl");
  Process write({kMotif, "replay", kData + "/131_02.bvh", "--format", "bvh-text", "--to", "127.0.0.1:9",
                 "--max-frames", "1", "--skeleton-out", skeleton.string()});
  ASSERT_EQ(write.Wait(20s), 0) << write.err();
  Process listen({kMotif, "listen", "--bvh-udp", "127.0.0.1:0", "--skeleton", skeleton.string(), "--jsonl",
                  jsonl.string(), "--warmup", "4", "--max-frames", "1247", "--idle-exit", "3"});
  const std::uint16_t port = ListeningPort(listen);
  ASSERT_NE(port, 0) << listen.err();
  Process replay({kMotif, "replay", kData + "/131_02.bvh", "--format", "bvh-text", "--to",
                  "127.0.0.1:" + std::to_string(port), "--speed", "20"});
  ASSERT_EQ(replay.Wait(20s), 0) << replay.err();
  ASSERT_EQ(listen.Wait(20s), 0) << listen.err();
  EXPECT_NE(listen.err().find("motif listen: 1247 frames"), std::string::npos) << listen.err();
  EXPECT_NE(listen.err().find("(120 fps)"), std::string::npos) << listen.err();  // from Frame Time
  int onsets = 0;
  for (const auto& e : ReadJsonLines(jsonl)) onsets += e["type"] == "onset";
  EXPECT_GT(onsets, 0);  // the sample walks: its steps recur
  std::filesystem::remove(skeleton);
  std::filesystem::remove(jsonl);
}

}  // namespace
