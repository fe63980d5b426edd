// SPDX-License-Identifier: MIT
#include <cstdio>

#include "motif/motif/miner.h"
#include "motif/stream/motion_file.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  auto clip = motif::stream::ReadMotionFile(argv[1]);
  if (!clip.ok()) {
    std::fprintf(stderr, "error: %s\n", clip.error().ToString().c_str());
    return 2;
  }
  auto det = motif::Detector::Create(clip->skeleton, motif::DefaultDetectorConfig(clip->fps));
  if (!det.ok()) return 1;
  std::vector<motif::MotifEvent> events;
  for (std::size_t f = 0; f < clip->frame_count(); ++f) {
    det->Push({static_cast<double>(f) / clip->fps, clip->Pose(f)}, &events);
  }
  det->Finish(&events);
  std::printf("consumer: %zu frames, %zu events\n", clip->frame_count(), events.size());
  return 0;
}
