// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif::stream {

struct ReadOptions {
  std::string asf_path;  // for .amc: the skeleton; empty = look for it (see FindAsfFor)
  double fps = 0;        // > 0 overrides the frame rate (AMC has none: default 120)
};

// Reads a .bvh or .amc file (by extension, case-insensitive) into a Clip.
Result<Clip> ReadMotionFile(const std::string& path, const ReadOptions& options = {});

// Reads a whole regular file; an Error (kIo/kNotFound) names the path. A directory, FIFO,
// socket or device is an error (a FIFO would block or never end), found without blocking.
Result<std::string> ReadTextFile(const std::string& path);

}  // namespace motif::stream
