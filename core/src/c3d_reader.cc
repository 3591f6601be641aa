// C3D reader (lipcart/c3d.h): header, parameter records and 3-D data of Intel-format files.
// Every read is bounds-checked, so a truncated or corrupt file is a DataLoss error naming the
// byte offset rather than a crash.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "lipcart/c3d.h"
#include "lipcart/labels.h"

namespace lipcart {
namespace {

constexpr size_t kBlock = 512;

struct Param {
  int8_t type = 0;
  std::vector<int> dims;
  std::string data;
};

class Reader {
 public:
  Reader(std::string_view bytes, std::string_view source) : b_(bytes), source_(source) {}

  Status Error(size_t at, const std::string& what) const {
    return DataLossError(std::string(source_) + ": byte " + std::to_string(at) + ": " + what);
  }
  Status Need(size_t at, size_t n, const char* what) const {
    if (at > b_.size() || b_.size() - at < n) {
      return Error(at, std::string("file ends inside ") + what + " (" + std::to_string(b_.size()) +
                           " bytes)");
    }
    return Status::Ok();
  }
  uint8_t U8(size_t at) const { return static_cast<uint8_t>(b_[at]); }
  int8_t I8(size_t at) const { return static_cast<int8_t>(b_[at]); }
  uint16_t U16(size_t at) const { return static_cast<uint16_t>(U8(at) | (U8(at + 1) << 8)); }
  int16_t I16(size_t at) const { return static_cast<int16_t>(U16(at)); }
  float F32(size_t at) const {
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u |= static_cast<uint32_t>(U8(at + i)) << (8 * i);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  std::string_view Bytes(size_t at, size_t n) const { return b_.substr(at, n); }
  size_t size() const { return b_.size(); }

 private:
  std::string_view b_;
  std::string_view source_;
};

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
  return out;
}

// "GROUP:NAME" -> parameter.
Result<std::map<std::string, Param>> ReadParameters(const Reader& r, size_t start) {
  LIPCART_RETURN_IF_ERROR(r.Need(start, 4, "the parameter section header"));
  if (r.U8(start + 1) != 0x50) return r.Error(start + 1, "parameter section key is not 0x50");
  if (r.U8(start + 3) != 84) {
    return r.Error(start + 3, "processor type " + std::to_string(r.U8(start + 3)) +
                                  "; only 84 (Intel) is read");
  }
  const size_t end = start + kBlock * r.U8(start + 2);
  std::map<int, std::string> groups;
  std::vector<std::pair<int, std::pair<std::string, Param>>> params;
  size_t at = start + 4;
  while (true) {
    LIPCART_RETURN_IF_ERROR(r.Need(at, 2, "a parameter record"));
    const int len = std::abs(r.I8(at));
    const int id = r.I8(at + 1);
    if (len == 0 || id == 0) break;  // some writers end the list with an empty record
    LIPCART_RETURN_IF_ERROR(r.Need(at + 2, len + 2, "a parameter name"));
    const std::string name = Upper(r.Bytes(at + 2, len));
    const size_t offset_at = at + 2 + len;
    const uint16_t offset = r.U16(offset_at);
    if (id < 0) {
      groups[-id] = name;
    } else {
      size_t p = offset_at + 2;
      LIPCART_RETURN_IF_ERROR(r.Need(p, 2, "a parameter's type"));
      Param param;
      param.type = r.I8(p);
      const int ndims = r.U8(p + 1);
      if (param.type != -1 && param.type != 1 && param.type != 2 && param.type != 4) {
        return r.Error(p, "parameter " + name + " has type " + std::to_string(param.type));
      }
      // The guide allows at most 7 dimensions; more would also let the element count wrap.
      if (ndims > 7)
        return r.Error(p + 1, "parameter " + name + " has " + std::to_string(ndims) +
                                  " dimensions (at most 7)");
      LIPCART_RETURN_IF_ERROR(r.Need(p + 2, ndims, "a parameter's dimensions"));
      size_t count = 1;
      for (int d = 0; d < ndims; ++d) {
        param.dims.push_back(r.U8(p + 2 + d));
        count *= param.dims.back();
      }
      p += 2 + ndims;
      const size_t n = count * std::abs(param.type);
      LIPCART_RETURN_IF_ERROR(r.Need(p, n, "a parameter's data"));
      param.data = std::string(r.Bytes(p, n));
      params.push_back({id, {name, std::move(param)}});
    }
    if (offset == 0) break;
    at = offset_at + offset;
    if (at >= end) break;
  }
  std::map<std::string, Param> out;
  for (auto& [id, named] : params) {
    const auto g = groups.find(id);
    if (g == groups.end()) continue;  // a parameter of an undeclared group: skip it
    out[g->second + ":" + named.first] = std::move(named.second);
  }
  return out;
}

// Element i of a numeric parameter; NaN when it has no such element (e.g. a dimension of 0).
double Number(const Param& p, size_t i = 0) {
  if (p.data.size() < (i + 1) * static_cast<size_t>(std::abs(p.type))) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Reader r(p.data, "");
  if (p.type == 2) return r.I16(2 * i);
  if (p.type == 4) return r.F32(4 * i);
  if (p.type == 1) return r.U8(i);
  return 0;
}

}  // namespace

Result<MarkerTrack> ParseC3d(std::string_view bytes, std::string_view source) {
  const Reader r(bytes, source);
  LIPCART_RETURN_IF_ERROR(r.Need(0, kBlock, "the header block"));
  if (r.U8(1) != 0x50) return r.Error(1, "not a C3D file (the key byte is not 0x50)");
  const size_t param_start = (r.U8(0) - 1) * kBlock;
  if (r.U8(0) == 0) return r.Error(0, "parameter block number 0");
  LIPCART_ASSIGN_OR_RETURN(auto params, ReadParameters(r, param_start));
  const auto get = [&](const std::string& key) -> const Param* {
    const auto it = params.find(key);
    return it == params.end() ? nullptr : &it->second;
  };
  const int points = r.U16(2);
  if (points == 0) return r.Error(2, "no 3-D points");
  const int analog_per_frame = r.U16(4);
  const int first = r.U16(6), last = r.U16(8);
  const float scale = r.F32(12);
  const int data_start = r.U16(16);
  MarkerTrack track;
  track.rate_hz = r.F32(20);
  if (const Param* rate = get("POINT:RATE")) track.rate_hz = Number(*rate);
  if (!(track.rate_hz > 0)) return r.Error(20, "the frame rate is not positive");
  int64_t frames = static_cast<int64_t>(last) - first + 1;
  const Param* end_field = get("TRIAL:ACTUAL_END_FIELD");
  const Param* start_field = get("TRIAL:ACTUAL_START_FIELD");
  if (last == 65535 && end_field && start_field && end_field->data.size() == 4 &&
      start_field->data.size() == 4) {
    const Reader e(end_field->data, ""), s(start_field->data, "");
    frames = (static_cast<int64_t>(e.U16(0)) | (static_cast<int64_t>(e.U16(2)) << 16)) -
             (static_cast<int64_t>(s.U16(0)) | (static_cast<int64_t>(s.U16(2)) << 16)) + 1;
  }
  if (frames < 0 || frames > std::numeric_limits<int>::max()) {
    return r.Error(6, "frame range " + std::to_string(first) + ".." + std::to_string(last));
  }
  const Param* labels = get("POINT:LABELS");
  if (labels && labels->type == -1 && labels->dims.size() == 2 && labels->dims[1] >= points) {
    for (int m = 0; m < points; ++m) {
      std::string name(labels->data.substr(m * labels->dims[0], labels->dims[0]));
      while (!name.empty() && (name.back() == ' ' || name.back() == '\0')) name.pop_back();
      track.marker_names.push_back(name);
    }
  } else {
    for (int m = 0; m < points; ++m) {
      std::string name = "M";  // appended: GCC 12 reports a false -Wrestrict on "M" + string
      name += std::to_string(m + 1);
      track.marker_names.push_back(name);
    }
  }
  // Coordinates are returned in mm, like every lipcart track.
  double to_mm = 1.0;
  if (const Param* units = get("POINT:UNITS"); units && units->type == -1) {
    std::string u = units->data;
    while (!u.empty() && (u.back() == ' ' || u.back() == '\0')) u.pop_back();
    if (u == "m") {
      to_mm = 1000.0;
    } else if (u == "cm") {
      to_mm = 10.0;
    } else if (u != "mm" && !u.empty()) {
      return r.Error(param_start, "POINT:UNITS '" + u + "' is not mm, cm or m");
    }
  }
  const bool floats = scale < 0;
  const size_t word = floats ? 4 : 2;
  const size_t frame_bytes = word * (4 * points + analog_per_frame);
  const size_t data_at = (static_cast<size_t>(data_start) - 1) * kBlock;
  if (data_start == 0) return r.Error(16, "DATA_START block 0");
  LIPCART_RETURN_IF_ERROR(r.Need(data_at, frame_bytes * frames, "the 3-D data"));
  track.positions.resize(frames, 3 * points);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int64_t f = 0; f < frames; ++f) {
    for (int m = 0; m < points; ++m) {
      const size_t at = data_at + f * frame_bytes + m * 4 * word;
      double v[4];
      for (int a = 0; a < 4; ++a) {
        v[a] = floats ? r.F32(at + a * 4) : r.I16(at + a * 2) * static_cast<double>(scale);
      }
      const bool invalid = floats ? v[3] < 0 : r.I16(at + 6) < 0;
      for (int a = 0; a < 3; ++a) track.positions(f, 3 * m + a) = invalid ? nan : v[a] * to_mm;
    }
  }
  return track;
}

Result<MarkerTrack> ReadC3dFile(const std::filesystem::path& path) {
  LIPCART_ASSIGN_OR_RETURN(const std::string bytes, ReadTextFile(path));
  return ParseC3d(bytes, path.string());
}

}  // namespace lipcart
