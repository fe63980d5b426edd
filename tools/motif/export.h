// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mine.h"
#include "mined_doc.h"
#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif::cli {

struct ExportedClip {
  std::string file;  // name inside the export folder
  int group = 0;     // the group's "id"
  int occurrence = -1;  // index into the group's occurrences, -1 = the exemplar
  SourceSpan span;   // source frames
};

// Writes, for every group of the `motif mine --json` document `doc`, its exemplar and each
// occurrence as a BVH clip on the source rig into folder `dir` (created when missing):
// group<ID>_exemplar.bvh and group<ID>_<N>.bvh (N = 1-based occurrence), at the source frame
// rate, plus motifs.json listing them (format motifstream.export/1). BVH inputs keep their own
// hierarchy and channel values byte for byte (only the frames are cut); other inputs (ASF/AMC)
// are written with 6 root and 3 joint channels (Z X Y rotation order). Every file is written
// atomically; on failure the files of this call are removed again.
Result<std::vector<ExportedClip>> ExportMotifs(const nlohmann::ordered_json& doc, std::span<const Clip> clips,
                                               std::span<const std::string> paths, const std::string& dir);

// `motif export FILE... -o DIR [mine options]`: `motif mine` with --export DIR.
CLI::App* AddExportCommand(CLI::App& app, MineOptions* opts);

}  // namespace motif::cli
