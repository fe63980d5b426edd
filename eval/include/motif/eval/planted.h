// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "motif/motion/clip.h"

namespace motif {

// Builds evaluation streams with known recurrences: segments cut from real clips are planted
// into a stream of other real motion, each copy at another tempo (slerp resampling), with joint
// noise and a heading rotation. Used by the acceptance tests and `motif bench`.
struct PlantOptions {
  int segments = 6;                 // distinct motifs
  double min_s = 1.0, max_s = 4.0;  // segment length at tempo 1 (seconds)
  std::vector<double> tempos = {1.0, 0.5, 0.8, 1.25, 2.0};  // one copy per tempo
  double noise_deg = 1.0;           // per joint, per frame, random rotation (degrees, 1 sigma)
  double max_heading_deg = 180;     // each copy turned about +Y by up to this angle
  double filler_s = 3.0;            // background motion between copies (seconds, at least)
  std::int64_t total_frames = 0;    // > 0: keep adding background motion (and re-planting the
                                    // same motifs) until the stream has this many frames
  std::uint64_t seed = 1;
};

struct PlantedCopy {
  int segment = 0;     // which motif
  double tempo = 1.0;
  std::int64_t start = 0, end = 0;  // frames [start, end) of the stream
};

// A run of background frames: stream frames [start, end) are frames [source, source + end - start)
// of the background clips laid end to end (the background is cycled, so the same source
// positions come back: real recurrences that are not planted).
struct BackgroundSpan {
  std::int64_t start = 0, end = 0;
  std::int64_t source = 0;
};

struct PlantedStream {
  Clip clip;
  std::vector<PlantedCopy> copies;
  std::vector<BackgroundSpan> background;  // in stream order
  std::int64_t background_frames = 0;      // frames of the background clips laid end to end
};

// `sources` give the motifs, `background` the motion between copies (cycled as needed); all must
// share one skeleton and frame rate (the first source's). Deterministic for a seed.
PlantedStream BuildPlantedStream(std::span<const Clip> sources, std::span<const Clip> background,
                                 const PlantOptions& options);

// Appends frames [start, end) of `src` to `dst` (same skeleton).
void AppendFrames(const Clip& src, std::size_t start, std::size_t end, Clip* dst);

}  // namespace motif
