// SPDX-License-Identifier: MIT
#include "motif/stream/text_scanner.h"

#include <gtest/gtest.h>

namespace motif::stream {
namespace {

TEST(ParseDouble, AcceptsCommonForms) {
  EXPECT_DOUBLE_EQ(*ParseDouble("1.5"), 1.5);
  EXPECT_DOUBLE_EQ(*ParseDouble(".0083333"), 0.0083333);
  EXPECT_DOUBLE_EQ(*ParseDouble("-.5"), -0.5);
  EXPECT_DOUBLE_EQ(*ParseDouble("+2"), 2.0);
  EXPECT_DOUBLE_EQ(*ParseDouble("-0.000000e+00"), 0.0);
  EXPECT_DOUBLE_EQ(*ParseDouble("1e3"), 1000.0);
}

TEST(ParseDouble, RejectsNonNumbersAndNonFinite) {
  for (const char* bad : {"", "abc", "1.5x", "nan", "NaN", "inf", "-inf", "infinity", "1e999",
                          "-", "+", ".", "1,5", "0x10"}) {
    EXPECT_FALSE(ParseDouble(bad).has_value()) << bad;
  }
}

TEST(TextScanner, TracksLinesAcrossCrlfAndTabs) {
  TextScanner s("a\tb\r\n\r\nc  d\n", "f.txt");
  EXPECT_EQ(*s.Next(), "a");
  EXPECT_EQ(s.line(), 1);
  EXPECT_EQ(*s.Next(), "b");
  EXPECT_TRUE(s.NextIsOnNewLine());
  EXPECT_EQ(*s.Next(), "c");
  EXPECT_EQ(s.line(), 3);
  EXPECT_EQ(*s.Peek(), "d");
  EXPECT_EQ(*s.Next(), "d");
  EXPECT_FALSE(s.Next().has_value());
  const Error e = s.Fail("expected more");
  EXPECT_EQ(e.ToString(), "f.txt:4: expected more");
}

TEST(TextScanner, SkipsBom) {
  TextScanner s("\xEF\xBB\xBFHIERARCHY", "f");
  EXPECT_EQ(*s.Next(), "HIERARCHY");
}

}  // namespace
}  // namespace motif::stream
