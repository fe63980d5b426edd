// SPDX-License-Identifier: MIT
#pragma once

#include "common.h"

namespace motif::cli {

struct InfoOptions {
  InputOptions input;
  bool json = false;
};
CLI::App* AddInfoCommand(CLI::App& app, InfoOptions* opts);
int RunInfo(const InfoOptions& opts);

}  // namespace motif::cli
