// SPDX-License-Identifier: MIT
// Offline mining over a database, as in "Mining Motifs from Human Motion" (Meng, Yuan, Hans, Wu;
// Eurographics 2008): clips concatenated into one top row, one final normalized cut.
#include "motif/motif/miner.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "motif/motion/resample.h"

namespace motif {

Result<MineResult> Mine(std::span<const Clip> clips, DetectorConfig config,
                        std::vector<MotifEvent>* events) {
  if (clips.empty()) return InvalidArgument("no input clips");
  const Clip& first = clips.front();
  config.fps = first.fps;
  if (Status st = config.Validate(); !st.ok()) return st.error();
  auto enc = FeatureEncoder::Create(first.skeleton, config.features);
  if (!enc.ok()) return enc.error();
  std::vector<std::string> weighted;
  for (int j : enc->joints()) weighted.push_back(first.skeleton.names[static_cast<std::size_t>(j)]);

  // Same rig, same rate.
  std::vector<Clip> resampled;
  std::vector<const Clip*> inputs;
  resampled.reserve(clips.size());
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const Clip& c = clips[i];
    auto e = FeatureEncoder::Create(c.skeleton, config.features);
    bool same = e.ok() && e->joints().size() == weighted.size();
    for (std::size_t k = 0; same && k < weighted.size(); ++k) {
      same = c.skeleton.names[static_cast<std::size_t>(e->joints()[k])] == weighted[k];
    }
    if (!same) {
      return InvalidArgument("input " + std::to_string(i + 1) +
                             " has another skeleton than input 1 (its weighted joints differ); "
                             "mine different rigs separately");
    }
    if (std::fabs(c.fps - first.fps) > 1e-6 * first.fps) {
      resampled.push_back(Resample(c, first.fps));
      inputs.push_back(&resampled.back());
    } else {
      inputs.push_back(&c);
    }
  }

  MineResult result;
  result.fps = first.fps;
  FrameId total = 0;
  for (const Clip* c : inputs) {
    result.first_frames.push_back(total);
    result.input_frames.push_back(static_cast<FrameId>(c->frame_count()));
    total += static_cast<FrameId>(c->frame_count());
  }
  result.frames = total;
  if (total < 2) return InvalidArgument("need at least 2 frames to mine");

  if (config.epsilon <= 0) {
    std::vector<float> feats(static_cast<std::size_t>(total) * static_cast<std::size_t>(enc->dims()));
    std::size_t f = 0;
    for (const Clip* c : inputs) {
      for (std::size_t k = 0; k < c->frame_count(); ++k, ++f) {
        enc->Encode(c->Pose(k), std::span<float>(feats.data() + f * static_cast<std::size_t>(enc->dims()),
                                                 static_cast<std::size_t>(enc->dims())));
      }
    }
    const EpsilonEstimate e = EstimateEpsilon(feats, enc->dims(), enc->weights_squared(),
                                              config.epsilon_pairs, config.seed,
                                              config.epsilon_rule, config.exclusion_frames());
    config.epsilon = e.epsilon > 0 ? e.epsilon : 1e-3;
    result.stats.epsilon_mean = e.mean;
    result.stats.epsilon_stddev = e.stddev;
  }
  auto det = Detector::Create(first.skeleton, config);
  if (!det.ok()) return det.error();
  std::vector<MotifEvent> local;
  std::vector<MotifEvent>* out = events != nullptr ? events : &local;
  FrameId g = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Clip* c = inputs[i];
    if (i > 0) det->Break(out);
    for (std::size_t k = 0; k < c->frame_count(); ++k, ++g) {
      det->Push(Frame{static_cast<double>(g) / config.fps, c->Pose(k)}, out);
      if (events == nullptr) local.clear();
    }
  }
  det->Finish(out);
  det->Recluster(out);

  const double mean = result.stats.epsilon_mean, sd = result.stats.epsilon_stddev;
  result.stats = det->stats();
  if (mean > 0) {
    result.stats.epsilon_mean = mean;
    result.stats.epsilon_stddev = sd;
  }
  result.epsilon = det->epsilon();

  // Place occurrences in their inputs.
  const MotifSets& sets = det->motif_sets();
  std::map<int, MinedGroup> groups;
  for (const Instance& in : det->instances()) {
    if (in.group < 0) continue;
    const auto it = std::upper_bound(result.first_frames.begin(), result.first_frames.end(), in.start);
    const int input = static_cast<int>(it - result.first_frames.begin()) - 1;
    const FrameId base = result.first_frames[static_cast<std::size_t>(input)];
    const FrameId limit = base + result.input_frames[static_cast<std::size_t>(input)];
    MinedInstance m;
    m.id = in.id;
    m.input = input;
    m.global_start = in.start;
    m.global_end = std::min(in.end, limit);
    m.start = m.global_start - base;
    m.end = m.global_end - base;
    m.start_s = static_cast<double>(m.start) / config.fps;
    m.end_s = static_cast<double>(m.end) / config.fps;
    m.distance = in.distance;
    m.score = in.score;
    MinedGroup& grp = groups[in.group];
    grp.id = in.group;
    grp.total_s += m.end_s - m.start_s;
    grp.instances.push_back(m);
  }
  for (auto& [id, grp] : groups) {
    if (grp.instances.size() < 2) continue;
    const MotifGroup* motif = sets.group(id);
    grp.duration_s = motif != nullptr ? static_cast<double>(motif->length()) / config.fps : 0.0;
    grp.exemplar = motif != nullptr && sets.Get(motif->exemplar) != nullptr ? motif->exemplar : -1;
    if (motif != nullptr) {
      grp.exemplar_start = motif->exemplar_start;
      grp.exemplar_end = motif->exemplar_end;
    }
    double sum = 0;
    for (const MinedInstance& m : grp.instances) sum += m.score;
    grp.mean_score = sum / static_cast<double>(grp.instances.size());
    grp.significance = static_cast<double>(grp.instances.size() - 1) * grp.duration_s * grp.mean_score;
    result.groups.push_back(std::move(grp));
  }
  std::sort(result.groups.begin(), result.groups.end(), [](const MinedGroup& a, const MinedGroup& b) {
    if (a.significance != b.significance) return a.significance > b.significance;
    return a.id < b.id;
  });
  if (config.groups > 0 && result.groups.size() > static_cast<std::size_t>(config.groups)) {
    result.groups.resize(static_cast<std::size_t>(config.groups));
  }
  for (std::size_t i = 0; i < result.groups.size(); ++i) result.groups[i].rank = static_cast<int>(i) + 1;
  return result;
}

}  // namespace motif
