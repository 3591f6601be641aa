// HTK label files (`start end label [score ...]`, 100 ns units), read strictly: the
// synthesizer assumes segments tile the utterance, so gaps and overlaps are errors here
// rather than surprises later.
#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "lipcart/labels.h"
#include "text_util.h"

namespace lipcart {
namespace {

using text::SplitBlanks;

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

// Parses a time field: a plain non-negative decimal integer.
Status ParseTime(std::string_view token, const char* which, std::string_view source, int line,
                 Ticks* out) {
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size()) {
    return Error(source, line,
                 std::string(which) + " time '" + std::string(token) +
                     "' is not an integer number of 100 ns units");
  }
  if (value < 0) {
    return Error(source, line,
                 std::string(which) + " time " + std::to_string(value) + " is negative");
  }
  *out = value;
  return Status::Ok();
}

// Checks `seg` against the segment before it: sorted, no overlap, no gap.
Status CheckFollows(const LabelSegment& prev, const LabelSegment& seg, std::string_view source) {
  const std::string prev_line = " (line " + std::to_string(prev.line) + ")";
  if (seg.start < prev.start) {
    return Error(source, seg.line,
                 "segments are not sorted: this one starts at " + std::to_string(seg.start) +
                     ", before the previous segment" + prev_line + " starts at " +
                     std::to_string(prev.start));
  }
  if (seg.start < prev.end) {
    return Error(source, seg.line,
                 "segment starting at " + std::to_string(seg.start) +
                     " overlaps the previous segment" + prev_line + ", which ends at " +
                     std::to_string(prev.end));
  }
  if (seg.start > prev.end) {
    return Error(source, seg.line,
                 "gap between the previous segment's end " + std::to_string(prev.end) + prev_line +
                     " and this segment's start " + std::to_string(seg.start) +
                     "; segments must be contiguous");
  }
  return Status::Ok();
}

}  // namespace

Result<std::vector<LabelSegment>> ParseHtkLabels(std::string_view text, std::string_view source) {
  text = text::StripBom(text);
  std::vector<LabelSegment> segments;
  text::LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.line_no();

    const std::vector<std::string_view> fields = SplitBlanks(line);
    if (fields.empty() || fields[0].front() == '#') continue;  // blank or comment
    if (fields.size() < 3) {
      return Error(source, line_no,
                   "expected 'start end label', found " + std::to_string(fields.size()) +
                       (fields.size() == 1 ? " field" : " fields"));
    }
    // Fields after the label (HTK scores, trailing comments) are ignored.
    LabelSegment seg;
    seg.line = line_no;
    LIPCART_RETURN_IF_ERROR(ParseTime(fields[0], "start", source, line_no, &seg.start));
    LIPCART_RETURN_IF_ERROR(ParseTime(fields[1], "end", source, line_no, &seg.end));
    if (seg.end <= seg.start) {
      return Error(source, line_no,
                   "segment end " + std::to_string(seg.end) + " is not after its start " +
                       std::to_string(seg.start));
    }
    seg.label = std::string(fields[2]);
    if (!segments.empty()) LIPCART_RETURN_IF_ERROR(CheckFollows(segments.back(), seg, source));
    segments.push_back(std::move(seg));
  }
  if (segments.empty()) {
    return Error(source, std::max(lines.line_no(), 1), "no label segments (empty label file)");
  }
  return segments;
}

Result<std::vector<LabelSegment>> ReadHtkLabelFile(const std::filesystem::path& path) {
  LIPCART_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  return ParseHtkLabels(text, path.string());
}

std::string FormatHtkLabels(const std::vector<LabelSegment>& segments) {
  std::string out;
  out.reserve(segments.size() * 24);
  char buf[64];
  for (const LabelSegment& seg : segments) {
    const int n = std::snprintf(buf, sizeof(buf), "%" PRId64 " %" PRId64 " ", seg.start, seg.end);
    out.append(buf, static_cast<size_t>(n));
    out += seg.label;
    out += '\n';
  }
  return out;
}

}  // namespace lipcart
