// act/mocap/text_reader.hpp: line and field reading for the MoCap text formats
// (ASF, AMC, BVH) with file:line error reports.
//
// Why: every loader error must name the file, the line and what was expected
// (issue 2), and parsing 100k-line clips must be fast. The whole file is read in
// one go; lines are string_views into it (LF or CRLF, a lone CR too), fields are
// split on blanks and numbers are read with std::from_chars (locale-free, no
// iostream per character).
#pragma once

#include <act/core/error.hpp>
#include <act/core/text_file.hpp>

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace act::mocap {

/// Reads a whole text file (act/core/text_file.hpp: ParseError when missing, unreadable or
/// over the size limit).
using act::read_text_file;

/// A cursor over the lines of a text held in memory. `source` is the name used in
/// error messages (normally the file path). The text must outlive the reader.
class TextReader {
 public:
  TextReader(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  /// Next line without its end-of-line characters; false at the end of the text.
  bool next_line(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = pos_;
    while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
    line = text_.substr(pos_, end - pos_);
    if (end < text_.size()) {
      if (text_[end] == '\r') {
        ++end;
        if (end < text_.size() && text_[end] == '\n') ++end;  // CRLF
      } else {
        ++end;  // LF
      }
    }
    pos_ = end;
    ++line_no_;
    return true;
  }

  /// Next line that is not blank and not a comment (starting with `comment`, after blanks).
  bool next_content_line(std::string_view& line, char comment = '#') {
    while (next_line(line)) {
      const std::string_view t = trim(line);
      if (t.empty() || t.front() == comment) continue;
      line = t;
      return true;
    }
    return false;
  }

  /// Puts the last line back so the next call returns it again (one level only).
  void unread(std::string_view line) {
    pos_ = static_cast<std::size_t>(line.data() - text_.data());
    --line_no_;
  }

  std::size_t line_number() const noexcept { return line_no_; }
  const std::string& source() const noexcept { return source_; }

  /// ParseError at the current line.
  [[noreturn]] void fail(const std::string& message) const { throw ParseError(source_, line_no_, message); }
  [[noreturn]] void fail_at(std::size_t line, const std::string& message) const { throw ParseError(source_, line, message); }

  // ---- field helpers ----------------------------------------------------

  static bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

  static std::string_view trim(std::string_view s) noexcept {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
  }

  /// Splits on blanks into `out` (cleared first); returns the count.
  static std::size_t split(std::string_view s, std::vector<std::string_view>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && is_blank(s[i])) ++i;
      const std::size_t b = i;
      while (i < s.size() && !is_blank(s[i])) ++i;
      if (i > b) out.push_back(s.substr(b, i - b));
    }
    return out.size();
  }

  /// Parses a whole field as a double; fails with "expected <what>, got '<field>'".
  double to_double(std::string_view field, const std::string& what) const {
    double v = 0;
    if (!parse_double(field, v)) fail("expected " + what + ", got '" + std::string(field) + "'");
    return v;
  }

  /// Parses a whole field as a non-negative integer.
  long to_long(std::string_view field, const std::string& what) const {
    long v = 0;
    const char* b = field.data();
    const char* e = b + field.size();
    auto r = std::from_chars(b, e, v);
    if (field.empty() || r.ec != std::errc() || r.ptr != e) fail("expected " + what + ", got '" + std::string(field) + "'");
    return v;
  }

  /// from_chars for doubles, also accepting a leading '+' and a bare leading '.'
  /// ("-.5", ".0083333" as BVH writers emit). Returns false unless the whole field is a number.
  static bool parse_double(std::string_view field, double& v) noexcept {
    if (field.empty()) return false;
    const char* b = field.data();
    const char* e = b + field.size();
    if (*b == '+') ++b;
    if (b == e) return false;
    auto r = std::from_chars(b, e, v, std::chars_format::general);
    return r.ec == std::errc() && r.ptr == e;
  }

 private:
  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  std::size_t line_no_ = 0;
};

/// Case-insensitive ASCII comparison (ASF keywords, BVH joint names).
inline bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace act::mocap
