// SPDX-License-Identifier: MIT
#include "motif/stream/bvh_reader.h"
