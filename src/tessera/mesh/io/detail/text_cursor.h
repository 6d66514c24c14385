// A forward cursor over the bytes of a text file, for the hand-written readers (OFF, PLY
// ascii, STL ascii, OBJ, VRML). It tracks the line number for error messages, never reads past
// the end, and parses numbers with std::from_chars (locale-free, no allocation).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "tessera/core/error.h"

namespace tessera::io::detail {

class TextCursor {
 public:
  TextCursor(std::span<const uint8_t> data, const std::string& name)
      : p_(reinterpret_cast<const char*>(data.data())), end_(p_ + data.size()), name_(name) {}

  // A saved place to come back to (look-ahead of a token or line).
  struct Mark {
    const char* p;
    size_t line;
  };
  Mark mark() const { return {p_, line_}; }
  void reset(Mark m) {
    p_ = m.p;
    line_ = m.line;
  }

  bool atEnd() const { return p_ >= end_; }
  size_t line() const { return line_; }
  const char* position() const { return p_; }
  const char* end() const { return end_; }
  size_t remaining() const { return size_t(end_ - p_); }
  const std::string& name() const { return name_; }

  // Skips spaces, tabs, CR and newlines (counting lines), and `comment` to end of line.
  void skipWhitespace(char comment = '#') {
    while (p_ < end_) {
      char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++p_;
      } else if (comment && c == comment) {
        while (p_ < end_ && *p_ != '\n') ++p_;
      } else {
        break;
      }
    }
  }
  // Skips spaces and tabs only (stays on the line).
  void skipBlanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
  }
  bool atLineEnd() const { return p_ >= end_ || *p_ == '\n' || *p_ == '#'; }
  // Moves past the next newline.
  void skipLine() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  // The rest of the current line (without CR/LF); the cursor moves past the newline.
  std::string_view readLine() {
    const char* b = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    const char* e = p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
    if (e > b && e[-1] == '\r') --e;
    return {b, size_t(e - b)};
  }
  // Next whitespace-delimited token after skipping whitespace and comments; empty at the end.
  std::string_view token(char comment = '#') {
    skipWhitespace(comment);
    const char* b = p_;
    while (p_ < end_ && !isSpace(*p_)) ++p_;
    return {b, size_t(p_ - b)};
  }
  // Token on the current line only; empty if the line ends first.
  std::string_view tokenOnLine() {
    skipBlanks();
    const char* b = p_;
    while (p_ < end_ && !isSpace(*p_)) ++p_;
    return {b, size_t(p_ - b)};
  }

  // Like token() and tokenOnLine(), but a `comment` character also ends the word, for formats
  // where a comment may follow a value without a space ("0.5#red" in OFF files).
  std::string_view word(char comment = '#') {
    skipWhitespace(comment);
    return wordHere(comment);
  }
  std::string_view wordOnLine(char comment = '#') {
    skipBlanks();
    return wordHere(comment);
  }

  template <typename T>
  static std::optional<T> parseNumber(std::string_view s) {
    if (s.empty()) return std::nullopt;
    const char* b = s.data();
    const char* e = b + s.size();
    if (*b == '+') ++b;  // from_chars rejects a leading '+', files use it
    T value{};
    auto [ptr, ec] = std::from_chars(b, e, value);
    if (ec == std::errc::result_out_of_range && std::is_floating_point_v<T> && ptr == e) {
      // Overflowing literals ("1e999") become ±inf like strtod; counted as non-finite later.
      double d = std::strtod(std::string(s).c_str(), nullptr);
      return static_cast<T>(d);
    }
    if (ec != std::errc() || ptr != e) return std::nullopt;
    return value;
  }
  // "nan", "inf", "-inf" as floats too (from_chars accepts them), so coordinates can be checked.

  template <typename... Args>
  Status errorAtLine(fmt::format_string<Args...> format, Args&&... args) const {
    return Status::error(fmt::format("{}:{}: ", name_, line_) +
                         fmt::format(format, std::forward<Args>(args)...));
  }

  static bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }

 private:
  std::string_view wordHere(char comment) {
    const char* b = p_;
    while (p_ < end_ && !isSpace(*p_) && *p_ != comment) ++p_;
    return {b, size_t(p_ - b)};
  }

  const char* p_;
  const char* end_;
  const std::string& name_;
  size_t line_ = 1;
};

// ASCII case-insensitive comparison of a token with a lower-case keyword ("SOLID" == "solid").
inline bool equalsNoCase(std::string_view token, std::string_view lower_keyword) {
  if (token.size() != lower_keyword.size()) return false;
  for (size_t i = 0; i < token.size(); ++i) {
    char c = token[i];
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    if (c != lower_keyword[i]) return false;
  }
  return true;
}

// Clips a token for an error message ("'abc...'").
inline std::string quoteToken(std::string_view t) {
  if (t.empty()) return "end of file";
  std::string s(t.substr(0, 32));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + s + (t.size() > 32 ? "...'" : "'");
}

}  // namespace tessera::io::detail
