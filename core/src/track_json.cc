// Track JSON writer and reader (lipcart/track_json.h). The writer uses std::to_chars, so the
// output is the same on every locale; the reader reuses json_lite, which keeps the line of
// every value for error messages.
#include "lipcart/track_json.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <system_error>

#include "json_lite.h"
#include "lipcart/labels.h"
#include "text_util.h"

namespace lipcart {
namespace {

using json::Value;

constexpr int kVersion = 1;

// Shortest decimal that reads back as the same float.
void AppendFloat(std::string* out, double v) {
  if (!std::isfinite(v)) {
    out->append("null");
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), static_cast<float>(v));
  out->append(buf, r.ptr);
}

// Shortest decimal that reads back as the same double (rates and phone times).
void AppendDouble(std::string* out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, r.ptr);
}

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

Status ExpectType(const Value& v, Value::Type type, std::string_view source,
                  const std::string& what) {
  if (v.type == type) return Status::Ok();
  return Error(source, v.line,
               what + " is " + json::TypeName(v.type) + ", expected " + json::TypeName(type));
}

Result<const Value*> Member(const Value& obj, const char* key, Value::Type type,
                            std::string_view source) {
  const Value* v = obj.Find(key);
  if (!v) return Error(source, obj.line, std::string("track has no \"") + key + "\"");
  LIPCART_RETURN_IF_ERROR(ExpectType(*v, type, source, std::string("\"") + key + "\""));
  return v;
}

Status ParseFrames(const Value& frames, int width, std::string_view source, MarkerTrack* track) {
  const int n = static_cast<int>(frames.items.size());
  track->positions.resize(n, width);
  for (int f = 0; f < n; ++f) {
    const Value& row = frames.items[f];
    const std::string where = "frame " + std::to_string(f);
    LIPCART_RETURN_IF_ERROR(ExpectType(row, Value::Type::kArray, source, where));
    if (static_cast<int>(row.items.size()) != width) {
      return Error(source, row.line,
                   where + " has " + std::to_string(row.items.size()) + " numbers, expected " +
                       std::to_string(width) + " (3 per marker)");
    }
    for (int c = 0; c < width; ++c) {
      const Value& x = row.items[c];
      if (x.type == Value::Type::kNull) {
        track->positions(f, c) = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      const std::string field =
          where + " marker " + std::to_string(c / 3) + " axis " + std::string(1, "xyz"[c % 3]);
      LIPCART_RETURN_IF_ERROR(ExpectType(x, Value::Type::kNumber, source, field));
      if (!std::isfinite(x.number) || std::abs(x.number) > std::numeric_limits<float>::max()) {
        return Error(source, x.line, field + " = " + x.text + " is outside the float range");
      }
      track->positions(f, c) = x.number;
    }
  }
  return Status::Ok();
}

Status ParsePhones(const Value& phones, std::string_view source, std::vector<TrackPhone>* out) {
  for (size_t i = 0; i < phones.items.size(); ++i) {
    const Value& p = phones.items[i];
    const std::string where = "phone " + std::to_string(i);
    LIPCART_RETURN_IF_ERROR(ExpectType(p, Value::Type::kObject, source, where));
    TrackPhone phone;
    const Value* name = p.Find("phone");
    if (!name) return Error(source, p.line, where + " has no \"phone\"");
    LIPCART_RETURN_IF_ERROR(ExpectType(*name, Value::Type::kString, source, where + " \"phone\""));
    if (name->text.empty()) return Error(source, name->line, where + " has an empty name");
    phone.phone = name->text;
    for (const char* key : {"start", "end"}) {
      const Value* t = p.Find(key);
      if (!t) return Error(source, p.line, where + " has no \"" + key + "\" time");
      LIPCART_RETURN_IF_ERROR(
          ExpectType(*t, Value::Type::kNumber, source, where + " \"" + key + "\""));
      if (t->number < 0) {
        return Error(source, t->line, where + " \"" + key + "\" time " + t->text + " is negative");
      }
      (key[0] == 's' ? phone.start_s : phone.end_s) = t->number;
    }
    if (phone.end_s <= phone.start_s) {
      return Error(source, p.line, where + " '" + phone.phone + "' ends before it starts");
    }
    out->push_back(std::move(phone));
  }
  return Status::Ok();
}

}  // namespace

std::string FormatTrackJson(const MarkerTrack& track, const std::vector<TrackPhone>& phones) {
  std::string out;
  out.reserve(64 + static_cast<size_t>(track.positions.size()) * 10);
  out += "{\"format\":\"lipcart-track\",\"version\":" + std::to_string(kVersion) + ",\"rate_hz\":";
  AppendDouble(&out, track.rate_hz);
  out += ",\"units\":\"mm\",\n\"markers\":[";
  for (int m = 0; m < track.num_markers(); ++m) {
    if (m) out += ',';
    out += json::Quote(track.marker_names[m]);
  }
  out += "],\n\"frame_count\":" + std::to_string(track.num_frames()) + ",\n\"frames\":[";
  for (int f = 0; f < track.num_frames(); ++f) {
    out += f ? ",\n[" : "\n[";
    for (int c = 0; c < track.positions.cols(); ++c) {
      if (c) out += ',';
      AppendFloat(&out, track.positions(f, c));
    }
    out += ']';
  }
  out += "]";
  if (!phones.empty()) {
    out += ",\n\"phones\":[";
    for (size_t i = 0; i < phones.size(); ++i) {
      out += i ? ",\n{\"phone\":" : "\n{\"phone\":";
      out += json::Quote(phones[i].phone) + ",\"start\":";
      AppendDouble(&out, phones[i].start_s);
      out += ",\"end\":";
      AppendDouble(&out, phones[i].end_s);
      out += '}';
    }
    out += "]";
  }
  out += "}\n";
  return out;
}

Status WriteTrackJsonFile(const MarkerTrack& track, const std::filesystem::path& path,
                          const std::vector<TrackPhone>& phones) {
  return WriteTextFile(path, FormatTrackJson(track, phones));
}

Result<TrackWithPhones> ParseTrackJson(std::string_view text, std::string_view source) {
  LIPCART_ASSIGN_OR_RETURN(const Value root, json::Parse(text, source));
  LIPCART_RETURN_IF_ERROR(ExpectType(root, Value::Type::kObject, source, "the track"));
  LIPCART_ASSIGN_OR_RETURN(const Value* format,
                           Member(root, "format", Value::Type::kString, source));
  if (format->text != "lipcart-track") {
    return Error(source, format->line,
                 "\"format\" is " + json::Quote(format->text) + ", expected \"lipcart-track\"");
  }
  LIPCART_ASSIGN_OR_RETURN(const Value* version,
                           Member(root, "version", Value::Type::kNumber, source));
  if (version->number != kVersion) {
    return Error(source, version->line,
                 "\"version\" is " + version->text + ", this reader reads version 1");
  }
  LIPCART_ASSIGN_OR_RETURN(const Value* units, Member(root, "units", Value::Type::kString, source));
  if (units->text != "mm") {
    return Error(source, units->line,
                 "\"units\" is " + json::Quote(units->text) + ", expected \"mm\"");
  }
  TrackWithPhones out;
  LIPCART_ASSIGN_OR_RETURN(const Value* rate,
                           Member(root, "rate_hz", Value::Type::kNumber, source));
  if (!(rate->number > 0) || !std::isfinite(rate->number)) {
    return Error(source, rate->line, "\"rate_hz\" " + rate->text + " is not a positive rate");
  }
  out.track.rate_hz = rate->number;
  LIPCART_ASSIGN_OR_RETURN(const Value* markers,
                           Member(root, "markers", Value::Type::kArray, source));
  if (markers->items.empty()) return Error(source, markers->line, "\"markers\" is empty");
  std::set<std::string> seen;
  for (size_t m = 0; m < markers->items.size(); ++m) {
    const Value& name = markers->items[m];
    const std::string where = "marker " + std::to_string(m);
    LIPCART_RETURN_IF_ERROR(ExpectType(name, Value::Type::kString, source, where));
    if (name.text.empty()) return Error(source, name.line, where + " has an empty name");
    if (!seen.insert(name.text).second) {
      return Error(source, name.line, where + " " + json::Quote(name.text) + " is repeated");
    }
    out.track.marker_names.push_back(name.text);
  }
  LIPCART_ASSIGN_OR_RETURN(const Value* count,
                           Member(root, "frame_count", Value::Type::kNumber, source));
  LIPCART_ASSIGN_OR_RETURN(const Value* frames,
                           Member(root, "frames", Value::Type::kArray, source));
  if (count->number != static_cast<double>(frames->items.size())) {
    return Error(source, count->line,
                 "\"frame_count\" is " + count->text + " but \"frames\" has " +
                     std::to_string(frames->items.size()) + " rows");
  }
  LIPCART_RETURN_IF_ERROR(ParseFrames(*frames, 3 * out.track.num_markers(), source, &out.track));
  if (const Value* phones = root.Find("phones")) {
    LIPCART_RETURN_IF_ERROR(ExpectType(*phones, Value::Type::kArray, source, "\"phones\""));
    LIPCART_RETURN_IF_ERROR(ParsePhones(*phones, source, &out.phones));
  }
  return out;
}

Result<TrackWithPhones> ReadTrackJsonFile(const std::filesystem::path& path) {
  LIPCART_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  return ParseTrackJson(text, path.string());
}

}  // namespace lipcart
