// Whitespace-separated tokens of a text format held in memory (PGM headers
// and P2 rasters, OFF, ascii PLY), with strict number parsing that refuses
// anything but a whole number token.
#ifndef RANGEBREP_IO_TEXT_SCANNER_H_
#define RANGEBREP_IO_TEXT_SCANNER_H_

#include <cstdint>
#include <string>
#include <string_view>

namespace rangebrep::io_internal {

class TextScanner {
 public:
  // '#' starts a comment up to the end of the line when comments is true.
  // what names the format in messages ("OFF data").
  TextScanner(std::string_view data, const std::string& path,
              const std::string& what, bool comments)
      : data_(data), path_(path), what_(what), comments_(comments) {}

  size_t position() const { return pos_; }
  void set_position(size_t pos) {
    pos_ = pos < data_.size() ? pos : data_.size();
  }
  size_t remaining() const { return data_.size() - pos_; }

  // Skips whitespace (and comments); true if no token is left.
  bool AtEnd();
  // The next token; throws "truncated ..." naming what was expected.
  std::string_view Token(const std::string& expected);
  // The next token as a whole number in [lo, hi].
  int64_t Int(const std::string& expected, int64_t lo, int64_t hi);
  // The next token as a number (may be nan or inf: callers decide).
  double Double(const std::string& expected);
  // Skips to just after the next newline (or to the end).
  void SkipLine();
  // Whitespace and comments up to the end of the current line only: true if
  // the line holds no more tokens.
  bool LineEnded();

  // "FILE: PROBLEM (line N)" as an InputError.
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  void SkipSpace();
  bool IsSpace(char c) const {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' ||
           c == '\f';
  }
  int LineNumber() const;

  std::string_view data_;
  std::string path_;
  std::string what_;
  bool comments_;
  size_t pos_ = 0;
};

// Strict parses of a whole token; false if it is not a number.
bool ParseInt64(std::string_view token, int64_t* out);
bool ParseDouble(std::string_view token, double* out);

// %.17g: reads back exactly; safe for any double (no integer casts).
std::string FormatNumber(double value);

}  // namespace rangebrep::io_internal

#endif  // RANGEBREP_IO_TEXT_SCANNER_H_
