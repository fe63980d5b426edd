// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "mine.h"
#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif::cli {

// Poses in the page are sampled at this rate at most (the source rate when lower).
inline constexpr double kReportPoseFps = 30.0;

// The self-contained HTML report of a mining run: the `motif mine --json` document `doc` (shown
// as it is, so new fields appear without changes here) plus, per occurrence, poses taken from
// `clips` (the mined inputs, in the document's order), sampled at kReportPoseFps and quantised.
// `paths` name the inputs. Fails when the document does not match the clips.
Result<std::string> BuildReportHtml(const nlohmann::ordered_json& doc, std::span<const Clip> clips,
                                    std::span<const std::string> paths);

// `motif report FILE... -o PATH [mine options]`: `motif mine` with --html PATH.
CLI::App* AddReportCommand(CLI::App& app, MineOptions* opts);

}  // namespace motif::cli
