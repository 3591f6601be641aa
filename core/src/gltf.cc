// glTF 2.0 writer (lipcart/gltf.h). One binary buffer holds the marker mesh (an icosahedron),
// the key-frame times and every marker's translations; the JSON describes them with
// bufferViews and accessors, as the glTF 2.0 specification lays out.
#include "lipcart/gltf.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "json_lite.h"
#include "lipcart/labels.h"

namespace lipcart {
namespace {

// glTF constants (specification, section 5).
constexpr int kFloat = 5126, kUnsignedShort = 5123;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

void AppendFloatText(std::string* out, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, r.ptr);
}

void AppendU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void AppendF32(std::string* out, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  AppendU32(out, u);
}
void Pad4(std::string* out, char fill) {
  while (out->size() % 4) out->push_back(fill);
}

std::string Base64(std::string_view in) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t n = static_cast<uint8_t>(in[i]) << 16;
    if (i + 1 < in.size()) n |= static_cast<uint8_t>(in[i + 1]) << 8;
    if (i + 2 < in.size()) n |= static_cast<uint8_t>(in[i + 2]);
    out.push_back(kAlphabet[(n >> 18) & 63]);
    out.push_back(kAlphabet[(n >> 12) & 63]);
    out.push_back(i + 1 < in.size() ? kAlphabet[(n >> 6) & 63] : '=');
    out.push_back(i + 2 < in.size() ? kAlphabet[n & 63] : '=');
  }
  return out;
}

// A unit icosahedron, faces wound counter-clockwise seen from outside.
constexpr double kPhi = 1.6180339887498949;
constexpr double kIcoVertices[12][3] = {{-1, kPhi, 0}, {1, kPhi, 0}, {-1, -kPhi, 0}, {1, -kPhi, 0},
                                        {0, -1, kPhi}, {0, 1, kPhi}, {0, -1, -kPhi}, {0, 1, -kPhi},
                                        {kPhi, 0, -1}, {kPhi, 0, 1}, {-kPhi, 0, -1}, {-kPhi, 0, 1}};
constexpr uint16_t kIcoFaces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};

// Accessor JSON with min/max computed from the floats actually stored.
std::string Accessor(int view, size_t byte_offset, size_t count, const char* type, int components,
                     const std::vector<float>& values) {
  std::vector<float> lo(components, std::numeric_limits<float>::infinity());
  std::vector<float> hi(components, -std::numeric_limits<float>::infinity());
  for (size_t i = 0; i < values.size(); ++i) {
    lo[i % components] = std::min(lo[i % components], values[i]);
    hi[i % components] = std::max(hi[i % components], values[i]);
  }
  std::string out = "{\"bufferView\":" + std::to_string(view) +
                    ",\"byteOffset\":" + std::to_string(byte_offset) +
                    ",\"componentType\":" + std::to_string(kFloat) +
                    ",\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\",\"min\":[";
  for (int c = 0; c < components; ++c) {
    if (c) out += ',';
    AppendFloatText(&out, lo[c]);
  }
  out += "],\"max\":[";
  for (int c = 0; c < components; ++c) {
    if (c) out += ',';
    AppendFloatText(&out, hi[c]);
  }
  return out + "]}";
}

std::string View(size_t offset, size_t length, int target) {
  std::string out = "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                    ",\"byteLength\":" + std::to_string(length);
  if (target) out += ",\"target\":" + std::to_string(target);
  return out + "}";
}

// Marker m's translations in metres; NaN samples hold the previous valid position (the
// first valid one before it appears; the origin when there is none).
std::vector<float> Translations(const MarkerTrack& track, int m) {
  const int frames = track.num_frames();
  std::vector<float> out(3 * static_cast<size_t>(frames), 0.0f);
  int first_valid = -1;
  for (int f = 0; f < frames && first_valid < 0; ++f) {
    if (track.positions.row(f).segment(3 * m, 3).allFinite()) first_valid = f;
  }
  if (first_valid < 0) return out;
  Eigen::Vector3d held = track.positions.row(first_valid).segment(3 * m, 3).transpose();
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d p = track.positions.row(f).segment(3 * m, 3).transpose();
    if (p.allFinite()) held = p;
    for (int a = 0; a < 3; ++a) out[3 * f + a] = static_cast<float>(held[a] / 1000.0);
  }
  return out;
}

}  // namespace

Result<std::string> FormatGltf(const MarkerTrack& track, GltfContainer container,
                               const GltfOptions& options) {
  const int markers = track.num_markers();
  const int frames = track.num_frames();
  if (markers == 0) return InvalidArgumentError("glTF: the track has no markers");
  if (frames == 0) return InvalidArgumentError("glTF: the track has no frames");
  if (track.positions.cols() != 3 * markers) {
    return InvalidArgumentError("glTF: the track has " + std::to_string(track.positions.cols()) +
                                " columns for " + std::to_string(markers) + " markers");
  }
  if (!(track.rate_hz > 0) || !std::isfinite(track.rate_hz)) {
    return InvalidArgumentError("glTF: the frame rate " + std::to_string(track.rate_hz) +
                                " Hz is not positive");
  }
  if (!(options.marker_radius_m > 0) || !std::isfinite(options.marker_radius_m)) {
    return InvalidArgumentError("glTF: the marker radius must be positive");
  }
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < 3 * markers; ++c) {
      const double v = track.positions(f, c);
      if (std::isinf(v) ||
          (std::isfinite(v) && std::abs(v) / 1000.0 > std::numeric_limits<float>::max())) {
        return InvalidArgumentError("glTF: frame " + std::to_string(f) + " marker '" +
                                    track.marker_names[c / 3] + "' is outside the float range");
      }
    }
  }

  std::string bin;
  std::vector<std::string> views, accessors;
  // Mesh: positions and normals (the unit vertex direction), then the triangle indices.
  std::vector<float> positions, normals;
  for (const auto& v : kIcoVertices) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; ++a) {
      normals.push_back(static_cast<float>(v[a] / len));
      positions.push_back(static_cast<float>(v[a] / len * options.marker_radius_m));
    }
  }
  const auto add_floats = [&](const std::vector<float>& values, int target) {
    const size_t offset = bin.size();
    for (float v : values) AppendF32(&bin, v);
    views.push_back(View(offset, values.size() * 4, target));
    return static_cast<int>(views.size()) - 1;
  };
  int view = add_floats(positions, kArrayBuffer);
  accessors.push_back(Accessor(view, 0, 12, "VEC3", 3, positions));
  view = add_floats(normals, kArrayBuffer);
  accessors.push_back(Accessor(view, 0, 12, "VEC3", 3, normals));
  {
    const size_t offset = bin.size();
    for (const auto& face : kIcoFaces) {
      for (uint16_t i : face) {
        bin.push_back(static_cast<char>(i & 0xff));
        bin.push_back(static_cast<char>(i >> 8));
      }
    }
    views.push_back(View(offset, 60 * 2, kElementArrayBuffer));
    Pad4(&bin, '\0');
    accessors.push_back("{\"bufferView\":" + std::to_string(views.size() - 1) +
                        ",\"componentType\":" + std::to_string(kUnsignedShort) +
                        ",\"count\":60,\"type\":\"SCALAR\"}");
  }
  // Animation: the shared time accessor, then one translation accessor per marker, all in
  // one bufferView (accessors into it differ by byteOffset).
  std::vector<float> times(frames);
  for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(f / track.rate_hz);
  view = add_floats(times, 0);
  const int time_accessor = static_cast<int>(accessors.size());
  accessors.push_back(Accessor(view, 0, frames, "SCALAR", 1, times));
  const size_t translations_offset = bin.size();
  const int translation_view = static_cast<int>(views.size());
  std::vector<std::vector<float>> first_positions(markers);
  for (int m = 0; m < markers; ++m) {
    const std::vector<float> t = Translations(track, m);
    accessors.push_back(
        Accessor(translation_view, bin.size() - translations_offset, frames, "VEC3", 3, t));
    for (float v : t) AppendF32(&bin, v);
    first_positions[m] = {t[0], t[1], t[2]};
  }
  views.push_back(View(translations_offset, bin.size() - translations_offset, 0));

  std::string j = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"lipcart\",\"extras\":{";
  char rate[32];
  const auto rate_end = std::to_chars(rate, rate + sizeof(rate), track.rate_hz).ptr;
  j += "\"rate_hz\":" + std::string(rate, rate_end) + ",\"frame_count\":" + std::to_string(frames) +
       ",\"units\":\"m (lipcart mm / 1000)\"}},\n";
  j += "\"scene\":0,\"scenes\":[{\"name\":\"lipcart\",\"nodes\":[0]}],\n\"nodes\":[";
  j += "{\"name\":\"lipcart_track\",\"children\":[";
  for (int m = 0; m < markers; ++m) j += (m ? "," : "") + std::to_string(m + 1);
  j += "]}";
  for (int m = 0; m < markers; ++m) {
    j += ",\n{\"name\":" + json::Quote(track.marker_names[m]) + ",\"mesh\":0,\"translation\":[";
    for (int a = 0; a < 3; ++a) {
      if (a) j += ',';
      AppendFloatText(&j, first_positions[m][a]);
    }
    j += "]}";
  }
  j += "],\n\"meshes\":[{\"name\":\"marker\",\"primitives\":[{\"attributes\":{\"POSITION\":0,"
       "\"NORMAL\":1},\"indices\":2,\"material\":0,\"mode\":4}]}],\n";
  j += "\"materials\":[{\"name\":\"marker\",\"pbrMetallicRoughness\":{\"baseColorFactor\":"
       "[0.9,0.25,0.2,1],\"metallicFactor\":0,\"roughnessFactor\":0.6}}],\n";
  j += "\"animations\":[{\"name\":\"track\",\"samplers\":[";
  for (int m = 0; m < markers; ++m) {
    j += (m ? ",\n" : "\n") + std::string("{\"input\":") + std::to_string(time_accessor) +
         ",\"output\":" + std::to_string(time_accessor + 1 + m) + ",\"interpolation\":\"LINEAR\"}";
  }
  j += "],\"channels\":[";
  for (int m = 0; m < markers; ++m) {
    j += (m ? ",\n" : "\n") + std::string("{\"sampler\":") + std::to_string(m) +
         ",\"target\":{\"node\":" + std::to_string(m + 1) + ",\"path\":\"translation\"}}";
  }
  j += "]}],\n\"accessors\":[";
  for (size_t i = 0; i < accessors.size(); ++i) j += (i ? ",\n" : "\n") + accessors[i];
  j += "],\n\"bufferViews\":[";
  for (size_t i = 0; i < views.size(); ++i) j += (i ? ",\n" : "\n") + views[i];
  j += "],\n\"buffers\":[{\"byteLength\":" + std::to_string(bin.size());
  if (container == GltfContainer::kGltf) {
    j += ",\"uri\":\"data:application/octet-stream;base64," + Base64(bin) + "\"}]}\n";
    return j;
  }
  j += "}]}";
  Pad4(&j, ' ');
  Pad4(&bin, '\0');
  std::string glb;
  AppendU32(&glb, kGlbMagic);
  AppendU32(&glb, 2);
  AppendU32(&glb, static_cast<uint32_t>(12 + 8 + j.size() + 8 + bin.size()));
  AppendU32(&glb, static_cast<uint32_t>(j.size()));
  AppendU32(&glb, kJsonChunk);
  glb += j;
  AppendU32(&glb, static_cast<uint32_t>(bin.size()));
  AppendU32(&glb, kBinChunk);
  glb += bin;
  return glb;
}

Status WriteGltfFile(const MarkerTrack& track, const std::filesystem::path& path,
                     GltfContainer container, const GltfOptions& options) {
  auto bytes = FormatGltf(track, container, options);
  if (!bytes.ok()) return bytes.status().WithContext(path.string());
  return WriteTextFile(path, *bytes);
}

}  // namespace lipcart
