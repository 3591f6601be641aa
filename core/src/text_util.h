// Small text helpers shared by the line-oriented parsers (TRC, HTK labels, TextGrid, HTK
// questions, .pho, phone maps, speech marks, expression spans). Internal to lipcart_core.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lipcart/status.h"

namespace lipcart::text {

inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

// Fields separated by runs of blanks.
inline std::vector<std::string_view> SplitBlanks(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// Drops a leading UTF-8 byte-order mark (editors on Windows write one).
inline std::string_view StripBom(std::string_view s) {
  if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
  return s;
}

// The lines of a text, numbered from 1, without their '\n' or a '\r' before it (CRLF files).
// A final line without '\n' counts; an empty text has no lines.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    *line = text_.substr(pos_, end - pos_);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    pos_ = end + 1;
    ++line_no_;
    return true;
  }
  // The number of the line Next returned last (0 before the first).
  int line_no() const { return line_no_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_no_ = 0;
};

// InvalidArgument "<source>:<line>: <what>".
inline Status LineError(std::string_view source, int line, const std::string& what) {
  return InvalidArgumentError(std::string(source) + ":" + std::to_string(line) + ": " + what);
}

}  // namespace lipcart::text
