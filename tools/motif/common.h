// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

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
// Writes `text` to PATH ('-' = stdout); false with *error set when it cannot.
bool WriteTo(const std::string& path, const std::string& text, std::string* error);
// Writes `text` to PATH through a temporary file in the same folder and a rename, so a failed
// write never leaves a partial file at PATH. False with *error set when it cannot.
bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error);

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
