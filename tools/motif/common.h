// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif::cli {

// Exit codes of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // runtime failure (e.g. cannot write output)
inline constexpr int kExitBadInput = 2;  // bad arguments, bad files

// Prints "error: <file>:<line>: <message>" to stderr and returns kExitBadInput.
int ReportError(const Error& error);
int ReportError(const std::string& message);
// Writes `text` to PATH ('-' = stdout); false with *error set when it cannot. Files are
// replaced atomically (stream::WriteFileAtomic): a killed run leaves the old file or the new one.
bool WriteTo(const std::string& path, const std::string& text, std::string* error);
// The one JSON serialiser of the CLI: every string (and key) goes through stream::ToValidUtf8
// first, so names and paths that are not UTF-8 never make nlohmann throw. indent -1 = one line.
std::string DumpJson(nlohmann::ordered_json j, int indent = -1);
// SIGINT/SIGTERM end the process at once with 130/143, after removing the temporary file of a
// write in progress: outputs are complete or absent. For commands that write only at the end.
void ExitOnInterrupt();
// Installs `handler` (async-signal-safe) for SIGINT and SIGTERM.
void OnInterrupt(void (*handler)(int));
// The same through stream::WriteFileAtomic, with the error as text (never '-').
bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error);
// Makes every string and key of `j` valid UTF-8 (stream::ToValidUtf8), in place.
void MakeJsonValidUtf8(nlohmann::ordered_json* j);

// Options shared by every subcommand that reads motion files.
struct InputOptions {
  std::vector<std::string> files;
  std::string asf;
  double fps = 0;  // 0 = from the file (AMC: 120)
};
void AddInputOptions(CLI::App* cmd, InputOptions* opts);

struct LoadedInput {
  std::string path;
  Clip clip;
};
// Reads every file; the first error stops (no partial results).
Result<std::vector<LoadedInput>> LoadInputs(const InputOptions& opts);

}  // namespace motif::cli
