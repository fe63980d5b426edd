// SPDX-License-Identifier: MIT
// The `motif` binary under faults and hostile input (issue 15): `mine` killed at random
// moments, SIGINT/SIGTERM exit codes, names and paths that are not UTF-8 through info, mine and
// listen, and hostile BVH/ASF files generated here. Loopback only; every wait has a deadline.
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "motif/stream/osc.h"
#include "motif/stream/udp.h"
#include "process.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using motif::testing::NumberAfter;
using motif::testing::Process;
using motif::testing::ReadFile;
using motif::testing::TempDir;
using motif::testing::WriteFile;

const std::string kMotif = MOTIF_BIN;
const std::string kData = MOTIF_TEST_DATA;

// True once the process has a handler for `sig` (the SigCgt mask of /proc/PID/status).
bool CatchesSignal(pid_t pid, int sig) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("SigCgt:", 0) == 0) return ((std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1) != 0;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Outputs survive faults

std::vector<std::string> MineArgs(const fs::path& json, const fs::path& events, int copies) {
  std::vector<std::string> a = {kMotif, "mine"};
  for (int i = 0; i < copies; ++i) {
    a.push_back(kData + "/charleston1.amc");
    a.push_back(kData + "/charleston2.amc");
  }
  for (const std::string& s : {std::string("--json"), json.string(), std::string("--events"), events.string()}) a.push_back(s);
  return a;
}

std::size_t EventLines(const std::string& text) {
  std::size_t n = 0;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    EXPECT_TRUE(nlohmann::json::parse(line).is_object());  // throws if a line is cut
    ++n;
  }
  return n;
}

// SIGKILL lands anywhere, the write included: each output is then absent, the old one, or
// complete (a truncated file would fail to parse or have fewer event lines).
TEST(MineFaults, SigkillAtRandomMomentsLeavesOldOrCompleteOutputs) {
  TempDir dir("kill");
  const fs::path json = dir.path / "out.json", events = dir.path / "events.jsonl";
  const auto args = MineArgs(json, events, 2);
  const auto t0 = std::chrono::steady_clock::now();
  Process full(args);
  ASSERT_EQ(full.Wait(60s), 0) << full.err();
  const auto run_time = std::chrono::steady_clock::now() - t0;
  const std::string complete_json = ReadFile(json);
  const std::size_t complete_events = EventLines(ReadFile(events));
  ASSERT_GT(complete_events, 0u);
  const std::string kOld = "{\"old\": true}\n";
  std::mt19937 rng(15);
  // Kill times spread over the whole run, a little past its usual end.
  std::uniform_int_distribution<long long> delay_us(0, std::chrono::duration_cast<std::chrono::microseconds>(run_time).count() * 11 / 10);
  int absent = 0, old = 0, whole = 0;
  for (int run = 0; run < 30; ++run) {
    SCOPED_TRACE(run);
    const bool had_old = run % 2 == 0;
    for (const auto& p : {json, events}) {
      if (had_old) {
        WriteFile(p, kOld);
      } else {
        fs::remove(p);
      }
    }
    Process p(args);
    ASSERT_TRUE(p.ok());
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));  // the random moment
    kill(p.pid(), SIGKILL);
    p.Wait(30s);
    if (!fs::exists(json)) {
      EXPECT_FALSE(had_old);
      ++absent;
    } else if (const std::string now = ReadFile(json); now == kOld) {
      EXPECT_TRUE(had_old);
      ++old;
    } else {
      const auto j = nlohmann::json::parse(now);         // throws if truncated
      EXPECT_EQ(j["format"], "motifstream.mine/2");
      EXPECT_EQ(j["groups"], nlohmann::json::parse(complete_json)["groups"]);
      ++whole;
    }
    if (fs::exists(events)) {
      const std::string text = ReadFile(events);
      if (text != kOld) {
        EXPECT_EQ(EventLines(text), complete_events);
      }
    }
    // SIGKILL may leave a temporary file (never the output itself): clear them for the next run.
    for (const std::string& name : dir.Names()) {
      if (name.find(".tmp.") != std::string::npos) fs::remove(dir.path / name);
    }
  }
  std::printf("30 SIGKILLs: json absent %d, old %d, complete %d\n", absent, old, whole);
}

TEST(MineFaults, SigintAndSigtermExit130And143WithoutOutput) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    TempDir dir("signal" + std::to_string(sig));
    const fs::path json = dir.path / "out.json", events = dir.path / "events.jsonl";
    Process p(MineArgs(json, events, 40));  // ~42,000 frames: still mining when the signal comes
    ASSERT_TRUE(p.ok());
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (!CatchesSignal(p.pid(), sig) && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
    kill(p.pid(), sig);
    const int code = p.Wait(60s);
    EXPECT_FALSE(p.signaled()) << "died of the signal instead of exiting";
    EXPECT_EQ(code, 128 + sig) << p.err();
    EXPECT_EQ(p.out(), "");
    EXPECT_TRUE(dir.Names().empty()) << dir.Names().front();  // no output, no temporary file
  }
}

// ---------------------------------------------------------------------------------------------
// Text that is not UTF-8

// 131_02.bvh with Windows-1252 joint names ("Spine\xE9" takes lowerback's place, and LeftCollar
// is renamed so that the generic rig, which matches "*spine*", weights it).
std::string Latin1Bvh() {
  std::string text = ReadFile(kData + "/131_02.bvh");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"JOINT lowerback", "JOINT Spine\xE9"},
                                 {"JOINT LeftCollar", "JOINT LeftCollar\xE9"}}) {
    const std::size_t at = text.find(from);
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

TEST(Utf8Cli, InfoAndMineJsonTranscodeNamesAndPaths) {
  TempDir dir("caf\xE9");
  const fs::path bvh = dir.path / "walk\xE9.bvh";
  WriteFile(bvh, Latin1Bvh());
  Process info({kMotif, "info", "--json", bvh.string()});
  ASSERT_EQ(info.Wait(30s), 0) << info.err();
  const auto j = nlohmann::json::parse(info.out());  // throws on invalid UTF-8
  EXPECT_NE(j["path"].get<std::string>().find("caf\xC3\xA9"), std::string::npos);
  EXPECT_NE(j["path"].get<std::string>().find("walk\xC3\xA9.bvh"), std::string::npos);
  EXPECT_NE(info.out().find("\"Spine\xC3\xA9\""), std::string::npos) << info.out();

  const fs::path out = dir.path / "r\xE9sult.json", events = dir.path / "ev\xE9nts.jsonl";
  Process mine({kMotif, "mine", bvh.string(), "--json", out.string(), "--events", events.string()});
  ASSERT_EQ(mine.Wait(60s), 0) << mine.err();
  const auto r = nlohmann::json::parse(ReadFile(out));
  EXPECT_NE(r["inputs"][0]["path"].get<std::string>().find("walk\xC3\xA9.bvh"), std::string::npos);
  EXPECT_GT(EventLines(ReadFile(events)), 0u);
  Process to_stdout({kMotif, "mine", bvh.string(), "--json", "-"});
  ASSERT_EQ(to_stdout.Wait(60s), 0) << to_stdout.err();
  EXPECT_NO_THROW(EXPECT_TRUE(nlohmann::json::parse(to_stdout.out()).is_object()));
}

// listen with a skeleton whose path and joint names are Windows-1252, an OSC prefix with such a
// byte, and JSON lines: every OSC string on the wire and every line is valid UTF-8.
TEST(Utf8Cli, ListenJsonLinesAndOscStrings) {
  TempDir dir("list\xE9n");
  const fs::path plain = dir.path / "plain.bvh", skeleton = dir.path / "skel\xE9.bvh";
  Process write({kMotif, "replay", kData + "/131_02.bvh", "--format", "bvh-text", "--to", "127.0.0.1:9",
                 "--max-frames", "1", "--skeleton-out", plain.string()});
  ASSERT_EQ(write.Wait(20s), 0) << write.err();
  std::string text = ReadFile(plain);
  const std::size_t at = text.find("JOINT lowerneck");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 15, "JOINT lowerneck\xE9");
  WriteFile(skeleton, text);

  auto rx = motif::stream::UdpReceiver::Bind(motif::stream::Endpoint{"127.0.0.1", 0});
  ASSERT_TRUE(rx.ok());
  std::mutex mu;
  std::vector<std::string> addresses;
  std::int64_t bad = 0;
  (*rx)->Start([&](std::span<const std::uint8_t> d, auto) {
    motif::osc::PacketReader reader;
    std::lock_guard lock(mu);
    if (!reader.Read(d).ok()) {
      ++bad;
      return;
    }
    for (const auto& m : reader.messages()) addresses.emplace_back(m.address);
  });
  const fs::path jsonl = dir.path / "ev\xE9.jsonl";
  Process listen({kMotif, "listen", "--bvh-udp", "127.0.0.1:0", "--skeleton", skeleton.string(), "--jsonl",
                  jsonl.string(), "--osc-out", "127.0.0.1:" + std::to_string((*rx)->local_port()),
                  "--osc-prefix", "/caf\xE9", "--warmup", "4", "--max-frames", "1247", "--idle-exit", "3"});
  const std::string prefix = "listening on 127.0.0.1:";
  ASSERT_TRUE(listen.ReadUntil([&] { return NumberAfter(listen.err(), prefix) > 0; }, 20s)) << listen.err();
  const auto port = NumberAfter(listen.err(), prefix);
  Process replay({kMotif, "replay", kData + "/131_02.bvh", "--format", "bvh-text", "--to",
                  "127.0.0.1:" + std::to_string(port), "--speed", "20"});
  ASSERT_EQ(replay.Wait(30s), 0) << replay.err();
  ASSERT_EQ(listen.Wait(30s), 0) << listen.err();
  (*rx)->Stop();
  const std::size_t lines = EventLines(ReadFile(jsonl));
  EXPECT_GT(lines, 0u);
  std::lock_guard lock(mu);
  EXPECT_EQ(bad, 0);
  EXPECT_FALSE(addresses.empty());
  for (const std::string& a : addresses) {
    EXPECT_EQ(a.rfind("/caf\xC3\xA9/", 0), 0u) << a;
    EXPECT_NO_THROW((void)nlohmann::json(a).dump());  // nlohmann throws on invalid UTF-8
  }
}

// ---------------------------------------------------------------------------------------------
// Hostile files: "error: <file>:<line>: <what>", exit 2, bounded memory, no crash.

struct Outcome {
  int code = -1;
  std::string err;
  long max_rss_kib = 0;
};

Outcome Info(const fs::path& file) {
  Process p({kMotif, "info", file.string()});
  Outcome o;
  o.code = p.Wait(120s);
  o.err = p.err();
  o.max_rss_kib = p.max_rss_kib();
  return o;
}

std::string Frame(int values, const char* v) {
  std::string line;
  for (int i = 0; i < values; ++i) line += i ? std::string(" ") + v : v;
  return line + "\n";
}

TEST(HostileFiles, HierarchyNested100000Deep) {
  TempDir dir("deep");
  constexpr int kDepth = 100000;
  std::string text = "HIERARCHY\n";
  for (int i = 0; i < kDepth; ++i) text += (i == 0 ? "ROOT j\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n" : "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n");
  for (int i = 0; i < kDepth; ++i) text += "}\n";
  text += "MOTION\nFrames: 2\nFrame Time: 0.01\n" + Frame(3 * kDepth, "0") + Frame(3 * kDepth, "1");
  WriteFile(dir.path / "deep.bvh", text);
  const Outcome ok = Info(dir.path / "deep.bvh");
  EXPECT_EQ(ok.code, 0) << ok.err;
  // The same without its last frame: the error names the line, after 100,000 levels.
  text.resize(text.size() - (Frame(3 * kDepth, "1").size()));
  WriteFile(dir.path / "cut.bvh", text);
  const Outcome cut = Info(dir.path / "cut.bvh");
  EXPECT_EQ(cut.code, 2);
  EXPECT_EQ(cut.err.rfind("error: " + (dir.path / "cut.bvh").string() + ":" + std::to_string(4 * kDepth + kDepth + 5) +
                              ": truncated frame 2 of 2", 0), 0u) << cut.err.substr(0, 300);
}

TEST(HostileFiles, MillionJoints) {
  TempDir dir("wide");
  std::string text = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  for (int i = 1; i < 1000000; ++i) text += "JOINT j{ OFFSET 0 1 0 }\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0\n";
  WriteFile(dir.path / "wide.bvh", text);
  const Outcome o = Info(dir.path / "wide.bvh");
  EXPECT_EQ(o.code, 0) << o.err.substr(0, 300);
}

TEST(HostileFiles, HugeClaimedFrameCountWithoutFrames) {
  TempDir dir("frames");
  const fs::path f = dir.path / "claims.bvh";
  WriteFile(f, "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n"
               "MOTION\nFrames: 2147483648\nFrame Time: 0.01\n");
  const Outcome o = Info(f);
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err.rfind("error: " + f.string() + ":9: truncated frame 1 of 2147483648", 0), 0u) << o.err;
  // 2^31 frames x 16-byte rotations would be 32 GiB: nothing near it may be allocated.
  EXPECT_LT(o.max_rss_kib, 512 * 1024);
}

TEST(HostileFiles, NumbersWithTenThousandDigits) {
  TempDir dir("digits");
  const std::string ones(10000, '1'), zeros(10000, '0');
  const std::string head = "HIERARCHY\nROOT Hips\n{\nOFFSET ";
  const std::string rest = "\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\nMOTION\n";
  WriteFile(dir.path / "offset.bvh", head + ones + " 0 0" + rest + "Frames: 1\nFrame Time: 0.01\n0 0 0\n");
  WriteFile(dir.path / "frames.bvh", head + "0 0 0" + rest + "Frames: " + ones + "\nFrame Time: 0.01\n0 0 0\n");
  WriteFile(dir.path / "fine.bvh", head + "0 0 0" + rest + "Frames: 1\nFrame Time: 0.01\n1." + zeros + " 0 0\n");
  const Outcome offset = Info(dir.path / "offset.bvh"), frames = Info(dir.path / "frames.bvh");
  EXPECT_EQ(offset.code, 2);
  EXPECT_NE(offset.err.find("offset.bvh:4: expected a number for OFFSET x of joint 'Hips'"), std::string::npos) << offset.err;
  EXPECT_NE(offset.err.find("(out of range for a double: 10000 characters)"), std::string::npos) << offset.err;
  EXPECT_LT(offset.err.size(), 400u);  // the token is shortened
  EXPECT_EQ(frames.code, 2);
  EXPECT_NE(frames.err.find("frames.bvh:8: expected a whole number after 'Frames:'"), std::string::npos) << frames.err;
  EXPECT_EQ(Info(dir.path / "fine.bvh").code, 0);
}

TEST(HostileFiles, FifoAndDirectoryAreRejectedWithoutBlocking) {
  TempDir dir("special");
  const fs::path fifo = dir.path / "pipe.bvh", folder = dir.path / "folder.bvh";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directory(folder);
  const Outcome f = Info(fifo), d = Info(folder);  // a blocking open would hit Info's deadline
  EXPECT_EQ(f.code, 2);
  EXPECT_EQ(f.err, "error: " + fifo.string() + ": is not a regular file (a FIFO, socket or device), expected a file\n");
  EXPECT_EQ(d.code, 2);
  EXPECT_EQ(d.err, "error: " + folder.string() + ": is a directory, expected a file\n");
}

TEST(HostileFiles, AsfChain100000DeepAndAmcFrameNumberOf10000Digits) {
  TempDir dir("asf");
  constexpr int kBones = 100000;
  std::string asf = ":version 1.10\n:name x\n:units\n  length 1\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n"
                    "  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n";
  for (int i = 0; i < kBones; ++i) {
    asf.append("begin\nid ").append(std::to_string(i + 1)).append("\nname b").append(std::to_string(i));
    asf.append("\ndirection 0 1 0\nlength 1\naxis 0 0 0 XYZ\ndof rx\nend\n");
  }
  asf += ":hierarchy\nbegin\nroot b0\n";
  // append(), not "b" + to_string(): GCC 12 warns about the latter (-Wrestrict, a false positive).
  for (int i = 0; i + 1 < kBones; ++i) asf.append("b").append(std::to_string(i)).append(" b").append(std::to_string(i + 1)).append("\n");
  asf += "end\n";
  WriteFile(dir.path / "x.asf", asf);
  std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n";
  for (int i = 0; i < kBones; ++i) amc.append("b").append(std::to_string(i)).append(" 5\n");
  WriteFile(dir.path / "x.amc", amc);
  const Outcome ok = Info(dir.path / "x.amc");
  EXPECT_EQ(ok.code, 0) << ok.err.substr(0, 300);
  WriteFile(dir.path / "digits.amc", ":FULLY-SPECIFIED\n:DEGREES\n" + std::string(10000, '9') + "\nroot 0 0 0 0 0 0\n");
  const Outcome digits = Info(dir.path / "digits.amc");
  EXPECT_EQ(digits.code, 2);
  EXPECT_EQ(digits.err.rfind("error: " + (dir.path / "digits.amc").string() + ":3: ", 0), 0u) << digits.err.substr(0, 300);
  EXPECT_LT(digits.err.size(), 400u);
}

}  // namespace
