// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "motif/util/result.h"

namespace motif::stream {

// Whitespace-separated tokenizer over a whole text with 1-based line tracking, shared by the
// file readers. Treats ' ', '\t', '\r', '\n', '\v', '\f' as separators (CRLF-safe); a UTF-8 BOM
// at the start is skipped. Never reads past the end; never allocates per token.
class TextScanner {
 public:
  TextScanner(std::string_view text, std::string file_name);

  // Next token, or nullopt at end of input. `line()` then reports the token's line.
  std::optional<std::string_view> Next();
  // Next token without consuming it.
  std::optional<std::string_view> Peek();
  // Skips the rest of the current line (after the last token returned).
  void SkipLine();
  // True if the next token starts on a later line than the last token returned.
  bool NextIsOnNewLine();
  // Remaining text of the current line, trimmed (for free-form headers).
  std::string_view RestOfLine();
  bool AtEnd();

  int line() const { return token_line_; }
  const std::string& file() const { return file_; }

  // An Error positioned at the last token's line.
  Error Fail(std::string message) const;
  Error FailAt(int line, std::string message) const;

 private:
  void SkipSpace();

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  int pos_line_ = 1;    // line at pos_
  int token_line_ = 1;  // line of the last token returned (or 1)
};

// Locale-independent number parsing of a whole token (std::from_chars). Accepts a leading '+',
// a leading dot (".5", "-.5"), exponents; rejects NaN, infinity, trailing junk and out-of-range.
std::optional<double> ParseDouble(std::string_view token);
std::optional<long long> ParseInt(std::string_view token);
// Why a token is not a usable number, for error messages: " (NaN and infinity are not
// allowed)", " (out of range for a double: N characters)" (e.g. 10,000 digits), " (out of
// range for a float)", or "" when it is no number at all (or a fine one).
std::string NumberProblem(std::string_view token);

// 'token' for an error message, cut to 40 bytes + "..." so a megabyte of garbage (or a number
// of 10,000 digits) cannot bloat the error.
std::string Quote(std::string_view token);

// Lower-cases ASCII.
std::string ToLower(std::string_view s);
char LowerAscii(char c);
// ASCII case-insensitive equality.
bool EqualsIgnoreCase(std::string_view a, std::string_view b);

}  // namespace motif::stream
