// SPDX-License-Identifier: MIT
#include "motif/stream/asf_amc_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "motif/stream/motion_file.h"
#include "support/test_data.h"

namespace motif::stream {
namespace {

// ----- Independent reference: rotation matrices written out element by element (degrees). ----

double Rad(double deg) { return deg * M_PI / 180.0; }

Eigen::Matrix3d Rx(double deg) {
  const double c = std::cos(Rad(deg)), s = std::sin(Rad(deg));
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, c, -s, 0, s, c;
  return m;
}
Eigen::Matrix3d Ry(double deg) {
  const double c = std::cos(Rad(deg)), s = std::sin(Rad(deg));
  Eigen::Matrix3d m;
  m << c, 0, s, 0, 1, 0, -s, 0, c;
  return m;
}
Eigen::Matrix3d Rz(double deg) {
  const double c = std::cos(Rad(deg)), s = std::sin(Rad(deg));
  Eigen::Matrix3d m;
  m << c, -s, 0, s, c, 0, 0, 0, 1;
  return m;
}

// C * M * C^-1 by matrix products (C is a rotation: C^-1 = C^T).
Eigen::Matrix3d Conjugate(const Eigen::Matrix3d& c, const Eigen::Matrix3d& m) {
  return c * m * c.transpose();
}

double MaxDiff(const Eigen::Quaternionf& q, const Eigen::Matrix3d& expected) {
  return (q.cast<double>().toRotationMatrix() - expected).cwiseAbs().maxCoeff();
}

std::string Crlf(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

// ----- A small skeleton exercising the ASF features. -----

// Segments after parsing (depth-first): root, Hip, thigh, shin, arm.
const char* const kAsf = R"(# An ASF written by hand  # with a second hash
:version 1.10
:name test skeleton   # trailing comment
:units
  mass 1.0
  length 0.45
  angle deg
:documentation
  Free text with a :colon inside, (parens), and the words begin end root
  second line # and a comment
:root
   order TX RZ TY RY TZ RX    # interleaved
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name Hip          # no dof: identity
     direction 0 -1 0
     length 2
     axis 0 0 0 XYZ
  end
  begin
     id 2
     name thigh
     direction 0.6 -0.8 0
     length 5
     axis 10 20 30 ZXY
     bodymass 3.5
    dof rz rx
    limits (-160.0 20.0)
           (-70.0,70.0)
  end
  begin
    id 3
    name shin
    direction 0 -1 0
    length 4
    axis 0 0 20 XYZ
    dof rx ry rz
    limits (-inf inf) (-10 10)
           (-5 5)
  end
  begin
    id 4
    name arm
    direction 1 0 0
    length 3
    axis -90 0 45 YZX
    dof ry tx
  end
:hierarchy
  begin
    ROOT hip arm    # several children on one line, names in another case
    hip thigh
    thigh shin
  end
)";

// Frame 7 then 8, with comments, a non-UTF-8 first line and bones in varying order.
const char* const kAmc =
    "#!OML:ASF F:\\VICON\\USERDATA\\caf\xE9\\skel.ASF\n"
    ":FULLY-SPECIFIED\n"
    ":DEGREES\n"
    "# a comment line\n"
    "7\n"
    "root 1 2 3 10 20 30   # tx rz ty ry tz rx\n"
    "thigh 15 -25\n"
    "  # an indented comment between bone lines\n"
    "shin 5 10 -20\n"
    "arm 40 99\n"
    "8   # frame number with a comment\n"
    "arm -30 1#comment right after a value\n"
    "shin 0 0 0\n"
    "THIGH 0 90\n"
    "root -1 -2 -3 0 0 0\n";

// Expected local rotations of frame 7 of kAmc (in degrees), composed independently.
Eigen::Matrix3d ThighC() { return Ry(30) * Rx(20) * Rz(10); }  // axis 10 20 30 ZXY
Eigen::Matrix3d ArmC() { return Rx(45) * Rz(0) * Ry(-90); }    // axis -90 0 45 YZX

void ExpectFrame7(const Clip& clip) {
  ASSERT_GE(clip.frame_count(), 1u);
  const auto pose = clip.Pose(0);
  // root: values in order TX RZ TY RY TZ RX = 1 2 3 10 20 30 -> rotations Z, Y, X about fixed axes.
  EXPECT_LT(MaxDiff(pose[0], Rx(30) * Ry(10) * Rz(2)), 1e-5);
  EXPECT_FLOAT_EQ(clip.root_positions[0].x(), 1.0f);
  EXPECT_FLOAT_EQ(clip.root_positions[0].y(), 3.0f);
  EXPECT_FLOAT_EQ(clip.root_positions[0].z(), 20.0f);
  // Hip: no dof.
  EXPECT_LT(MaxDiff(pose[1], Eigen::Matrix3d::Identity()), 1e-7);
  // thigh: dof rz rx = 15 -25 -> M = Rx(-25) * Rz(15).
  EXPECT_LT(MaxDiff(pose[2], Conjugate(ThighC(), Rx(-25) * Rz(15))), 1e-5);
  // shin: dof rx ry rz = 5 10 -20, axis 0 0 20 XYZ.
  EXPECT_LT(MaxDiff(pose[3], Conjugate(Rz(20), Rz(-20) * Ry(10) * Rx(5))), 1e-5);
  // arm: dof ry tx = 40 99 (the translation takes a slot but is not a rotation).
  EXPECT_LT(MaxDiff(pose[4], Conjugate(ArmC(), Ry(40))), 1e-5);
}

TEST(AsfParse, SkeletonLayout) {
  auto asf = ParseAsf(kAsf, "t.asf");
  ASSERT_TRUE(asf.ok()) << asf.error().ToString();
  const Skeleton& sk = asf->skeleton;
  ASSERT_EQ(sk.joint_count(), 5);
  EXPECT_EQ(sk.names, (std::vector<std::string>{"root", "Hip", "thigh", "shin", "arm"}));
  EXPECT_EQ(sk.parents, (std::vector<int>{-1, 0, 1, 2, 0}));
  EXPECT_TRUE(sk.IsValid());
  EXPECT_TRUE(sk.offsets[0].isZero());
  EXPECT_TRUE(sk.offsets[1].isZero());                             // child of root
  EXPECT_TRUE(sk.offsets[2].isApprox(Eigen::Vector3f(0, -2, 0)));  // Hip's direction * length
  EXPECT_TRUE(sk.offsets[3].isApprox(Eigen::Vector3f(3, -4, 0)));  // thigh's
  EXPECT_TRUE(sk.offsets[4].isZero());
  // Leaf bones get an end site at their own tip.
  EXPECT_EQ(sk.end_site_parents, (std::vector<int>{3, 4}));
  EXPECT_TRUE(sk.end_site_offsets[0].isApprox(Eigen::Vector3f(0, -4, 0)));
  EXPECT_TRUE(sk.end_site_offsets[1].isApprox(Eigen::Vector3f(3, 0, 0)));
  EXPECT_EQ(asf->dofs[0], (std::vector<int>{kAsfTx, kAsfRz, kAsfTy, kAsfRy, kAsfTz, kAsfRx}));
  EXPECT_TRUE(asf->dofs[1].empty());
  EXPECT_EQ(asf->dofs[2], (std::vector<int>{kAsfRz, kAsfRx}));
  EXPECT_EQ(asf->dofs[3], (std::vector<int>{kAsfRx, kAsfRy, kAsfRz}));
  EXPECT_EQ(asf->dofs[4], (std::vector<int>{kAsfRy, kAsfTx}));
  EXPECT_EQ(asf->dof_total, 13);
  EXPECT_TRUE(asf->degrees);
  EXPECT_DOUBLE_EQ(asf->length_scale, 0.45);
  EXPECT_EQ(asf->name, "test skeleton");
  EXPECT_EQ(asf->version, "1.10");
  EXPECT_EQ(asf->documentation,
            "Free text with a :colon inside, (parens), and the words begin end root\nsecond line");
  EXPECT_LT((asf->axis[2].toRotationMatrix() - ThighC()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((asf->axis[4].toRotationMatrix() - ArmC()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(AmcParse, DecodesRotationsPositionsAndFrameNumbers) {
  auto asf = ParseAsf(kAsf, "t.asf");
  ASSERT_TRUE(asf.ok()) << asf.error().ToString();
  auto clip = ParseAmc(*asf, kAmc, "t.amc", 0);
  ASSERT_TRUE(clip.ok()) << clip.error().ToString();
  EXPECT_EQ(clip->format, "asf/amc");
  EXPECT_EQ(clip->frame_count(), 2u);
  EXPECT_EQ(clip->rotations.size(), 10u);
  EXPECT_EQ(clip->channel_count, 13);
  EXPECT_EQ(clip->first_frame_number, 7);
  EXPECT_DOUBLE_EQ(clip->fps, 120.0);
  ExpectFrame7(*clip);
  // Frame 8: bones in another order, THIGH in upper case.
  const auto pose = clip->Pose(1);
  // root "-1 -2 -3 0 0 0" in order TX RZ TY RY TZ RX.
  EXPECT_LT(MaxDiff(pose[0], Rz(-2)), 1e-6);
  EXPECT_TRUE(clip->root_positions[1].isApprox(Eigen::Vector3f(-1, -3, 0)));
  EXPECT_LT(MaxDiff(pose[2], Conjugate(ThighC(), Rx(90))), 1e-5);
  EXPECT_LT(MaxDiff(pose[3], Eigen::Matrix3d::Identity()), 1e-6);
  EXPECT_LT(MaxDiff(pose[4], Conjugate(ArmC(), Ry(-30))), 1e-5);
  for (const auto& q : clip->rotations) EXPECT_NEAR(q.norm(), 1.0f, 1e-6f);
}

TEST(AmcParse, CrlfGivesTheSameResult) {
  auto asf = ParseAsf(Crlf(kAsf), "t.asf");
  ASSERT_TRUE(asf.ok()) << asf.error().ToString();
  EXPECT_EQ(asf->skeleton.names.size(), 5u);
  auto clip = ParseAmc(*asf, Crlf(kAmc), "t.amc", 30);
  ASSERT_TRUE(clip.ok()) << clip.error().ToString();
  EXPECT_EQ(clip->frame_count(), 2u);
  EXPECT_DOUBLE_EQ(clip->fps, 30.0);
  ExpectFrame7(*clip);
}

// The same skeleton in radians: axis angles and motion values are radians.
TEST(AmcParse, RadiansFromAsfUnits) {
  const std::string asf_text = R"(:units
  angle rad
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    name b
    direction 0 1 0
    length 1
    axis 0 0 0.5 XYZ
    dof rz rx
  end
:hierarchy
  begin
    root b
  end
)";
  auto asf = ParseAsf(asf_text, "r.asf");
  ASSERT_TRUE(asf.ok()) << asf.error().ToString();
  EXPECT_FALSE(asf->degrees);
  const Eigen::Matrix3d c = Rz(0.5 * 180 / M_PI);
  const Eigen::Matrix3d m = Rx(-0.25 * 180 / M_PI) * Rz(0.75 * 180 / M_PI);
  {
    auto clip = ParseAmc(*asf, ":FULLY-SPECIFIED\n1\nroot 0 0 0 0 0 0\nb 0.75 -0.25\n", "r.amc", 0);
    ASSERT_TRUE(clip.ok()) << clip.error().ToString();
    EXPECT_LT(MaxDiff(clip->Pose(0)[1], Conjugate(c, m)), 1e-5);
  }
  {
    // An AMC :DEGREES header overrides the ASF's unit for the motion values (not for the axis).
    auto clip = ParseAmc(*asf, ":DEGREES\n1\nroot 0 0 0 0 0 0\nb 30 40\n", "r.amc", 0);
    ASSERT_TRUE(clip.ok()) << clip.error().ToString();
    EXPECT_LT(MaxDiff(clip->Pose(0)[1], Conjugate(c, Rx(40) * Rz(30))), 1e-5);
  }
}

TEST(AmcParse, RadiansHeaderOverridesDegreesAsf) {
  auto asf = ParseAsf(kAsf, "t.asf");
  ASSERT_TRUE(asf.ok()) << asf.error().ToString();
  auto clip =
      ParseAmc(*asf, ":RADIANS\n1\nroot 0 0 0 0 0 0\nthigh 0 1\nshin 0 0 0\narm 0 0\n", "t.amc", 0);
  ASSERT_TRUE(clip.ok()) << clip.error().ToString();
  EXPECT_LT(MaxDiff(clip->Pose(0)[2], Conjugate(ThighC(), Rx(180 / M_PI))), 1e-5);
}

TEST(AmcParse, SegmentWithoutDofMayAppearEmpty) {
  auto asf = ParseAsf(kAsf, "t.asf");
  ASSERT_TRUE(asf.ok());
  auto clip =
      ParseAmc(*asf, "1\nroot 0 0 0 0 0 0\nhip\nthigh 0 0\nshin 0 0 0\narm 0 0\n", "t.amc", 0);
  ASSERT_TRUE(clip.ok()) << clip.error().ToString();
  auto bad =
      ParseAmc(*asf, "1\nroot 0 0 0 0 0 0\nhip 4\nthigh 0 0\nshin 0 0 0\narm 0 0\n", "t.amc", 0);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().line, 3);
  EXPECT_NE(bad.error().message.find("expected 0 values for bone 'Hip' in frame 1, got 1"),
            std::string::npos)
      << bad.error().message;
}

// ----- Malformed AMC: one rule per test. -----

struct AmcError {
  int line;
  std::string message;
};

AmcError ParseBadAmc(const std::string& amc) {
  auto asf = ParseAsf(kAsf, "t.asf");
  EXPECT_TRUE(asf.ok());
  if (!asf.ok()) return {-1, ""};
  auto clip = ParseAmc(*asf, amc, "bad.amc", 0);
  EXPECT_FALSE(clip.ok());
  if (clip.ok()) return {-1, ""};
  EXPECT_EQ(clip.error().file, "bad.amc");
  EXPECT_EQ(clip.error().code, ErrorCode::kParse);
  return {clip.error().line, clip.error().message};
}

const char* const kGoodFrame1 = "1\nroot 0 0 0 0 0 0\nthigh 0 0\nshin 0 0 0\narm 0 0\n";

#define EXPECT_AMC_ERROR(amc, want_line, substring)                       \
  do {                                                                    \
    const AmcError e = ParseBadAmc(amc);                                  \
    EXPECT_EQ(e.line, want_line) << e.message;                            \
    EXPECT_NE(e.message.find(substring), std::string::npos) << e.message; \
  } while (false)

TEST(AmcErrors, Empty) {
  EXPECT_AMC_ERROR("", 1, "no frames");
  EXPECT_AMC_ERROR("#!OML:ASF x\n:FULLY-SPECIFIED\n:DEGREES\n", 3, "no frames");
}

TEST(AmcErrors, TruncatedLastFrame) {
  EXPECT_AMC_ERROR(std::string(kGoodFrame1) + "2\nroot 0 0 0 0 0 0\nthigh 0 0\n", 6,
                   "frame 2 has no line for bone 'shin'");
  EXPECT_AMC_ERROR(std::string(kGoodFrame1) + "2\nroot 0 0 0 0 0 0\nthigh 0 0\n", 6,
                   "ends inside this frame");
  EXPECT_AMC_ERROR(std::string(kGoodFrame1) + "2\n", 6, "frame 2 has no line for bone 'root'");
}

TEST(AmcErrors, TruncatedLine) {
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0\nshin 1 2", 4,
                   "expected 3 values for bone 'shin' in frame 1, got 2");
}

TEST(AmcErrors, TooManyValues) {
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0 7 8\nshin 1 2 3\narm 0 0\n", 3,
                   "expected 2 values for bone 'thigh' in frame 1, got 4");
  // Values may not continue on the next line: the line is the unit.
  EXPECT_AMC_ERROR("1\nroot 0 0 0\n0 0 0\nthigh 0 0\nshin 0 0 0\narm 0 0\n", 2,
                   "expected 6 values for bone 'root' in frame 1, got 3");
}

TEST(AmcErrors, NonNumber) {
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0\nshin 1 x 3\narm 0 0\n", 4,
                   "expected a number for value 2 (ry) of bone 'shin' in frame 1, got 'x'");
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0\nshin 1 2,5 3\narm 0 0\n", 4, "got '2,5'");
}

TEST(AmcErrors, NanAndInfinity) {
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh nan 0\nshin 1 2 3\narm 0 0\n", 3, "got 'nan'");
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0\nshin 1 2 3\narm -inf 0\n", 5, "got '-inf'");
  EXPECT_AMC_ERROR("1\nroot 0 1e999 0 0 0 0\nthigh 0 0\nshin 1 2 3\narm 0 0\n", 2, "got '1e999'");
  EXPECT_AMC_ERROR("1\nroot 0 1e300 0 0 0 0\nthigh 0 0\nshin 1 2 3\narm 0 0\n", 2,
                   "does not fit a float");
}

TEST(AmcErrors, UnknownBone) {
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0\nelbow 1 2 3\n", 4,
                   "unknown bone 'elbow' in frame 1");
}

TEST(AmcErrors, MissingBone) {
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0\nshin 0 0 0\n2\nroot 0 0 0 0 0 0\n", 1,
                   "frame 1 has no line for bone 'arm'");
}

TEST(AmcErrors, DuplicateBone) {
  EXPECT_AMC_ERROR("1\nroot 0 0 0 0 0 0\nthigh 0 0\nshin 0 0 0\nThigh 0 0\narm 0 0\n", 5,
                   "bone 'Thigh' appears twice in frame 1");
}

TEST(AmcErrors, BadFrameNumbers) {
  const std::string two = std::string(kGoodFrame1) + "3\nroot 0 0 0 0 0 0\n";
  EXPECT_AMC_ERROR(two, 6, "expected frame number 2 after frame 1, got '3'");
  EXPECT_AMC_ERROR(std::string(kGoodFrame1) + "1\n", 6, "expected frame number 2");
  // An incomplete frame is reported before a wrong number of the frame after it.
  EXPECT_AMC_ERROR(std::string(kGoodFrame1) + "2\nroot 0 0 0 0 0 0\n5\n", 6,
                   "frame 2 has no line for bone 'thigh'");
  EXPECT_AMC_ERROR("1 root\n", 1, "alone on its line");
  EXPECT_AMC_ERROR(":DEGREES\nroot 0 0 0 0 0 0\n", 2, "expected a frame number");
  EXPECT_AMC_ERROR("frame1\n", 1, "expected a frame number");
  EXPECT_AMC_ERROR("99999999999\n", 1, "out of range");
}

TEST(AmcErrors, HeaderAfterFrames) {
  EXPECT_AMC_ERROR(std::string(kGoodFrame1) + ":DEGREES\n", 6, "after the first frame");
}

TEST(AmcErrors, InvalidFps) {
  auto asf = ParseAsf(kAsf, "t.asf");
  ASSERT_TRUE(asf.ok());
  auto clip = ParseAmc(*asf, kGoodFrame1, "t.amc", std::nan(""));
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.error().code, ErrorCode::kInvalidArgument);
}

// ----- Malformed ASF. -----

struct AsfError {
  int line;
  std::string message;
};

AsfError ParseBadAsf(const std::string& text) {
  auto asf = ParseAsf(text, "bad.asf");
  EXPECT_FALSE(asf.ok());
  if (asf.ok()) return {-1, ""};
  EXPECT_EQ(asf.error().file, "bad.asf");
  return {asf.error().line, asf.error().message};
}

#define EXPECT_ASF_ERROR(text, want_line, substring)                      \
  do {                                                                    \
    const AsfError e = ParseBadAsf(text);                                 \
    EXPECT_EQ(e.line, want_line) << e.message;                            \
    EXPECT_NE(e.message.find(substring), std::string::npos) << e.message; \
  } while (false)

const char* const kRoot = ":root\n order TX TY TZ RX RY RZ\n axis XYZ\n";

TEST(AsfErrors, EmptyAndMissingSections) {
  EXPECT_ASF_ERROR("", 0, "empty ASF file");
  EXPECT_ASF_ERROR("  # only a comment\n", 0, "empty ASF file");
  EXPECT_ASF_ERROR(":bonedata\n:hierarchy\nbegin\nend\n", 0, "missing ':root'");
  EXPECT_ASF_ERROR(kRoot, 0, "missing ':bonedata'");
  EXPECT_ASF_ERROR("order TX\n", 1, "expected a section keyword");
}

TEST(AsfErrors, BoneWithoutName) {
  EXPECT_ASF_ERROR(std::string(kRoot) + ":bonedata\n begin\n  id 1\n  dof rx\n end\n", 5,
                   "bone block without a 'name'");
}

TEST(AsfErrors, UnclosedBoneBlock) {
  EXPECT_ASF_ERROR(std::string(kRoot) + ":bonedata\n begin\n  name a\n:hierarchy\n", 7,
                   "not closed");
}

TEST(AsfErrors, DuplicateBoneAndDof) {
  EXPECT_ASF_ERROR(std::string(kRoot) + ":bonedata\n begin\n name a\n end\n begin\n name A\n end\n",
                   8, "bone 'A' is defined twice");
  EXPECT_ASF_ERROR(std::string(kRoot) + ":bonedata\n begin\n name a\n dof rx ry rx\n end\n", 7,
                   "dof 'rx' listed twice");
}

const char* const kTwoBones = ":bonedata\n begin\n name a\n end\n begin\n name b\n end\n";

TEST(AsfErrors, UnknownNameInHierarchy) {
  EXPECT_ASF_ERROR(std::string(kRoot) + kTwoBones + ":hierarchy\n begin\n root a c\n end\n", 13,
                   "unknown segment 'c' in :hierarchy");
  EXPECT_ASF_ERROR(std::string(kRoot) + kTwoBones + ":hierarchy\n begin\n root a\n x b\n end\n", 14,
                   "unknown segment 'x'");
}

TEST(AsfErrors, ChildListedTwice) {
  EXPECT_ASF_ERROR(std::string(kRoot) + kTwoBones + ":hierarchy\n begin\n root a b\n a b\n end\n",
                   14, "segment 'b' is listed twice as a child (first on line 13)");
  EXPECT_ASF_ERROR(std::string(kRoot) + kTwoBones + ":hierarchy\n begin\n a root\n end\n", 13,
                   "the root cannot be the child");
}

TEST(AsfErrors, UnreachableSegment) {
  // a -> b -> a is a cycle that the root never reaches.
  EXPECT_ASF_ERROR(std::string(kRoot) + kTwoBones + ":hierarchy\n begin\n a b\n b a\n end\n", 5,
                   "bone 'a' is not reachable from the root");
  EXPECT_ASF_ERROR(std::string(kRoot) + kTwoBones + ":hierarchy\n begin\n root a\n end\n", 8,
                   "bone 'b' is not reachable from the root");
  EXPECT_ASF_ERROR(std::string(kRoot) + kTwoBones, 5, "(no ':hierarchy' section)");
}

TEST(AsfErrors, BadValues) {
  EXPECT_ASF_ERROR(":units\n angle grad\n", 2, "expected 'deg' or 'rad'");
  EXPECT_ASF_ERROR(":root\n order TX TY QQ\n", 2, "unexpected 'QQ' in :root");
  EXPECT_ASF_ERROR(std::string(kRoot) + ":bonedata\n begin\n name a\n dof rx rw rz\n end\n", 7,
                   "unexpected 'rw' in bone 'a'");
  EXPECT_ASF_ERROR(":root\n order\n axis XYZ\n", 2, "expected root order tokens");
  EXPECT_ASF_ERROR(":root\n axis XQZ\n", 2, "expected an axis order");
  EXPECT_ASF_ERROR(std::string(kRoot) + ":bonedata\n begin\n name a\n direction 1 nan 0\n end\n", 7,
                   "got 'nan'");
  EXPECT_ASF_ERROR(std::string(kRoot) +
                       ":bonedata\n begin\n name a\n length 1e300\n"
                       " direction 1e10 0 0\n end\n",
                   5, "too long");
  EXPECT_ASF_ERROR(std::string(kRoot) + ":bonedata\n begin\n name a\n axis 0 0 0 dof rx\n end\n", 7,
                   "expected an axis order such as XYZ");
  EXPECT_ASF_ERROR(
      std::string(kRoot) + ":bonedata\n begin\n name a\n dof rx ry\n limits (0 1)\n end\n", 8,
      "expected 2 (min max) pairs");
}

// ----- FindAsfFor / ReadAsfAmc with temporary folders. -----

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("motif_asf_test_" + std::to_string(rd()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string Write(const std::string& name, const std::string& text = "") const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

TEST(AsfFind, SingleAsf) {
  TempDir dir;
  dir.Write("skeleton.ASF");
  dir.Write("notes.txt");
  const std::string amc = dir.Write("take.amc");
  auto found = FindAsfFor(amc);
  ASSERT_TRUE(found.ok()) << found.error().ToString();
  EXPECT_EQ(*found, dir.Path("skeleton.ASF"));
}

TEST(AsfFind, LongestPrefixWins) {
  TempDir dir;
  dir.Write("0.asf");
  dir.Write("05.asf");
  dir.Write("06.asf");
  dir.Write("charleston.asf");
  auto a = FindAsfFor(dir.Write("05_01.amc"));
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_EQ(*a, dir.Path("05.asf"));
  auto b = FindAsfFor(dir.Write("charleston1.amc"));
  ASSERT_TRUE(b.ok()) << b.error().ToString();
  EXPECT_EQ(*b, dir.Path("charleston.asf"));
}

TEST(AsfFind, NoneIsNotFound) {
  TempDir dir;
  const std::string amc = dir.Write("take.amc");
  auto none = FindAsfFor(amc);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(none.error().file, amc);
  EXPECT_NE(none.error().message.find("--asf"), std::string::npos);
  dir.Write("a.asf");
  dir.Write("b.asf");
  auto several = FindAsfFor(amc);
  ASSERT_FALSE(several.ok());
  EXPECT_EQ(several.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(several.error().file, amc);
  EXPECT_NE(several.error().message.find("--asf"), std::string::npos);
}

TEST(AsfFind, ReadAsfAmcReportsMissingAsfAndNamesFiles) {
  TempDir dir;
  const std::string amc = dir.Write("take.amc", kAmc);
  auto missing = ReadAsfAmc(amc, "", 0);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("--asf"), std::string::npos);

  // An ASF error names the ASF.
  const std::string bad_asf = dir.Write("take.asf", ":root\n axis XQZ\n");
  auto bad = ReadAsfAmc(amc, "", 0);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().file, bad_asf);
  EXPECT_EQ(bad.error().line, 2);

  // Found automatically, and through ReadMotionFile with an fps override.
  dir.Write("take.asf", kAsf);
  auto clip = ReadAsfAmc(amc, "", -1);
  ASSERT_TRUE(clip.ok()) << clip.error().ToString();
  EXPECT_DOUBLE_EQ(clip->fps, 120.0);
  ExpectFrame7(*clip);
  auto via = ReadMotionFile(amc, ReadOptions{dir.Path("take.asf"), 60});
  ASSERT_TRUE(via.ok()) << via.error().ToString();
  EXPECT_DOUBLE_EQ(via->fps, 60.0);

  // An AMC error names the AMC; a missing AMC is reported as such.
  const std::string bad_amc = dir.Write("bad.amc", "1\nroot 0 0 0 0 0 0\nthigh 0\n");
  auto e = ReadAsfAmc(bad_amc, dir.Path("take.asf"), 0);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().file, bad_amc);
  EXPECT_EQ(e.error().line, 3);
  auto gone = ReadAsfAmc(dir.Path("gone.amc"), "", 0);
  ASSERT_FALSE(gone.ok());
  EXPECT_EQ(gone.error().file, dir.Path("gone.amc"));
}

// ----- Bundled and real data. -----

void ExpectCmuClip(const Clip& clip, std::size_t frames, const std::string& what) {
  EXPECT_EQ(clip.frame_count(), frames) << what;
  EXPECT_EQ(clip.skeleton.joint_count(), 31) << what;
  EXPECT_EQ(clip.channel_count, 62) << what;
  EXPECT_EQ(clip.first_frame_number, 1) << what;
  EXPECT_TRUE(clip.skeleton.IsValid()) << what;
  EXPECT_EQ(clip.skeleton.names[0], "root") << what;
  EXPECT_EQ(clip.skeleton.end_site_parents.size(), 7u) << what;  // toes, fingers, thumbs, head
  ASSERT_EQ(clip.rotations.size(), frames * 31) << what;
  // Plain loops over the raw floats: Eigen expressions are slow in Debug and this sees 2.3M.
  std::size_t bad = 0;
  for (const auto& r : clip.rotations) {
    const float* q = r.coeffs().data();
    const double n2 =
        double{q[0]} * q[0] + double{q[1]} * q[1] + double{q[2]} * q[2] + double{q[3]} * q[3];
    if (!std::isfinite(n2) || std::fabs(n2 - 1.0) > 2e-5) ++bad;
  }
  EXPECT_EQ(bad, 0u) << what;
  for (const auto& r : clip.root_positions) {
    const float* p = r.data();
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) ++bad;
  }
  EXPECT_EQ(bad, 0u) << what;
}

TEST(AsfAmcBundled, CharlestonParsesWithoutSharedData) {
  const std::string dir = motif::testing::TestDataDir();
  auto one = ReadAsfAmc(dir + "/charleston1.amc", "", 0);
  ASSERT_TRUE(one.ok()) << one.error().ToString();
  ExpectCmuClip(*one, 506, "charleston1");
  auto two = ReadAsfAmc(dir + "/charleston2.amc", dir + "/charleston.asf", 0);
  ASSERT_TRUE(two.ok()) << two.error().ToString();
  ExpectCmuClip(*two, 546, "charleston2");
  EXPECT_EQ(one->skeleton, two->skeleton);
}

TEST(AsfAmcRealData, EveryCmuFileParsesWithItsFrameCount) {
  MOTIF_REQUIRE_SHARED_DATA();
  // Frame counts from /work/shared/data/README.md.
  const std::vector<std::pair<std::string, std::size_t>> kFiles = {
      {"gsimchoni/backflip.amc", 247},
      {"gsimchoni/charleston1.amc", 506},
      {"gsimchoni/charleston2.amc", 546},
      {"gsimchoni/lambada.amc", 2180},
      {"gsimchoni/pirouette.amc", 591},
      {"gsimchoni/zombie.amc", 1558},
      {"05/05_01.amc", 598},
      {"05/05_02.amc", 1123},
      {"05/05_03.amc", 434},
      {"05/05_04.amc", 1199},
      {"05/05_05.amc", 915},
      {"05/05_06.amc", 885},
      {"05/05_07.amc", 1191},
      {"05/05_08.amc", 721},
      {"05/05_09.amc", 1143},
      {"05/05_10.amc", 817},
      {"05/05_11.amc", 591},
      {"05/05_12.amc", 1354},
      {"05/05_13.amc", 1095},
      {"05/05_14.amc", 642},
      {"05/05_15.amc", 540},
      {"05/05_16.amc", 525},
      {"05/05_17.amc", 1043},
      {"05/05_18.amc", 1829},
      {"05/05_19.amc", 860},
      {"05/05_20.amc", 1095},
      {"55/55_12.amc", 2075},
      {"55/55_25.amc", 3188},
      {"55/55_27.amc", 5003},
      {"60/60_01.amc", 2242},
      {"60/60_02.amc", 2101},
      {"60/60_03.amc", 1830},
      {"60/60_04.amc", 1871},
      {"60/60_05.amc", 1678},
      {"60/60_06.amc", 1772},
      {"60/60_07.amc", 2071},
      {"60/60_08.amc", 3421},
      {"60/60_09.amc", 2575},
      {"60/60_10.amc", 1197},
      {"60/60_11.amc", 2108},
      {"60/60_12.amc", 1690},
      {"60/60_13.amc", 2271},
      {"60/60_14.amc", 1949},
      {"60/60_15.amc", 2140},
      {"61/61_01.amc", 2242},
      {"61/61_02.amc", 2101},
      {"61/61_03.amc", 1830},
      {"61/61_04.amc", 1871},
      {"61/61_05.amc", 1678},
  };
  // The table must cover every .amc on disk.
  std::size_t on_disk = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(motif::testing::SharedPath("cmu-amc"))) {
    if (e.path().extension() == ".amc") ++on_disk;
  }
  EXPECT_EQ(on_disk, kFiles.size());
  std::size_t total = 0;
  for (const auto& [rel, frames] : kFiles) {
    auto clip = ReadAsfAmc(motif::testing::SharedPath("cmu-amc/" + rel), "", 0);
    ASSERT_TRUE(clip.ok()) << clip.error().ToString();
    ExpectCmuClip(*clip, frames, rel);
    total += clip->frame_count();
  }
  EXPECT_EQ(total, 75132u);
}

TEST(AsfAmcRealData, FirstFrameOf0501MatchesHandComputedRotation) {
  MOTIF_REQUIRE_SHARED_DATA();
  auto clip = ReadAsfAmc(motif::testing::SharedPath("cmu-amc/05/05_01.amc"), "", 0);
  ASSERT_TRUE(clip.ok()) << clip.error().ToString();
  const Skeleton& sk = clip->skeleton;
  const int lfemur = sk.Find("lfemur");
  const int lhip = sk.Find("lhipjoint");
  ASSERT_GE(lfemur, 0);
  ASSERT_GE(lhip, 0);
  EXPECT_EQ(sk.parents[static_cast<std::size_t>(lfemur)], lhip);
  EXPECT_EQ(sk.parents[static_cast<std::size_t>(lhip)], 0);
  // lfemur's offset = lhipjoint's direction * length in 05.asf.
  EXPECT_TRUE(sk.offsets[static_cast<std::size_t>(lfemur)].isApprox(
      Eigen::Vector3f(0.653368f, -0.678499f, 0.335782f) * 2.51848f, 1e-5f));
  // Frame 1: "lfemur -23.3432 -9.63608 -22.465", axis 0 0 20 XYZ, dof rx ry rz.
  const Eigen::Matrix3d expected = Conjugate(Rz(20), Rz(-22.465) * Ry(-9.63608) * Rx(-23.3432));
  EXPECT_LT(MaxDiff(clip->Pose(0)[static_cast<std::size_t>(lfemur)], expected), 1e-5);
  // "root 1.01254 16.5239 -34.8207 12.4295 1.23383 -0.941524".
  EXPECT_TRUE(clip->root_positions[0].isApprox(Eigen::Vector3f(1.01254f, 16.5239f, -34.8207f)));
  EXPECT_LT(MaxDiff(clip->Pose(0)[0], Rz(-0.941524) * Ry(1.23383) * Rx(12.4295)), 1e-5);
  // ltibia has only rx: "ltibia 30.0825", axis 0 0 20.
  const int ltibia = sk.Find("ltibia");
  ASSERT_GE(ltibia, 0);
  EXPECT_LT(
      MaxDiff(clip->Pose(0)[static_cast<std::size_t>(ltibia)], Conjugate(Rz(20), Rx(30.0825))),
      1e-5);
}

// Forward kinematics with the Clip conventions (global R = R_parent * local, joint position =
// parent position + R_parent * offset, end site = joint + R_joint * offset) must give a standing
// human: a wrong axis/dof convention or offset rule puts the feet or the head elsewhere.
TEST(AsfAmcRealData, ForwardKinematicsLooksHuman) {
  MOTIF_REQUIRE_SHARED_DATA();
  for (const char* rel : {"cmu-amc/05/05_01.amc", "cmu-amc/60/60_01.amc"}) {
    auto clip = ReadAsfAmc(motif::testing::SharedPath(rel), "", 0);
    ASSERT_TRUE(clip.ok()) << clip.error().ToString();
    const Skeleton& sk = clip->skeleton;
    const auto joints = static_cast<std::size_t>(sk.joint_count());
    std::vector<Eigen::Quaternionf> rot(joints);
    std::vector<Eigen::Vector3f> pos(joints);
    const auto pose = clip->Pose(0);
    for (std::size_t j = 0; j < joints; ++j) {
      const int p = sk.parents[j];
      if (p < 0) {
        rot[j] = pose[j];
        pos[j] = clip->root_positions[0];
      } else {
        const auto pj = static_cast<std::size_t>(p);
        rot[j] = rot[pj] * pose[j];
        pos[j] = pos[pj] + rot[pj] * sk.offsets[j];
      }
    }
    const double to_m = 1.0 / 0.45 * 0.0254;  // CMU FAQ
    auto tip_height = [&](const std::string& name) {
      for (std::size_t e = 0; e < sk.end_site_parents.size(); ++e) {
        const auto j = static_cast<std::size_t>(sk.end_site_parents[e]);
        if (sk.names[j] == name) return (pos[j] + rot[j] * sk.end_site_offsets[e]).y() * to_m;
      }
      ADD_FAILURE() << "no end site on " << name;
      return 0.0;
    };
    EXPECT_NEAR(tip_height("ltoes"), 0.0, 0.12) << rel;
    EXPECT_NEAR(tip_height("rtoes"), 0.0, 0.12) << rel;
    EXPECT_GT(tip_height("head"), 1.4) << rel;
    EXPECT_LT(tip_height("head"), 1.9) << rel;
  }
}

TEST(AsfAmcRealData, PirouetteEquals0511) {
  MOTIF_REQUIRE_SHARED_DATA();
  auto a = ReadAsfAmc(motif::testing::SharedPath("cmu-amc/gsimchoni/pirouette.amc"), "", 0);
  auto b = ReadAsfAmc(motif::testing::SharedPath("cmu-amc/05/05_11.amc"), "", 0);
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  ASSERT_TRUE(b.ok()) << b.error().ToString();
  ASSERT_EQ(a->frame_count(), b->frame_count());
  EXPECT_EQ(a->skeleton.names, b->skeleton.names);
  EXPECT_EQ(a->root_positions, b->root_positions);
  ASSERT_EQ(a->rotations.size(), b->rotations.size());
  // pirouette.asf writes "axis 180 30 90" where 05.asf has "-180 30 90" (rhumerus, rradius): the
  // same frame C up to rounding (measured: a few hundred coefficients differ by ~1e-16), so
  // compare coefficients (same sign expected) with a tight tolerance instead of bitwise.
  float worst = 0;
  for (std::size_t i = 0; i < a->rotations.size(); ++i) {
    const float* p = a->rotations[i].coeffs().data();
    const float* q = b->rotations[i].coeffs().data();
    for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(p[c] - q[c]));
  }
  EXPECT_LT(worst, 1e-6f);
}

}  // namespace
}  // namespace motif::stream
