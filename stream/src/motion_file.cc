// SPDX-License-Identifier: MIT
#include "motif/stream/motion_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "motif/stream/asf_amc_reader.h"
#include "motif/stream/bvh_reader.h"
#include "motif/stream/text_scanner.h"

namespace motif::stream {

Result<std::string> ReadTextFile(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then rejects it. It has no
  // effect on regular files.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return Error{ErrorCode::kNotFound, "file not found", path, 0};
    return Error{ErrorCode::kIo, std::string("cannot open file for reading: ") + std::strerror(errno), path, 0};
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const bool dir = S_ISDIR(st.st_mode);
    ::close(fd);
    return Error{ErrorCode::kIo,
                 dir ? "is a directory, expected a file"
                     : "is not a regular file (a FIFO, socket or device), expected a file",
                 path, 0};
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));  // the file's real size, not a claim
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return Error{ErrorCode::kIo, "read error", path, 0};
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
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
