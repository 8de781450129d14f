#include "io/text_scanner.h"

#include <charconv>
#include <cstdio>
#include <system_error>

#include "rangebrep/errors.h"

namespace rangebrep::io_internal {

bool ParseInt64(std::string_view token, int64_t* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

bool ParseDouble(std::string_view token, double* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  // from_chars: locale-independent, and reports overflow instead of
  // silently returning inf.
  auto [ptr, ec] = std::from_chars(token.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void TextScanner::SkipSpace() {
  while (pos_ < data_.size()) {
    const char c = data_[pos_];
    if (IsSpace(c)) {
      ++pos_;
    } else if (comments_ && c == '#') {
      SkipLine();
    } else {
      break;
    }
  }
}

bool TextScanner::AtEnd() {
  SkipSpace();
  return pos_ >= data_.size();
}

std::string_view TextScanner::Token(const std::string& expected) {
  if (AtEnd()) Fail("truncated " + what_ + ": expected " + expected);
  const size_t start = pos_;
  while (pos_ < data_.size() && !IsSpace(data_[pos_]) &&
         !(comments_ && data_[pos_] == '#')) {
    ++pos_;
  }
  return data_.substr(start, pos_ - start);
}

int64_t TextScanner::Int(const std::string& expected, int64_t lo, int64_t hi) {
  const std::string_view token = Token(expected);
  int64_t value = 0;
  if (!ParseInt64(token, &value)) {
    Fail("expected " + expected + " (a whole number), found \"" +
         std::string(token.substr(0, 40)) + "\"");
  }
  if (value < lo || value > hi) {
    Fail(expected + " " + std::to_string(value) + " is out of range [" +
         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return value;
}

double TextScanner::Double(const std::string& expected) {
  const std::string_view token = Token(expected);
  double value = 0.0;
  if (!ParseDouble(token, &value)) {
    Fail("expected " + expected + " (a number), found \"" +
         std::string(token.substr(0, 40)) + "\"");
  }
  return value;
}

void TextScanner::SkipLine() {
  while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  if (pos_ < data_.size()) ++pos_;
}

bool TextScanner::LineEnded() {
  while (pos_ < data_.size()) {
    const char c = data_[pos_];
    if (c == '\n') return true;
    if (comments_ && c == '#') return true;
    if (!IsSpace(c)) return false;
    ++pos_;
  }
  return true;
}

int TextScanner::LineNumber() const {
  int line = 1;
  for (size_t i = 0; i < pos_ && i < data_.size(); ++i) {
    if (data_[i] == '\n') ++line;
  }
  return line;
}

void TextScanner::Fail(const std::string& problem) const {
  throw InputError(path_,
                   problem + " (line " + std::to_string(LineNumber()) + ")");
}

}  // namespace rangebrep::io_internal
