// A forward-only cursor over the text of an OBJ, PLY or OFF file. It never
// reads past the end and counts lines for error messages. Numbers are parsed
// with std::from_chars (no locale, no iostream), which is what makes the
// text readers fast.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace pwmesh {

class TextCursor {
 public:
  explicit TextCursor(std::string_view text) : p_(text.data()), begin_(text.data()), end_(text.data() + text.size()) {}

  bool atEnd() const { return p_ == end_; }
  size_t line() const { return line_; }            // 1-based line of the cursor
  size_t offset() const { return size_t(p_ - begin_); }
  size_t remaining() const { return size_t(end_ - p_); }
  char peek() const { return p_ < end_ ? *p_ : '\0'; }
  void advance() {
    if (p_ < end_) ++p_;
  }

  static bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

  // Spaces and tabs (and the '\r' of CRLF files), but not newlines.
  void skipBlanks() {
    while (p_ < end_ && isBlank(*p_)) ++p_;
  }
  // Blanks and newlines.
  void skipWhitespace() {
    while (p_ < end_) {
      if (*p_ == '\n') {
        ++line_;
      } else if (!isBlank(*p_)) {
        break;
      }
      ++p_;
    }
  }
  bool atLineEnd() const { return p_ == end_ || *p_ == '\n'; }
  // True where a number or word may end: blank, newline or end of text.
  bool atSeparator() const { return p_ == end_ || *p_ == '\n' || isBlank(*p_); }

  // Moves to the start of the next line (or to the end of the text).
  void nextLine() {
    const void* nl = std::memchr(p_, '\n', size_t(end_ - p_));
    if (!nl) {
      p_ = end_;
      return;
    }
    p_ = static_cast<const char*>(nl) + 1;
    ++line_;
  }

  // The run of non-blank characters at the cursor (empty at a line end); moves past it.
  std::string_view word() {
    const char* b = p_;
    while (p_ < end_ && *p_ != '\n' && !isBlank(*p_)) ++p_;
    return {b, size_t(p_ - b)};
  }

 private:
  const char* p_;
  const char* begin_;
  const char* end_;
  size_t line_ = 1;
};

// Whole-word number parsing: the word must be exactly one number ("1.5x" is
// not). Floats too large for the type become +-infinity, which the readers
// then reject as non-finite; too small ones become 0.
bool parseFloat(std::string_view word, float& out);
bool parseDouble(std::string_view word, double& out);
bool parseInt(std::string_view word, int64_t& out);

// A word for an error message: quoted, at most 24 characters, and with
// unprintable bytes shown as '?' (the input may be binary garbage).
std::string quoteWord(std::string_view word);

}  // namespace pwmesh
