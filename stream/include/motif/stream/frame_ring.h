// SPDX-License-Identifier: MIT
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include <Eigen/Geometry>

#include "motif/stream/frame_decoder.h"

namespace motif::stream {

using SteadyTime = std::chrono::steady_clock::time_point;

// One queued frame, copied by value out of the decoder's views.
struct RingFrame {
  double sender_t = -1;        // LiveFrame::t
  std::int64_t sequence = -1;  // LiveFrame::sequence
  Eigen::Vector3f root_position = Eigen::Vector3f::Zero();
  std::vector<Eigen::Quaternionf> rotations;  // joint_count entries
  SteadyTime arrival{};        // when the datagram that completed the frame was received
};

// Copies a decoder's frame (views) into *out, whose rotations already hold the frame's joint
// count (checked). No allocation.
void CopyFrame(const LiveFrame& frame, SteadyTime arrival, RingFrame* out);

// A bounded single-producer / single-consumer frame queue with preallocated slots: Push copies
// into a slot (no allocation), Pop swaps the slot's storage with the caller's (O(1), no
// allocation). When full, Push drops the OLDEST queued frame and counts it, so a producer
// reading a socket never blocks on a slow consumer. The mutex is held only for the copy of one
// frame (joint_count quaternions), never across I/O. Thread-safe for one producer and one
// consumer (and any number of readers of the counters).
class FrameRing {
 public:
  FrameRing(std::size_t capacity, int joint_count);  // capacity >= 1
  FrameRing(const FrameRing&) = delete;
  FrameRing& operator=(const FrameRing&) = delete;

  // Producer. frame.rotations.size() must be joint_count (checked).
  void Push(const LiveFrame& frame, SteadyTime arrival);
  // Consumer: waits up to `timeout` for a frame and moves it into *out (whose rotations get
  // joint_count entries the first time). False on timeout, or when closed and empty.
  bool Pop(RingFrame* out, std::chrono::nanoseconds timeout);
  // Consumer: waits up to `timeout` until a frame is queued or the ring is closed; true if so.
  // (Pop with a zero timeout then takes the frame: a consumer can take a lock in between.)
  bool WaitReady(std::chrono::nanoseconds timeout);
  // Wakes a waiting consumer; later Pops return the frames still queued, then false at once.
  void Close();

  std::size_t capacity() const { return slots_.size(); }
  int joint_count() const { return joint_count_; }
  std::size_t size() const;
  std::int64_t pushed() const;   // frames offered by the producer
  std::int64_t dropped() const;  // oldest frames dropped because the ring was full
  bool closed() const;

 private:
  const int joint_count_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<RingFrame> slots_;
  std::size_t head_ = 0;  // oldest queued slot
  std::size_t count_ = 0;
  std::int64_t pushed_ = 0;
  std::int64_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace motif::stream
