// SPDX-License-Identifier: MIT
// libFuzzer target for the BVH text (Axis-Neuron-style) decoder: any datagram must be decoded
// into whole frames of unit quaternions or counted as bad, never crash.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "motif/stream/bvh_text.h"

namespace {
struct CheckSink : motif::FrameSink {
  int joints = 0;
  void OnFrame(const motif::LiveFrame& f) override {
    if (static_cast<int>(f.rotations.size()) != joints) __builtin_trap();
    for (const auto& q : f.rotations) {
      if (!(q.norm() > 0.99f && q.norm() < 1.01f)) __builtin_trap();
    }
    if (!f.root_position.allFinite()) __builtin_trap();
  }
};

motif::FrameDecoder& Decoder() {
  static std::unique_ptr<motif::FrameDecoder> dec = [] {
    auto d = motif::MakeBvhTextDecoder(MOTIF_FUZZ_SKELETON);
    if (!d.ok()) __builtin_trap();
    return std::move(d).value();
  }();
  return *dec;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  motif::FrameDecoder& dec = Decoder();
  CheckSink sink;
  sink.joints = dec.skeleton().joint_count();
  const std::int64_t bad = dec.stats().bad_packets, frames = dec.stats().frames;
  dec.Feed(std::span<const std::uint8_t>(data, size), sink);
  // A datagram is either bad as a whole or delivers its frames.
  const bool counted_bad = dec.stats().bad_packets == bad + 1;
  if (counted_bad && dec.stats().frames != frames) __builtin_trap();
  if (!counted_bad && dec.stats().bad_packets != bad) __builtin_trap();
  return 0;
}
