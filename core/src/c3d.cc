// C3D writer and reader (lipcart/c3d.h), following the C3D User Guide: 512-byte blocks, a
// header block, a parameter section of group and parameter records, then the 3-D data.
// Everything is little-endian (processor type 84, Intel) with IEEE floats.
#include "lipcart/c3d.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "lipcart/labels.h"

namespace lipcart {
namespace {

constexpr int kBlock = 512;
constexpr uint8_t kKey = 0x50;           // the C3D key byte (80) in header and parameter section
constexpr uint8_t kIntelProcessor = 84;  // 83 + 1
constexpr int kMaxFrames16 = 65535;      // the header and POINT:FRAMES are 16-bit
constexpr float kScale = -1.0f;          // negative: floating-point data; |scale| scales residuals

enum ParamType : int8_t { kChar = -1, kByte = 1, kInt16 = 2, kFloat = 4 };

void PutU16(std::string* out, size_t at, uint16_t v) {
  (*out)[at] = static_cast<char>(v & 0xff);
  (*out)[at + 1] = static_cast<char>(v >> 8);
}
void PutF32(std::string* out, size_t at, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int i = 0; i < 4; ++i) (*out)[at + i] = static_cast<char>((u >> (8 * i)) & 0xff);
}
void AppendU16(std::string* out, uint16_t v) {
  out->push_back(static_cast<char>(v & 0xff));
  out->push_back(static_cast<char>(v >> 8));
}
void AppendF32(std::string* out, float v) {
  out->append(4, '\0');
  PutF32(out, out->size() - 4, v);
}

// Builds the parameter records. Each record's 16-bit "offset to next" counts from the offset
// field itself; the last record's is 0, which ends the list.
class ParameterWriter {
 public:
  void Group(int id, const std::string& name, const std::string& description) {
    std::string tail;
    AppendDescription(&tail, description);
    Record(static_cast<int8_t>(-id), name, tail);
  }
  void Param(int group, const std::string& name, ParamType type, const std::vector<int>& dims,
             const std::string& data, const std::string& description) {
    std::string tail;
    tail.push_back(static_cast<char>(type));
    tail.push_back(static_cast<char>(dims.size()));
    for (int d : dims) tail.push_back(static_cast<char>(d));
    tail += data;
    AppendDescription(&tail, description);
    Record(static_cast<int8_t>(group), name, tail);
  }
  void Int16(int group, const std::string& name, uint16_t v, const std::string& desc) {
    std::string data;
    AppendU16(&data, v);
    Param(group, name, kInt16, {}, data, desc);
  }
  void Float(int group, const std::string& name, float v, const std::string& desc) {
    std::string data;
    AppendF32(&data, v);
    Param(group, name, kFloat, {}, data, desc);
  }
  void Text(int group, const std::string& name, const std::string& v, const std::string& desc) {
    Param(group, name, kChar, {static_cast<int>(v.size())}, v, desc);
  }
  // Strings padded with spaces to the longest: a char[width][count] parameter.
  void Texts(int group, const std::string& name, const std::vector<std::string>& v,
             const std::string& desc) {
    size_t width = 1;
    for (const auto& s : v) width = std::max(width, s.size());
    std::string data;
    for (const auto& s : v) data += s + std::string(width - s.size(), ' ');
    Param(group, name, kChar, {static_cast<int>(width), static_cast<int>(v.size())}, data, desc);
  }

  // The section: 4-byte header, the records, zero padding to whole blocks.
  std::string Finish() {
    if (last_offset_at_ != std::string::npos) PutU16(&records_, last_offset_at_, 0);
    std::string out(4, '\0');
    out += records_;
    const size_t blocks = (out.size() + kBlock - 1) / kBlock;
    out.resize(blocks * kBlock, '\0');
    out[0] = 1;  // the guide: first parameter block, kept for old readers
    out[1] = static_cast<char>(kKey);
    out[2] = static_cast<char>(blocks);
    out[3] = static_cast<char>(kIntelProcessor);
    return out;
  }

 private:
  static void AppendDescription(std::string* out, const std::string& d) {
    out->push_back(static_cast<char>(d.size()));
    *out += d;
  }
  void Record(int8_t id, const std::string& name, const std::string& tail) {
    records_.push_back(static_cast<char>(name.size()));
    records_.push_back(static_cast<char>(id));
    records_ += name;
    last_offset_at_ = records_.size();
    AppendU16(&records_, static_cast<uint16_t>(2 + tail.size()));
    records_ += tail;
  }

  std::string records_;
  size_t last_offset_at_ = std::string::npos;
};

}  // namespace

Result<std::string> FormatC3d(const MarkerTrack& track) {
  const int markers = track.num_markers();
  const int64_t frames = track.num_frames();
  if (markers == 0) return InvalidArgumentError("C3D: the track has no markers");
  if (frames == 0) return InvalidArgumentError("C3D: the track has no frames");
  if (markers > 255) {
    return InvalidArgumentError("C3D: " + std::to_string(markers) +
                                " markers; POINT:LABELS holds at most 255");
  }
  if (track.positions.cols() != 3 * markers) {
    return InvalidArgumentError("C3D: the track has " + std::to_string(track.positions.cols()) +
                                " columns for " + std::to_string(markers) + " markers");
  }
  if (!(track.rate_hz > 0) || !std::isfinite(track.rate_hz)) {
    return InvalidArgumentError("C3D: the frame rate " + std::to_string(track.rate_hz) +
                                " Hz is not positive");
  }
  for (int m = 0; m < markers; ++m) {
    const auto& name = track.marker_names[m];
    if (name.size() > 255) {
      return InvalidArgumentError("C3D: marker " + std::to_string(m) + " has a name of " +
                                  std::to_string(name.size()) + " bytes; at most 255 fit");
    }
  }
  const double kFloatMax = std::numeric_limits<float>::max();
  for (int64_t f = 0; f < frames; ++f) {
    for (int c = 0; c < 3 * markers; ++c) {
      const double v = track.positions(f, c);
      if (std::isfinite(v) ? std::abs(v) > kFloatMax : std::isinf(v)) {
        return InvalidArgumentError("C3D: frame " + std::to_string(f) + " marker '" +
                                    track.marker_names[c / 3] + "' is outside the float range");
      }
    }
  }
  const uint16_t frames16 = static_cast<uint16_t>(std::min<int64_t>(frames, kMaxFrames16));
  const float rate = static_cast<float>(track.rate_hz);

  // DATA_START depends on the parameter section's size, which does not depend on its value.
  const auto parameters = [&](int data_start) {
    ParameterWriter p;
    p.Group(1, "POINT", "3-D point parameters");
    p.Int16(1, "USED", static_cast<uint16_t>(markers), "number of 3-D points");
    p.Float(1, "SCALE", kScale, "negative: floating-point data");
    p.Float(1, "RATE", rate, "3-D frame rate (Hz)");
    p.Int16(1, "DATA_START", static_cast<uint16_t>(data_start), "first block of 3-D data");
    p.Int16(1, "FRAMES", frames16, "number of frames (see TRIAL when 65535)");
    p.Text(1, "UNITS", "mm", "units of the coordinates");
    p.Texts(1, "LABELS", track.marker_names, "marker names");
    p.Texts(1, "DESCRIPTIONS", track.marker_names, "marker descriptions");
    p.Text(1, "X_SCREEN", "+X", "screen x axis: speaker's left");
    p.Text(1, "Y_SCREEN", "+Y", "screen y axis: up");
    p.Group(2, "ANALOG", "analog data");
    p.Int16(2, "USED", 0, "number of analog channels");
    p.Float(2, "RATE", 0.0f, "no analog data");
    p.Group(3, "TRIAL", "trial range");
    std::string start, end;
    AppendU16(&start, 1);
    AppendU16(&start, 0);
    AppendU16(&end, static_cast<uint16_t>(frames & 0xffff));
    AppendU16(&end, static_cast<uint16_t>(frames >> 16));
    p.Param(3, "ACTUAL_START_FIELD", kInt16, {2}, start, "first frame (low, high word)");
    p.Param(3, "ACTUAL_END_FIELD", kInt16, {2}, end, "last frame (low, high word)");
    return p.Finish();
  };
  const int param_blocks = static_cast<int>(parameters(0).size() / kBlock);
  if (param_blocks > 255) {
    return InvalidArgumentError("C3D: the marker names need " + std::to_string(param_blocks) +
                                " parameter blocks; the format allows 255");
  }
  const int data_start = 2 + param_blocks;
  const std::string params = parameters(data_start);

  std::string out(kBlock, '\0');
  out[0] = 2;  // parameter section starts at block 2
  out[1] = static_cast<char>(kKey);
  PutU16(&out, 2, static_cast<uint16_t>(markers));
  PutU16(&out, 4, 0);  // analog measurements per 3-D frame
  PutU16(&out, 6, 1);  // first frame
  PutU16(&out, 8, frames16);
  PutU16(&out, 10, 0);  // maximum interpolation gap: lipcart never interpolates gaps here
  PutF32(&out, 12, kScale);
  PutU16(&out, 16, static_cast<uint16_t>(data_start));
  PutU16(&out, 18, 0);  // analog samples per 3-D frame
  PutF32(&out, 20, rate);
  PutU16(&out, 2 * 149, 12345);  // word 150: 4-character event labels; no events follow
  out += params;

  const size_t data_bytes = static_cast<size_t>(frames) * markers * 16;
  out.reserve(out.size() + data_bytes + kBlock);
  for (int64_t f = 0; f < frames; ++f) {
    for (int m = 0; m < markers; ++m) {
      const double x = track.positions(f, 3 * m), y = track.positions(f, 3 * m + 1),
                   z = track.positions(f, 3 * m + 2);
      const bool valid = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      AppendF32(&out, valid ? static_cast<float>(x) : 0.0f);
      AppendF32(&out, valid ? static_cast<float>(y) : 0.0f);
      AppendF32(&out, valid ? static_cast<float>(z) : 0.0f);
      AppendF32(&out, valid ? 0.0f : -1.0f);
    }
  }
  out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
  return out;
}

Status WriteC3dFile(const MarkerTrack& track, const std::filesystem::path& path) {
  auto bytes = FormatC3d(track);
  if (!bytes.ok()) return bytes.status().WithContext(path.string());
  return WriteTextFile(path, *bytes);
}

}  // namespace lipcart
