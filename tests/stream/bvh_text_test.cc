// SPDX-License-Identifier: MIT
#include "motif/stream/bvh_text.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "motif/stream/bvh_reader.h"
#include "motif/stream/motion_file.h"
#include "support/test_data.h"

namespace motif {
namespace {

using Bytes = std::vector<std::uint8_t>;

class CollectSink : public FrameSink {
 public:
  void OnFrame(const LiveFrame& f) override {
    roots.push_back(f.root_position);
    rotations.emplace_back(f.rotations.begin(), f.rotations.end());
    times.push_back(f.t);
  }
  std::vector<Eigen::Vector3f> roots;
  std::vector<std::vector<Eigen::Quaternionf>> rotations;
  std::vector<double> times;
};

float QuatDistance(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

Bytes B(std::string_view s) { return Bytes(s.begin(), s.end()); }

// A temporary file removed at the end of the test.
struct TempPath {
  std::string path;
  explicit TempPath(const std::string& name)
      : path((std::filesystem::temp_directory_path() /
              (name + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".bvh"))
                 .string()) {}
  ~TempPath() { std::remove(path.c_str()); }
};

void CheckRoundTrip(const std::string& file) {
  auto clip = stream::ReadMotionFile(testing::TestDataDir() + "/" + file);
  ASSERT_TRUE(clip.ok()) << clip.error().ToString();
  auto enc = BvhTextEncoder::Create(clip->skeleton);
  ASSERT_TRUE(enc.ok()) << enc.error().ToString();
  TempPath tmp("bvh_text_" + file);
  ASSERT_TRUE(enc->WriteSkeleton(tmp.path).ok());
  // The skeleton file is itself a valid BVH with 0 frames.
  auto empty = stream::ReadBvhFile(tmp.path);
  ASSERT_TRUE(empty.ok()) << empty.error().ToString();
  EXPECT_EQ(empty->frame_count(), 0u);
  EXPECT_EQ(empty->skeleton.joint_count(), clip->skeleton.joint_count());
  EXPECT_EQ(empty->skeleton.end_site_parents.size(), clip->skeleton.end_site_parents.size());

  auto dec = MakeBvhTextDecoder(tmp.path);
  ASSERT_TRUE(dec.ok()) << dec.error().ToString();
  const Skeleton& s = (*dec)->skeleton();
  ASSERT_EQ(s.joint_count(), clip->skeleton.joint_count());
  const auto& order = enc->file_order();
  for (int j = 0; j < s.joint_count(); ++j) {
    const auto src = static_cast<std::size_t>(order[static_cast<std::size_t>(j)]);
    EXPECT_EQ(s.names[static_cast<std::size_t>(j)], clip->skeleton.names[src]);
    EXPECT_LE((s.offsets[static_cast<std::size_t>(j)] - clip->skeleton.offsets[src]).norm(), 0.0f);
  }
  CollectSink sink;
  Bytes line;
  for (std::size_t f = 0; f < clip->frame_count(); ++f) {
    enc->EncodeFrame(*clip, f, &line);
    (*dec)->Feed(line, sink);
  }
  ASSERT_EQ(sink.rotations.size(), clip->frame_count());
  EXPECT_EQ((*dec)->stats().bad_packets, 0);
  float worst = 0, worst_root = 0;
  for (std::size_t f = 0; f < clip->frame_count(); ++f) {
    const auto pose = clip->Pose(f);
    for (int j = 0; j < s.joint_count(); ++j) {
      const auto src = static_cast<std::size_t>(order[static_cast<std::size_t>(j)]);
      worst = std::max(worst, QuatDistance(sink.rotations[f][static_cast<std::size_t>(j)], pose[src]));
    }
    worst_root = std::max(worst_root, (sink.roots[f] - clip->root_positions[f]).norm());
    EXPECT_EQ(sink.times[f], -1);
  }
  EXPECT_LE(worst, 1e-5f);
  EXPECT_LE(worst_root, 1e-5f);
  std::printf("%s: worst quaternion distance %.3g over %zu frames\n", file.c_str(), worst,
              clip->frame_count());
}

TEST(BvhText, CmuBvhRoundTrip) { CheckRoundTrip("131_01.bvh"); }
TEST(BvhText, CmuAsfRoundTrip) { CheckRoundTrip("charleston1.amc"); }

class BvhTextDecoderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Two joints: root 6 channels (ZXY after positions), child 3.
    const std::string text =
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
        "Zrotation Xrotation Yrotation\n JOINT Spine\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Zrotation "
        "Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 0\n"
        "Frame Time: 0.04\n";
    FILE* f = std::fopen(tmp_.path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    auto d = MakeBvhTextDecoder(tmp_.path);
    ASSERT_TRUE(d.ok()) << d.error().ToString();
    dec_ = std::move(*d);
  }
  TempPath tmp_{"bvh_text_decoder"};
  std::unique_ptr<FrameDecoder> dec_;
  CollectSink sink_;
};

TEST_F(BvhTextDecoderTest, PlainAndAxisNeuronLines) {
  dec_->Feed(B("1 2 3 0 0 90 0 0 0\n"), sink_);
  dec_->Feed(B("0 Avatar01 1 2 3 0 0 90 0 0 0 ||\n"), sink_);
  dec_->Feed(B("Avatar01 1 2 3 0 0 90 0 0 0||"), sink_);
  dec_->Feed(B("\t1 2 3 0 0 90 0 0 0\r\n"), sink_);
  ASSERT_EQ(sink_.rotations.size(), 4u);
  EXPECT_EQ(dec_->stats().bad_packets, 0);
  const Eigen::Quaternionf y90(Eigen::AngleAxisf(std::numbers::pi_v<float> / 2, Eigen::Vector3f::UnitY()));
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(sink_.roots[k], Eigen::Vector3f(1, 2, 3));
    EXPECT_LE(QuatDistance(sink_.rotations[k][0], y90), 1e-6f);
    EXPECT_LE(QuatDistance(sink_.rotations[k][1], Eigen::Quaternionf::Identity()), 1e-6f);
  }
}

TEST_F(BvhTextDecoderTest, SeveralLinesInOneDatagram) {
  dec_->Feed(B("1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 0 0 0\n\n"), sink_);
  ASSERT_EQ(sink_.roots.size(), 2u);
  EXPECT_EQ(sink_.roots[1], Eigen::Vector3f(4, 5, 6));
}

TEST_F(BvhTextDecoderTest, BadLinesAreCountedAndDropped) {
  const char* bad[] = {
      "",                                  // empty datagram
      "   \n",                             // only whitespace
      "1 2 3 0 0 0 0 0",                   // one value short
      "1 2 3 0 0 0 0 0 0 0",               // one value too many
      "1 2 3 0 0 x 0 0 0",                 // not a number
      "1 2 3 0 0 nan 0 0 0",               // NaN
      "1 2 3 0 0 inf 0 0 0",               // infinity
      "1 2 3 0 0 1e999 0 0 0",             // overflows a double
      "1e300 2 3 0 0 0 0 0 0",             // a double, but not a float (found by fuzzing)
      "1 2 3 0 0 0 0 0 0 || 7",            // tokens after ||
      "0 Avatar 1 2 3 0 0 0 0 0",          // Axis prefix, one value short
      "a b 1 2 3 0 0 0 0 0 0",             // two names
      "1 2 3 0 0 0 0 0 0\n1 2 3",          // second line short: whole datagram dropped
      "\x01\x02\xff garbage",
  };
  for (const char* b : bad) dec_->Feed(B(b), sink_);
  EXPECT_EQ(dec_->stats().bad_packets, static_cast<std::int64_t>(std::size(bad)));
  EXPECT_TRUE(sink_.roots.empty());
  dec_->Feed(B("1 2 3 0 0 0 0 0 0"), sink_);
  EXPECT_EQ(sink_.roots.size(), 1u);
  EXPECT_EQ(dec_->stats().datagrams, static_cast<std::int64_t>(std::size(bad)) + 1);
}

TEST(BvhText, DecoderErrorsOnBadSkeletonFiles) {
  EXPECT_FALSE(MakeBvhTextDecoder("/nonexistent/skeleton.bvh").ok());
  EXPECT_FALSE(MakeBvhTextDecoder(testing::TestDataDir() + "/bad/empty.bvh").ok());
}

TEST(BvhText, EncoderRejectsUnwritableNames) {
  Skeleton s;
  s.names = {"a{b"};
  s.parents = {-1};
  s.offsets = {Eigen::Vector3f::Zero()};
  EXPECT_FALSE(BvhTextEncoder::Create(s).ok());
  EXPECT_FALSE(BvhTextEncoder::Create(Skeleton{}).ok());
}

}  // namespace
}  // namespace motif
