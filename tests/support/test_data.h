// SPDX-License-Identifier: MIT
#pragma once

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace motif::testing {

// Folder of the bundled samples (tests/data).
std::string TestDataDir();
// Folder of ../shared/data, or "" when it is absent.
std::string SharedDataDir();
// Path inside SharedDataDir().
std::string SharedPath(const std::string& relative);

}  // namespace motif::testing

// Skips the test when ../shared/data is absent (a user's clone); in CI (CI=true) it fails instead,
// so a missing data folder can never turn the acceptance tests green.
#define MOTIF_REQUIRE_SHARED_DATA()                                                  \
  do {                                                                               \
    if (::motif::testing::SharedDataDir().empty()) {                                 \
      const char* ci = std::getenv("CI");                                            \
      if (ci != nullptr && std::string(ci) == "true") {                              \
        FAIL() << "../shared/data is required in CI but was not found";             \
      }                                                                              \
      GTEST_SKIP() << "../shared/data not found: real-data test skipped";            \
    }                                                                                \
  } while (false)
