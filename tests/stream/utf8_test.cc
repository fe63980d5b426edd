// SPDX-License-Identifier: MIT
// The writers' text rule: valid UTF-8 unchanged, every other byte read as Windows-1252.
#include "motif/stream/utf8.h"

#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace motif::stream {
namespace {

TEST(Utf8, ValidTextPassesUnchanged) {
  for (const std::string s : {"", "Hips", "Spine\xC3\xA9", "\xE2\x82\xAC", "\xF0\x9F\x95\xBA", "a\tb"}) {
    EXPECT_TRUE(IsValidUtf8(s)) << s;
    EXPECT_EQ(ToValidUtf8(s), s);
  }
}

TEST(Utf8, Windows1252BytesAreTranscoded) {
  EXPECT_EQ(ToValidUtf8("Spine\xE9"), "Spine\xC3\xA9");       // e acute (Latin-1 range)
  EXPECT_EQ(ToValidUtf8("\x80"), "\xE2\x82\xAC");             // euro sign (0x80..0x9F table)
  EXPECT_EQ(ToValidUtf8("\x9F"), "\xC5\xB8");                 // Y diaeresis
  const std::string replacement = "\xEF\xBF\xBD";  // U+FFFD for the 5 unassigned bytes
  EXPECT_EQ(ToValidUtf8("\x81\x8D\x8F\x90\x9D"),
            replacement + replacement + replacement + replacement + replacement);
  EXPECT_EQ(ToValidUtf8("caf\xE9 \xC3\xA9"), "caf\xC3\xA9 \xC3\xA9");  // mixed: the valid part stays
}

TEST(Utf8, MalformedSequencesAreInvalid) {
  // Overlong, surrogate, above U+10FFFF, truncated, lone continuation.
  for (const std::string s : {"\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x82", "\x80"}) {
    EXPECT_FALSE(IsValidUtf8(s));
    EXPECT_TRUE(IsValidUtf8(ToValidUtf8(s)));
  }
  EXPECT_EQ(ToValidUtf8("\xC0\xAF"), "\xC3\x80\xC2\xAF");  // each byte on its own
}

TEST(Utf8, AnyBytesGiveTextThatJsonAccepts) {
  std::mt19937 rng(6);
  std::uniform_int_distribution<int> byte(1, 255), len(0, 64);
  for (int i = 0; i < 2000; ++i) {
    std::string s(static_cast<std::size_t>(len(rng)), '\0');
    for (char& c : s) c = static_cast<char>(byte(rng));
    const std::string out = ToValidUtf8(s);
    ASSERT_TRUE(IsValidUtf8(out));
    ASSERT_EQ(ToValidUtf8(out), out);  // idempotent
    // An independent check: nlohmann's serialiser throws on invalid UTF-8.
    ASSERT_NO_THROW((void)nlohmann::json(out).dump()) << i;
  }
}

}  // namespace
}  // namespace motif::stream
