// SPDX-License-Identifier: MIT
#include "motif/stream/bvh_reader.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/stream/text_scanner.h"
#include "support/test_data.h"

namespace motif::stream {
namespace {

// ---------------------------------------------------------------------------------------------
// Independent reference rotations: explicit matrices, element by element (column vectors).

using Mat3 = std::array<std::array<double, 3>, 3>;

double Rad(double deg) { return deg * std::numbers::pi / 180.0; }

Mat3 Rx(double deg) {
  const double c = std::cos(Rad(deg)), s = std::sin(Rad(deg));
  return {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
Mat3 Ry(double deg) {
  const double c = std::cos(Rad(deg)), s = std::sin(Rad(deg));
  return {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
Mat3 Rz(double deg) {
  const double c = std::cos(Rad(deg)), s = std::sin(Rad(deg));
  return {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}
Mat3 Identity3() { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }
Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += a[i][k] * b[k][j];
      r[i][j] = sum;
    }
  }
  return r;
}
Mat3 Mul(const Mat3& a, const Mat3& b, const Mat3& c) { return Mul(Mul(a, b), c); }

void ExpectRotation(const Eigen::Quaternionf& q, const Mat3& expected, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_NEAR(q.norm(), 1.0f, 1e-5f);
  const Eigen::Matrix3f m = q.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(m(i, j), expected[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], 5e-6)
          << "element (" << i << "," << j << ")";
    }
  }
}

void ExpectVec(const Eigen::Vector3f& v, float x, float y, float z) {
  EXPECT_FLOAT_EQ(v.x(), x);
  EXPECT_FLOAT_EQ(v.y(), y);
  EXPECT_FLOAT_EQ(v.z(), z);
}

const Eigen::Quaternionf& Rot(const Clip& clip, std::size_t frame, std::size_t joint) {
  return clip.rotations[frame * static_cast<std::size_t>(clip.skeleton.joint_count()) + joint];
}

Result<Clip> Parse(std::string_view text) { return ParseBvh(text, "t.bvh"); }

// Checks an error: not ok, code, file, line and a telling part of the message.
void ExpectError(const Result<Clip>& r, int line, std::string_view part,
                 ErrorCode code = ErrorCode::kParse) {
  ASSERT_FALSE(r.ok()) << "expected an error containing '" << part << "'";
  const Error& e = r.error();
  EXPECT_EQ(e.code, code) << e.ToString();
  EXPECT_EQ(e.file, "t.bvh");
  EXPECT_EQ(e.line, line) << e.ToString();
  EXPECT_NE(e.message.find(part), std::string::npos)
      << "message '" << e.message << "' lacks '" << part << "'";
}

// ---------------------------------------------------------------------------------------------
// Well-formed inputs.

TEST(BvhReader, OneLineBracesAndEverythingOnOneLine) {
  const auto r = Parse(
      "HIERARCHY ROOT Hips { OFFSET 1 2 3 CHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation JOINT Spine { OFFSET 0 4 0 CHANNELS 3 Zrotation Xrotation Yrotation "
      "End Site { OFFSET 0 5 0 } } } MOTION Frames: 2 Frame Time: 0.5 "
      "10 20 30 0 0 0 0 0 0 11 21 31 90 0 0 0 90 0");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const Clip& c = *r;
  EXPECT_EQ(c.format, "bvh");
  EXPECT_EQ(c.channel_count, 9);
  EXPECT_DOUBLE_EQ(c.fps, 2.0);
  ASSERT_EQ(c.frame_count(), 2u);
  ASSERT_EQ(c.rotations.size(), 4u);
  EXPECT_TRUE(c.skeleton.IsValid());
  EXPECT_EQ(c.skeleton.names, (std::vector<std::string>{"Hips", "Spine"}));
  EXPECT_EQ(c.skeleton.parents, (std::vector<int>{-1, 0}));
  ExpectVec(c.skeleton.offsets[0], 1, 2, 3);
  ExpectVec(c.skeleton.offsets[1], 0, 4, 0);
  ASSERT_EQ(c.skeleton.end_site_parents, (std::vector<int>{1}));
  ExpectVec(c.skeleton.end_site_offsets[0], 0, 5, 0);
  ExpectVec(c.root_positions[0], 10, 20, 30);
  ExpectVec(c.root_positions[1], 11, 21, 31);
  ExpectRotation(Rot(c, 0, 0), Identity3(), "f0 hips");
  ExpectRotation(Rot(c, 1, 0), Rz(90), "f1 hips");
  ExpectRotation(Rot(c, 1, 1), Rx(90), "f1 spine");
}

TEST(BvhReader, BracesAndNamesSplitOverLines) {
  // "ROOT\nHips\n{" and a glued "Hips{" / "Site{" both work.
  const auto r = Parse(
      "HIERARCHY\nROOT\nHips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n"
      "JOINT Chest{\nOFFSET 0 1 0\nCHANNELS 0\nEnd Site{\nOFFSET 0 1 0\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->skeleton.names, (std::vector<std::string>{"Hips", "Chest"}));
  EXPECT_EQ(r->skeleton.end_site_parents, (std::vector<int>{1}));
  ExpectRotation(Rot(*r, 0, 0), Mul(Rx(1), Ry(2), Rz(3)), "hips");
  ExpectRotation(Rot(*r, 0, 1), Identity3(), "chest (0 channels)");
}

TEST(BvhReader, MultiWordAndKeywordLikeJointNames) {
  const auto r = Parse(
      "HIERARCHY\nROOT Bip01\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "JOINT Bip01 L Thigh\n{\nOFFSET 1 0 0\n}\n"
      "JOINT root { OFFSET 0 0 0 }\n"
      "JOINT End\n{\nOFFSET 0 0 0\n}\n}\n"
      "MOTION\nFrames: 0\nFrame Time: 0.1\n");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->skeleton.names, (std::vector<std::string>{"Bip01", "Bip01 L Thigh", "root", "End"}));
  EXPECT_EQ(r->skeleton.parents, (std::vector<int>{-1, 0, 0, 0}));
  EXPECT_EQ(r->frame_count(), 0u);
}

TEST(BvhReader, CrlfAndTabs) {
  const auto r = Parse(
      "HIERARCHY\r\nROOT\tHips\r\n{\r\n\tOFFSET\t0.5\t0\t0\t\r\n\tCHANNELS\t6\tXposition\tYposition"
      "\tZposition\tZrotation\tYrotation\tXrotation \r\n\tEnd Site\r\n\t{\r\n\t\tOFFSET 0 1 0\r\n"
      "\t}\r\n}\r\nMOTION\r\nFrames:\t2\r\nFrame Time:\t0.25\r\n1\t2\t3\t10\t20\t30\t\r\n"
      "4\t5\t6\t-10\t-20\t-30\r\n");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_DOUBLE_EQ(r->fps, 4.0);
  ASSERT_EQ(r->frame_count(), 2u);
  ExpectVec(r->skeleton.offsets[0], 0.5f, 0, 0);
  ExpectVec(r->root_positions[1], 4, 5, 6);
  ExpectRotation(Rot(*r, 0, 0), Mul(Rz(10), Ry(20), Rx(30)), "f0");
  ExpectRotation(Rot(*r, 1, 0), Mul(Rz(-10), Ry(-20), Rx(-30)), "f1");
}

TEST(BvhReader, MixedRotationOrdersPerJoint) {
  const auto r = Parse(R"(HIERARCHY
ROOT A
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT B
  {
    OFFSET 0 1 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    JOINT C
    {
      OFFSET 0 1 0
      CHANNELS 3 Yrotation Zrotation Xrotation
      End Site
      {
        OFFSET 0 1 0
      }
    }
  }
  JOINT D
  {
    OFFSET 1 0 0
    CHANNELS 2 Yrotation Xrotation
    End Site
    {
      OFFSET 1 0 0
    }
  }
  JOINT E
  {
    OFFSET 0 0 1
    CHANNELS 1 Zrotation
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
1 2 3  30 -45 60   10 20 30   -70 15 100   25 -35  12
4 5 6  -120 80 5   170 -10 45  33 44 55  0 90  -170
)");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const Clip& c = *r;
  EXPECT_EQ(c.skeleton.names, (std::vector<std::string>{"A", "B", "C", "D", "E"}));
  EXPECT_EQ(c.skeleton.parents, (std::vector<int>{-1, 0, 1, 0, 0}));
  EXPECT_EQ(c.skeleton.end_site_parents, (std::vector<int>{2, 3}));
  EXPECT_EQ(c.channel_count, 15);
  ASSERT_EQ(c.frame_count(), 2u);
  ASSERT_EQ(c.rotations.size(), 10u);
  ExpectRotation(Rot(c, 0, 0), Mul(Rz(30), Rx(-45), Ry(60)), "f0 A ZXY");
  ExpectRotation(Rot(c, 0, 1), Mul(Rx(10), Ry(20), Rz(30)), "f0 B XYZ");
  ExpectRotation(Rot(c, 0, 2), Mul(Ry(-70), Rz(15), Rx(100)), "f0 C YZX");
  ExpectRotation(Rot(c, 0, 3), Mul(Ry(25), Rx(-35)), "f0 D YX");
  ExpectRotation(Rot(c, 0, 4), Rz(12), "f0 E Z");
  ExpectRotation(Rot(c, 1, 0), Mul(Rz(-120), Rx(80), Ry(5)), "f1 A ZXY");
  ExpectRotation(Rot(c, 1, 1), Mul(Rx(170), Ry(-10), Rz(45)), "f1 B XYZ");
  ExpectRotation(Rot(c, 1, 2), Mul(Ry(33), Rz(44), Rx(55)), "f1 C YZX");
  ExpectRotation(Rot(c, 1, 3), Mul(Ry(0), Rx(90)), "f1 D YX");
  ExpectRotation(Rot(c, 1, 4), Rz(-170), "f1 E Z");
  ExpectVec(c.root_positions[1], 4, 5, 6);
  // The order matters: the same angles in another order give another rotation.
  const Mat3 other = Mul(Rx(-45), Rz(30), Ry(60));
  const Eigen::Matrix3f m = Rot(c, 0, 0).toRotationMatrix();
  EXPECT_GT(std::fabs(m(0, 1) - other[0][1]) + std::fabs(m(1, 2) - other[1][2]), 1e-2);
}

TEST(BvhReader, SixChannelsOnEveryJointBandaiStyle) {
  const auto r = Parse(R"(HIERARCHY
ROOT joint_Root
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Hips
  {
    OFFSET 0.847027 93.984 -452.225
    CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
    JOINT Spine
    {
      OFFSET 15.7357 0 0
      CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 0 0
      }
    }
  }
}
MOTION
Frames:	1
Frame Time:	0.0333333
0 0 0 0 0 -0 -0.53398 93.523 -9.02016 88.9893 -5.14473 4.5493
15.7357 5.1072e-06 -5.51765e-07 90.4797 85.4553 -90.559
)");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->channel_count, 18);
  EXPECT_NEAR(r->fps, 30.0, 1e-3);
  ExpectVec(r->root_positions[0], 0, 0, 0);  // first ROOT's channels, not Hips'
  ExpectRotation(Rot(*r, 0, 0), Identity3(), "root");
  ExpectRotation(Rot(*r, 0, 1), Mul(Rz(88.9893), Rx(-5.14473), Ry(4.5493)), "hips");
  ExpectRotation(Rot(*r, 0, 2), Mul(Rz(90.4797), Rx(85.4553), Ry(-90.559)), "spine");
  // Non-root position channels are not stored: offsets stay as declared.
  ExpectVec(r->skeleton.offsets[1], 0.847027f, 93.984f, -452.225f);
}

TEST(BvhReader, ThreeChannelsOnRootUsesOffsetAsPosition) {
  const auto r = Parse(
      "HIERARCHY\nROOT R\n{\nOFFSET 7 8 9\nCHANNELS 3 Yrotation Xrotation Zrotation\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.01\n10 20 30\n-1 -2 -3\n");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_NEAR(r->fps, 100.0, 1e-9);
  ASSERT_EQ(r->frame_count(), 2u);
  ExpectVec(r->root_positions[0], 7, 8, 9);
  ExpectVec(r->root_positions[1], 7, 8, 9);
  ExpectRotation(Rot(*r, 0, 0), Mul(Ry(10), Rx(20), Rz(30)), "f0");
  ExpectRotation(Rot(*r, 1, 0), Mul(Ry(-1), Rx(-2), Rz(-3)), "f1");
}

TEST(BvhReader, PositionChannelsAmongRotationChannels) {
  const std::string text =
      "HIERARCHY\nROOT R\n{\nOFFSET 100 200 300\n"
      "CHANNELS 5 Zrotation Xposition Xrotation Zposition Yrotation\n"
      "JOINT J\n{\nOFFSET 0 1 0\nCHANNELS 4 Yrotation Zposition Xrotation Yposition\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n15 1.5 25 3.5 35  45 9 55 8\n";
  const auto r = Parse(text);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  // Y has no channel on the root: it keeps the OFFSET's Y.
  ExpectVec(r->root_positions[0], 1.5f, 200, 3.5f);
  ExpectRotation(Rot(*r, 0, 0), Mul(Rz(15), Rx(25), Ry(35)), "root ZXY");
  ExpectRotation(Rot(*r, 0, 1), Mul(Ry(45), Rx(55)), "joint YX");

  const auto h = ParseBvhHierarchy(text, "t.bvh");
  ASSERT_TRUE(h.ok()) << h.error().ToString();
  ASSERT_EQ(h->channels.size(), 2u);
  EXPECT_EQ(h->channel_count, 9);
  EXPECT_EQ(h->channels[0].first, 0);
  EXPECT_EQ(h->channels[0].kinds, (std::vector<int>{kBvhZrotation, kBvhXposition, kBvhXrotation,
                                                    kBvhZposition, kBvhYrotation}));
  EXPECT_EQ(h->channels[1].first, 5);
  EXPECT_EQ(h->channels[1].count, 4);
  EXPECT_EQ(h->channels[1].kinds,
            (std::vector<int>{kBvhYrotation, kBvhZposition, kBvhXrotation, kBvhYposition}));
}

TEST(BvhReader, TwoRoots) {
  const auto r = Parse(R"(HIERARCHY
ROOT A
{
  OFFSET 1 1 1
  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation
  JOINT A1
  {
    OFFSET 0 1 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    End Site
    {
      OFFSET 0 1 0
    }
  }
}
ROOT B
{
  OFFSET 5 5 5
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT B1
  {
    OFFSET 0 2 0
    CHANNELS 3 Yrotation Xrotation Zrotation
  }
}
MOTION
Frames: 1
Frame Time: 0.1
1 2 3 10 0 0  0 20 0   7 8 9 30 0 0  0 0 40
)");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->skeleton.names, (std::vector<std::string>{"A", "A1", "B", "B1"}));
  EXPECT_EQ(r->skeleton.parents, (std::vector<int>{-1, 0, -1, 2}));
  EXPECT_TRUE(r->skeleton.IsValid());
  EXPECT_EQ(r->channel_count, 18);
  ExpectVec(r->root_positions[0], 1, 2, 3);  // the first ROOT
  ExpectRotation(Rot(*r, 0, 0), Rx(10), "A");
  ExpectRotation(Rot(*r, 0, 1), Ry(20), "A1");
  ExpectRotation(Rot(*r, 0, 2), Rz(30), "B");
  ExpectRotation(Rot(*r, 0, 3), Rz(40), "B1");
}

TEST(BvhReader, EndSiteSpellings) {
  const auto r = Parse(
      "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "End Site\n{\nOFFSET 1 0 0\n}\n"
      "End site\n{\nOFFSET 2 0 0\n}\n"
      "END SITE { OFFSET 3 0 0 }\n"
      "end Site{\nOFFSET 4 0 0\n}\n"
      "EndSite {\nOFFSET 5 0 0\n}\n"
      "JOINT J\n{\nOFFSET 0 1 0\nEnd Site\n{\nOFFSET 6 0 0\n}\n}\n}\n"
      "MOTION\nFrames: 0\nFrame Time: 0.1\n");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->skeleton.joint_count(), 2);
  EXPECT_EQ(r->skeleton.end_site_parents, (std::vector<int>{0, 0, 0, 0, 0, 1}));
  ASSERT_EQ(r->skeleton.end_site_offsets.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_FLOAT_EQ(r->skeleton.end_site_offsets[i].x(), static_cast<float>(i + 1));
  }
}

TEST(BvhReader, LeadingDotAndExponentNumbers) {
  const auto r = Parse(
      "HIERARCHY\nROOT R\n{\nOFFSET .5 -.25 +1\n"
      "CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n}\n"
      "MOTION\nFrames: 1\nFrame Time: .0083333\n"
      "-0.000000e+00 .125 -1.5E+01 .0 -.5e1 1e1\n");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ExpectVec(r->skeleton.offsets[0], 0.5f, -0.25f, 1.0f);
  ExpectVec(r->root_positions[0], 0.0f, 0.125f, -15.0f);
  ExpectRotation(Rot(*r, 0, 0), Mul(Rx(0), Ry(-5), Rz(10)), "rotation");
  EXPECT_NEAR(r->fps, 1.0 / 0.0083333, 1e-9);
  EXPECT_NEAR(r->fps, 120.0, 1e-3);
}

TEST(BvhReader, GluedAndSpacedMotionHeaderForms) {
  const std::string hier = "HIERARCHY ROOT R { OFFSET 0 0 0 CHANNELS 1 Xrotation }\nMOTION\n";
  for (const char* header : {"Frames: 2\nFrame Time: 0.5\n", "Frames:2\nFrame Time:0.5\n",
                             "Frames : 2\nFrame Time : 0.5\n", "FRAMES: 2\nframe time: 0.5\n",
                             "Frames:\t2\nFrameTime:\t0.5\n", "Frame Time: 0.5\nFrames: 2\n"}) {
    SCOPED_TRACE(header);
    const auto r = Parse(hier + header + "1\n2\n");
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    EXPECT_EQ(r->frame_count(), 2u);
    EXPECT_DOUBLE_EQ(r->fps, 2.0);
  }
}

TEST(BvhReader, ValuesAreATokenStreamNotLines) {
  // Frames split over lines and several frames on one line.
  const auto r = Parse(
      "HIERARCHY ROOT R { OFFSET 0 0 0 CHANNELS 3 Xrotation Yrotation Zrotation }\n"
      "MOTION\nFrames: 3\nFrame Time: 0.1\n1\n2\n3 4 5\n6 7 8\n9\n");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->frame_count(), 3u);
  ExpectRotation(Rot(*r, 0, 0), Mul(Rx(1), Ry(2), Rz(3)), "f0");
  ExpectRotation(Rot(*r, 1, 0), Mul(Rx(4), Ry(5), Rz(6)), "f1");
  ExpectRotation(Rot(*r, 2, 0), Mul(Rx(7), Ry(8), Rz(9)), "f2");
}

TEST(BvhReader, VeryLongLine) {
  constexpr int kFrames = 100000;
  std::string text =
      "HIERARCHY ROOT R { OFFSET 0 0 0 CHANNELS 3 Xrotation Yrotation Zrotation }\n"
      "MOTION\nFrames: " +
      std::to_string(kFrames) + "\nFrame Time: 0.01\n";
  for (int f = 0; f < kFrames; ++f) text += (f % 2 == 0) ? "10 20 30 " : "-5 0.5 90 ";
  text += "\n";  // about 1 MB on one line
  const auto r = Parse(text);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->frame_count(), static_cast<std::size_t>(kFrames));
  ExpectRotation(Rot(*r, kFrames - 1, 0), Mul(Rx(-5), Ry(0.5), Rz(90)), "last");
}

TEST(BvhReader, HierarchyAloneAndDecodeFrame) {
  // A live (Axis Neuron style) header without MOTION, then one motion line decoded by hand.
  const auto h = ParseBvhHierarchy(
      "HIERARCHY\nROOT Hips\n{\nOFFSET 1 2 3\nCHANNELS 6 Xposition Yposition Zposition Yrotation "
      "Xrotation Zrotation\nJOINT Head\n{\nOFFSET 0 10 0\nCHANNELS 3 Zrotation Xrotation "
      "Yrotation\n}\n}\n",
      "live");
  ASSERT_TRUE(h.ok()) << h.error().ToString();
  EXPECT_EQ(h->channel_count, 9);
  EXPECT_EQ(h->first_root, 0);
  const std::array<double, 9> values = {4, 5, 6, 10, 20, 30, 40, 50, 60};
  Eigen::Vector3f root;
  std::vector<Eigen::Quaternionf> rotations;
  DecodeBvhFrame(*h, values.data(), &root, &rotations);
  ExpectVec(root, 4, 5, 6);
  ASSERT_EQ(rotations.size(), 2u);
  ExpectRotation(rotations[0], Mul(Ry(10), Rx(20), Rz(30)), "hips");
  ExpectRotation(rotations[1], Mul(Rz(40), Rx(50), Ry(60)), "head");
  DecodeBvhFrame(*h, values.data(), nullptr, &rotations);  // appends, root optional
  EXPECT_EQ(rotations.size(), 4u);
}

TEST(BvhReader, ZeroFramesIsAnEmptyClip) {
  const auto r = Parse(
      "HIERARCHY ROOT R { OFFSET 0 0 0 CHANNELS 1 Xrotation } MOTION Frames: 0 "
      "Frame Time: 0.1");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->frame_count(), 0u);
  EXPECT_TRUE(r->rotations.empty());
}

TEST(BvhReader, ByteOrderMark) {
  const auto r = Parse(
      "\xEF\xBB\xBFHIERARCHY ROOT R { OFFSET 0 0 0 CHANNELS 1 Xrotation } MOTION "
      "Frames: 1 Frame Time: 0.1 5");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ExpectRotation(Rot(*r, 0, 0), Rx(5), "bom");
}

// ---------------------------------------------------------------------------------------------
// Malformed inputs: one test per rule, mostly as edits of one reference text.

constexpr std::string_view kRootChannels =
    "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation";
constexpr std::string_view kSpineChannels = "CHANNELS 3 Zrotation Xrotation Yrotation";

// Exactly 15 lines, 9 channels:
//   1 HIERARCHY   2 ROOT Hips   3 {   4 OFFSET 0 0 0   5 <root_channels>   6 JOINT Spine   7 {
//   8 OFFSET 0 1 0   9 <spine_channels>   10 End Site   11 {   12 OFFSET 0 1 0   13 }   14 }
//   15 }
std::string Hierarchy(std::string_view root_channels = kRootChannels,
                      std::string_view spine_channels = kSpineChannels) {
  return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  " + std::string(root_channels) +
         "\n  JOINT Spine\n  {\n    OFFSET 0 1 0\n    " + std::string(spine_channels) +
         "\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\n";
}

// Lines 16.. : MOTION, Frames, Frame Time, then `data` from line 19.
std::string Motion(std::string_view frames, std::string_view dt, std::string_view data) {
  return "MOTION\nFrames: " + std::string(frames) + "\nFrame Time: " + std::string(dt) + "\n" +
         std::string(data);
}

constexpr std::string_view kTwoFrames = "1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 9\n";

TEST(BvhReaderErrors, ReferenceTextIsValid) {
  const auto r = Parse(Hierarchy() + Motion("2", "0.5", kTwoFrames));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->frame_count(), 2u);
  EXPECT_EQ(r->channel_count, 9);
}

TEST(BvhReaderErrors, EmptyFile) {
  ExpectError(Parse(""), 1, "empty file");
  ExpectError(Parse(" \r\n\t\n"), 1, "empty file");
}

TEST(BvhReaderErrors, NotABvhFile) {
  ExpectError(Parse("\nhello world\n"), 2, "expected HIERARCHY");
}

TEST(BvhReaderErrors, TruncatedHierarchy) {
  std::string text = Hierarchy();
  text.resize(text.find("    End Site"));  // ends after line 9
  ExpectError(Parse(text), 9, "truncated hierarchy: expected '}' to close joint 'Spine'");
  ExpectError(Parse("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0\n"), 4, "OFFSET z of joint 'Hips'");
  ExpectError(Parse("HIERARCHY\nROOT Hips\n{\nCHANNELS 3 Xrotation\n"), 4,
              "expected channel name 2");
  ExpectError(Parse("HIERARCHY\nROOT\n"), 2, "expected a joint name after ROOT");
}

TEST(BvhReaderErrors, MissingMotion) { ExpectError(Parse(Hierarchy()), 15, "expected MOTION"); }

TEST(BvhReaderErrors, TruncatedFrame) {
  ExpectError(Parse(Hierarchy() + Motion("2", "0.5", "1 2 3 4 5 6 7 8 9\n1 2 3 4 5\n")), 20,
              "truncated frame 2 of 2: expected 9 numbers, got 5");
  ExpectError(Parse(Hierarchy() + Motion("2", "0.5", "")), 18, "truncated frame 1 of 2");
}

TEST(BvhReaderErrors, NotANumber) {
  ExpectError(Parse(Hierarchy() + Motion("2", "0.5", "1 2 3 4 5 6 7 8 9\n1 2 3 4 abc 6 7 8 9\n")),
              20,
              "expected a number for channel 5 of frame 2 (Xrotation of joint 'Hips'), got 'abc'");
  ExpectError(Parse(Hierarchy() + Motion("2", "0.5", "1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 1,5\n")),
              20, "channel 9 of frame 2 (Yrotation of joint 'Spine'), got '1,5'");
}

TEST(BvhReaderErrors, NanAndInfinity) {
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1.#QNAN"}) {
    SCOPED_TRACE(bad);
    ExpectError(
        Parse(Hierarchy() +
              Motion("2", "0.5", std::string("1 2 3 ") + bad + " 5 6 7 8 9\n1 2 3 4 5 6 7 8 9\n")),
        19, "NaN and infinity are not allowed");
  }
  ExpectError(Parse(Hierarchy() + Motion("1", "0.5", "1 2 3 4 5 6 7 8 1e999\n")), 19,
              "channel 9 of frame 1");
  // Finite as a double but not as a float.
  ExpectError(Parse(Hierarchy() + Motion("1", "0.5", "1e300 2 3 4 5 6 7 8 9\n")), 19,
              "out of range for a float");
}

TEST(BvhReaderErrors, MoreNumbersThanFrames) {
  ExpectError(
      Parse(Hierarchy() + Motion("1", "0.5", kTwoFrames)), 20,
      "Frames: 1 disagrees with the data: 9 more numbers follow the last frame (1 more frames)");
  ExpectError(Parse(Hierarchy() + Motion("2", "0.5", std::string(kTwoFrames) + "\n\n7\n")), 23,
              "Frames: 2 disagrees with the data: 1 more numbers");
}

TEST(BvhReaderErrors, JunkAfterLastFrame) {
  ExpectError(Parse(Hierarchy() + Motion("2", "0.5", std::string(kTwoFrames) + "END\n")), 21,
              "expected end of file after frame 2");
}

TEST(BvhReaderErrors, UnbalancedBraces) {
  ExpectError(Parse(Hierarchy() + "}\n" + Motion("2", "0.5", kTwoFrames)), 16,
              "unbalanced braces: '}' without a matching '{'");
  std::string missing = Hierarchy();
  missing.resize(missing.size() - 2);  // drop line 15 "}"
  ExpectError(
      Parse(missing + Motion("2", "0.5", kTwoFrames)), 15,
      "unbalanced braces: expected '}' to close joint 'Hips' (opened on line 2) before MOTION");
  ExpectError(Parse("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n{\n}\n}\n"), 5,
              "expected OFFSET, CHANNELS, JOINT, End Site or '}' in joint 'Hips', got '{'");
}

TEST(BvhReaderErrors, ChannelsCountLargerThanNames) {
  ExpectError(Parse(Hierarchy(kRootChannels, "CHANNELS 4 Zrotation Xrotation Yrotation") +
                    Motion("2", "0.5", kTwoFrames)),
              10, "CHANNELS 4 of joint 'Spine' lists only 3 channel names");
}

TEST(BvhReaderErrors, ChannelsCountSmallerThanNames) {
  ExpectError(Parse(Hierarchy(kRootChannels, "CHANNELS 2 Zrotation Xrotation Yrotation") +
                    Motion("2", "0.5", kTwoFrames)),
              9, "more names than its CHANNELS count 2");
}

TEST(BvhReaderErrors, MoreThanSixChannels) {
  ExpectError(Parse(Hierarchy("CHANNELS 7 Xposition Yposition Zposition Zrotation Xrotation "
                              "Yrotation Xrotation") +
                    Motion("2", "0.5", kTwoFrames)),
              5, "CHANNELS count of joint 'Hips' must be 0..6, got 7");
  ExpectError(Parse(Hierarchy("CHANNELS -1") + Motion("2", "0.5", kTwoFrames)), 5,
              "must be 0..6, got -1");
  ExpectError(Parse(Hierarchy("CHANNELS three") + Motion("2", "0.5", kTwoFrames)), 5,
              "expected a channel count after CHANNELS of joint 'Hips', got 'three'");
}

TEST(BvhReaderErrors, UnknownOrDuplicateChannel) {
  ExpectError(
      Parse(Hierarchy("CHANNELS 3 Xposition Wrotation Zposition") + Motion("2", "0.5", kTwoFrames)),
      5, "unknown channel name 'Wrotation' in CHANNELS of joint 'Hips'");
  ExpectError(Parse(Hierarchy("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                              "Xrotation") +
                    Motion("2", "0.5", kTwoFrames)),
              5, "duplicate channel 'Xrotation' in CHANNELS of joint 'Hips'");
}

TEST(BvhReaderErrors, ZeroJoints) {
  ExpectError(Parse("HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 0.1\n"), 2,
              "expected at least one ROOT joint");
  ExpectError(Parse("HIERARCHY\n"), 1, "expected at least one ROOT joint");
  EXPECT_FALSE(ParseBvhHierarchy("HIERARCHY\n", "t.bvh").ok());
}

TEST(BvhReaderErrors, NegativeOrNonIntegerFrames) {
  ExpectError(Parse(Hierarchy() + Motion("-1", "0.5", "")), 17,
              "Frames must not be negative, got -1");
  ExpectError(Parse(Hierarchy() + Motion("2.5", "0.5", kTwoFrames)), 17,
              "expected a whole number after 'Frames:', got '2.5'");
  ExpectError(Parse(Hierarchy() + Motion("", "0.5", kTwoFrames)), 18,
              "expected a whole number after 'Frames:', got 'Frame'");
}

TEST(BvhReaderErrors, BadFrameTime) {
  for (const char* dt : {"0", "-0.0083333", "nan", "inf", "abc", "1e-320"}) {
    SCOPED_TRACE(dt);
    ExpectError(Parse(Hierarchy() + Motion("2", dt, kTwoFrames)), 18,
                "expected a positive number of seconds after 'Frame Time:'");
  }
}

TEST(BvhReaderErrors, MissingMotionHeader) {
  ExpectError(Parse(Hierarchy() + "MOTION\n1 2 3\n"), 17,
              "expected 'Frames:' in the MOTION header, got '1'");
  ExpectError(Parse(Hierarchy() + "MOTION\nFrames: 2\n"), 17,
              "truncated MOTION header: expected 'Frame Time:'");
  ExpectError(Parse(Hierarchy() + "MOTION\nFrames: 2\nFrames: 2\n"), 18, "second 'Frames:'");
  ExpectError(Parse(Hierarchy() + "MOTION\nFrames: 2\nFrame Rate: 30\n"), 18,
              "expected 'Frame Time:', got 'Frame' followed by 'Rate:'");
}

TEST(BvhReaderErrors, LyingFramesHeaderIsTruncationNotAHugeAllocation) {
  ExpectError(Parse(Hierarchy() + Motion("999999999", "0.5", kTwoFrames)), 20,
              "truncated frame 3 of 999999999");
  ExpectError(Parse(Hierarchy() + Motion("9223372036854775807", "0.5", kTwoFrames)), 20,
              "truncated frame 3 of 9223372036854775807");
  ExpectError(Parse(Hierarchy() + Motion("99999999999999999999", "0.5", kTwoFrames)), 17,
              "expected a whole number after 'Frames:'");
}

TEST(BvhReaderErrors, TenThousandDigitNumbers) {
  const std::string ones(10000, '1'), zeros(10000, '0');
  // Out of range as a double: said so, with the token shortened in the message.
  ExpectError(Parse(Hierarchy() + Motion("1", "0.5", ones + " 2 3 4 5 6 7 8 9\n")), 19,
              "(out of range for a double: 10000 characters)");
  ExpectError(Parse(Hierarchy() + Motion("1", "0.5", "1 2 0." + zeros + "1 4 5 6 7 8 9\n")), 19,
              "channel 3 of frame 1");
  ExpectError(Parse(Hierarchy() + Motion(ones, "0.5", kTwoFrames)), 17,
              "expected a whole number after 'Frames:', got '1111111111");
  ExpectError(Parse(Hierarchy() + Motion(ones, "0.5", kTwoFrames)), 17, "(too large)");
  // Many digits of a representable value are fine.
  const auto r = Parse(Hierarchy() + Motion("1", "0.5", "1." + zeros + " 2 3 4 5 6 7 8 9\n"));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_FLOAT_EQ(r->root_positions[0].x(), 1.0f);
}

TEST(BvhReaderErrors, TooManyRotationsIsRejectedBeforeAllocating) {
  // 20000 channel-less joints x 20000 one-value frames = 4e8 quaternions > the 2^28 limit.
  std::string text = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int i = 0; i < 19999; ++i) text += "JOINT j { OFFSET 0 0 0 }\n";
  text += "}\nMOTION\nFrames: 20000\nFrame Time: 0.1\n";
  const int frame_time_line = 5 + 19999 + 4;  // "}", MOTION, Frames:, Frame Time:
  for (int f = 0; f < 20000; ++f) text += "1\n";
  ExpectError(Parse(text), frame_time_line, "clip too large", ErrorCode::kUnsupported);
}

TEST(BvhReaderErrors, FramesWithoutChannels) {
  ExpectError(Parse("HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1000000000\n"
                    "Frame Time: 0.1\n"),
              8, "declares no channels");
}

TEST(BvhReaderErrors, BadOffset) {
  std::string text = Hierarchy();
  text.replace(text.find("OFFSET 0 1 0"), 12, "OFFSET 0 1");
  ExpectError(Parse(text + Motion("2", "0.5", kTwoFrames)), 9,
              "expected a number for OFFSET z of joint 'Spine', got 'CHANNELS'");
  ExpectError(Parse("HIERARCHY\nROOT R\n{\nOFFSET 0 nan 0\n}\n"), 4,
              "OFFSET y of joint 'R', got 'nan'");
}

TEST(BvhReaderErrors, MissingOffsetOrBrace) {
  ExpectError(Parse("HIERARCHY\nROOT R\n{\nCHANNELS 1 Xrotation\n}\nMOTION\n"), 5,
              "expected OFFSET in joint 'R' before '}'");
  ExpectError(Parse("HIERARCHY\nROOT R\nOFFSET 0 0 0\n"), 3,
              "expected '{' after joint name 'R', got 'OFFSET'");
  ExpectError(Parse("HIERARCHY\nROOT R { OFFSET 0 0 0 End Site { } }\n"), 2,
              "expected OFFSET in End Site of joint 'R' before '}'");
  ExpectError(Parse("HIERARCHY\nROOT R { OFFSET 0 0 0 End Zone { OFFSET 0 0 0 } }\n"), 2,
              "expected 'Site' after 'End', got 'Zone'");
}

TEST(BvhReaderErrors, EndSiteWithChannels) {
  ExpectError(Parse("HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nEnd Site\n{\nOFFSET 0 1 0\n"
                    "CHANNELS 1 Xrotation\n}\n}\n"),
              8, "expected '}' in End Site of joint 'R', got 'CHANNELS'");
}

TEST(BvhReaderErrors, DuplicateOffsetOrChannels) {
  ExpectError(Parse("HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nOFFSET 0 0 0\n}\n"), 5, "second OFFSET");
  ExpectError(Parse("HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 0\nCHANNELS 0\n}\n"), 6,
              "second CHANNELS");
}

TEST(BvhReaderErrors, DeepNestingDoesNotOverflowTheStack) {
  // 100000 nested joints: an explicit stack, no recursion. Missing closing braces -> error.
  std::string text = "HIERARCHY\n";
  for (int i = 0; i < 100000; ++i)
    text += (i == 0 ? "ROOT j{ OFFSET 0 0 0 " : "JOINT j{ OFFSET 0 0 0 ");
  ExpectError(Parse(text), 2, "truncated hierarchy");
}

TEST(BvhReaderErrors, ReadMissingFile) {
  const auto r = ReadBvhFile("/nonexistent/dir/none.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(r.error().file, "/nonexistent/dir/none.bvh");
}

TEST(BvhReaderErrors, EveryPrefixOfAValidFileFailsCleanly) {
  // No prefix short of the whole text may parse (the last frame is required), none may crash.
  const std::string text = Hierarchy() + Motion("2", "0.5", "1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 9");
  for (std::size_t n = 0; n + 1 < text.size(); ++n) {
    const auto r = Parse(std::string_view(text).substr(0, n));
    EXPECT_FALSE(r.ok()) << "prefix of " << n << " bytes parsed";
    if (!r.ok()) {
      EXPECT_GE(r.error().line, 1);
    }
  }
  EXPECT_TRUE(Parse(text).ok());
}

// ---------------------------------------------------------------------------------------------
// Real data.

// Checks that every rotation is a finite unit quaternion and every root position finite.
void ExpectSaneClip(const Clip& clip, const std::string& name) {
  ASSERT_EQ(clip.rotations.size(),
            clip.frame_count() * static_cast<std::size_t>(clip.skeleton.joint_count()))
      << name;
  std::size_t bad = 0;
  for (const Eigen::Quaternionf& q : clip.rotations) {
    if (!q.coeffs().allFinite() || std::fabs(q.norm() - 1.0f) >= 1e-4f) ++bad;
  }
  EXPECT_EQ(bad, 0u) << name << ": rotations that are not finite unit quaternions";
  std::size_t bad_pos = 0;
  for (const Eigen::Vector3f& p : clip.root_positions) {
    if (!p.allFinite()) ++bad_pos;
  }
  EXPECT_EQ(bad_pos, 0u) << name;
  EXPECT_TRUE(clip.skeleton.IsValid()) << name;
}

TEST(BvhRealData, CmuFiles) {
  MOTIF_REQUIRE_SHARED_DATA();
  const std::array<std::pair<const char*, std::size_t>, 3> files = {
      {{"cmu-bvh/131/131_01.bvh", 994},
       {"cmu-bvh/131/131_02.bvh", 1247},
       {"cmu-bvh/131/131_03.bvh", 1102}}};
  for (const auto& [rel, frames] : files) {
    SCOPED_TRACE(rel);
    const std::string path = testing::SharedPath(rel);
    const auto r = ReadBvhFile(path);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    EXPECT_EQ(r->frame_count(), frames);
    EXPECT_EQ(r->skeleton.joint_count(), 31);
    EXPECT_EQ(r->channel_count, 96);
    EXPECT_EQ(r->skeleton.end_site_parents.size(), 7u);
    EXPECT_EQ(r->skeleton.names[0], "Hips");
    EXPECT_EQ(r->skeleton.parents[0], -1);
    EXPECT_NEAR(r->fps, 120.0, 1e-3);
    EXPECT_EQ(r->format, "bvh");
    ExpectSaneClip(*r, rel);
  }
}

TEST(BvhRealData, CmuFirstFrameValues) {
  MOTIF_REQUIRE_SHARED_DATA();
  // 131_01 frame 1 starts "5.2300 16.9002 -33.8986 -5.4029 9.8098 10.4956"; the root's
  // channels are Xposition Yposition Zposition Zrotation Yrotation Xrotation.
  const auto r = ReadBvhFile(testing::SharedPath("cmu-bvh/131/131_01.bvh"));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ExpectVec(r->root_positions[0], 5.23f, 16.9002f, -33.8986f);
  ExpectRotation(Rot(*r, 0, 0), Mul(Rz(-5.4029), Ry(9.8098), Rx(10.4956)), "131_01 f0 Hips");
}

// Minimal CSV (the labels have no quoted fields).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    if (!cell.empty() && cell.back() == '\r') cell.pop_back();
    out.push_back(cell);
  }
  return out;
}

TEST(BvhRealData, BandaiNamcoAllFilesMatchLabels) {
  MOTIF_REQUIRE_SHARED_DATA();
  const std::string root = testing::SharedPath("bandai-namco-1");
  std::ifstream csv(root + "/labels.csv");
  ASSERT_TRUE(csv.good()) << root << "/labels.csv";
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = SplitCsv(line);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int file_col = column("file"), frames_col = column("frames"), fps_col = column("fps"),
            joints_col = column("joints");
  ASSERT_GE(file_col, 0);
  ASSERT_GE(frames_col, 0);
  ASSERT_GE(fps_col, 0);
  ASSERT_GE(joints_col, 0);
  struct Label {
    long long frames;
    double fps;
    int joints;
  };
  std::map<std::string, Label> labels;  // by file name
  while (std::getline(csv, line)) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = SplitCsv(line);
    ASSERT_EQ(cells.size(), header.size()) << line;
    const std::string name =
        std::filesystem::path(cells[static_cast<std::size_t>(file_col)]).filename().string();
    const auto frames = ParseInt(cells[static_cast<std::size_t>(frames_col)]);
    const auto fps = ParseDouble(cells[static_cast<std::size_t>(fps_col)]);
    const auto joints = ParseInt(cells[static_cast<std::size_t>(joints_col)]);
    ASSERT_TRUE(frames && fps && joints) << line;
    labels[name] = Label{*frames, *fps, static_cast<int>(*joints)};
  }
  ASSERT_EQ(labels.size(), 174u);

  std::size_t parsed = 0;
  long long total_frames = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root + "/bvh")) {
    if (entry.path().extension() != ".bvh") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const auto it = labels.find(name);
    ASSERT_NE(it, labels.end()) << "no label row";
    const auto r = ReadBvhFile(entry.path().string());
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    EXPECT_EQ(static_cast<long long>(r->frame_count()), it->second.frames);
    EXPECT_NEAR(r->fps, it->second.fps, 1e-3);
    EXPECT_EQ(r->skeleton.joint_count(), it->second.joints);
    EXPECT_EQ(r->skeleton.joint_count(), 22);
    EXPECT_EQ(r->channel_count, 132);
    EXPECT_EQ(r->skeleton.names[0], "joint_Root");
    ExpectSaneClip(*r, name);
    total_frames += static_cast<long long>(r->frame_count());
    ++parsed;
  }
  EXPECT_EQ(parsed, 174u);
  EXPECT_EQ(total_frames, 31914);
}

TEST(BvhRealData, BundledSample) {
  const auto r = ReadBvhFile(testing::TestDataDir() + "/131_01.bvh");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->frame_count(), 994u);
  EXPECT_EQ(r->skeleton.joint_count(), 31);
  EXPECT_EQ(r->channel_count, 96);
  ExpectSaneClip(*r, "131_01.bvh");
}

}  // namespace
}  // namespace motif::stream
