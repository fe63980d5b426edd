// SPDX-License-Identifier: MIT
#include "motif/stream/text_scanner.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace motif::stream {
namespace {

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

}  // namespace

TextScanner::TextScanner(std::string_view text, std::string file_name)
    : text_(text), file_(std::move(file_name)) {
  if (text_.size() >= 3 && static_cast<unsigned char>(text_[0]) == 0xEF &&
      static_cast<unsigned char>(text_[1]) == 0xBB && static_cast<unsigned char>(text_[2]) == 0xBF) {
    pos_ = 3;
  }
}

void TextScanner::SkipSpace() {
  while (pos_ < text_.size() && IsSpace(text_[pos_])) {
    if (text_[pos_] == '\n') ++pos_line_;
    ++pos_;
  }
}

std::optional<std::string_view> TextScanner::Next() {
  SkipSpace();
  if (pos_ >= text_.size()) {
    token_line_ = pos_line_;
    return std::nullopt;
  }
  const std::size_t start = pos_;
  while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
  token_line_ = pos_line_;
  return text_.substr(start, pos_ - start);
}

std::optional<std::string_view> TextScanner::Peek() {
  const std::size_t pos = pos_;
  const int pos_line = pos_line_;
  const int token_line = token_line_;
  auto tok = Next();
  pos_ = pos;
  pos_line_ = pos_line;
  token_line_ = token_line;
  return tok;
}

void TextScanner::SkipLine() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
}

bool TextScanner::NextIsOnNewLine() {
  SkipSpace();
  return pos_line_ > token_line_;
}

std::string_view TextScanner::RestOfLine() {
  while (pos_ < text_.size() && text_[pos_] != '\n' && IsSpace(text_[pos_])) ++pos_;
  const std::size_t start = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  std::size_t end = pos_;
  while (end > start && IsSpace(text_[end - 1])) --end;
  return text_.substr(start, end - start);
}

bool TextScanner::AtEnd() {
  SkipSpace();
  return pos_ >= text_.size();
}

Error TextScanner::Fail(std::string message) const { return FailAt(token_line_, std::move(message)); }

Error TextScanner::FailAt(int line, std::string message) const {
  return Error{ErrorCode::kParse, std::move(message), file_, line};
}

namespace {

enum class NumberKind { kNumber, kNotANumber, kOutOfRange };

NumberKind ReadDouble(std::string_view token, double* out) {
  if (token.empty()) return NumberKind::kNotANumber;
  std::string buf;  // only for the rare forms from_chars rejects ("+1", ".5", "-.5")
  std::string_view s = token;
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return NumberKind::kNotANumber;
  bool neg = false;
  std::string_view body = s;
  if (body.front() == '-') {
    neg = true;
    body.remove_prefix(1);
  }
  if (body.empty()) return NumberKind::kNotANumber;
  // from_chars accepts "inf"/"nan": reject anything that does not start with a digit or a dot.
  if (!(body.front() == '.' || (body.front() >= '0' && body.front() <= '9'))) return NumberKind::kNotANumber;
  if (body.front() == '.') {
    if (body.size() < 2 || body[1] < '0' || body[1] > '9') return NumberKind::kNotANumber;
    buf.reserve(body.size() + 2);
    if (neg) buf += '-';
    buf += '0';
    buf.append(body);
    s = buf;
  }
  const char* first = s.data();
  const char* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(first, last, *out, std::chars_format::general);
  if (ptr != last) return NumberKind::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberKind::kOutOfRange;
  if (ec != std::errc() || !std::isfinite(*out)) return NumberKind::kNotANumber;
  return NumberKind::kNumber;
}

}  // namespace

std::optional<double> ParseDouble(std::string_view token) {
  double v = 0;
  if (ReadDouble(token, &v) != NumberKind::kNumber) return std::nullopt;
  return v;
}

std::string NumberProblem(std::string_view token) {
  const std::string lower = ToLower(token.substr(0, std::min<std::size_t>(token.size(), 16)));
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos) {
    return " (NaN and infinity are not allowed)";
  }
  double v = 0;
  switch (ReadDouble(token, &v)) {
    case NumberKind::kOutOfRange:
      return " (out of range for a double: " + std::to_string(token.size()) + " characters)";
    case NumberKind::kNumber:
      if (std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
        return " (out of range for a float)";
      }
      return "";
    case NumberKind::kNotANumber:
      return "";
  }
  return "";
}

std::optional<long long> ParseInt(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return std::nullopt;
  long long v = 0;
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  return v;
}

std::string Quote(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  out.append(token.substr(0, kMaxShown));
  if (token.size() > kMaxShown) out += "...";
  out += '\'';
  return out;
}

char LowerAscii(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (LowerAscii(a[i]) != LowerAscii(b[i])) return false;
  }
  return true;
}

std::string ToLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

}  // namespace motif::stream
