// SPDX-License-Identifier: MIT
#include "common.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <sys/stat.h>
#include <unistd.h>

#include "motif/stream/motion_file.h"

namespace motif::cli {

int ReportError(const Error& error) {
  std::fprintf(stderr, "error: %s\n", error.ToString().c_str());
  return kExitBadInput;
}

int ReportError(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return kExitBadInput;
}

void AddInputOptions(CLI::App* cmd, InputOptions* opts) {
  cmd->add_option("files", opts->files, "Motion files (.bvh, or .amc with its .asf)")->required();
  cmd->add_option("--asf", opts->asf, "Skeleton for .amc files (default: the .asf beside them)");
  cmd->add_option("--fps", opts->fps, "Frame rate override (AMC stores none; default 120)")
      ->check(CLI::Range(0.001, 100000.0));
}

Result<std::vector<LoadedInput>> LoadInputs(const InputOptions& opts) {
  std::vector<LoadedInput> out;
  out.reserve(opts.files.size());
  stream::ReadOptions ro;
  ro.asf_path = opts.asf;
  ro.fps = opts.fps;
  for (const auto& f : opts.files) {
    auto clip = stream::ReadMotionFile(f, ro);
    if (!clip.ok()) return clip.error();
    out.push_back({f, std::move(clip).value()});
  }
  return out;
}

bool WriteTo(const std::string& path, const std::string& text, std::string* error) {
  if (path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    return true;
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    *error = path + ": cannot open for writing";
    return false;
  }
  out << text;
  if (!out) {
    *error = path + ": write failed";
    return false;
  }
  return true;
}

bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error) {
  std::string tmp = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) {
    *error = path + ": cannot open for writing (" + std::strerror(errno) + ")";
    return false;
  }
  int failure = 0;  // errno of the first failing step
  std::size_t done = 0;
  while (done < text.size() && failure == 0) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n == 0 || errno != EINTR) {
      failure = n == 0 ? EIO : errno;
    }
  }
  // mkstemp creates 0600; the result is an ordinary file (0666 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (failure == 0 && ::fchmod(fd, 0666 & ~mask) != 0) failure = errno;
  if (::close(fd) != 0 && failure == 0) failure = errno;
  if (failure == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) failure = errno;
  if (failure != 0) {
    ::unlink(tmp.c_str());
    *error = path + ": write failed (" + std::strerror(failure) + ")";
    return false;
  }
  return true;
}

}  // namespace motif::cli
