// SPDX-License-Identifier: MIT
#include "mined_doc.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motif::cli {

using Json = nlohmann::ordered_json;

const Json& GroupOccurrences(const Json& group) {
  static const Json kEmpty = Json::array();
  for (const char* key : {"occurrences", "instances"}) {
    if (auto it = group.find(key); it != group.end() && it->is_array()) return *it;
  }
  return kEmpty;
}

namespace {

Error DocError(const std::string& message) { return InvalidArgument("mine document: " + message); }

// Maps an occurrence in mined frames to its source clip's frames.
Result<SourceSpan> ToSource(const Json& occ, const Json& doc, std::span<const Clip> clips) {
  auto get = [&occ](const char* key) -> const Json* {
    auto it = occ.find(key);
    return it != occ.end() && it->is_number_integer() ? &*it : nullptr;
  };
  const Json* in = get("input");
  const Json* start = get("start");
  const Json* end = get("end");
  if (in == nullptr || start == nullptr || end == nullptr) {
    return DocError("an occurrence lacks an integer input, start or end");
  }
  const long long i = in->get<long long>();
  if (i < 0 || static_cast<std::size_t>(i) >= clips.size()) return DocError("occurrence input out of range");
  const Clip& clip = clips[static_cast<std::size_t>(i)];
  // Mined frames are at the document's rate; the clip may have been resampled to it.
  double scale = 1.0;
  if (auto fps = doc.find("params"); fps != doc.end() && fps->contains("fps") && (*fps)["fps"].is_number()) {
    const double mined = (*fps)["fps"].get<double>();
    if (mined > 0 && clip.fps > 0) scale = clip.fps / mined;
  }
  const double s = static_cast<double>(start->get<long long>()) * scale;
  const double e = static_cast<double>(end->get<long long>()) * scale;
  const double n = static_cast<double>(clip.frame_count());
  if (!(s >= 0) || !(e > s) || e > n + scale + 0.5) return DocError("occurrence frames outside their input");
  SourceSpan span;
  span.input = static_cast<int>(i);
  span.start = static_cast<std::size_t>(std::lround(s));
  span.end = std::min(clip.frame_count(), std::max(span.start + 1, static_cast<std::size_t>(std::lround(e))));
  if (span.start >= clip.frame_count()) return DocError("occurrence frames outside their input");
  return span;
}

bool SameSpan(const Json& a, const Json& b) {
  for (const char* key : {"input", "start", "end"}) {
    if (!a.contains(key) || !b.contains(key) || a[key] != b[key]) return false;
  }
  return true;
}

// Index of the exemplar among `occs`, or -1 with the exemplar given as its own object.
int FindExemplar(const Json& group, const Json& occs, const Json** separate) {
  *separate = nullptr;
  if (auto ex = group.find("exemplar"); ex != group.end()) {
    if (ex->is_object()) {
      for (std::size_t i = 0; i < occs.size(); ++i) {
        if (ex->contains("id") && occs[i].contains("id") && (*ex)["id"] == occs[i]["id"]) return static_cast<int>(i);
        if (SameSpan(*ex, occs[i])) return static_cast<int>(i);
      }
      if (ex->contains("input")) {
        *separate = &*ex;
        return -1;
      }
    } else if (ex->is_number_integer()) {
      const long long v = ex->get<long long>();
      for (std::size_t i = 0; i < occs.size(); ++i) {
        if (occs[i].contains("id") && occs[i]["id"] == v) return static_cast<int>(i);
      }
      if (v >= 0 && static_cast<std::size_t>(v) < occs.size()) return static_cast<int>(v);
    }
  }
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  long long earliest = std::numeric_limits<long long>::max();
  for (std::size_t i = 0; i < occs.size(); ++i) {
    const Json& o = occs[i];
    if (o.contains("distance") && o["distance"].is_number()) {
      const double d = o["distance"].get<double>();
      if (d < best_distance) {
        best_distance = d;
        best = static_cast<int>(i);
      }
    } else if (std::isinf(best_distance) && o.contains("global_start") && o["global_start"].is_number_integer() &&
               o["global_start"].get<long long>() < earliest) {
      earliest = o["global_start"].get<long long>();
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

Result<std::vector<DocGroup>> ReadDocGroups(const Json& doc, std::span<const Clip> clips) {
  if (!doc.is_object() || !doc.contains("groups") || !doc["groups"].is_array()) {
    return DocError("no \"groups\" array");
  }
  std::vector<DocGroup> out;
  for (const Json& g : doc["groups"]) {
    if (!g.is_object()) return DocError("a group is not an object");
    const Json& occs = GroupOccurrences(g);
    if (occs.empty()) return DocError("a group has no occurrences");
    DocGroup dg;
    dg.json = &g;
    for (const Json& o : occs) {
      auto span = ToSource(o, doc, clips);
      if (!span.ok()) return span.error();
      dg.occurrences.push_back(*span);
    }
    const Json* separate = nullptr;
    dg.exemplar_index = FindExemplar(g, occs, &separate);
    if (separate != nullptr) {
      auto span = ToSource(*separate, doc, clips);
      if (!span.ok()) return span.error();
      dg.exemplar = *span;
    } else {
      dg.exemplar = dg.occurrences[static_cast<std::size_t>(dg.exemplar_index)];
    }
    out.push_back(std::move(dg));
  }
  return out;
}

}  // namespace motif::cli
