// SPDX-License-Identifier: MIT
#include "support/test_data.h"

#include <cstdlib>
#include <filesystem>

namespace motif::testing {

std::string TestDataDir() { return MOTIF_TEST_DATA; }

std::string SharedDataDir() {
  if (const char* env = std::getenv("MOTIF_SHARED_DATA"); env != nullptr && *env != '\0') {
    return std::filesystem::is_directory(env) ? std::string(env) : std::string();
  }
  const std::filesystem::path p(MOTIF_SHARED_DATA);
  std::error_code ec;
  if (!std::filesystem::is_directory(p / "cmu-amc", ec)) return {};
  return std::filesystem::weakly_canonical(p, ec).string();
}

std::string SharedPath(const std::string& relative) { return SharedDataDir() + "/" + relative; }

}  // namespace motif::testing
