// SPDX-License-Identifier: MIT
#include "motif/util/check.h"

#include <cstdio>
#include <cstdlib>

namespace motif {
namespace {

void DefaultHandler(const char* file, int line, const char* condition, const char* msg) {
  std::fprintf(stderr, "motif: check failed at %s:%d: %s (%s)\n", file, line, condition, msg);
  std::abort();
}

CheckHandler g_handler = &DefaultHandler;

}  // namespace

void SetCheckHandler(CheckHandler handler) { g_handler = handler ? handler : &DefaultHandler; }

void CheckFailed(const char* file, int line, const char* condition, const char* msg) {
  g_handler(file, line, condition, msg);
  std::abort();  // a handler must not return
}

}  // namespace motif
