// SPDX-License-Identifier: MIT
// Motif sets over the trellis paths of "Mining Motifs from Human Motion" (Meng, Yuan, Hans, Wu;
// Eurographics 2008): the paper's step 3 (instances from the longest paths, grouped) made into
// one exemplar per group and occurrences aligned to it (DESIGN.md, "Motif sets").
#include "motif/motif/motif_sets.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "motif/motion/features.h"

namespace motif {

Status MotifSetConfig::Validate() const {
  if (lambda < 1) return InvalidArgument("lambda must be >= 1 frame");
  if (!(bound > 0 && bound <= 16)) return InvalidArgument("occurrence bound must be in (0, 16] eps");
  if (max_samples < 2 || max_samples > 4096) return InvalidArgument("alignment samples must be in 2..4096");
  if (!(same_fraction > 0 && same_fraction <= 1)) return InvalidArgument("same-occurrence share must be in (0, 1]");
  if (!(max_overlap >= 0 && max_overlap < same_fraction)) {
    return InvalidArgument("occurrence overlap must be in [0, same-occurrence share)");
  }
  if (!(static_fraction > 0 && static_fraction <= 1)) return InvalidArgument("static fraction must be in (0, 1]");
  return Status::Ok();
}

MotifSets::MotifSets(const MotifSetConfig& config, int dims, std::span<const float> weights_sq)
    : config_(config), dims_(dims), weights_sq_(weights_sq.begin(), weights_sq.end()) {
  // Scratch for the alignments, the held occurrences and the merge candidates are sized once, so
  // a path that ends without an occurrence allocates nothing.
  scratch_.reserve(static_cast<std::size_t>(config_.max_samples) * static_cast<std::size_t>(config_.max_samples));
  pending_.reserve(kMaxPending);
  links_.reserve(kMaxLinks);
}

void MotifSets::AddBreak(FrameId frame) {
  if (breaks_.empty() || breaks_.back() < frame) breaks_.push_back(frame);
}


FrameId MotifSets::SegmentBegin(FrameId f) const {
  const auto it = std::upper_bound(breaks_.begin(), breaks_.end(), f);
  return it == breaks_.begin() ? std::numeric_limits<FrameId>::min() : *(it - 1);
}

FrameId MotifSets::SegmentEnd(FrameId f) const {
  const auto it = std::upper_bound(breaks_.begin(), breaks_.end(), f);
  return it == breaks_.end() ? std::numeric_limits<FrameId>::max() : *it;
}

float MotifSets::Distance(const float* a, const float* b) const { return PoseDistance(a, b, weights_sq_); }

const Instance* MotifSets::BestCovering(FrameId start, FrameId end, int group) const {
  const Instance* best = nullptr;
  FrameId best_ov = 0;
  for (auto it = by_start_.lower_bound(start - max_length_); it != by_start_.end() && it->first < end; ++it) {
    const Instance& in = instances_.at(it->second);
    if (group >= 0 && in.group != group) continue;
    const FrameId ov = std::min(end, in.end) - std::max(start, in.start);
    if (ov > best_ov || (ov == best_ov && best != nullptr && in.id < best->id)) {
      best_ov = ov;
      best = &in;
    }
  }
  return 2 * best_ov >= end - start ? best : nullptr;
}

int MotifSets::GroupOf(FrameId start, FrameId end) const {
  const Instance* in = BestCovering(start, end, -1);
  return in != nullptr ? in->group : -1;
}

// A segment holds one pose when every sampled frame stays within static_fraction * eps of its
// first frame (slow motion still leaves that ball; a held pose only jitters inside it).
bool MotifSets::IsStatic(const FeatureStore& store, FrameId a, FrameId b) const {
  a = std::max(a, store.begin_id());
  b = std::min(b, store.end_id()) - 1;
  if (b <= a) return true;
  const float limit = static_cast<float>(config_.static_fraction) * epsilon_;
  const FrameId step = std::max<FrameId>(1, (b - a) / 32);
  for (FrameId f = a + step; f <= b; f += step) {
    if (Distance(store.Get(a), store.Get(f)) > limit) return false;
  }
  return Distance(store.Get(a), store.Get(b)) <= limit;
}

// The frame near `predicted` (within `radius`, inside [lo, hi)) whose pose is closest to
// `target`, with a small pull towards the prediction so a held pose does not wander.
FrameId MotifSets::Refine(const FeatureStore& store, const float* target, FrameId predicted, FrameId lo,
                          FrameId hi, FrameId radius) const {
  lo = std::max({lo, predicted - radius, store.begin_id()});
  hi = std::min({hi, predicted + radius + 1, store.end_id()});
  if (lo >= hi) return std::clamp(predicted, std::min(lo, hi), std::max(lo, hi));
  const float pull = 0.25f * epsilon_ / static_cast<float>(std::max<FrameId>(1, radius));
  FrameId best = std::clamp(predicted, lo, hi - 1);
  float best_cost = std::numeric_limits<float>::infinity();
  for (FrameId f = lo; f < hi; ++f) {
    const float cost = Distance(store.Get(f), target) + pull * static_cast<float>(std::abs(f - predicted));
    if (cost < best_cost) {
      best_cost = cost;
      best = f;
    }
  }
  return best;
}

float MotifSets::PairDistance(const FeatureStore& store, FrameId a0, FrameId a1, FrameId b0, FrameId b1,
                               bool open_end) {
  if (!(epsilon_ > 0) || a1 <= a0 || b1 <= b0 || !store.Contains(a0) || !store.Contains(a1 - 1) ||
      !store.Contains(b0) || !store.Contains(b1 - 1)) {
    return std::numeric_limits<float>::infinity();
  }
  AlignOptions o;
  o.max_samples = config_.max_samples;
  o.open_end = open_end;
  return AlignSegments(SegmentView::Of(store, a0, a1), SegmentView::Of(store, b0, b1), weights_sq_, o, &scratch_).mean /
         epsilon_;
}

float MotifSets::AlignToExemplar(const FeatureStore& store, const MotifGroup& g, const Candidate& c) {
  AlignOptions o;
  o.max_samples = config_.max_samples;
  o.open_end = c.open_end;
  const Alignment a = AlignSegments(SegmentView::Of(store, c.start, c.end), SegmentView::Of(g.features, dims_),
                                    weights_sq_, o, &scratch_);
  return a.mean / epsilon_;
}

MotifGroup& MotifSets::NewGroup(const FeatureStore& store, int id, FrameId start, FrameId end) {
  MotifGroup& g = groups_[id];
  g.id = id;
  g.exemplar_start = start;
  g.exemplar_end = end;
  g.features.resize(static_cast<std::size_t>(end - start) * static_cast<std::size_t>(dims_));
  for (FrameId f = start; f < end; ++f) {
    std::copy_n(store.Get(f), dims_, g.features.data() + static_cast<std::size_t>(f - start) * static_cast<std::size_t>(dims_));
  }
  next_group_ = std::max(next_group_, id + 1);
  return g;
}

void MotifSets::Emit(MotifEvent::Type type, const Instance& in, FrameId frame, double time,
                     const PathMatch& match, int cycle, std::vector<MotifEvent>* events) const {
  MotifEvent e;
  e.type = type;
  e.frame = frame;
  e.t = time;
  e.group = in.group;
  e.start = in.start;
  e.end = in.end;
  e.match_start = match.m0;
  e.match_end = match.m1;
  e.instance = in.id;
  e.cycle = cycle;
  e.distance = in.distance;
  e.score = in.score;
  events->push_back(e);
}

void MotifSets::SetBounds(Instance* in, FrameId start, FrameId end) {
  auto range = by_start_.equal_range(in->start);
  for (auto it = range.first; it != range.second; ++it) {
    if (it->second == in->id) {
      by_start_.erase(it);
      break;
    }
  }
  MotifGroup& g = groups_.at(in->group);
  g.members.erase(in->start);
  in->start = start;
  in->end = end;
  by_start_.emplace(start, in->id);
  g.members[start] = in->id;
  max_length_ = std::max(max_length_, end - start);
}

void MotifSets::Remove(InstanceId id) {
  const auto it = instances_.find(id);
  if (it == instances_.end()) return;
  auto range = by_start_.equal_range(it->second.start);
  for (auto b = range.first; b != range.second; ++b) {
    if (b->second == id) {
      by_start_.erase(b);
      break;
    }
  }
  if (auto g = groups_.find(it->second.group); g != groups_.end()) {
    auto m = g->second.members.find(it->second.start);
    if (m != g->second.members.end() && m->second == id) g->second.members.erase(m);
  }
  instances_.erase(it);
}

InstanceId MotifSets::Insert(MotifGroup& g, FrameId start, FrameId end, float distance, bool partial, FrameId frame,
                             double time, const PathMatch& match, int cycle, std::vector<MotifEvent>* events,
                             InstanceId keep_id) {
  const float score = std::clamp(1.0f - distance / config_.bound, 0.0f, 1.0f);
  // One repetition: the member this candidate covers (or that covers it) by half the shorter.
  Instance* same = nullptr;
  FrameId same_ov = 0;
  for (auto it = g.members.lower_bound(start - max_length_); it != g.members.end() && it->first < end; ++it) {
    Instance& o = instances_.at(it->second);
    const FrameId ov = std::min(end, o.end) - std::max(start, o.start);
    const FrameId shorter = std::min(end - start, o.end - o.start);
    if (ov > same_ov && static_cast<double>(ov) >= config_.same_fraction * static_cast<double>(shorter)) {
      same = &o;
      same_ov = ov;
    }
  }
  if (same != nullptr) {
    ++same->evidence;
    // A complete alignment beats a prefix; otherwise the closer one wins.
    const bool better = same->partial != partial ? !partial : distance + 1e-4f < same->distance;
    if (better) {
      // Better aligned: take its boundaries where they keep clear of the neighbours.
      bool clear = true;
      for (auto it = g.members.lower_bound(start - max_length_); it != g.members.end() && it->first < end; ++it) {
        const Instance& o = instances_.at(it->second);
        if (o.id == same->id) continue;
        const FrameId ov = std::min(end, o.end) - std::max(start, o.start);
        const FrameId shorter = std::min(end - start, o.end - o.start);
        clear &= static_cast<double>(ov) <= config_.max_overlap * static_cast<double>(shorter);
      }
      if (clear) {
        SetBounds(same, start, end);
        same->distance = distance;
        same->score = score;
        same->partial = partial;
        Emit(MotifEvent::Type::kInstance, *same, frame, time, match, cycle, events);
      }
    }
    return same->id;
  }
  // Keep clear of the group's other occurrences: trim where they overlap more than allowed.
  for (int pass = 0; pass < 4; ++pass) {
    bool trimmed = false;
    for (auto it = g.members.lower_bound(start - max_length_); it != g.members.end() && it->first < end; ++it) {
      const Instance& o = instances_.at(it->second);
      const FrameId ov = std::min(end, o.end) - std::max(start, o.start);
      const FrameId shorter = std::min(end - start, o.end - o.start);
      if (ov <= 0 || static_cast<double>(ov) <= config_.max_overlap * static_cast<double>(shorter)) continue;
      if (o.start <= start) {
        start = o.end;
      } else {
        end = o.start;
      }
      trimmed = true;
      break;
    }
    if (!trimmed || end - start < config_.lambda) break;
  }
  if (end - start < config_.lambda) return -1;
  Instance in;
  in.id = keep_id >= 0 ? keep_id : next_id_++;
  in.start = start;
  in.end = end;
  in.group = g.id;
  in.distance = distance;
  in.score = score;
  in.partial = partial;
  instances_.emplace(in.id, in);
  by_start_.emplace(start, in.id);
  g.members[start] = in.id;
  max_length_ = std::max(max_length_, end - start);
  if (keep_id < 0) ++created_;
  Emit(MotifEvent::Type::kInstance, in, frame, time, match, cycle, events);
  return in.id;
}

bool MotifSets::TryAdd(const FeatureStore& store, MotifGroup& g, Candidate c, FrameId frame, double time,
                       const PathMatch& match, int cycle, std::vector<MotifEvent>* events) {
  c.start = std::max(c.start, store.begin_id());
  c.end = std::min(c.end, store.end_id());
  if (c.end - c.start < config_.lambda) return false;
  if (config_.drop_static && IsStatic(store, c.start, c.end)) {
    ++static_dropped_;
    return false;
  }
  const float d = AlignToExemplar(store, g, c);
  if (!(d <= config_.bound)) return false;
  return Insert(g, c.start, c.end, d, c.open_end, frame, time, match, cycle, events) >= 0;
}

void MotifSets::Link(int a, int b) {
  if (a == b || a < 0 || b < 0) return;
  const std::pair<int, int> l(std::min(a, b), std::max(a, b));
  if (links_.size() < kMaxLinks && std::find(links_.begin(), links_.end(), l) == links_.end()) links_.push_back(l);
}

void MotifSets::AddMatch(const FeatureStore& store, const PathMatch& match, int group_hint, FrameId frame,
                         double time, std::vector<MotifEvent>* events) {
  if (!(epsilon_ > 0) || match.c1 <= match.c0 || match.m1 <= match.m0) return;
  PathMatch m = match;
  // The trellis knows no inputs on its matched side: a path may run over the end of one earlier
  // input into the next. Keep the larger part, with the current side cut at the same place.
  const FrameId split = SegmentEnd(m.m0);
  if (split < m.m1) {
    const auto at = [&](FrameId j) {
      return m.c0 + static_cast<FrameId>(std::llround(static_cast<double>(j - m.m0) * static_cast<double>(m.c1 - m.c0) /
                                                      static_cast<double>(m.m1 - m.m0)));
    };
    const FrameId cut = at(split);
    if (split - m.m0 >= m.m1 - split) {
      m.c1 = cut;
      m.m1 = split;
    } else {
      m.c0 = cut;
      m.m0 = split;
    }
    if (m.c1 <= m.c0 || m.m1 <= m.m0) return;
  }
  if (m.m1 > m.c0) {
    AddBout(store, m, group_hint, frame, time, events);
  } else {
    AddPair(store, m, group_hint, frame, time, events);
  }
}

void MotifSets::AddPair(const FeatureStore& store, const PathMatch& m, int group_hint, FrameId frame,
                        double time, std::vector<MotifEvent>* events) {
  const Instance* om = BestCovering(m.m0, m.m1, -1);
  const Instance* oc = BestCovering(m.c0, m.c1, -1);
  if (om != nullptr && oc != nullptr && om->group == oc->group) {
    ++instances_.at(om->id).evidence;
    ++instances_.at(oc->id).evidence;
    return;
  }
  // The known side's occurrence, mapped through the path's (linear) alignment onto the other
  // side: the new occurrence spans what aligns with [exemplar start, exemplar end).
  bool held = false;
  auto mapped = [&](const Instance& known, FrameId k0, FrameId k1, FrameId o0, FrameId o1, FrameId limit) {
    const double rate = static_cast<double>(o1 - o0) / static_cast<double>(std::max<FrameId>(1, k1 - k0));
    FrameId s = o0 + static_cast<FrameId>(std::llround(static_cast<double>(known.start - k0) * rate));
    FrameId e = o0 + static_cast<FrameId>(std::llround(static_cast<double>(known.end - k0) * rate));
    const MotifGroup& g = groups_.at(known.group);
    const FrameId radius = std::max<FrameId>(2, (e - s) / 10);
    const FrameId lo = std::max(SegmentBegin(o0), store.begin_id());
    const FrameId hi = std::min({SegmentEnd(o0), limit, store.end_id()});
    Candidate c{s, e, false};
    c.start = s < lo ? lo : Refine(store, g.features.data(), s, lo, hi, radius);
    if (limit > frame && e + radius >= hi && e - c.start <= 4 * static_cast<FrameId>(g.length()) &&
        e < SegmentEnd(o0) && pending_.size() < kMaxPending) {
      // The occurrence goes on past the present: settle it when the stream gets there.
      pending_.push_back(Pending{known.group, c.start, e, radius, m});
      held = true;
      return c;
    }
    if (e >= hi) {
      c.end = hi;
      c.open_end = true;
    } else {
      const float* last = g.features.data() + static_cast<std::size_t>(g.length() - 1) * static_cast<std::size_t>(dims_);
      c.end = Refine(store, last, e - 1, c.start + 1, hi, radius) + 1;
    }
    return c;
  };
  if (om != nullptr) {
    const int gid = om->group;
    const Candidate c = mapped(*om, m.m0, m.m1, m.c0, m.c1, frame + 1);
    if (held) {
      if (oc != nullptr) Link(gid, oc->group);
      return;
    }
    if (TryAdd(store, groups_.at(gid), c, frame, time, m, 0, events)) {
      if (oc != nullptr) Link(gid, oc->group);
      return;
    }
  }
  if (oc != nullptr) {
    const int gid = oc->group;
    if (TryAdd(store, groups_.at(gid), mapped(*oc, m.c0, m.c1, m.m0, m.m1, m.c0), frame, time, m, 0, events)) {
      if (om != nullptr) Link(gid, om->group);
      return;
    }
  }
  // A new motif: the earlier side is its exemplar, both sides its first occurrences.
  if (m.m1 - m.m0 < config_.lambda || m.c1 - m.c0 < config_.lambda) return;
  if (m.m0 < store.begin_id() || m.c1 > store.end_id()) return;
  if (config_.drop_static && IsStatic(store, m.m0, m.m1)) {
    ++static_dropped_;
    return;
  }
  const float d = PairDistance(store, m.c0, m.c1, m.m0, m.m1, false);
  if (!(d <= config_.bound)) return;
  const int id = group_hint >= 0 && groups_.count(group_hint) == 0 ? group_hint : ReserveGroup();
  MotifGroup& g = NewGroup(store, id, m.m0, m.m1);
  g.exemplar = Insert(g, m.m0, m.m1, d, false, frame, time, m, 0, events);
  Insert(g, m.c0, m.c1, d, false, frame, time, m, 0, events);
  if (om != nullptr) Link(id, om->group);
  if (oc != nullptr) Link(id, oc->group);
}

void MotifSets::AddBout(const FeatureStore& store, const PathMatch& m, int group_hint, FrameId frame,
                        double time, std::vector<MotifEvent>* events) {
  // The bout [m0, c1) repeats with the path's lag, which drifts linearly from start to end.
  const FrameId lag0 = std::max<FrameId>(1, m.c0 - m.m0);
  const FrameId lag1 = std::max<FrameId>(1, m.c1 - m.m1);
  const FrameId lo = std::max(SegmentBegin(m.c0), store.begin_id());
  const FrameId hi = std::min({m.c1, SegmentEnd(m.c0), store.end_id()});
  if (lag0 < config_.lambda / 2 || hi - std::max(lo, m.m0) < 2 * config_.lambda) return;
  const Instance* known = BestCovering(m.m0, m.m0 + lag0, -1);
  MotifGroup* g = nullptr;
  FrameId p = m.m0;
  bool fresh = false;
  if (known != nullptr) {
    g = &groups_.at(known->group);
    p = std::max(known->start, lo);
  } else {
    if (lag0 < config_.lambda || m.m0 < lo) return;
    if (config_.drop_static && IsStatic(store, m.m0, m.m0 + lag0)) {
      ++static_dropped_;
      return;
    }
    // The second cycle must align with the first before a motif is made of them.
    const FrameId second_end = std::min(hi, m.m0 + 2 * lag0);
    const bool open = second_end < m.m0 + 2 * lag0;
    if (second_end - (m.m0 + lag0) < config_.lambda ||
        !(PairDistance(store, m.m0 + lag0, second_end, m.m0, m.m0 + lag0, open) <= config_.bound)) {
      return;
    }
    const int id = group_hint >= 0 && groups_.count(group_hint) == 0 ? group_hint : ReserveGroup();
    g = &NewGroup(store, id, m.m0, m.m0 + lag0);
    fresh = true;
  }
  const float* start_pose = g->features.data();
  const double span = static_cast<double>(std::max<FrameId>(1, hi - m.m0));
  InstanceId first = -1;
  float first_distance = std::numeric_limits<float>::infinity();
  for (int cycle = 1; p < hi && cycle < 100000; ++cycle) {
    const double at = std::clamp(static_cast<double>(p - m.m0) / span, 0.0, 1.0);
    const FrameId lag = std::max<FrameId>(1, static_cast<FrameId>(std::llround(
                                                 static_cast<double>(lag0) + static_cast<double>(lag1 - lag0) * at)));
    const FrameId predicted = p + lag;
    const FrameId radius = std::max<FrameId>(2, lag / 5);
    if (predicted + radius / 2 >= hi) {
      // The bout's last repetition, cut short where the path ends.
      TryAdd(store, *g, Candidate{p, hi, true}, frame, time, m, cycle, events);
      break;
    }
    const FrameId q = Refine(store, start_pose, predicted, p + std::max(1, config_.lambda / 2), hi, radius);
    if (fresh && cycle == 1) {
      first = Insert(*g, p, q, 0, false, frame, time, m, cycle, events);
      g->exemplar = first;
    } else {
      const bool added = TryAdd(store, *g, Candidate{p, q, false}, frame, time, m, cycle, events);
      if (fresh && added && cycle == 2) {
        const auto it = g->members.rbegin();
        first_distance = instances_.at(it->second).distance;
      }
    }
    p = q;
  }
  if (fresh) {
    if (g->members.size() < 2) {
      // The exemplar repeats nowhere within the bound: no motif.
      for (const auto& [start, id] : std::map<FrameId, InstanceId>(g->members)) Remove(id);
      groups_.erase(g->id);
      return;
    }
    if (auto it = instances_.find(first); it != instances_.end() && std::isfinite(first_distance)) {
      it->second.distance = first_distance;
      it->second.score = std::clamp(1.0f - first_distance / config_.bound, 0.0f, 1.0f);
    }
  }
}

void MotifSets::Settle(const FeatureStore& store, FrameId frame, double time, bool all,
                       std::vector<MotifEvent>* events) {
  for (std::size_t i = 0; i < pending_.size();) {
    const Pending p = pending_[i];
    const FrameId now = frame + 1;  // frames before this one are in the store
    const auto g = groups_.find(p.group);
    if (g == groups_.end()) {
      pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(i));
      continue;
    }
    if (!all && p.end + p.radius > now && p.end < SegmentEnd(p.start)) {
      ++i;
      continue;
    }
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(i));
    const FrameId hi = std::min({now, SegmentEnd(p.start), store.end_id()});
    Candidate c{p.start, std::min(p.end, hi), p.end >= hi};
    if (!c.open_end) {
      const MotifGroup& mg = g->second;
      const float* last = mg.features.data() + static_cast<std::size_t>(mg.length() - 1) * static_cast<std::size_t>(dims_);
      c.end = Refine(store, last, p.end - 1, c.start + 1, hi, p.radius) + 1;
    }
    TryAdd(store, g->second, c, frame, time, p.match, 0, events);
  }
}

MotifSets::MergePlan MotifSets::PlanMerges() const {
  MergePlan plan;
  plan.dims = dims_;
  std::vector<std::pair<int, int>> pairs(links_.begin(), links_.end());
  // Groups that hold the same frames are candidates too.
  for (auto it = by_start_.begin(); it != by_start_.end(); ++it) {
    const Instance& a = instances_.at(it->second);
    for (auto jt = std::next(it); jt != by_start_.end() && jt->first < a.end; ++jt) {
      const Instance& b = instances_.at(jt->second);
      if (a.group == b.group) continue;
      const FrameId ov = std::min(a.end, b.end) - std::max(a.start, b.start);
      if (2 * ov >= std::min(a.end - a.start, b.end - b.start)) {
        pairs.emplace_back(std::min(a.group, b.group), std::max(a.group, b.group));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [a, b] : pairs) {
    const auto ga = groups_.find(a), gb = groups_.find(b);
    if (ga == groups_.end() || gb == groups_.end()) continue;
    const int la = ga->second.length(), lb = gb->second.length();
    // Beyond the trellis' tempo range (B = 3: 0.5x-2x) the exemplars are not compared: measured
    // on planted streams, allowing 4x merged sub-cycles into whole copies and lost copies.
    if (2 * std::min(la, lb) < std::max(la, lb)) continue;
    plan.pairs.push_back({a, b, ga->second.features, gb->second.features, 0});
  }
  return plan;
}

void MotifSets::ScorePlan(MergePlan* plan, std::span<const float> weights_sq, float epsilon, float bound,
                          int max_samples) {
  std::vector<float> scratch;
  AlignOptions o;
  o.max_samples = max_samples;
  for (auto& p : plan->pairs) {
    p.distance = AlignSegments(SegmentView::Of(p.ea, plan->dims), SegmentView::Of(p.eb, plan->dims), weights_sq, o,
                               &scratch).mean / epsilon;
  }
  std::sort(plan->pairs.begin(), plan->pairs.end(), [](const auto& x, const auto& y) {
    return x.distance != y.distance ? x.distance < y.distance : std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  plan->pairs.erase(std::remove_if(plan->pairs.begin(), plan->pairs.end(),
                                   [bound](const auto& p) { return !(p.distance <= bound); }),
                    plan->pairs.end());
  plan->scored = true;
}

int MotifSets::ApplyPlan(const MergePlan& plan, const FeatureStore& store, FrameId frame, double time,
                         std::vector<MotifEvent>* events) {
  links_.clear();
  std::map<int, int> merged_into;
  auto root = [&](int g) {
    while (merged_into.count(g) != 0) g = merged_into[g];
    return g;
  };
  int changed = 0;
  const PathMatch none{};
  for (const auto& p : plan.pairs) {
    int a = root(p.a), b = root(p.b);
    if (a == b || groups_.count(a) == 0 || groups_.count(b) == 0) continue;
    // The larger group stays (on a tie the older id), so ids downstream stay where they were.
    const std::size_t na = groups_.at(a).members.size(), nb = groups_.at(b).members.size();
    if (nb > na || (nb == na && b < a)) std::swap(a, b);
    MotifGroup& keep = groups_.at(a);
    // Each moving occurrence is measured against the staying exemplar first: the groups are one
    // motif only when most of them fit it; those that do not stay where they are.
    const std::map<FrameId, InstanceId> moving = groups_.at(b).members;
    std::vector<std::pair<InstanceId, float>> fit;
    for (const auto& [start, id] : moving) {
      const Instance& in = instances_.at(id);
      const Candidate c{std::max(in.start, store.begin_id()), in.end, in.partial};
      float d = std::numeric_limits<float>::infinity();
      if (c.end <= store.end_id() && c.end - c.start >= config_.lambda) d = AlignToExemplar(store, keep, c);
      if (d <= config_.bound) fit.emplace_back(id, d);
    }
    if (4 * fit.size() < 3 * moving.size()) continue;
    for (const auto& [id, d] : fit) {
      const Instance in = instances_.at(id);
      Remove(id);
      const InstanceId got = Insert(keep, std::max(in.start, store.begin_id()), in.end, d, in.partial, frame, time,
                                    none, 0, events, in.id);
      if (got == in.id) {
        ++changed;
      } else {
        Emit(MotifEvent::Type::kRetracted, in, frame, time, none, 0, events);
      }
    }
    if (groups_.at(b).members.empty()) {
      groups_.erase(b);
      merged_into[b] = a;
    }
  }
  RetractExplained(frame, time, events);
  return changed;
}

double MotifSets::Significance(const MotifGroup& g) const {
  if (g.members.size() < 2) return 0;
  double sum = 0;
  for (const auto& [start, id] : g.members) sum += instances_.at(id).score;
  return static_cast<double>(g.members.size() - 1) * g.length() * sum / static_cast<double>(g.members.size());
}

// A group that only repeats parts of a more significant motif's occurrences, one part per
// occurrence, tells nothing the larger one does not: its occurrences are retracted. A shorter
// move repeated within one occurrence of the larger (punches inside a combination) stays.
void MotifSets::RetractExplained(FrameId frame, double time, std::vector<MotifEvent>* events) {
  std::vector<std::pair<double, int>> order;
  for (const auto& [id, g] : groups_) order.emplace_back(-Significance(g), id);
  std::sort(order.begin(), order.end());
  for (auto it = order.rbegin(); it != order.rend(); ++it) {  // least significant first
    MotifGroup& g = groups_.at(it->second);
    if (g.members.empty()) continue;
    const double sig = -it->first;
    std::map<int, std::set<InstanceId>> inside;  // container group -> its occurrences used
    std::map<int, int> count;                     // container group -> our occurrences inside it
    std::set<int> repeated;
    std::map<int, int> runs;  // group -> our occurrences that are a run of >= 2 of its occurrences
    for (const auto& [start, id] : g.members) {
      const Instance& in = instances_.at(id);
      std::map<int, std::pair<FrameId, int>> cover;  // group -> (frames covered, occurrences within)
      for (auto b = by_start_.lower_bound(in.start - max_length_); b != by_start_.end() && b->first < in.end; ++b) {
        const Instance& c = instances_.at(b->second);
        if (c.group == g.id) continue;
        const FrameId ov = std::min(in.end, c.end) - std::max(in.start, c.start);
        if (ov <= 0) continue;
        cover[c.group].first += ov;
        if (4 * ov >= 3 * (c.end - c.start)) ++cover[c.group].second;
        if (4 * ov < 3 * (in.end - in.start)) continue;
        if (!inside[c.group].insert(c.id).second) repeated.insert(c.group);
        ++count[c.group];
      }
      for (const auto& [other, cv] : cover) {
        if (cv.second >= 2 && 5 * cv.first >= 4 * (in.end - in.start)) ++runs[other];
      }
    }
    bool explained = false;
    // Only ever a run of another motif's repetitions (a bout cut at twice the period): the
    // repetitions are the motif.
    for (const auto& [other, n] : runs) explained |= n == static_cast<int>(g.members.size());
    for (const auto& [container, n] : count) {
      if (explained) break;
      if (repeated.count(container) != 0 || 4 * n < 3 * static_cast<int>(g.members.size())) continue;
      const auto cg = groups_.find(container);
      explained = cg != groups_.end() && Significance(cg->second) > sig;
    }
    if (explained) {
      for (const auto& [start, id] : std::map<FrameId, InstanceId>(g.members)) {
        const Instance in = instances_.at(id);
        Remove(id);
        Emit(MotifEvent::Type::kRetracted, in, frame, time, PathMatch{}, 0, events);
      }
    }
  }
  for (auto it = groups_.begin(); it != groups_.end();) {
    if (it->second.members.empty()) {
      it = groups_.erase(it);
    } else {
      ++it;
    }
  }
}

void MotifSets::EvictBefore(FrameId frame) {
  for (auto it = by_start_.begin(); it != by_start_.end() && it->first < frame;) {
    const InstanceId id = it->second;
    ++it;  // Remove erases only this id's entry: `it` stays valid
    if (instances_.at(id).end <= frame) Remove(id);
  }
  for (auto it = groups_.begin(); it != groups_.end();) {
    if (it->second.members.empty() && it->second.exemplar_end <= frame) {
      it = groups_.erase(it);
    } else {
      ++it;
    }
  }
  const auto b = std::upper_bound(breaks_.begin(), breaks_.end(), frame);
  if (b - breaks_.begin() > 1) breaks_.erase(breaks_.begin(), b - 1);
}

std::vector<Instance> MotifSets::instances() const {
  std::vector<Instance> out;
  out.reserve(instances_.size());
  for (const auto& [start, id] : by_start_) out.push_back(instances_.at(id));
  return out;
}

const Instance* MotifSets::Get(InstanceId id) const {
  const auto it = instances_.find(id);
  return it == instances_.end() ? nullptr : &it->second;
}

const MotifGroup* MotifSets::group(int id) const {
  const auto it = groups_.find(id);
  return it == groups_.end() ? nullptr : &it->second;
}

std::vector<int> MotifSets::group_ids() const {
  std::vector<int> out;
  for (const auto& [id, g] : groups_) out.push_back(id);
  return out;
}

std::size_t MotifSets::memory_bytes() const {
  std::size_t bytes = instances_.size() * (sizeof(Instance) + 64) + by_start_.size() * 64 +
                      links_.capacity() * sizeof(std::pair<int, int>) + breaks_.capacity() * sizeof(FrameId) +
                      scratch_.capacity() * sizeof(float);
  for (const auto& [id, g] : groups_) bytes += sizeof(MotifGroup) + g.features.capacity() * sizeof(float) + g.members.size() * 64;
  return bytes;
}

}  // namespace motif
