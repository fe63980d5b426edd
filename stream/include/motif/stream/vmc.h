// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motif/motion/clip.h"
#include "motif/motion/skeleton.h"
#include "motif/stream/frame_decoder.h"
#include "motif/util/result.h"

// VMC (Virtual Motion Capture protocol, OSC over UDP; see FORMATS.md §2.2).
//
// Coordinates: VMC uses Unity's left-handed frame (+Y up, +Z forward, metres). The project is
// right-handed, +Y up. The conversion mirrors X (VRM 1.0 / glTF convention):
//   position (x, y, z)        <-> (-x, y, z)
//   quaternion (x, y, z, w)   <-> (x, -y, -z, w)
// Both directions are the same exact sign flips, so encode -> decode round-trips bit for bit.
namespace motif {

// The Unity HumanBodyBones tree (55 bones), names as VMC sends them ("Hips", "Spine", "Chest",
// "UpperChest", "Neck", "Head", "LeftEye", "RightEye", "Jaw", "LeftShoulder", "LeftUpperArm",
// "LeftLowerArm", "LeftHand", 15 fingers per hand ("LeftThumbProximal" ...
// "LeftLittleDistal"), "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToes", and Right*).
// Hips is the only root; parents first. Offsets are typical adult proportions in metres
// (right-handed, character facing +Z, T-pose); they are only used for display, not features.
const Skeleton& VmcHumanoidSkeleton();          // Unity HumanBodyBones tree, names as VMC sends them
                                                // ("Hips", "Spine", "Chest", "LeftUpperLeg", ...)

// Decoder for VMC performer streams. Skeleton: VmcHumanoidSkeleton().
//
// Messages used (others are counted in ignored_messages; extra arguments are ignored):
//  * /VMC/Ext/Root/Pos  s f f f f f f f [f...]: root transform (position, quaternion x y z w).
//  * /VMC/Ext/Bone/Pos  s f f f f f f f [f...]: bone local position + rotation (x y z w). Only
//    the Hips position is used (the skeleton's offsets are fixed); an unknown bone name is
//    an ignored message.
//  * /VMC/Ext/T f: sender time (s) -> LiveFrame::t.
//  * /VMC/Ext/OK [...]: ends a frame when messages arrive unbundled.
// Frame rule: a datagram that is a bundle is one frame if it (including nested bundles) carried
// any Root/Pos or Bone/Pos; the frame ends at the end of the datagram. Bare (unbundled)
// messages accumulate until a bare /VMC/Ext/OK, which ends the frame if bone data arrived
// since the last one. A datagram that is not valid OSC, or whose Root/Pos, Bone/Pos or T has
// too few or wrong-typed ('f' only) arguments, non-finite values, a position coordinate beyond
// 1e6 m or a zero quaternion, is counted in bad_packets and dropped whole (bare messages
// already pending stay pending).
// Frame output: rotations = the bones' local rotations converted to right-handed (unit
// quaternions; Hips = root rotation * Hips rotation); root_position = root position + root
// rotation * Hips position. Bones not received in a frame keep their last value (identity
// at start). sequence is always -1 (VMC has no frame counter).
// Time checks (frames whose T is known): T equal to the last delivered frame's -> dropped,
// `duplicates`; T lower -> dropped, `reordered`; once 3 steps are known, a step above 1.5x
// the median of the last 16 steps adds round(step / median) - 1 to `gaps` (the frame itself
// is delivered). A dropped frame changes no state. A bundle without bone data is ignored
// (its T does not carry over). Bad packets allocate their error text; nothing else does
// after the first frame.
std::unique_ptr<FrameDecoder> MakeVmcDecoder(); // skeleton() == VmcHumanoidSkeleton()

// Encodes clips of a known rig as VMC frames (one bundle per frame: /VMC/Ext/Root/Pos, one
// /VMC/Ext/Bone/Pos per mapped bone, /VMC/Ext/T, /VMC/Ext/OK).
//
// Rig mapping (by the joint names of the source; see vmc.cc for the full tables):
//   humanoid      cmu-asf     cmu-bvh (3dsMax)  cmu-bvh-mb / mixamo      bandai-namco
//   Hips          root        Hips              Hips                     Hips
//   Spine         lowerback   lowerback         LowerBack / Spine        Spine
//   Chest         upperback   Chest             Spine / Spine1           Chest
//   UpperChest    thorax      Chest2            Spine1 / Spine2          -
//   Neck, Head    lowerneck, head  lowerneck, Head  Neck, Head           Neck, Head
//   LeftShoulder  lclavicle   LeftCollar        LeftShoulder             Shoulder_L
//   LeftUpperArm  lhumerus    LeftShoulder      LeftArm                  UpperArm_L
//   LeftLowerArm  lradius     LeftElbow         LeftForeArm              LowerArm_L
//   LeftHand      lhand       lhand             LeftHand                 Hand_L
//   LeftUpperLeg  lfemur      LeftHip           LeftUpLeg                UpperLeg_L
//   LeftLowerLeg  ltibia      LeftKnee          LeftLeg                  LowerLeg_L
//   LeftFoot/Toes lfoot ltoes LeftAnkle LeftToe LeftFoot LeftToeBase     Foot_L Toes_L
// (+ thumb/index where the rig has them, Right* alike; "mixamorig:" prefixes are accepted;
// a source that already uses the humanoid names maps one to one, rig "vmc-humanoid".)
// A humanoid bone's local rotation = inverse(global rotation of the source joint of its
// nearest mapped humanoid ancestor) * global rotation of its own source joint, i.e. the
// product of the source's local rotations along the chain in between (skipped joints such as
// lhipjoint, upperneck or lwrist are composed in). Hips uses the source's global rotation.
// Unmapped humanoid bones are not sent. No rest-pose retargeting: rotations are relative to
// the source's rest pose. Root position: the source root position scaled to metres so that
// the source's hip-to-ankle length is 0.85 m, sent as the Hips bone position; Root/Pos is
// the identity at the origin.
class VmcEncoder {
 public:
  static Result<VmcEncoder> Create(const Skeleton& source);  // error: rig not mappable
  void EncodeFrame(const Clip& clip, std::size_t frame, double t, std::vector<std::uint8_t>* out) const;
                                                // clears *out, writes one datagram
  // Same, as separate bare messages (what liblo's oscsendfile replays): one datagram per message.
  void EncodeFrameMessages(const Clip& clip, std::size_t frame, double t,
                           std::vector<std::vector<std::uint8_t>>* datagrams) const;
  const std::string& rig() const { return rig_; }

  // The humanoid pose EncodeFrame sends for one frame, in the project's right-handed frame:
  // local rotations of all VmcHumanoidSkeleton() bones (identity for unmapped ones) and the
  // root position (metres). `rotations` must hold joint_count() entries.
  void MapFrame(const Clip& clip, std::size_t frame, Eigen::Vector3f* root_position,
                std::span<Eigen::Quaternionf> rotations) const;
  // Humanoid bone index -> source joint index, or -1 when the bone is not sent.
  const std::vector<int>& source_joints() const { return source_joint_; }
  float position_scale() const { return scale_; }

 private:
  struct Chain {
    int bone = 0;                // humanoid index
    std::uint32_t up_begin = 0;  // chain_ indices of the anchor side (inverted)
    std::uint32_t up_end = 0;
    std::uint32_t down_begin = 0;  // chain_ indices of the bone side
    std::uint32_t down_end = 0;
  };
  void Write(const Clip& clip, std::size_t frame, double t, bool bundle,
             std::vector<std::uint8_t>* out, std::vector<std::vector<std::uint8_t>>* list) const;

  std::string rig_;
  int source_joint_count_ = 0;
  std::vector<int> source_joint_;
  std::vector<Chain> chains_;  // in humanoid order (parents first)
  std::vector<int> chain_;     // flattened source joint lists
  float scale_ = 1.0f;
};

}  // namespace motif
