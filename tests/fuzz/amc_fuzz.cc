// SPDX-License-Identifier: MIT
// libFuzzer target for the ASF/AMC reader: the input is split at the first NUL into an ASF and
// an AMC text; any bytes must give a Clip or an Error, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "motif/stream/asf_amc_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = all.find('\0');
  const std::string_view asf = all.substr(0, cut);
  const std::string_view amc = cut == std::string_view::npos ? std::string_view() : all.substr(cut + 1);
  auto skel = motif::stream::ParseAsf(asf, "fuzz.asf");
  if (skel.ok()) (void)motif::stream::ParseAmc(*skel, amc, "fuzz.amc", 120);
  return 0;
}
