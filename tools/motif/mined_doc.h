// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif::cli {

// Reading a `motif mine --json` document (format motifstream.mine/1) for the report and the
// export. Only the fields every version has are required (groups, their occurrences with input,
// start, end); the rest is passed through, so new fields reach the page without code here.

// One occurrence located in its source clip: frames [start, end) at the clip's own frame rate
// (mined frames are at the first input's rate when inputs were resampled).
struct SourceSpan {
  int input = 0;
  std::size_t start = 0, end = 0;
};

struct DocGroup {
  const nlohmann::ordered_json* json = nullptr;  // the group object inside the document
  std::vector<SourceSpan> occurrences;           // in the document's order
  SourceSpan exemplar;
  int exemplar_index = -1;  // index into occurrences, -1 = exemplar is not one of them
};

// The occurrence list of a group: "occurrences" when present, else "instances".
const nlohmann::ordered_json& GroupOccurrences(const nlohmann::ordered_json& group);

// Validates the document against the clips it was mined from and maps every occurrence and
// exemplar to source frames. The exemplar is the group's "exemplar" (an occurrence object or an
// index/id into the occurrences) when present, else the occurrence with the smallest "distance",
// else the earliest in the stream (the detector's own rule: the first occurrence).
Result<std::vector<DocGroup>> ReadDocGroups(const nlohmann::ordered_json& doc, std::span<const Clip> clips);

}  // namespace motif::cli
