// Int16 chunk decoding: value = offset[c] + scale[c] * q, within scale / 2 of the original.
#include <gtest/gtest.h>

#include <cmath>

#include "convert.h"

namespace lipcart::client {
namespace {

// Quantizes like the protocol describes: scale = (max - min) / 65535 per column.
lipcart::v1::FrameChunk EncodeInt16(const std::vector<float>& v, int frames, int vpf) {
  lipcart::v1::FrameChunk c;
  c.set_frame_count(frames);
  c.set_values_per_frame(vpf);
  std::string bytes(2 * v.size(), '\0');
  for (int col = 0; col < vpf; ++col) {
    float lo = v[col], hi = v[col];
    for (int f = 0; f < frames; ++f) {
      lo = std::min(lo, v[f * vpf + col]);
      hi = std::max(hi, v[f * vpf + col]);
    }
    const float scale = (hi - lo) / 65535.0f;
    const float offset = lo + 32768.0f * scale;
    c.add_scale(scale);
    c.add_offset(offset);
    for (int f = 0; f < frames; ++f) {
      const size_t i = static_cast<size_t>(f * vpf + col);
      const long q = scale > 0 ? std::lround((v[i] - offset) / scale) : 0;
      const auto u = static_cast<uint16_t>(static_cast<int16_t>(std::clamp(q, -32768L, 32767L)));
      bytes[2 * i] = static_cast<char>(u & 0xff);
      bytes[2 * i + 1] = static_cast<char>(u >> 8);
    }
  }
  c.set_int16_values(bytes);
  return c;
}

TEST(DecodeChunk, Int16ValuesAreWithinHalfAScaleStep) {
  const int frames = 30, vpf = 6;
  std::vector<float> v(frames * vpf);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < vpf; ++c) v[f * vpf + c] = 10.0f * c + 50.0f * std::sin(0.3f * f + c);
  }
  const auto chunk = EncodeInt16(v, frames, vpf);
  Chunk out;
  ASSERT_TRUE(DecodeChunk(chunk, &out).ok());
  ASSERT_EQ(out.values.size(), v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const float bound = chunk.scale(static_cast<int>(i % vpf)) / 2 + 1e-4f;
    EXPECT_NEAR(out.values[i], v[i], bound) << "value " << i;
  }
}

TEST(DecodeChunk, Int16ReadsLittleEndianSignedValues) {
  lipcart::v1::FrameChunk c;
  c.set_frame_count(1);
  c.set_values_per_frame(3);
  c.set_int16_values(std::string("\x01\x00\xff\xff\x00\x80", 6));  // 1, -1, -32768
  for (int i = 0; i < 3; ++i) {
    c.add_scale(0.5f);
    c.add_offset(100.0f);
  }
  Chunk out;
  ASSERT_TRUE(DecodeChunk(c, &out).ok());
  EXPECT_EQ(out.values, (std::vector<float>{100.5f, 99.5f, 100.0f - 16384.0f}));
}

TEST(DecodeChunk, AWrongPayloadSizeIsDataLoss) {
  lipcart::v1::FrameChunk c;
  c.set_frame_count(2);
  c.set_values_per_frame(3);
  c.add_values(1.0f);
  Chunk out;
  EXPECT_EQ(DecodeChunk(c, &out).code(), Code::kDataLoss);
  c.clear_values();
  c.set_int16_values(std::string(4, '\0'));
  EXPECT_EQ(DecodeChunk(c, &out).code(), Code::kDataLoss);
}

TEST(CodeName, NamesMatchGrpc) {
  EXPECT_STREQ(CodeName(Code::kUnavailable), "UNAVAILABLE");
  EXPECT_STREQ(CodeName(Code::kDeadlineExceeded), "DEADLINE_EXCEEDED");
  EXPECT_STREQ(CodeName(Code::kUnauthenticated), "UNAUTHENTICATED");
  EXPECT_EQ(Status(Code::kNotFound, "x").ToString(), "NOT_FOUND: x");
}

}  // namespace
}  // namespace lipcart::client
