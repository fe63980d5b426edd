// SPDX-License-Identifier: MIT
#include "motif/stream/frame_ring.h"

#include <algorithm>
#include <utility>

#include "motif/util/check.h"

namespace motif::stream {

FrameRing::FrameRing(std::size_t capacity, int joint_count) : joint_count_(joint_count) {
  MOTIF_CHECK(capacity >= 1, "FrameRing needs a capacity of at least one frame");
  MOTIF_CHECK(joint_count >= 1, "FrameRing needs at least one joint");
  slots_.resize(capacity);
  for (RingFrame& s : slots_) s.rotations.resize(static_cast<std::size_t>(joint_count));
}

void CopyFrame(const LiveFrame& frame, SteadyTime arrival, RingFrame* out) {
  MOTIF_CHECK(frame.rotations.size() == out->rotations.size(), "CopyFrame: frame has another joint count");
  out->sender_t = frame.t;
  out->sequence = frame.sequence;
  out->root_position = frame.root_position;
  std::copy(frame.rotations.begin(), frame.rotations.end(), out->rotations.begin());
  out->arrival = arrival;
}

void FrameRing::Push(const LiveFrame& frame, SteadyTime arrival) {
  MOTIF_CHECK(static_cast<int>(frame.rotations.size()) == joint_count_,
              "FrameRing::Push: frame has another joint count");
  {
    std::lock_guard lock(mu_);
    ++pushed_;
    if (count_ == slots_.size()) {  // full: the oldest frame goes, the socket reader never waits
      head_ = (head_ + 1) % slots_.size();
      --count_;
      ++dropped_;
    }
    CopyFrame(frame, arrival, &slots_[(head_ + count_) % slots_.size()]);
    ++count_;
  }
  cv_.notify_one();
}

bool FrameRing::WaitReady(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mu_);
  return cv_.wait_for(lock, timeout, [&] { return count_ > 0 || closed_; });
}

bool FrameRing::Pop(RingFrame* out, std::chrono::nanoseconds timeout) {
  if (out->rotations.size() != static_cast<std::size_t>(joint_count_)) {
    out->rotations.resize(static_cast<std::size_t>(joint_count_));  // once per consumer buffer
  }
  std::unique_lock lock(mu_);
  if (count_ == 0 && !closed_) {
    cv_.wait_for(lock, timeout, [&] { return count_ > 0 || closed_; });
  }
  if (count_ == 0) return false;
  RingFrame& s = slots_[head_];
  out->sender_t = s.sender_t;
  out->sequence = s.sequence;
  out->root_position = s.root_position;
  out->arrival = s.arrival;
  out->rotations.swap(s.rotations);  // both hold joint_count entries: O(1), no allocation
  head_ = (head_ + 1) % slots_.size();
  --count_;
  return true;
}

void FrameRing::Close() {
  {
    std::lock_guard lock(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

std::size_t FrameRing::size() const {
  std::lock_guard lock(mu_);
  return count_;
}

std::int64_t FrameRing::pushed() const {
  std::lock_guard lock(mu_);
  return pushed_;
}

std::int64_t FrameRing::dropped() const {
  std::lock_guard lock(mu_);
  return dropped_;
}

bool FrameRing::closed() const {
  std::lock_guard lock(mu_);
  return closed_;
}

}  // namespace motif::stream
