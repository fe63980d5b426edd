// SPDX-License-Identifier: MIT
// A fresh folder per test and whole-file helpers (header-only, for any test binary).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace motif::testing {

// <temp>/motif_<name>_<pid>, emptied now and removed with its contents at scope end. `name`
// may hold any bytes (tests of non-UTF-8 paths use that).
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("motif_" + name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::vector<std::string> Names() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path)) out.push_back(e.path().filename().string());
    return out;
  }
  int TempFiles() const {  // WriteFileAtomic's "<name>.tmp.<pid>.<n>"
    int n = 0;
    for (const std::string& name : Names()) n += name.find(".tmp.") != std::string::npos;
    return n;
  }
};

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

}  // namespace motif::testing
