#include "phone_segments.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "text_util.h"

namespace lipcart::phone_input {

Status CheckContiguous(const LabelSegment& prev, const LabelSegment& seg, std::string_view source) {
  const std::string prev_line = " (line " + std::to_string(prev.line) + ")";
  if (seg.start < prev.start) {
    return text::LineError(source, seg.line,
                           "times decrease: this segment starts at " +
                               Seconds(TicksToSeconds(seg.start)) + ", before the previous one" +
                               prev_line + " starts at " + Seconds(TicksToSeconds(prev.start)));
  }
  if (seg.start < prev.end) {
    return text::LineError(source, seg.line,
                           "segment starting at " + Seconds(TicksToSeconds(seg.start)) +
                               " overlaps the previous one" + prev_line + ", which ends at " +
                               Seconds(TicksToSeconds(prev.end)));
  }
  if (seg.start > prev.end) {
    return text::LineError(source, seg.line,
                           "gap between the previous segment's end " +
                               Seconds(TicksToSeconds(prev.end)) + prev_line +
                               " and this one's start " + Seconds(TicksToSeconds(seg.start)) +
                               "; segments must be contiguous");
  }
  return Status::Ok();
}

std::string Ms(double ms) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.7g ms", ms);
  return buf;
}

std::string Seconds(double s) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.7g s", s);
  return buf;
}

bool ParseDecimal(std::string_view token, double* out) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), *out,
                                         std::chars_format::fixed | std::chars_format::scientific);
  return ec == std::errc() && ptr == token.data() + token.size() && std::isfinite(*out);
}

std::string FormatFixed(Ticks ticks, Ticks divisor, int decimals) {
  const bool negative = ticks < 0;
  const Ticks a = negative ? -ticks : ticks;
  // Appended, not const char* + std::string: GCC 12 warns falsely (-Wrestrict) on that.
  std::string out = negative ? "-" : "";
  out += std::to_string(a / divisor);
  Ticks frac = a % divisor;
  if (frac != 0) {
    std::string digits = std::to_string(frac);
    digits.insert(0, static_cast<size_t>(decimals) - digits.size(), '0');
    while (!digits.empty() && digits.back() == '0') digits.pop_back();
    out += '.';
    out += digits;
  }
  return out;
}

}  // namespace lipcart::phone_input
