// SPDX-License-Identifier: MIT
#include "motif/stream/asf_amc_reader.h"
