// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>

#include "motif/util/result.h"

namespace motif::stream {

// Writes `data` to `path` so that a reader, or a crash at any moment, sees either the old file
// (or none) or the complete new one: the bytes go to "<path>.tmp.<pid>.<n>" in the same folder,
// are fsync'ed, then renamed over `path` (and the folder is fsync'ed). A failed write removes the
// temporary file. A SIGKILL can leave a temporary file behind, never a truncated `path`.
// Errors: cannot create, write, sync or rename (kIo, with errno text).
Status WriteFileAtomic(const std::string& path, std::string_view data);

// Async-signal-safe: removes the temporary file of a WriteFileAtomic in progress, if any. For
// SIGINT/SIGTERM handlers that _exit(), so an interrupted write leaves nothing behind.
void RemovePendingTempFile() noexcept;

}  // namespace motif::stream
