// SPDX-License-Identifier: MIT
#pragma once

namespace motif {

// Handler for violated programmer invariants (never for bad external input). Aborts by default;
// tests may replace it. Must not return.
using CheckHandler = void (*)(const char* file, int line, const char* condition, const char* msg);
void SetCheckHandler(CheckHandler handler);
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition, const char* msg);

}  // namespace motif

#define MOTIF_CHECK(cond, msg)                                      \
  do {                                                              \
    if (!(cond)) [[unlikely]]                                       \
      ::motif::CheckFailed(__FILE__, __LINE__, #cond, (msg));       \
  } while (false)

#ifdef NDEBUG
#define MOTIF_DCHECK(cond, msg) \
  do {                          \
  } while (false && (cond))
#else
#define MOTIF_DCHECK(cond, msg) MOTIF_CHECK(cond, msg)
#endif
