// MBROLA .pho reader and writer. Durations are relative, so the reader accumulates them in
// 100 ns ticks (rounded per phone: a sum of ms values then stays exact for ms inputs).
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/phone_input.h"
#include "lipcart/synthesizer.h"
#include "phone_segments.h"
#include "text_util.h"

namespace lipcart {
namespace {

using phone_input::Ms;
using phone_input::ParseDecimal;

constexpr Ticks kTicksPerMs = kTicksPerSecond / 1000;
// Below this a "duration" is almost surely seconds written where ms belong.
constexpr double kMinDurationMs = 1.0;

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

Status CheckPitch(const std::vector<std::string_view>& fields, std::string_view source, int line) {
  if ((fields.size() - 2) % 2 != 0) {
    return Error(source, line,
                 "pitch point '" + std::string(fields.back()) +
                     "' has no frequency: pitch points are 'position% Hz' pairs");
  }
  for (size_t i = 2; i + 1 < fields.size(); i += 2) {
    double pos = 0, hz = 0;
    if (!ParseDecimal(fields[i], &pos) || pos < 0 || pos > 100) {
      return Error(source, line,
                   "pitch position '" + std::string(fields[i]) +
                       "' is not a percentage of the phone (0 to 100)");
    }
    if (!ParseDecimal(fields[i + 1], &hz) || hz <= 0) {
      return Error(source, line,
                   "pitch '" + std::string(fields[i + 1]) + "' is not a positive frequency in Hz");
    }
  }
  return Status::Ok();
}

}  // namespace

Result<std::vector<LabelSegment>> ParsePho(std::string_view text, std::string_view source) {
  text = text::StripBom(text);
  std::vector<LabelSegment> segments;
  Ticks t = 0;
  text::LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.line_no();
    if (const size_t c = line.find(';'); c != std::string_view::npos) line = line.substr(0, c);
    const std::vector<std::string_view> fields = text::SplitBlanks(line);
    if (fields.empty() || (fields.size() == 1 && fields[0] == "#")) continue;
    if (fields.size() < 2) {
      return Error(source, line_no,
                   "phone '" + std::string(fields[0]) +
                       "' has no duration: expected 'phone duration_ms [pos% Hz]...'");
    }
    double ms = 0;
    if (!ParseDecimal(fields[1], &ms)) {
      return Error(source, line_no,
                   "duration '" + std::string(fields[1]) + "' is not a number of milliseconds");
    }
    if (ms < 0) return Error(source, line_no, "duration " + Ms(ms) + " is negative");
    if (ms < kMinDurationMs) {
      return Error(source, line_no,
                   "duration " + Ms(ms) +
                       " is shorter than 1 ms; .pho durations are milliseconds (seconds given?)");
    }
    LIPCART_RETURN_IF_ERROR(CheckPitch(fields, source, line_no));
    // Bounded before rounding, so neither the tick count nor the running end can overflow.
    if (ms > static_cast<double>(kMaxPhoneTime / kTicksPerMs) ||
        t + std::llround(ms * static_cast<double>(kTicksPerMs)) > kMaxPhoneTime) {
      return Error(source, line_no,
                   "duration " + Ms(ms) + " ends the phones after " +
                       phone_input::Seconds(TicksToSeconds(kMaxPhoneTime)) +
                       ", the longest utterance lipcart handles");
    }
    const Ticks d = std::llround(ms * static_cast<double>(kTicksPerMs));
    std::string label(fields[0]);
    if (label == "_") label.clear();  // silence, as an empty TextGrid interval
    segments.push_back({t, t + d, std::move(label), line_no});
    t += d;
  }
  if (segments.empty()) {
    return Error(source, std::max(lines.line_no(), 1), "no phones (empty .pho file)");
  }
  return segments;
}

std::string FormatPho(const std::vector<LabelSegment>& segments) {
  std::string out;
  auto line = [&](std::string_view label, Ticks d) {
    out += label.empty() ? "_" : std::string(label);
    out += ' ';
    out += phone_input::FormatFixed(d, kTicksPerMs, 4);
    out += '\n';
  };
  if (!segments.empty() && segments.front().start > 0) line("_", segments.front().start);
  for (const LabelSegment& s : segments) line(s.label, s.end - s.start);
  return out;
}

}  // namespace lipcart
