// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>

namespace motif::stream {

// The one text rule of every writer (JSON, JSON lines, OSC strings, HTML): output is valid
// UTF-8 for any input bytes. Well-formed UTF-8 passes through unchanged; every other byte is
// read as Windows-1252 (the usual encoding of non-UTF-8 joint names, e.g. DAZ or older
// exporters: "Spine\xE9" -> "Spine\u00e9") and transcoded; its five unassigned bytes (0x81,
// 0x8D, 0x8F, 0x90, 0x9D) become U+FFFD. Overlong forms, surrogates and code points above
// U+10FFFF count as invalid. O(n); allocates only when the input is not already valid.
std::string ToValidUtf8(std::string_view bytes);
// True when `bytes` is well-formed UTF-8 (the rule above leaves it unchanged).
bool IsValidUtf8(std::string_view bytes);

}  // namespace motif::stream
