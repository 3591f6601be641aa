// OpenSim TRC reader and writer. The reader walks the text once, splitting lines and fields
// in place and parsing numbers with std::from_chars, so a 200 MB corpus loads in about a
// second; the writer uses std::to_chars so its output is byte-identical on every locale.
#include "lipcart/trc.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_set>
#include <utility>
#include <vector>

#include "lipcart/labels.h"
#include "text_util.h"

namespace lipcart {
namespace {

using text::IsBlank;
using text::SplitBlanks;
using text::Trim;

Status Error(std::string_view source, int line, const std::string& what) {
  return text::LineError(source, line, what);
}

constexpr char kAxisNames[3] = {'x', 'y', 'z'};

using text::LineReader;

// Fields separated by single tabs; empty fields are kept (the marker-name line needs them).
std::vector<std::string_view> SplitTabs(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t tab = line.find('\t', start);
    if (tab == std::string_view::npos) {
      out.push_back(Trim(line.substr(start)));
      return out;
    }
    out.push_back(Trim(line.substr(start, tab - start)));
    start = tab + 1;
  }
}

// Parses the whole token as a number (a leading '+' is allowed, unlike plain from_chars).
template <typename T>
bool ParseNumber(std::string_view s, T* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

std::string Quoted(std::string_view s) {
  std::string q(1, '\'');  // appended piecewise: "'" + string trips GCC 12's -Wrestrict
  q.append(s).push_back('\'');
  return q;
}

// Splits a data row on single tabs, where an empty field is a missing sample (NaN), and parses
// it into `values`. Returns the number of fields, trailing empty ones beyond `columns` not
// counted; records the first unparseable field like the blank-separated scan does.
size_t ParseTabRow(std::string_view line, size_t columns, double* values, size_t* bad_column,
                   std::string_view* bad_token) {
  std::vector<std::string_view> fields = SplitTabs(line);
  while (fields.size() > columns && fields.back().empty()) fields.pop_back();
  if (fields.size() != columns) return fields.size();
  *bad_column = SIZE_MAX;
  for (size_t k = 0; k < columns; ++k) {
    const std::string_view f = fields[k];
    bool ok = true;
    if (k == 0) {
      int64_t frame_number = 0;
      ok = ParseNumber(f, &frame_number);
    } else if (k == 1) {
      double time = 0;
      ok = ParseNumber(f, &time) && std::isfinite(time);
    } else if (f.empty()) {
      values[k - 2] = std::numeric_limits<double>::quiet_NaN();
    } else {
      ok = ParseNumber(f, &values[k - 2]);
    }
    if (!ok && *bad_column == SIZE_MAX) {
      *bad_column = k;
      *bad_token = f;
    }
  }
  return columns;
}

struct TrcHeader {
  double rate_hz = 0;
  int64_t num_frames = 0;
  int num_markers = 0;
  double scale_to_mm = 1;
  std::vector<std::string> names;
};

// Lines 2 and 3: a row of keys and a row of values under them.
Status ParseRateLine(std::string_view keys_line, std::string_view values_line,
                     std::string_view source, TrcHeader* h) {
  const std::vector<std::string_view> keys = SplitBlanks(keys_line);
  const std::vector<std::string_view> values = SplitBlanks(values_line);
  if (values.size() < keys.size()) {
    return Error(source, 3,
                 "expected " + std::to_string(keys.size()) +
                     " header values under the keys of line 2, found " +
                     std::to_string(values.size()));
  }
  auto find = [&](std::string_view key, std::string_view* value) -> Status {
    for (size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == key) {
        *value = values[i];
        return Status::Ok();
      }
    }
    return Error(source, 2, "header has no " + std::string(key) + " field");
  };
  std::string_view rate, frames, markers, units;
  LIPCART_RETURN_IF_ERROR(find("DataRate", &rate));
  LIPCART_RETURN_IF_ERROR(find("NumFrames", &frames));
  LIPCART_RETURN_IF_ERROR(find("NumMarkers", &markers));
  LIPCART_RETURN_IF_ERROR(find("Units", &units));

  if (!ParseNumber(rate, &h->rate_hz) || !std::isfinite(h->rate_hz) || h->rate_hz <= 0) {
    return Error(source, 3, "DataRate " + Quoted(rate) + " is not a positive number");
  }
  if (!ParseNumber(frames, &h->num_frames) || h->num_frames < 0) {
    return Error(source, 3, "NumFrames " + Quoted(frames) + " is not a non-negative integer");
  }
  if (h->num_frames == 0) return Error(source, 3, "NumFrames is 0; the track has no frames");
  int64_t m = 0;
  if (!ParseNumber(markers, &m) || m <= 0 || m > 100000) {
    return Error(source, 3, "NumMarkers " + Quoted(markers) + " is not a positive integer");
  }
  h->num_markers = static_cast<int>(m);
  for (const auto& [name, scale] : {std::pair{"mm", 1.0}, {"cm", 10.0}, {"m", 1000.0}}) {
    if (units == name) {
      h->scale_to_mm = scale;
      return Status::Ok();
    }
  }
  return Error(source, 3, "unsupported Units " + Quoted(units) + " (expected mm, cm or m)");
}

// Line 4: `Frame#  Time  UL  <tab><tab>  LL ...`; names sit at fields 2, 5, 8, ... with
// empty fields between them, so keep empty fields and take the non-empty ones.
Status ParseNameLine(std::string_view line, std::string_view source, TrcHeader* h) {
  const bool has_tabs = line.find('\t') != std::string_view::npos;
  const std::vector<std::string_view> fields = has_tabs ? SplitTabs(line) : SplitBlanks(line);
  if (fields.size() < 2 || fields[0] != "Frame#") {
    return Error(source, 4, "expected the marker-name line to start with Frame# and Time");
  }
  std::unordered_set<std::string_view> seen;
  for (size_t i = 2; i < fields.size(); ++i) {
    if (fields[i].empty()) continue;
    if (!seen.insert(fields[i]).second) {
      return Error(source, 4, "duplicate marker name " + Quoted(fields[i]));
    }
    h->names.emplace_back(fields[i]);
  }
  if (static_cast<int>(h->names.size()) != h->num_markers) {
    return Error(source, 4,
                 "header NumMarkers is " + std::to_string(h->num_markers) +
                     " but this line names " + std::to_string(h->names.size()) + " markers");
  }
  return Status::Ok();
}

}  // namespace

Result<MarkerTrack> ParseTrc(std::string_view text, std::string_view source) {
  text = text::StripBom(text);
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return Error(source, 1, "empty file");
  }
  LineReader lines(text);
  std::string_view header[5];
  static constexpr const char* kWhat[5] = {
      "PathFileType line", "header key line (DataRate ...)", "header value line",
      "marker-name line (Frame# Time ...)", "axis line (X1 Y1 Z1 ...)"};
  for (int i = 0; i < 5; ++i) {
    if (!lines.Next(&header[i])) {
      return Error(source, i + 1, std::string("missing ") + kWhat[i] + "; file ends early");
    }
  }
  const std::vector<std::string_view> first = SplitBlanks(header[0]);
  if (first.empty() || first[0] != "PathFileType") {
    return Error(source, 1, "not a TRC file: the first line must start with PathFileType");
  }
  if (first.size() < 2 || first[1] != "4") {
    return Error(source, 1, "unsupported PathFileType (expected 4)");
  }
  TrcHeader h;
  LIPCART_RETURN_IF_ERROR(ParseRateLine(header[1], header[2], source, &h));
  LIPCART_RETURN_IF_ERROR(ParseNameLine(header[3], source, &h));
  const int num_values = 3 * h.num_markers;
  const size_t axis_labels = SplitBlanks(header[4]).size();
  if (axis_labels != static_cast<size_t>(num_values)) {
    return Error(source, 5,
                 "expected " + std::to_string(num_values) + " axis labels (X1 Y1 Z1 ...), found " +
                     std::to_string(axis_labels));
  }

  // Every row has at least 2 * columns - 1 characters, which bounds the number of rows a
  // corrupt NumFrames can make us allocate.
  const size_t columns = 2 + static_cast<size_t>(num_values);
  const auto max_rows = static_cast<int64_t>(text.size() / (2 * columns - 1) + 1);

  MarkerTrack track;
  track.marker_names = std::move(h.names);
  track.rate_hz = h.rate_hz;
  track.positions.resize(std::min(h.num_frames, max_rows), num_values);
  const std::string expected_columns = "expected " + std::to_string(columns) +
                                       " columns (Frame#, Time and 3 x " +
                                       std::to_string(h.num_markers) + " markers), found ";

  std::vector<double> row(num_values);
  int64_t frames = 0;
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.line_no();
    // Scan every field once: count them, parse the values, remember the first bad one.
    size_t count = 0;
    size_t bad_column = SIZE_MAX;
    std::string_view bad_token;
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && IsBlank(line[i])) ++i;
      const size_t start = i;
      while (i < line.size() && !IsBlank(line[i])) ++i;
      if (i == start) break;
      const std::string_view token = line.substr(start, i - start);
      if (count >= 2 && count < columns) {
        double v = 0;
        if (ParseNumber(token, &v)) {
          row[count - 2] = v;
        } else if (bad_column == SIZE_MAX) {
          bad_column = count;
          bad_token = token;
        }
      } else if (count < 2 && bad_column == SIZE_MAX) {
        int64_t frame_number = 0;
        double time = 0;
        if (count == 0 ? !ParseNumber(token, &frame_number)
                       : !ParseNumber(token, &time) || !std::isfinite(time)) {
          bad_column = count;
          bad_token = token;
        }
      }
      ++count;
    }
    if (count == 0) continue;  // blank lines, e.g. line 6 and the end of the file
    if (count != columns && line.find('\t') != std::string_view::npos) {
      // Exporters write a marker that was not seen as empty tab-separated fields.
      count = ParseTabRow(line, columns, row.data(), &bad_column, &bad_token);
    }
    if (count != columns) return Error(source, line_no, expected_columns + std::to_string(count));
    if (bad_column == 0) {
      return Error(source, line_no, "Frame# " + Quoted(bad_token) + " is not an integer");
    }
    if (bad_column == 1) {
      return Error(source, line_no, "Time " + Quoted(bad_token) + " is not a finite number");
    }
    if (frames >= h.num_frames) {
      return Error(
          source, line_no,
          "more data rows than the header's NumFrames (" + std::to_string(h.num_frames) + ")");
    }
    for (int c = 0; c < num_values; ++c) {
      const bool unparsed = bad_column == static_cast<size_t>(c) + 2;
      const double v = row[c];
      // NaN is a missing sample (the corpus loader fills or excludes it); infinity is not.
      if (unparsed || std::isinf(v)) {
        std::string what = "marker " + track.marker_names[c / 3] + " " + kAxisNames[c % 3];
        what += unparsed ? ": " + Quoted(bad_token) + " is not a number" : " is infinite";
        return Error(source, line_no, what);
      }
      track.positions(frames, c) = v * h.scale_to_mm;
    }
    ++frames;
  }
  if (frames != h.num_frames) {
    return Error(source, 3,
                 "header NumFrames is " + std::to_string(h.num_frames) + " but the file has " +
                     std::to_string(frames) + " data rows");
  }
  return track;
}

Result<MarkerTrack> ReadTrcFile(const std::filesystem::path& path) {
  LIPCART_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  return ParseTrc(text, path.string());
}

namespace {

// Appends `v` with exactly `decimals` digits after the point, independent of locale.
void AppendFixed(std::string* out, double v, int decimals) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  if (r.ec == std::errc()) {
    // Print -0.000000 (from -0.0 or tiny negatives) as 0.000000; the sign carries nothing.
    char* begin = buf;
    if (buf[0] == '-' && std::string_view(buf + 1, r.ptr - buf - 1).find_first_not_of("0.") ==
                             std::string_view::npos) {
      ++begin;
    }
    out->append(begin, r.ptr);
  } else {
    // Only values beyond about 1e57 do not fit; fall back to scientific notation.
    const auto s = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::scientific, 17);
    out->append(buf, s.ptr);
  }
}

// A rate with 6 decimals when that is exact (500.000000), else the shortest decimal that
// reads back as the same double (59.94005994005994), so DataRate survives a round trip.
void AppendRate(std::string* out, double rate) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), rate, std::chars_format::fixed, 6);
  double back = 0;
  if (r.ec == std::errc() && std::from_chars(buf, r.ptr, back).ec == std::errc() && back == rate) {
    out->append(buf, r.ptr);
    return;
  }
  r = std::to_chars(buf, buf + sizeof(buf), rate);
  out->append(buf, r.ptr);
}

}  // namespace

std::string FormatTrc(const MarkerTrack& track, std::string_view file_name) {
  const int frames = track.num_frames();
  const int markers = track.num_markers();
  const std::string n_frames = std::to_string(frames);
  std::string out;
  out.reserve(256 + static_cast<size_t>(frames) * (24 + 12 * 3 * static_cast<size_t>(markers)));
  out += "PathFileType\t4\t(X/Y/Z)\t";
  out += file_name;
  out +=
      "\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
      "OrigDataStartFrame\tOrigNumFrames\n";
  AppendRate(&out, track.rate_hz);
  out += '\t';
  AppendRate(&out, track.rate_hz);
  out += "\t" + n_frames + "\t" + std::to_string(markers) + "\tmm\t";
  AppendRate(&out, track.rate_hz);
  out += "\t1\t" + n_frames + "\nFrame#\tTime";
  for (const std::string& name : track.marker_names) out += "\t" + name + "\t\t";
  out += "\n\t";
  for (int m = 1; m <= markers; ++m) {
    const std::string k = std::to_string(m);
    out += "\tX" + k + "\tY" + k + "\tZ" + k;
  }
  out += "\n\n";
  for (int f = 0; f < frames; ++f) {
    out += std::to_string(f + 1);
    out += '\t';
    AppendFixed(&out, static_cast<double>(f) / track.rate_hz, 6);
    for (int c = 0; c < 3 * markers; ++c) {
      out += '\t';
      AppendFixed(&out, track.positions(f, c), 6);
    }
    out += '\n';
  }
  return out;
}

Status WriteTrcFile(const MarkerTrack& track, const std::filesystem::path& path) {
  return WriteTextFile(path, FormatTrc(track, path.filename().string()));
}

std::string FormatMarkerCsv(const MarkerTrack& track) {
  const int frames = track.num_frames();
  const int values = 3 * track.num_markers();
  std::string out = "time";
  out.reserve(64 + static_cast<size_t>(frames) * (16 + 12 * static_cast<size_t>(values)));
  for (const std::string& name : track.marker_names) {
    out += "," + name + "_x," + name + "_y," + name + "_z";
  }
  out += '\n';
  for (int f = 0; f < frames; ++f) {
    AppendFixed(&out, static_cast<double>(f) / track.rate_hz, 9);
    for (int c = 0; c < values; ++c) {
      out += ',';
      AppendFixed(&out, track.positions(f, c), 6);
    }
    out += '\n';
  }
  return out;
}

Status WriteMarkerCsvFile(const MarkerTrack& track, const std::filesystem::path& path) {
  return WriteTextFile(path, FormatMarkerCsv(track));
}

}  // namespace lipcart
