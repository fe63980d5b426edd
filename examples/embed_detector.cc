// SPDX-License-Identifier: MIT
// Embedding the online Detector: feed frames one by one and react the moment a move recurs.
// Usage: embed_detector FILE.bvh|FILE.amc
#include <cstdio>

#include "motif/motif/detector.h"
#include "motif/stream/motion_file.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: embed_detector FILE\n");
    return 2;
  }
  auto clip = motif::stream::ReadMotionFile(argv[1]);
  if (!clip.ok()) {
    std::fprintf(stderr, "error: %s\n", clip.error().ToString().c_str());
    return 2;
  }
  auto detector = motif::Detector::Create(clip->skeleton, motif::DefaultDetectorConfig(clip->fps));
  if (!detector.ok()) {
    std::fprintf(stderr, "error: %s\n", detector.error().ToString().c_str());
    return 2;
  }
  std::vector<motif::MotifEvent> events;  // caller-owned; the detector appends to it
  int onsets = 0;
  for (std::size_t f = 0; f < clip->frame_count(); ++f) {
    events.clear();
    detector->Push({static_cast<double>(f) / clip->fps, clip->Pose(f)}, &events);
    for (const motif::MotifEvent& e : events) {
      if (e.type == motif::MotifEvent::Type::kOnset) {
        ++onsets;
        std::printf("t=%.2fs  motif %d recurs (repeats frames %lld-%lld)\n", e.t, e.group,
                    static_cast<long long>(e.match_start), static_cast<long long>(e.match_end));
      }
    }
  }
  events.clear();
  detector->Finish(&events);
  std::printf("%d onsets in %zu frames\n", onsets, clip->frame_count());
  return onsets > 0 ? 0 : 1;  // the sample walks: a recurring move must be found
}
