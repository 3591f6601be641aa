// Small text helpers shared by the line-oriented parsers (TRC, HTK labels, TextGrid, HTK
// questions). Internal to lipcart_core.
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

// InvalidArgument "<source>:<line>: <what>".
inline Status LineError(std::string_view source, int line, const std::string& what) {
  return InvalidArgumentError(std::string(source) + ":" + std::to_string(line) + ": " + what);
}

}  // namespace lipcart::text
