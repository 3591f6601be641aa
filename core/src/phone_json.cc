// JSON phone list reader and writer: [{"phone", "start", "end"}, ...] in seconds (or ms when
// the object form says "units": "ms").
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

// A phone longer than this is almost surely a time in ms read as seconds.
constexpr double kMaxSegmentSeconds = 60.0;

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

Status Time(const Value& obj, const char* key, double scale, std::string_view source, Ticks* out) {
  const Value* v = obj.Find(key);
  if (!v) return Error(source, obj.line, std::string("phone has no \"") + key + "\" time");
  if (v->type != Value::Type::kNumber) {
    return Error(source, v->line,
                 std::string("\"") + key + "\" is " + json::TypeName(v->type) +
                     ", expected a number of seconds");
  }
  if (v->number < 0) {
    return Error(source, v->line, std::string("\"") + key + "\" time " + v->text + " is negative");
  }
  // Bounded before rounding, so the tick count and end - start cannot overflow.
  if (v->number * scale > TicksToSeconds(kMaxPhoneTime)) {
    return Error(source, v->line,
                 std::string("\"") + key + "\" time " + v->text + " is after " +
                     phone_input::Seconds(TicksToSeconds(kMaxPhoneTime)) +
                     ", the longest utterance lipcart handles");
  }
  *out = std::llround(v->number * scale * static_cast<double>(kTicksPerSecond));
  return Status::Ok();
}

}  // namespace

Result<std::vector<LabelSegment>> ParsePhoneJson(std::string_view text, std::string_view source) {
  LIPCART_ASSIGN_OR_RETURN(const Value root, json::Parse(text, source));
  const Value* list = &root;
  double scale = 1.0;  // to seconds
  if (root.type == Value::Type::kObject) {
    list = root.Find("phones");
    if (!list) return Error(source, root.line, "object has no \"phones\" array");
    if (const Value* units = root.Find("units")) {
      if (units->type == Value::Type::kString && units->text == "s") {
        scale = 1.0;
      } else if (units->type == Value::Type::kString && units->text == "ms") {
        scale = 1e-3;
      } else {
        return Error(source, units->line, "\"units\" must be \"s\" or \"ms\"");
      }
    }
  }
  if (list->type != Value::Type::kArray) {
    return Error(source, list->line,
                 std::string("expected an array of phones, found ") + json::TypeName(list->type));
  }
  if (list->items.empty()) return Error(source, list->line, "no phones (empty array)");
  std::vector<LabelSegment> segments;
  for (const Value& item : list->items) {
    if (item.type != Value::Type::kObject) {
      return Error(source, item.line,
                   std::string("phone is ") + json::TypeName(item.type) +
                       ", expected an object {\"phone\", \"start\", \"end\"}");
    }
    LabelSegment seg;
    seg.line = item.line;
    const Value* phone = item.Find("phone");
    if (!phone) return Error(source, item.line, "phone has no \"phone\" label");
    if (phone->type != Value::Type::kString) {
      return Error(
          source, phone->line,
          std::string("\"phone\" is ") + json::TypeName(phone->type) + ", expected a string");
    }
    seg.label = phone->text;
    LIPCART_RETURN_IF_ERROR(Time(item, "start", scale, source, &seg.start));
    LIPCART_RETURN_IF_ERROR(Time(item, "end", scale, source, &seg.end));
    if (seg.end <= seg.start) {
      return Error(source, item.line,
                   "end " + phone_input::Seconds(TicksToSeconds(seg.end)) + " is not after start " +
                       phone_input::Seconds(TicksToSeconds(seg.start)));
    }
    if (TicksToSeconds(seg.end - seg.start) > kMaxSegmentSeconds) {
      return Error(source, item.line,
                   "phone '" + seg.label + "' lasts " +
                       phone_input::Seconds(TicksToSeconds(seg.end - seg.start)) +
                       "; times are seconds (for milliseconds use {\"units\": \"ms\", \"phones\": "
                       "[...]})");
    }
    if (!segments.empty()) {
      LIPCART_RETURN_IF_ERROR(phone_input::CheckContiguous(segments.back(), seg, source));
    }
    segments.push_back(std::move(seg));
  }
  return segments;
}

std::string FormatPhoneJson(const std::vector<LabelSegment>& segments) {
  std::string out = "[\n";
  for (size_t i = 0; i < segments.size(); ++i) {
    const LabelSegment& s = segments[i];
    out += "  {\"phone\": " + json::Quote(s.label) +
           ", \"start\": " + phone_input::FormatFixed(s.start, kTicksPerSecond, 7) +
           ", \"end\": " + phone_input::FormatFixed(s.end, kTicksPerSecond, 7) + "}";
    out += i + 1 < segments.size() ? ",\n" : "\n";
  }
  return out + "]\n";
}

}  // namespace lipcart
