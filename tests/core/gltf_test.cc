#include "lipcart/gltf.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

namespace lipcart {
namespace {

using ::testing::HasSubstr;

MarkerTrack MakeTrack(int frames, int markers, double rate_hz = 100.0) {
  MarkerTrack t;
  t.rate_hz = rate_hz;
  for (int m = 0; m < markers; ++m) {
    t.marker_names.push_back(std::string("Lip").append(std::to_string(m)));
  }
  t.positions.resize(frames, 3 * markers);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < 3 * markers; ++c) t.positions(f, c) = 30.0 * std::cos(0.2 * f + c);
  }
  return t;
}

uint32_t U32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);  // little-endian on x86-64, as GLB is
  return v;
}
float F32(const std::string& b, size_t at) {
  float v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

std::string DecodeBase64(const std::string& in) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : in) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      break;  // '=' padding
    acc = (acc << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

struct Glb {
  std::string json, bin;
};

Glb SplitGlb(const std::string& b) {
  Glb g;
  EXPECT_EQ(U32(b, 0), 0x46546C67u);  // "glTF"
  EXPECT_EQ(U32(b, 4), 2u);
  EXPECT_EQ(U32(b, 8), b.size());
  const uint32_t json_len = U32(b, 12);
  EXPECT_EQ(U32(b, 16), 0x4E4F534Au);  // JSON
  EXPECT_EQ(json_len % 4, 0u);
  g.json = b.substr(20, json_len);
  const uint32_t bin_len = U32(b, 20 + json_len);
  EXPECT_EQ(U32(b, 24 + json_len), 0x004E4942u);  // BIN
  EXPECT_EQ(bin_len % 4, 0u);
  g.bin = b.substr(28 + json_len, bin_len);
  EXPECT_EQ(28 + json_len + bin_len, b.size());
  return g;
}

TEST(GltfWriter, GlbAndGltfHoldTheSameJsonAndBuffer) {
  const MarkerTrack track = MakeTrack(9, 3);
  const auto gltf = FormatGltf(track, GltfContainer::kGltf);
  const auto glb = FormatGltf(track, GltfContainer::kGlb);
  ASSERT_TRUE(gltf.ok() && glb.ok());
  const Glb g = SplitGlb(*glb);
  const std::string uri_key = ",\"uri\":\"data:application/octet-stream;base64,";
  const size_t uri = gltf->find(uri_key);
  ASSERT_NE(uri, std::string::npos);
  const size_t uri_end = gltf->find('"', uri + uri_key.size());
  const std::string base64 = gltf->substr(uri + uri_key.size(), uri_end - uri - uri_key.size());
  EXPECT_EQ(DecodeBase64(base64), g.bin);
  std::string json_without_uri = gltf->substr(0, uri) + gltf->substr(uri_end + 1);
  std::string glb_json = g.json;
  while (!glb_json.empty() && glb_json.back() == ' ') glb_json.pop_back();
  while (!json_without_uri.empty() && json_without_uri.back() == '\n') json_without_uri.pop_back();
  EXPECT_EQ(json_without_uri, glb_json);
  EXPECT_THAT(glb_json, HasSubstr("\"byteLength\":" + std::to_string(g.bin.size())));
}

TEST(GltfWriter, NamesOneAnimatedNodePerMarker) {
  const auto gltf = FormatGltf(MakeTrack(4, 3), GltfContainer::kGltf);
  ASSERT_TRUE(gltf.ok());
  EXPECT_THAT(*gltf, HasSubstr("\"version\":\"2.0\""));
  for (const char* name : {"\"name\":\"Lip0\"", "\"name\":\"Lip1\"", "\"name\":\"Lip2\""}) {
    EXPECT_THAT(*gltf, HasSubstr(name));
  }
  size_t linear = 0, translation = 0;
  for (size_t at = 0; (at = gltf->find("\"LINEAR\"", at)) != std::string::npos; ++at) ++linear;
  for (size_t at = 0; (at = gltf->find("\"path\":\"translation\"", at)) != std::string::npos;
       ++at) {
    ++translation;
  }
  EXPECT_EQ(linear, 3u);
  EXPECT_EQ(translation, 3u);
}

// The writer's buffer layout: 12 vertex positions, 12 normals, 60 uint16 indices (408 bytes),
// the frame times, then each marker's translations in turn.
float Translation(const std::string& bin, int frames, int marker, int frame, int axis) {
  return F32(bin, 408 + 4 * frames + 12 * frames * marker + 12 * frame + 4 * axis);
}

TEST(GltfWriter, StoresMetresAndTimesInSeconds) {
  const MarkerTrack track = MakeTrack(6, 2, 50.0);
  const auto glb = FormatGltf(track, GltfContainer::kGlb);
  ASSERT_TRUE(glb.ok());
  const Glb g = SplitGlb(*glb);
  EXPECT_EQ(F32(g.bin, 408 + 4 * 5), static_cast<float>(5 / 50.0));
  EXPECT_EQ(Translation(g.bin, 6, 1, 4, 2), static_cast<float>(track.positions(4, 5) / 1000.0));
  EXPECT_EQ(Translation(g.bin, 6, 0, 0, 0), static_cast<float>(track.positions(0, 0) / 1000.0));
}

TEST(GltfWriter, HoldsThePreviousPositionOverAGap) {
  MarkerTrack track = MakeTrack(5, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  track.positions(0, 1) = nan;  // leading gap: the first valid sample (frame 1)
  track.positions(3, 0) = nan;  // inner gap: frame 2's position
  const auto glb = FormatGltf(track, GltfContainer::kGlb);
  ASSERT_TRUE(glb.ok()) << glb.status().ToString();
  const Glb g = SplitGlb(*glb);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(Translation(g.bin, 5, 0, 0, a), static_cast<float>(track.positions(1, a) / 1000));
    EXPECT_EQ(Translation(g.bin, 5, 0, 3, a), static_cast<float>(track.positions(2, a) / 1000));
  }
  EXPECT_THAT(g.json, ::testing::Not(HasSubstr("nan")));
}

TEST(GltfWriter, RejectsTracksItCannotWrite) {
  EXPECT_THAT(FormatGltf(MakeTrack(3, 0), GltfContainer::kGlb).status().message(),
              HasSubstr("no markers"));
  EXPECT_THAT(FormatGltf(MakeTrack(0, 2), GltfContainer::kGlb).status().message(),
              HasSubstr("no frames"));
  EXPECT_THAT(FormatGltf(MakeTrack(3, 2, 0.0), GltfContainer::kGltf).status().message(),
              HasSubstr("not positive"));
  MarkerTrack inf = MakeTrack(3, 2);
  inf.positions(2, 4) = -std::numeric_limits<double>::infinity();
  EXPECT_THAT(FormatGltf(inf, GltfContainer::kGltf).status().message(),
              HasSubstr("frame 2 marker 'Lip1' is outside the float range"));
  GltfOptions bad;
  bad.marker_radius_m = 0;
  EXPECT_THAT(FormatGltf(MakeTrack(3, 2), GltfContainer::kGlb, bad).status().message(),
              HasSubstr("marker radius"));
}

}  // namespace
}  // namespace lipcart
