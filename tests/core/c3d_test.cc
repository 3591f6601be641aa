#include "lipcart/c3d.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace lipcart {
namespace {

using ::testing::HasSubstr;

MarkerTrack MakeTrack(int frames, int markers, double rate_hz = 60000.0 / 1001.0) {
  MarkerTrack t;
  t.rate_hz = rate_hz;
  for (int m = 0; m < markers; ++m) {
    t.marker_names.push_back(std::string("Marker").append(std::to_string(m)));
  }
  t.positions.resize(frames, 3 * markers);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < 3 * markers; ++c) t.positions(f, c) = 50.0 * std::sin(0.11 * f + 0.7 * c);
  }
  return t;
}

// Little-endian fields read straight from the bytes, as the C3D User Guide lays them out.
uint16_t Word(const std::string& b, size_t byte) {
  return static_cast<uint16_t>(static_cast<uint8_t>(b[byte]) |
                               (static_cast<uint8_t>(b[byte + 1]) << 8));
}
float Float(const std::string& b, size_t byte) {
  float f;
  std::memcpy(&f, b.data() + byte, 4);  // x86-64 is little-endian, like processor type 84
  return f;
}

TEST(C3dWriter, WritesTheHeaderFieldsTheGuideSpecifies) {
  const MarkerTrack track = MakeTrack(10, 3);
  const auto bytes = FormatC3d(track);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  const std::string& b = *bytes;
  ASSERT_EQ(b.size() % 512, 0u);
  EXPECT_EQ(static_cast<uint8_t>(b[0]), 2);     // parameters start at block 2
  EXPECT_EQ(static_cast<uint8_t>(b[1]), 0x50);  // the key byte
  EXPECT_EQ(Word(b, 2), 3);                     // 3-D points
  EXPECT_EQ(Word(b, 4), 0);                     // analog measurements per frame
  EXPECT_EQ(Word(b, 6), 1);                     // first frame
  EXPECT_EQ(Word(b, 8), 10);                    // last frame
  EXPECT_LT(Float(b, 12), 0.0f);                // negative scale: floating-point data
  EXPECT_EQ(Float(b, 20), static_cast<float>(track.rate_hz));
  // Parameter section header: key byte, block count, Intel processor type.
  EXPECT_EQ(static_cast<uint8_t>(b[512 + 1]), 0x50);
  EXPECT_EQ(static_cast<uint8_t>(b[512 + 3]), 84);
  const int data_start = Word(b, 16);
  EXPECT_EQ(data_start, 2 + static_cast<uint8_t>(b[512 + 2]));
  // The data: frame f, marker m at (data_start - 1) * 512 + 16 * (f * markers + m).
  const size_t at = (data_start - 1) * 512 + 16 * (7 * 3 + 2);
  EXPECT_EQ(Float(b, at), static_cast<float>(track.positions(7, 6)));
  EXPECT_EQ(Float(b, at + 4), static_cast<float>(track.positions(7, 7)));
  EXPECT_EQ(Float(b, at + 8), static_cast<float>(track.positions(7, 8)));
  EXPECT_EQ(Float(b, at + 12), 0.0f);  // residual 0: a valid point
  EXPECT_THAT(b.substr(512, 512 * (data_start - 2)), HasSubstr("Marker0Marker1Marker2"));
}

TEST(C3dWriter, WritesAGapAsAnInvalidPointWithNegativeResidual) {
  MarkerTrack track = MakeTrack(4, 2);
  track.positions(2, 4) = std::numeric_limits<double>::quiet_NaN();  // marker 1, y
  const auto bytes = FormatC3d(track);
  ASSERT_TRUE(bytes.ok());
  const size_t at = (Word(*bytes, 16) - 1) * 512 + 16 * (2 * 2 + 1);
  EXPECT_EQ(Float(*bytes, at), 0.0f);
  EXPECT_EQ(Float(*bytes, at + 4), 0.0f);
  EXPECT_EQ(Float(*bytes, at + 8), 0.0f);
  EXPECT_LT(Float(*bytes, at + 12), 0.0f);
  const auto back = ParseC3d(*bytes, "gap.c3d");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::isnan(back->positions(2, 3 + a)));
  EXPECT_FALSE(std::isnan(back->positions(2, 0)));
}

TEST(C3dWriter, RoundTripsThroughItsReaderToFloatPrecision) {
  const MarkerTrack track = MakeTrack(25, 5);
  const auto bytes = FormatC3d(track);
  ASSERT_TRUE(bytes.ok());
  const auto back = ParseC3d(*bytes, "t.c3d");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->marker_names, track.marker_names);
  EXPECT_EQ(static_cast<float>(back->rate_hz), static_cast<float>(track.rate_hz));
  ASSERT_EQ(back->num_frames(), 25);
  ASSERT_EQ(back->positions.cols(), 15);
  for (int f = 0; f < 25; ++f) {
    for (int c = 0; c < 15; ++c) {
      EXPECT_EQ(back->positions(f, c), static_cast<float>(track.positions(f, c)));
    }
  }
}

TEST(C3dWriter, StoresMoreThan65535FramesInTheTrialRange) {
  const MarkerTrack track = MakeTrack(70000, 1, 100.0);
  const auto bytes = FormatC3d(track);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_EQ(Word(*bytes, 8), 65535);  // the 16-bit header field saturates
  const auto back = ParseC3d(*bytes, "long.c3d");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->num_frames(), 70000);
  EXPECT_EQ(back->positions(69999, 2), static_cast<float>(track.positions(69999, 2)));
}

TEST(C3dWriter, RejectsTracksTheFormatCannotHold) {
  EXPECT_THAT(FormatC3d(MakeTrack(3, 0)).status().message(), HasSubstr("no markers"));
  EXPECT_THAT(FormatC3d(MakeTrack(0, 2)).status().message(), HasSubstr("no frames"));
  EXPECT_THAT(FormatC3d(MakeTrack(3, 2, 0.0)).status().message(), HasSubstr("not positive"));
  EXPECT_THAT(FormatC3d(MakeTrack(3, 2, -60.0)).status().message(), HasSubstr("not positive"));
  EXPECT_THAT(FormatC3d(MakeTrack(1, 256)).status().message(),
              HasSubstr("256 markers; POINT:LABELS holds at most 255"));
  MarkerTrack long_name = MakeTrack(2, 1);
  long_name.marker_names[0] = std::string(256, 'a');
  EXPECT_THAT(FormatC3d(long_name).status().message(), HasSubstr("name of 256 bytes"));
  MarkerTrack inf = MakeTrack(3, 2);
  inf.positions(1, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(FormatC3d(inf).status().message(),
              HasSubstr("frame 1 marker 'Marker1' is outside the float range"));
  inf.positions(1, 3) = 1e39;
  EXPECT_FALSE(FormatC3d(inf).ok());
}

TEST(C3dReader, RejectsEveryTruncationWithoutCrashing) {
  const auto bytes = FormatC3d(MakeTrack(40, 4));
  ASSERT_TRUE(bytes.ok());
  // The data ends before the last block's padding; cut anywhere before that.
  const size_t data_end = (Word(*bytes, 16) - 1) * 512 + 40 * 4 * 16;
  for (size_t n = 0; n < data_end; n += 61) {
    const auto r = ParseC3d(bytes->substr(0, n), "cut.c3d");
    ASSERT_FALSE(r.ok()) << n << " bytes parsed";
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
    EXPECT_THAT(r.status().message(), HasSubstr("cut.c3d: byte "));
  }
}

TEST(C3dReader, RejectsFilesThatAreNotIntelC3d) {
  auto bytes = FormatC3d(MakeTrack(3, 1));
  ASSERT_TRUE(bytes.ok());
  std::string not_c3d = *bytes;
  not_c3d[1] = 'x';
  EXPECT_THAT(ParseC3d(not_c3d, "a.c3d").status().message(), HasSubstr("not a C3D file"));
  std::string dec = *bytes;
  dec[512 + 3] = 85;  // DEC processor
  EXPECT_THAT(ParseC3d(dec, "a.c3d").status().message(),
              HasSubstr("processor type 85; only 84 (Intel) is read"));
}

// Offset of parameter `name` (its length byte) in the parameter section; npos if absent.
size_t ParameterAt(const std::string& b, const std::string& name) {
  for (size_t at = 512 + 4; at + 2 + name.size() < b.size();) {
    const int len = std::abs(static_cast<int8_t>(b[at]));
    if (len == 0) break;
    if (static_cast<int8_t>(b[at + 1]) > 0 && b.compare(at + 2, len, name) == 0) return at;
    const uint16_t next = Word(b, at + 2 + len);
    if (next == 0) break;
    at += 2 + len + next;
  }
  return std::string::npos;
}

// The offset of the RATE parameter's type byte (then its dimension count and sizes), after
// its name length, group, name ("RATE") and offset-to-next word.
size_t RateTypeAt(const std::string& b) {
  const size_t at = ParameterAt(b, "RATE");
  return at == std::string::npos ? at : at + 2 + 4 + 2;
}

TEST(C3dReader, RejectsAFileWithNoPointsInsteadOfLoopingOverEmptyFrames) {
  auto bytes = FormatC3d(MakeTrack(3, 1));
  ASSERT_TRUE(bytes.ok());
  std::string b = *bytes;
  b[2] = b[3] = 0;  // header word 2: number of 3-D points
  EXPECT_THAT(ParseC3d(b, "a.c3d").status().message(), HasSubstr("no 3-D points"));
}

TEST(C3dReader, ARateParameterWithNoElementsIsAnErrorNotARead) {
  auto bytes = FormatC3d(MakeTrack(3, 1));
  ASSERT_TRUE(bytes.ok());
  std::string b = *bytes;
  const size_t type_at = RateTypeAt(b);
  ASSERT_NE(type_at, std::string::npos);
  ASSERT_EQ(static_cast<int8_t>(b[type_at]), 4);  // a float scalar
  b[type_at + 1] = 1;                             // one dimension ...
  b[type_at + 2] = 0;                             // ... of size 0: no data at all
  std::memset(&b[20], 0xff, 4);                   // and no usable header rate either (NaN)
  EXPECT_THAT(ParseC3d(b, "a.c3d").status().message(), HasSubstr("frame rate is not positive"));
}

TEST(C3dReader, RejectsMoreThanSevenDimensions) {
  auto bytes = FormatC3d(MakeTrack(3, 1));
  ASSERT_TRUE(bytes.ok());
  std::string b = *bytes;
  const size_t type_at = RateTypeAt(b);
  ASSERT_NE(type_at, std::string::npos);
  b[type_at + 1] = 8;  // dimension count
  EXPECT_THAT(ParseC3d(b, "a.c3d").status().message(), HasSubstr("8 dimensions (at most 7)"));
}

TEST(C3dReader, SurvivesRandomByteCorruption) {
  const auto bytes = FormatC3d(MakeTrack(6, 3));
  ASSERT_TRUE(bytes.ok());
  std::mt19937 rng(7);
  int rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string b = *bytes;
    // Corrupt the header and parameter blocks, where the structure lives.
    const size_t limit = std::min<size_t>(b.size(), 1024);
    for (int k = 0; k < 4; ++k) b[rng() % limit] = static_cast<char>(rng());
    const auto r = ParseC3d(b, "fuzz.c3d");  // must return, not crash or over-read (ASan)
    if (!r.ok()) ++rejected;
  }
  EXPECT_GT(rejected, 0);
}

TEST(C3dReader, ConvertsMetresToMillimetresAndRejectsUnknownUnits) {
  auto bytes = FormatC3d(MakeTrack(2, 1));
  ASSERT_TRUE(bytes.ok());
  const size_t units = bytes->find("mm", 512);  // POINT:UNITS, the first "mm" in the parameters
  ASSERT_NE(units, std::string::npos);
  std::string metres = *bytes;
  metres.replace(units, 2, "m ");
  const auto a = ParseC3d(*bytes, "mm.c3d");
  const auto b = ParseC3d(metres, "m.c3d");
  ASSERT_TRUE(a.ok() && b.ok()) << b.status().ToString();
  EXPECT_DOUBLE_EQ(b->positions(1, 2), 1000.0 * a->positions(1, 2));
  std::string inches = *bytes;
  inches.replace(units, 2, "in");
  EXPECT_THAT(ParseC3d(inches, "in.c3d").status().message(),
              HasSubstr("POINT:UNITS 'in' is not mm, cm or m"));
}

}  // namespace
}  // namespace lipcart
