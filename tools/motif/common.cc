// SPDX-License-Identifier: MIT
#include "common.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "motif/stream/atomic_file.h"
#include "motif/stream/motion_file.h"
#include "motif/stream/utf8.h"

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
  return WriteFileAtomically(path, text, error);
}

void MakeJsonValidUtf8(nlohmann::ordered_json* j) {
  if (j->is_string()) {
    auto& s = j->get_ref<std::string&>();
    if (!stream::IsValidUtf8(s)) s = stream::ToValidUtf8(s);
  } else if (j->is_array()) {
    for (auto& v : *j) MakeJsonValidUtf8(&v);
  } else if (j->is_object()) {
    bool keys_valid = true;
    for (auto it = j->begin(); it != j->end(); ++it) {
      MakeJsonValidUtf8(&it.value());
      keys_valid = keys_valid && stream::IsValidUtf8(it.key());
    }
    if (keys_valid) return;
    nlohmann::ordered_json fixed = nlohmann::ordered_json::object();
    for (auto it = j->begin(); it != j->end(); ++it) fixed[stream::ToValidUtf8(it.key())] = std::move(it.value());
    *j = std::move(fixed);
  }
}

bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error) {
  const Status st = stream::WriteFileAtomic(path, text);
  if (!st.ok()) *error = st.error().ToString();
  return st.ok();
}

namespace {

extern "C" void ExitNow(int sig) {
  stream::RemovePendingTempFile();
  _exit(128 + sig);
}

}  // namespace

std::string DumpJson(nlohmann::ordered_json j, int indent) {
  MakeJsonValidUtf8(&j);
  return j.dump(indent);
}

void OnInterrupt(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void ExitOnInterrupt() { OnInterrupt(ExitNow); }

}  // namespace motif::cli
