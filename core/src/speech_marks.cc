// Speech-mark JSON lines (Amazon Polly's format): onsets only, so each phone ends where the
// next begins and the last one gets a configured duration.
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "json_lite.h"
#include "lipcart/phone_input.h"
#include "lipcart/synthesizer.h"
#include "phone_segments.h"
#include "text_util.h"

namespace lipcart {
namespace {

using json::Value;

constexpr Ticks kTicksPerMs = kTicksPerSecond / 1000;

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

struct Mark {
  int64_t ms = 0;
  std::string type, value;
  int line = 0;
};

Result<Mark> ReadMark(const Value& obj, std::string_view source) {
  if (obj.type != Value::Type::kObject) {
    return Error(source, obj.line,
                 std::string("speech mark is ") + json::TypeName(obj.type) +
                     ", expected an object {\"time\", \"type\", \"value\"}");
  }
  Mark m;
  m.line = obj.line;
  const Value* time = obj.Find("time");
  if (!time) return Error(source, obj.line, "speech mark has no \"time\"");
  if (time->type != Value::Type::kNumber) {
    return Error(source, time->line,
                 std::string("\"time\" is ") + json::TypeName(time->type) +
                     ", expected an integer number of milliseconds");
  }
  if (time->number < 0) return Error(source, time->line, "\"time\" " + time->text + " is negative");
  if (time->number != std::floor(time->number)) {
    return Error(source, time->line,
                 "\"time\" " + time->text +
                     " is not an integer: speech-mark times are milliseconds (seconds given?)");
  }
  // Bounded before the conversion, which is undefined for values beyond int64.
  if (time->number > static_cast<double>(kMaxPhoneTime / kTicksPerMs)) {
    return Error(source, time->line,
                 "\"time\" " + time->text + " ms is after " +
                     phone_input::Seconds(TicksToSeconds(kMaxPhoneTime)) +
                     ", the longest utterance lipcart handles");
  }
  m.ms = static_cast<int64_t>(time->number);
  for (const auto& [key, out] : {std::pair{"type", &m.type}, std::pair{"value", &m.value}}) {
    const Value* v = obj.Find(key);
    if (!v) return Error(source, obj.line, std::string("speech mark has no \"") + key + "\"");
    if (v->type != Value::Type::kString) {
      return Error(
          source, v->line,
          std::string("\"") + key + "\" is " + json::TypeName(v->type) + ", expected a string");
    }
    *out = v->text;
  }
  if (m.type != "phoneme" && m.type != "viseme" && m.type != "word" && m.type != "sentence" &&
      m.type != "ssml") {
    return Error(source, m.line,
                 "unknown speech-mark type \"" + m.type +
                     "\" (expected phoneme, viseme, word, sentence or ssml)");
  }
  return m;
}

}  // namespace

Result<std::vector<LabelSegment>> ParseSpeechMarks(std::string_view text, std::string_view source,
                                                   const SpeechMarkOptions& options) {
  if (!(options.last_phone_ms > 0)) {
    return InvalidArgumentError("last phone duration must be positive, got " +
                                phone_input::Ms(options.last_phone_ms));
  }
  text = text::StripBom(text);
  std::vector<Mark> phonemes, visemes;
  text::LineReader lines(text);
  int64_t last_ms = -1;
  int last_line = 0;
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.line_no();
    if (text::Trim(line).empty()) continue;
    LIPCART_ASSIGN_OR_RETURN(const Value v, json::Parse(line, source, line_no));
    LIPCART_ASSIGN_OR_RETURN(Mark m, ReadMark(v, source));
    // All marks share one clock; a decrease means unsorted marks or mixed units.
    if (m.ms < last_ms) {
      return Error(source, line_no,
                   "time " + std::to_string(m.ms) + " ms is before the previous mark's " +
                       std::to_string(last_ms) + " ms (line " + std::to_string(last_line) +
                       "); marks must be in time order");
    }
    last_ms = m.ms;
    last_line = line_no;
    if (m.type == "phoneme") {
      phonemes.push_back(std::move(m));
    } else if (m.type == "viseme") {
      visemes.push_back(std::move(m));
    }
  }
  if (last_line == 0) return Error(source, 1, "no speech marks (empty file)");
  const std::vector<Mark>& marks = phonemes.empty() ? visemes : phonemes;
  if (marks.empty()) {
    return Error(source, last_line, "no phoneme or viseme marks, so no phone timing");
  }
  std::vector<LabelSegment> segments;
  if (marks.front().ms > 0) segments.push_back({0, marks.front().ms * kTicksPerMs, "", 0});
  const Ticks last = std::llround(options.last_phone_ms * static_cast<double>(kTicksPerMs));
  for (size_t i = 0; i < marks.size(); ++i) {
    const Mark& m = marks[i];
    const Ticks start = m.ms * kTicksPerMs;
    const Ticks end = i + 1 < marks.size() ? marks[i + 1].ms * kTicksPerMs : start + last;
    if (end <= start) {
      return Error(source, marks[i + 1].line,
                   m.type + " onset " + std::to_string(marks[i + 1].ms) +
                       " ms equals the previous one (line " + std::to_string(m.line) +
                       "), which would last 0 ms");
    }
    segments.push_back({start, end, m.value, m.line});
  }
  if (segments.front().line == 0) segments.front().line = segments[1].line;
  return segments;
}

std::string FormatSpeechMarks(const std::vector<LabelSegment>& segments) {
  std::string out;
  for (const LabelSegment& s : segments) {
    const int64_t ms = (s.start + kTicksPerMs / 2) / kTicksPerMs;
    out += "{\"time\":" + std::to_string(ms) +
           ",\"type\":\"phoneme\",\"value\":" + json::Quote(s.label.empty() ? "sil" : s.label) +
           "}\n";
  }
  return out;
}

}  // namespace lipcart
