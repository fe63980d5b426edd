// SPDX-License-Identifier: MIT
#include "motif/stream/frame_ring.h"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace motif::stream {
namespace {

using std::chrono::milliseconds;

LiveFrame MakeFrame(std::int64_t seq, std::vector<Eigen::Quaternionf>* storage) {
  for (auto& q : *storage) q = Eigen::Quaternionf(static_cast<float>(seq), 0, 0, 1);
  LiveFrame f;
  f.sequence = seq;
  f.t = static_cast<double>(seq) / 100.0;
  f.rotations = *storage;
  return f;
}

TEST(FrameRing, DropsTheOldestAndCountsThem) {
  FrameRing ring(4, 3);
  std::vector<Eigen::Quaternionf> q(3);
  for (int i = 0; i < 10; ++i) ring.Push(MakeFrame(i, &q), std::chrono::steady_clock::now());
  EXPECT_EQ(ring.pushed(), 10);
  EXPECT_EQ(ring.dropped(), 6);
  EXPECT_EQ(ring.size(), 4u);
  RingFrame out;
  for (int want = 6; want < 10; ++want) {
    ASSERT_TRUE(ring.Pop(&out, milliseconds(0)));
    EXPECT_EQ(out.sequence, want);
    ASSERT_EQ(out.rotations.size(), 3u);
    EXPECT_EQ(out.rotations[2].w(), static_cast<float>(want));  // the frame's own data, copied
  }
  EXPECT_FALSE(ring.Pop(&out, milliseconds(1)));
}

TEST(FrameRing, CopiesByValueSoTheDecoderMayReuseItsBuffer) {
  FrameRing ring(2, 2);
  std::vector<Eigen::Quaternionf> q(2);
  ring.Push(MakeFrame(1, &q), {});
  MakeFrame(99, &q);  // the decoder overwrites its views after Push
  RingFrame out;
  ASSERT_TRUE(ring.Pop(&out, milliseconds(0)));
  EXPECT_EQ(out.rotations[0].w(), 1.0f);
}

TEST(FrameRing, WaitReadyReportsAQueuedFrameOrCloseWithoutTakingIt) {
  FrameRing ring(4, 1);
  std::vector<Eigen::Quaternionf> q(1);
  EXPECT_FALSE(ring.WaitReady(milliseconds(1)));  // empty: times out
  ring.Push(MakeFrame(7, &q), {});
  EXPECT_TRUE(ring.WaitReady(milliseconds(0)));
  EXPECT_EQ(ring.size(), 1u);  // still queued
  RingFrame out;
  ASSERT_TRUE(ring.Pop(&out, milliseconds(0)));
  EXPECT_EQ(out.sequence, 7);
  std::thread closer([&] { ring.Close(); });
  EXPECT_TRUE(ring.WaitReady(milliseconds(5000)));  // woken by Close
  closer.join();
  EXPECT_FALSE(ring.Pop(&out, milliseconds(0)));
}

TEST(FrameRing, CloseWakesTheConsumerAndKeepsQueuedFrames) {
  FrameRing ring(8, 1);
  std::vector<Eigen::Quaternionf> q(1);
  ring.Push(MakeFrame(5, &q), {});
  std::thread closer([&] { ring.Close(); });
  RingFrame out;
  ASSERT_TRUE(ring.Pop(&out, milliseconds(5000)));
  EXPECT_EQ(out.sequence, 5);
  closer.join();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(ring.Pop(&out, milliseconds(5000)));  // closed and empty: returns at once
  EXPECT_LT(std::chrono::steady_clock::now() - t0, milliseconds(1000));
}

// One producer, one consumer: every frame is either delivered in order or counted as dropped.
TEST(FrameRing, ConcurrentProducerNeverBlocksAndNothingIsLost) {
  constexpr int kFrames = 200000;
  FrameRing ring(64, 4);
  std::int64_t received = 0, last = -1;
  bool ordered = true;
  std::thread consumer([&] {
    RingFrame out;
    while (ring.Pop(&out, milliseconds(2000))) {
      ordered &= out.sequence > last;
      last = out.sequence;
      ++received;
    }
  });
  std::vector<Eigen::Quaternionf> q(4);
  for (int i = 0; i < kFrames; ++i) ring.Push(MakeFrame(i, &q), {});
  ring.Close();
  consumer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received + ring.dropped(), kFrames);
  EXPECT_EQ(last, kFrames - 1);  // the newest frame is never the one dropped
}

}  // namespace
}  // namespace motif::stream
