// SPDX-License-Identifier: MIT
#include "motif/stream/motion_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "motif/stream/asf_amc_reader.h"
#include "motif/stream/bvh_reader.h"
#include "motif/stream/text_scanner.h"

namespace motif::stream {

Result<std::string> ReadTextFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return Error{ErrorCode::kNotFound, "file not found", path, 0};
  }
  if (std::filesystem::is_directory(path, ec)) {
    return Error{ErrorCode::kIo, "is a directory, expected a file", path, 0};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{ErrorCode::kIo, "cannot open file for reading", path, 0};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error{ErrorCode::kIo, "read error", path, 0};
  return ss.str();
}

Result<Clip> ReadMotionFile(const std::string& path, const ReadOptions& options) {
  const std::string ext = ToLower(std::filesystem::path(path).extension().string());
  if (ext == ".bvh") {
    auto clip = ReadBvhFile(path);
    if (clip.ok() && options.fps > 0) clip->fps = options.fps;
    return clip;
  }
  if (ext == ".amc") return ReadAsfAmc(path, options.asf_path, options.fps);
  return Error{ErrorCode::kUnsupported,
               "unknown file type '" + ext + "', expected .bvh or .amc (with its .asf)", path, 0};
}

}  // namespace motif::stream
