// SPDX-License-Identifier: MIT
#include "motif/stream/event_sink.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace motif::stream {
namespace {

// The reference: what `motif mine --events` wrote with nlohmann::json before the shared writer.
nlohmann::ordered_json NlohmannEvent(const MotifEvent& e, double fps) {
  nlohmann::ordered_json j;
  j["type"] = ToString(e.type);
  j["frame"] = e.frame;
  (void)fps;
  j["t"] = e.t;
  j["group"] = e.group;
  if (e.type == MotifEvent::Type::kGroupsUpdated) {
    j["groups"] = e.group;
    j["changed"] = e.changed;
    return j;
  }
  j["start"] = e.start;
  j["end"] = e.end;
  j["match_start"] = e.match_start;
  j["match_end"] = e.match_end;
  if (e.type == MotifEvent::Type::kInstance || e.type == MotifEvent::Type::kRetracted) j["instance"] = e.instance;
  j["cycle"] = e.cycle;
  if (e.type != MotifEvent::Type::kRetracted) {
    j["score"] = static_cast<double>(e.score);
    j["distance"] = static_cast<double>(e.distance);
  }
  if (e.type == MotifEvent::Type::kOnset) j["new_group"] = e.new_group;
  return j;
}

// Same keys in the same order and the same values (doubles round-trip exactly; the text of a
// double may differ in its last digit, since nlohmann's Grisu2 is not always the shortest form).
TEST(EventJson, MatchesTheNlohmannObjectOfMotifMine) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int64_t> frame(0, 5'000'000);
  const double rates[] = {120, 60, 30, 29.97, 1, 7, 1000};
  for (int i = 0; i < 5000; ++i) {
    MotifEvent e;
    e.type = static_cast<MotifEvent::Type>(i % 4);
    e.frame = i < 10 ? i : frame(rng);
    e.t = static_cast<double>(frame(rng)) / 120.0;
    e.score = static_cast<float>(i % 101) / 100.0f;
    e.distance = static_cast<float>(i % 37) / 10.0f;
    e.group = static_cast<int>(frame(rng) % 50) - 1;
    e.start = frame(rng);
    e.end = frame(rng);
    e.match_start = frame(rng);
    e.match_end = frame(rng);
    e.instance = frame(rng);
    e.cycle = i % 4;
    e.new_group = i % 2 == 0;
    e.changed = i % 9;
    const double fps = rates[static_cast<std::size_t>(i) % std::size(rates)];
    const std::string text = EventToJson(e, fps);
    ASSERT_EQ(nlohmann::ordered_json::parse(text), NlohmannEvent(e, fps)) << text;
    if (i < 10 && fps == 120) {
      EXPECT_EQ(text, NlohmannEvent(e, fps).dump());
    }
  }
}

TEST(JsonLinesSink, WritesOneFlushedLinePerEvent) {
  const auto path = std::filesystem::temp_directory_path() / ("motif_jsonl_" + std::to_string(::getpid()) + ".jsonl");
  auto sink = JsonLinesSink::Open(path.string());
  ASSERT_TRUE(sink.ok());
  MotifEvent e;
  e.frame = 120;
  e.t = 1.0;
  (*sink)->OnEvent(e, 120);
  {
    std::ifstream in(path);  // visible before the sink closes: flushed per event
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, "{\"type\":\"onset\",\"frame\":120,\"t\":1.0,\"group\":-1,\"start\":0,\"end\":0,"
                    "\"match_start\":0,\"match_end\":0,\"cycle\":0,\"score\":0.0,\"distance\":0.0,\"new_group\":false}");
  }
  EXPECT_EQ((*sink)->lines(), 1);
  sink->reset();
  std::filesystem::remove(path);
  auto bad = JsonLinesSink::Open("/nonexistent-dir/x.jsonl");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().ToString().find("/nonexistent-dir/x.jsonl"), std::string::npos);
}

}  // namespace
}  // namespace motif::stream

#include <condition_variable>
#include <mutex>

#include "motif/stream/osc.h"
#include "motif/stream/udp.h"

namespace motif::stream {
namespace {

TEST(OscSink, SendsOneBareMessagePerEventWithDocumentedArguments) {
  auto rx = UdpReceiver::Bind(Endpoint{"127.0.0.1", 0});
  ASSERT_TRUE(rx.ok());
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::vector<std::uint8_t>> got;
  (*rx)->Start([&](std::span<const std::uint8_t> d, std::chrono::steady_clock::time_point) {
    std::lock_guard lock(mu);
    got.emplace_back(d.begin(), d.end());
    cv.notify_all();
  });
  auto sink = OscSink::Open("127.0.0.1:" + std::to_string((*rx)->local_port()));
  ASSERT_TRUE(sink.ok()) << sink.error().ToString();
  MotifEvent onset;
  onset.type = MotifEvent::Type::kOnset;
  onset.frame = 240;
  onset.t = 2.0;
  onset.score = 0.75f;
  onset.group = 3;
  onset.match_start = 60;
  onset.match_end = 120;
  onset.cycle = 2;
  onset.new_group = true;
  MotifEvent inst = onset;
  inst.type = MotifEvent::Type::kInstance;
  inst.start = 180;
  inst.end = 240;
  inst.instance = 9;
  MotifEvent groups;
  groups.type = MotifEvent::Type::kGroupsUpdated;
  groups.frame = 360;
  groups.t = 3.0;
  groups.group = 4;
  groups.changed = 2;
  (*sink)->OnEvent(onset, 120);
  (*sink)->OnEvent(onset, 120);
  (*sink)->OnEvent(inst, 120);
  (*sink)->OnEvent(groups, 120);
  {
    std::unique_lock lock(mu);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return got.size() == 4; }));
  }
  (*rx)->Stop();
  EXPECT_EQ((*sink)->sent(), 4);
  osc::PacketReader r;
  ASSERT_TRUE(r.Read(got[1]).ok());
  ASSERT_EQ(r.messages().size(), 1u);
  const osc::Message& m = r.messages()[0];
  EXPECT_EQ(m.address, "/motif/onset");
  EXPECT_EQ(m.types, "isfffiiii");
  EXPECT_EQ(m.timetag, 1u);  // bare message, not a bundle
  EXPECT_EQ(m.args[0].i, 3);
  EXPECT_EQ(m.args[1].s, "motif-3");
  EXPECT_EQ(m.args[2].f, 0.75f);        // score
  EXPECT_FLOAT_EQ(m.args[3].f, 2.0f);   // t, as the engine set it
  EXPECT_FLOAT_EQ(m.args[4].f, 0.5f);   // earlier occurrence: 60 frames
  EXPECT_EQ(m.args[5].i, 2);            // second onset of group 3
  EXPECT_EQ(m.args[6].i, 240);
  EXPECT_EQ(m.args[7].i, 2);
  EXPECT_EQ(m.args[8].i, 1);
  ASSERT_TRUE(r.Read(got[2]).ok());
  EXPECT_EQ(r.messages()[0].address, "/motif/instance");
  EXPECT_EQ(r.messages()[0].types, "isfffffiiiff");
  EXPECT_FLOAT_EQ(r.messages()[0].args[3].f, 1.5f);  // start 180 / 120
  EXPECT_EQ(r.messages()[0].args[7].i, 9);
  EXPECT_FLOAT_EQ(r.messages()[0].args[10].f, 0.75f);  // score
  ASSERT_TRUE(r.Read(got[3]).ok());
  EXPECT_EQ(r.messages()[0].address, "/motif/groups");
  EXPECT_EQ(r.messages()[0].types, "ifii");
  EXPECT_EQ(r.messages()[0].args[0].i, 4);
  EXPECT_FLOAT_EQ(r.messages()[0].args[1].f, 3.0f);
  EXPECT_EQ(r.messages()[0].args[2].i, 2);
}

TEST(OscSink, RejectsBadAddressesAndPrefixes) {
  EXPECT_FALSE(OscSink::Open("127.0.0.1:0").ok());
  EXPECT_FALSE(OscSink::Open("::1:9000").ok());
  EXPECT_FALSE(OscSink::Open("127.0.0.1:9000", "motif").ok());
  EXPECT_FALSE(OscSink::Open("127.0.0.1:9000", "/motif/").ok());
  EXPECT_FALSE(OscSink::Open("127.0.0.1:9000", "/mo tif").ok());
  EXPECT_TRUE(OscSink::Open("127.0.0.1:9000", "/td/motif").ok());
}

}  // namespace
}  // namespace motif::stream
