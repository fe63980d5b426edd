// SPDX-License-Identifier: MIT
#include "motif/eval/planted.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "motif/motion/resample.h"
#include "motif/util/check.h"

namespace motif {

void AppendFrames(const Clip& src, std::size_t start, std::size_t end, Clip* dst) {
  const auto j = static_cast<std::size_t>(src.skeleton.joint_count());
  end = std::min(end, src.frame_count());
  if (start >= end) return;
  dst->root_positions.insert(dst->root_positions.end(), src.root_positions.begin() + static_cast<std::ptrdiff_t>(start),
                             src.root_positions.begin() + static_cast<std::ptrdiff_t>(end));
  dst->rotations.insert(dst->rotations.end(), src.rotations.begin() + static_cast<std::ptrdiff_t>(start * j),
                        src.rotations.begin() + static_cast<std::ptrdiff_t>(end * j));
}

PlantedStream BuildPlantedStream(std::span<const Clip> sources, std::span<const Clip> background,
                                 const PlantOptions& o) {
  MOTIF_CHECK(!sources.empty() && !background.empty(), "sources and background needed");
  std::mt19937_64 rng(o.seed);
  const Clip& first = sources.front();
  const double fps = first.fps;
  const auto joints = static_cast<std::size_t>(first.skeleton.joint_count());
  PlantedStream out;
  out.clip.skeleton = first.skeleton;
  out.clip.fps = fps;
  out.clip.format = first.format;
  out.clip.channel_count = first.channel_count;

  // Pick the motif segments: a random clip and a random window of it.
  struct Seg {
    std::size_t clip, start, end;
  };
  std::vector<Seg> segs;
  std::uniform_real_distribution<double> len_s(o.min_s, o.max_s);
  for (int s = 0; s < o.segments; ++s) {
    const std::size_t c = static_cast<std::size_t>(rng() % sources.size());
    const std::size_t n = sources[c].frame_count();
    const auto len = std::min<std::size_t>(n, static_cast<std::size_t>(len_s(rng) * fps));
    const std::size_t start = n > len ? static_cast<std::size_t>(rng() % (n - len)) : 0;
    segs.push_back({c, start, start + len});
  }

  std::size_t bg_clip = 0, bg_pos = 0;
  std::vector<std::int64_t> bg_offset;  // first frame of each background clip, end to end
  for (const Clip& b : background) {
    bg_offset.push_back(out.background_frames);
    out.background_frames += static_cast<std::int64_t>(b.frame_count());
  }
  auto add_background = [&](std::size_t frames) {
    while (frames > 0) {
      const Clip& b = background[bg_clip % background.size()];
      const std::size_t take = std::min(frames, b.frame_count() - bg_pos);
      const auto at = static_cast<std::int64_t>(out.clip.frame_count());
      const std::int64_t src = bg_offset[bg_clip % background.size()] + static_cast<std::int64_t>(bg_pos);
      if (!out.background.empty() && out.background.back().end == at &&
          out.background.back().source + (at - out.background.back().start) == src) {
        out.background.back().end += static_cast<std::int64_t>(take);
      } else if (take > 0) {
        out.background.push_back({at, at + static_cast<std::int64_t>(take), src});
      }
      AppendFrames(b, bg_pos, bg_pos + take, &out.clip);
      frames -= take;
      bg_pos += take;
      if (bg_pos >= b.frame_count()) {
        bg_pos = 0;
        ++bg_clip;
      }
    }
  };
  std::normal_distribution<float> noise(0.f, static_cast<float>(o.noise_deg * M_PI / 180.0));
  std::uniform_real_distribution<float> heading(static_cast<float>(-o.max_heading_deg * M_PI / 180.0),
                                                static_cast<float>(o.max_heading_deg * M_PI / 180.0));
  const auto filler = static_cast<std::size_t>(o.filler_s * fps);
  std::vector<std::pair<int, double>> order;
  for (int s = 0; s < o.segments; ++s) {
    for (double t : o.tempos) order.emplace_back(s, t);
  }
  const auto plant_round = [&]() {
    std::shuffle(order.begin(), order.end(), rng);
    for (const auto& [s, tempo] : order) {
      add_background(filler + static_cast<std::size_t>(rng() % std::max<std::size_t>(1, filler)));
      const Seg& g = segs[static_cast<std::size_t>(s)];
      Clip piece;
      piece.skeleton = first.skeleton;
      piece.fps = sources[g.clip].fps;
      AppendFrames(sources[g.clip], g.start, g.end, &piece);
      const Clip copy = Resample(piece, fps, tempo);
      const Eigen::Quaternionf turn(Eigen::AngleAxisf(heading(rng), Eigen::Vector3f::UnitY()));
      PlantedCopy pc{s, tempo, static_cast<std::int64_t>(out.clip.frame_count()), 0};
      for (std::size_t f = 0; f < copy.frame_count(); ++f) {
        out.clip.root_positions.push_back(turn * copy.root_positions[f]);
        for (std::size_t k = 0; k < joints; ++k) {
          Eigen::Quaternionf q = copy.rotations[f * joints + k];
          if (k == 0) q = turn * q;
          if (o.noise_deg > 0) {
            const Eigen::Vector3f r(noise(rng), noise(rng), noise(rng));
            const float a = r.norm();
            if (a > 0) q = q * Eigen::Quaternionf(Eigen::AngleAxisf(a, r / a));
          }
          out.clip.rotations.push_back(q.normalized());
        }
      }
      pc.end = static_cast<std::int64_t>(out.clip.frame_count());
      out.copies.push_back(pc);
    }
  };
  plant_round();
  while (o.total_frames > 0 && static_cast<std::int64_t>(out.clip.frame_count()) < o.total_frames) {
    plant_round();
  }
  add_background(filler);
  if (o.total_frames > 0 && static_cast<std::int64_t>(out.clip.frame_count()) > o.total_frames) {
    const auto n = static_cast<std::size_t>(o.total_frames);
    out.clip.root_positions.resize(n);
    out.clip.rotations.resize(n * joints);
    out.copies.erase(std::remove_if(out.copies.begin(), out.copies.end(),
                                    [&](const PlantedCopy& c) { return c.end > o.total_frames; }),
                     out.copies.end());
    while (!out.background.empty() && out.background.back().start >= o.total_frames) out.background.pop_back();
    if (!out.background.empty()) out.background.back().end = std::min(out.background.back().end, o.total_frames);
  }
  return out;
}

}  // namespace motif
