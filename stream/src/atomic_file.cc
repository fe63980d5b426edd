// SPDX-License-Identifier: MIT
#include "motif/stream/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

namespace motif::stream {
namespace {

// The temporary file being written, readable from a signal handler: a fixed buffer and a flag,
// set before the file exists and cleared after the rename (unlinking a missing name is harmless).
char g_pending[4096];
volatile std::sig_atomic_t g_has_pending = 0;
std::atomic<unsigned> g_counter{0};

Error IoError(const std::string& path, const char* what) {
  return Error{ErrorCode::kIo, std::string(what) + ": " + std::strerror(errno), path, 0};
}

bool WriteAll(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

// Devices and FIFOs (/dev/null, /dev/stdout, a pipe) cannot be replaced by a rename: write
// them in place.
Status WriteInPlace(const std::string& path, std::string_view data) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) return IoError(path, "cannot open for writing");
  const bool ok = WriteAll(fd, data);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (!ok) return IoError(path, "write failed");
  return Status::Ok();
}

}  // namespace

Status WriteFileAtomic(const std::string& requested, std::string_view data) {
  std::string path = requested;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) {
      errno = EISDIR;
      return IoError(path, "cannot open for writing");
    }
    return WriteInPlace(path, data);
  }
  // A symbolic link stays a link: the file it points to is replaced.
  std::error_code ec;
  if (std::filesystem::is_symlink(path, ec)) {
    const auto resolved = std::filesystem::weakly_canonical(path, ec);
    if (!ec) path = resolved.string();
  }
  const std::filesystem::path target(path);
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_counter++);
    if (tmp.size() >= sizeof g_pending) {
      errno = ENAMETOOLONG;
      return IoError(path, "cannot create a temporary file");
    }
    g_has_pending = 0;
    std::memcpy(g_pending, tmp.c_str(), tmp.size() + 1);
    g_has_pending = 1;
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    g_has_pending = 0;
    return IoError(path, "cannot open for writing");
  }
  auto fail = [&](const char* what) {
    Error e = IoError(path, what);
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    g_has_pending = 0;
    return e;
  };
  if (!WriteAll(fd, data)) return fail("write failed");
  if (::fsync(fd) != 0) return fail("fsync failed");
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) return fail("close failed");
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("cannot rename the temporary file");
  g_has_pending = 0;
  // Make the rename itself durable; a folder that cannot be opened is not an error.
  const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return Status::Ok();
}

void RemovePendingTempFile() noexcept {
  if (g_has_pending != 0) ::unlink(g_pending);
}

}  // namespace motif::stream
