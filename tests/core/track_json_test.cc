#include "lipcart/track_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace lipcart {
namespace {

using ::testing::HasSubstr;

// A track whose coordinates need all of a float's digits (irrational-looking values).
MarkerTrack MakeTrack(int frames, int markers) {
  MarkerTrack t;
  t.rate_hz = 60000.0 / 1001.0;
  for (int m = 0; m < markers; ++m)
    t.marker_names.push_back(std::string("M").append(std::to_string(m)));
  t.positions.resize(frames, 3 * markers);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < 3 * markers; ++c) t.positions(f, c) = 40.0 * std::sin(0.37 * f + 1.3 * c);
  }
  return t;
}

// The smallest valid track JSON, with one field replaceable for the bad-input tests.
std::string Doc(const std::string& units = "\"mm\"",
                const std::string& frames = "[[1,2,3],[4,5,6]]", const std::string& count = "2",
                const std::string& extra = "") {
  return "{\"format\":\"lipcart-track\",\"version\":1,\"rate_hz\":100,\"units\":" + units +
         ",\n\"markers\":[\"UL\"],\n\"frame_count\":" + count + ",\n\"frames\":" + frames + extra +
         "}";
}

std::string ErrorOf(const std::string& text) {
  const auto r = ParseTrackJson(text, "a.json");
  EXPECT_FALSE(r.ok()) << text;
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  return r.status().message();
}

TEST(TrackJson, RoundTripsToTheFloatRoundedTrackExactly) {
  MarkerTrack track = MakeTrack(7, 3);
  track.positions(2, 4) = std::numeric_limits<double>::quiet_NaN();
  const std::vector<TrackPhone> phones = {{"sil", 0.0, 0.05}, {"b", 0.05, 0.0812}};
  const auto back = ParseTrackJson(FormatTrackJson(track, phones), "t.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->track.marker_names, track.marker_names);
  EXPECT_EQ(back->track.rate_hz, track.rate_hz);  // doubles are written in full
  ASSERT_EQ(back->track.num_frames(), 7);
  ASSERT_EQ(back->track.positions.cols(), 9);
  for (int f = 0; f < 7; ++f) {
    for (int c = 0; c < 9; ++c) {
      if (f == 2 && c == 4) {
        EXPECT_TRUE(std::isnan(back->track.positions(f, c)));
      } else {
        EXPECT_EQ(static_cast<float>(back->track.positions(f, c)),
                  static_cast<float>(track.positions(f, c)))
            << f << "," << c;
      }
    }
  }
  ASSERT_EQ(back->phones.size(), 2u);
  EXPECT_EQ(back->phones[1].phone, "b");
  EXPECT_EQ(back->phones[1].start_s, 0.05);
  EXPECT_EQ(back->phones[1].end_s, 0.0812);
}

TEST(TrackJson, WritesTheAgreedSchemaFields) {
  const std::string text = FormatTrackJson(MakeTrack(3, 2));
  EXPECT_THAT(text, HasSubstr("\"format\":\"lipcart-track\""));
  EXPECT_THAT(text, HasSubstr("\"version\":1"));
  EXPECT_THAT(text, HasSubstr("\"units\":\"mm\""));
  EXPECT_THAT(text, HasSubstr("\"markers\":[\"M0\",\"M1\"]"));
  EXPECT_THAT(text, HasSubstr("\"frame_count\":3"));
  EXPECT_THAT(text, HasSubstr("\"rate_hz\":59.94005994005994"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("\"phones\"")));  // optional, omitted when empty
}

TEST(TrackJson, ReadsTheMinimalDocumentAndWritesNanAsNull) {
  const auto r = ParseTrackJson(Doc("\"mm\"", "[[1,null,3],[4,5,6.5]]"), "a.json");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->track.positions(1, 2), 6.5);
  EXPECT_TRUE(std::isnan(r->track.positions(0, 1)));
  EXPECT_THAT(FormatTrackJson(r->track), HasSubstr("[1,null,3]"));
  EXPECT_TRUE(r->phones.empty());
}

TEST(TrackJson, RejectsEveryTruncationOfAValidFile) {
  const std::string text =
      FormatTrackJson(MakeTrack(3, 2), {{"sil", 0.0, 0.02}, {"m", 0.02, 0.05}});
  for (size_t n = 0; n + 1 < text.size(); n += 7) {
    const auto r = ParseTrackJson(text.substr(0, n), "cut.json");
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes parsed";
    EXPECT_THAT(r.status().message(), HasSubstr("cut.json:"));
  }
}

TEST(TrackJson, SurvivesRandomCorruptionWithErrorsNamingTheSource) {
  const std::string text = FormatTrackJson(MakeTrack(4, 2), {{"sil", 0.0, 0.02}});
  std::mt19937 rng(11);
  const char kBytes[] = "{}[],:\"0-.e9nul ";
  for (int i = 0; i < 3000; ++i) {
    std::string t = text;
    for (int k = 0; k < 3; ++k) t[rng() % t.size()] = kBytes[rng() % (sizeof(kBytes) - 1)];
    const auto r = ParseTrackJson(t, "fuzz.json");
    if (!r.ok()) {
      EXPECT_THAT(r.status().message(), ::testing::StartsWith("fuzz.json:"));
    } else {
      EXPECT_EQ(r->track.positions.cols(), 3 * r->track.num_markers());
    }
  }
}

TEST(TrackJson, RejectsUnitsOtherThanMillimetres) {
  EXPECT_THAT(ErrorOf(Doc("\"m\"")), HasSubstr("a.json:1: \"units\" is \"m\", expected \"mm\""));
  EXPECT_THAT(ErrorOf(Doc("1000")), HasSubstr("\"units\" is a number, expected a string"));
}

TEST(TrackJson, RejectsAFrameOfTheWrongWidthNamingTheFrame) {
  EXPECT_THAT(ErrorOf(Doc("\"mm\"", "[[1,2,3],\n[4,5]]")),
              HasSubstr("a.json:5: frame 1 has 2 numbers, expected 3 (3 per marker)"));
  EXPECT_THAT(ErrorOf(Doc("\"mm\"", "[[1,2,3],[4,5,6,7]]")), HasSubstr("frame 1 has 4 numbers"));
  EXPECT_THAT(ErrorOf(Doc("\"mm\"", "[[1,2,3],7]")),
              HasSubstr("frame 1 is a number, expected an array"));
}

TEST(TrackJson, RejectsNanInfinityAndNonNumericCoordinates) {
  EXPECT_FALSE(ParseTrackJson(Doc("\"mm\"", "[[1,NaN,3],[4,5,6]]"), "a.json").ok());
  EXPECT_FALSE(ParseTrackJson(Doc("\"mm\"", "[[1,Infinity,3],[4,5,6]]"), "a.json").ok());
  EXPECT_THAT(ErrorOf(Doc("\"mm\"", "[[1,2,3],[4,1e39,6]]")),
              HasSubstr("frame 1 marker 0 axis y = 1e39 is outside the float range"));
  EXPECT_THAT(ErrorOf(Doc("\"mm\"", "[[1,2,\"3\"],[4,5,6]]")),
              HasSubstr("frame 0 marker 0 axis z is a string, expected a number"));
}

TEST(TrackJson, RejectsAFrameCountThatDisagreesWithTheFrames) {
  EXPECT_THAT(ErrorOf(Doc("\"mm\"", "[[1,2,3],[4,5,6]]", "3")),
              HasSubstr("\"frame_count\" is 3 but \"frames\" has 2 rows"));
}

TEST(TrackJson, RejectsNegativeReversedAndEmptyPhones) {
  const auto with = [](const std::string& phones) {
    return Doc("\"mm\"", "[[1,2,3],[4,5,6]]", "2", ",\"phones\":" + phones);
  };
  EXPECT_THAT(ErrorOf(with("[{\"phone\":\"b\",\"start\":-0.1,\"end\":0.2}]")),
              HasSubstr("phone 0 \"start\" time -0.1 is negative"));
  EXPECT_THAT(ErrorOf(with("[{\"phone\":\"b\",\"start\":0.3,\"end\":0.2}]")),
              HasSubstr("phone 0 'b' ends before it starts"));
  EXPECT_THAT(ErrorOf(with("[{\"phone\":\"\",\"start\":0,\"end\":0.2}]")),
              HasSubstr("phone 0 has an empty name"));
  EXPECT_THAT(ErrorOf(with("[{\"phone\":\"b\",\"start\":0}]")),
              HasSubstr("phone 0 has no \"end\" time"));
  EXPECT_THAT(ErrorOf(with("{}")), HasSubstr("\"phones\" is an object, expected an array"));
}

TEST(TrackJson, RejectsBadHeaderFields) {
  EXPECT_THAT(ErrorOf(""), HasSubstr("a.json:1:"));
  EXPECT_THAT(ErrorOf("[]"), HasSubstr("the track is an array, expected an object"));
  std::string doc = Doc();
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = doc;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_THAT(ErrorOf(replaced("\"lipcart-track\"", "\"other\"")),
              HasSubstr("\"format\" is \"other\", expected \"lipcart-track\""));
  EXPECT_THAT(ErrorOf(replaced("\"version\":1", "\"version\":2")),
              HasSubstr("\"version\" is 2, this reader reads version 1"));
  EXPECT_THAT(ErrorOf(replaced("\"rate_hz\":100", "\"rate_hz\":-5")),
              HasSubstr("\"rate_hz\" -5 is not a positive rate"));
  EXPECT_THAT(ErrorOf(replaced("\"rate_hz\":100", "\"rate_hz\":0")),
              HasSubstr("\"rate_hz\" 0 is not a positive rate"));
  EXPECT_THAT(ErrorOf(replaced("[\"UL\"]", "[]")), HasSubstr("a.json:2: \"markers\" is empty"));
  EXPECT_THAT(ErrorOf(replaced("[\"UL\"]", "[\"\"]")), HasSubstr("marker 0 has an empty name"));
  EXPECT_THAT(ErrorOf(replaced(",\n\"frame_count\":2", "")),
              HasSubstr("track has no \"frame_count\""));
}

TEST(TrackJson, RejectsRepeatedMarkerNames) {
  const std::string doc =
      "{\"format\":\"lipcart-track\",\"version\":1,\"rate_hz\":100,\"units\":\"mm\","
      "\"markers\":[\"UL\",\"UL\"],\"frame_count\":0,\"frames\":[]}";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("marker 1 \"UL\" is repeated"));
}

TEST(TrackJson, ReadingAMissingFileIsAnErrorNamingIt) {
  const auto r = ReadTrackJsonFile("/nonexistent/dir/t.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("/nonexistent/dir/t.json"));
}

TEST(TrackJson, WritesAFileThatReadsBack) {
  const auto path =
      std::filesystem::temp_directory_path() /
      (std::string("lipcart_track_json_").append(std::to_string(::getpid())).append(".json"));
  const MarkerTrack track = MakeTrack(4, 2);
  ASSERT_TRUE(WriteTrackJsonFile(track, path).ok());
  const auto back = ReadTrackJsonFile(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->track.num_frames(), 4);
  EXPECT_FLOAT_EQ(static_cast<float>(back->track.positions(3, 5)),
                  static_cast<float>(track.positions(3, 5)));
}

}  // namespace
}  // namespace lipcart
