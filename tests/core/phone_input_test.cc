// MBROLA .pho, JSON phone lists and speech marks: reading, writing back, and every kind of
// bad input naming its file and line.
#include "lipcart/phone_input.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace lipcart {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr Ticks kMs = 10'000;

// "hello world" with a leading and trailing silence, in ms-aligned 100 ns ticks.
std::vector<LabelSegment> HelloWorld() {
  const std::vector<std::pair<const char*, int>> phones = {
      {"sil", 250}, {"hh", 80},  {"ah", 60}, {"l", 80},  {"ow", 170},
      {"w", 80},    {"er", 160}, {"l", 80},  {"d", 100}, {"sil", 300}};
  std::vector<LabelSegment> out;
  Ticks t = 0;
  for (const auto& [label, ms] : phones) {
    out.push_back({t, t + ms * kMs, label, 0});
    t += ms * kMs;
  }
  return out;
}

void ExpectSameTiming(const std::vector<LabelSegment>& got, const std::vector<LabelSegment>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].start, want[i].start) << "segment " << i;
    EXPECT_EQ(got[i].end, want[i].end) << "segment " << i;
    EXPECT_EQ(got[i].label, want[i].label) << "segment " << i;
  }
}

template <typename R>
std::string ErrorOf(const R& r) {
  EXPECT_FALSE(r.ok());
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  return r.status().message();
}

// ---- MBROLA .pho ----

TEST(Pho, AccumulatesMillisecondDurationsFromZeroAndDropsPitchPoints) {
  const auto r =
      ParsePho("; hello, from espeak-ng --pho\n_ 250\nh 80 50 120\n@ 60 0 118 100 110\n\n#\nl 80\n",
               "a.pho");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 4u);
  EXPECT_EQ((*r)[0].label, "");  // `_` is silence
  EXPECT_EQ((*r)[0].end, 250 * kMs);
  EXPECT_EQ((*r)[1].label, "h");
  EXPECT_EQ((*r)[1].start, 250 * kMs);
  EXPECT_EQ((*r)[1].end, 330 * kMs);
  EXPECT_EQ((*r)[1].line, 3);
  EXPECT_EQ((*r)[3].start, 390 * kMs);
  EXPECT_EQ((*r)[3].end, 470 * kMs);
  EXPECT_EQ((*r)[3].line, 7);
}

TEST(Pho, AcceptsFractionalMillisecondsExactToTheTick) {
  const auto r = ParsePho("a 12.3456\nb 0001.5\n", "a.pho");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ((*r)[0].end, 123456);
  EXPECT_EQ((*r)[1].end, 123456 + 15000);
}

TEST(Pho, WritesSegmentsThatReadBackIdentically) {
  const std::vector<LabelSegment> segs = HelloWorld();
  const std::string text = FormatPho(segs);
  EXPECT_THAT(text, HasSubstr("hh 80\n"));
  const auto r = ParsePho(text, "round.pho");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectSameTiming(*r, segs);
}

TEST(Pho, WritesALeadingSilenceForSegmentsNotStartingAtZeroAndOddTicks) {
  const std::vector<LabelSegment> segs = {{1234567, 1300001, "aa", 0}, {1300001, 1400000, "", 0}};
  const auto r = ParsePho(FormatPho(segs), "round.pho");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].label, "");
  EXPECT_EQ((*r)[0].end, 1234567);
  EXPECT_EQ((*r)[1].end, 1300001);
  EXPECT_EQ((*r)[2].label, "");
  EXPECT_EQ((*r)[2].end, 1400000);
}

TEST(Pho, RejectsAnEmptyFileAndOneWithOnlyComments) {
  EXPECT_THAT(ErrorOf(ParsePho("", "e.pho")), HasSubstr("e.pho:1: no phones"));
  EXPECT_THAT(ErrorOf(ParsePho("; nothing\n\n", "e.pho")), HasSubstr("e.pho:2: no phones"));
}

TEST(Pho, RejectsAPhoneWithoutADurationAsTruncated) {
  EXPECT_THAT(ErrorOf(ParsePho("a 50\nb 60\nc", "t.pho")),
              AllOf(HasSubstr("t.pho:3:"), HasSubstr("'c' has no duration")));
}

TEST(Pho, RejectsNonNumericNegativeAndSecondLikeDurations) {
  EXPECT_THAT(ErrorOf(ParsePho("a 50\nb fifty\n", "d.pho")),
              AllOf(HasSubstr("d.pho:2:"), HasSubstr("'fifty' is not a number")));
  EXPECT_THAT(ErrorOf(ParsePho("a -50\n", "d.pho")),
              AllOf(HasSubstr("d.pho:1:"), HasSubstr("negative")));
  EXPECT_THAT(ErrorOf(ParsePho("a 0.08\nb 0.06\n", "d.pho")),
              AllOf(HasSubstr("d.pho:1:"), HasSubstr("seconds given?")));
  EXPECT_THAT(ErrorOf(ParsePho("a 0x10\n", "d.pho")), HasSubstr("d.pho:1:"));
}

TEST(Pho, RejectsIncompleteOrOutOfRangePitchPoints) {
  EXPECT_THAT(ErrorOf(ParsePho("a 50 10\n", "p.pho")),
              AllOf(HasSubstr("p.pho:1:"), HasSubstr("no frequency")));
  EXPECT_THAT(ErrorOf(ParsePho("a 50\na 50 150 100\n", "p.pho")),
              AllOf(HasSubstr("p.pho:2:"), HasSubstr("percentage")));
  EXPECT_THAT(ErrorOf(ParsePho("a 50 50 -3\n", "p.pho")),
              AllOf(HasSubstr("p.pho:1:"), HasSubstr("positive frequency")));
}

// ---- JSON phone list ----

TEST(PhoneJson, ReadsAnArrayOfPhonesInSecondsWithTheirLines) {
  const auto r = ParsePhoneJson(
      "[\n  {\"phone\": \"sil\", \"start\": 0, \"end\": 0.25},\n"
      "  {\"phone\": \"hh\", \"start\": 0.25, \"end\": 0.33, \"word\": \"hello\"}\n]\n",
      "a.json");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[1].label, "hh");
  EXPECT_EQ((*r)[1].start, 2'500'000);
  EXPECT_EQ((*r)[1].end, 3'300'000);
  EXPECT_EQ((*r)[1].line, 3);
}

TEST(PhoneJson, ReadsTheObjectFormWithMillisecondUnits) {
  const auto r = ParsePhoneJson(
      "{\"units\": \"ms\", \"phones\": [{\"phone\": \"aa\", \"start\": 0, \"end\": 80.5}]}",
      "o.json");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ((*r)[0].end, 805'000);
}

TEST(PhoneJson, WritesSegmentsThatReadBackIdentically) {
  std::vector<LabelSegment> segs = HelloWorld();
  segs[1].label = "h\"q\\";  // escapes survive
  segs.back().end += 3;      // and odd ticks
  const auto r = ParsePhoneJson(FormatPhoneJson(segs), "round.json");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectSameTiming(*r, segs);
}

TEST(PhoneJson, RejectsEmptyAndTruncatedFiles) {
  EXPECT_THAT(ErrorOf(ParsePhoneJson("", "e.json")), HasSubstr("e.json:1: empty input"));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[]", "e.json")), HasSubstr("e.json:1: no phones"));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[\n{\"phone\": \"a\", \"start\": 0, \"end\": 0.1},\n{\"ph",
                                     "t.json")),
              AllOf(HasSubstr("t.json:3:"), HasSubstr("truncated")));
}

TEST(PhoneJson, RejectsMissingWrongTypedAndNegativeTimes) {
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[\n{\"phone\": \"a\", \"end\": 0.1}]", "m.json")),
              AllOf(HasSubstr("m.json:2:"), HasSubstr("no \"start\"")));
  EXPECT_THAT(
      ErrorOf(ParsePhoneJson("[{\"phone\": \"a\",\n \"start\": \"0\", \"end\": 1}]", "m.json")),
      AllOf(HasSubstr("m.json:2:"), HasSubstr("\"start\" is a string")));
  EXPECT_THAT(
      ErrorOf(ParsePhoneJson("[{\"phone\": \"a\", \"start\": -0.1, \"end\": 1}]", "m.json")),
      AllOf(HasSubstr("m.json:1:"), HasSubstr("negative")));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[{\"phone\": 3, \"start\": 0, \"end\": 1}]", "m.json")),
              HasSubstr("\"phone\" is a number"));
}

TEST(PhoneJson, RejectsEndsBeforeStartsDecreasingTimesAndGaps) {
  EXPECT_THAT(
      ErrorOf(ParsePhoneJson("[{\"phone\": \"a\", \"start\": 0.2, \"end\": 0.1}]", "n.json")),
      AllOf(HasSubstr("n.json:1:"), HasSubstr("not after start")));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[{\"phone\": \"a\", \"start\": 0.2, \"end\": 0.3},\n"
                                     "{\"phone\": \"b\", \"start\": 0.1, \"end\": 0.2}]",
                                     "n.json")),
              AllOf(HasSubstr("n.json:2:"), HasSubstr("times decrease")));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[{\"phone\": \"a\", \"start\": 0, \"end\": 0.1},\n"
                                     "{\"phone\": \"b\", \"start\": 0.2, \"end\": 0.3}]",
                                     "n.json")),
              AllOf(HasSubstr("n.json:2:"), HasSubstr("gap")));
}

TEST(PhoneJson, RejectsMillisecondsWrittenAsSeconds) {
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[{\"phone\": \"a\", \"start\": 0, \"end\": 80},\n"
                                     "{\"phone\": \"b\", \"start\": 80, \"end\": 150}]",
                                     "u.json")),
              AllOf(HasSubstr("u.json:1:"), HasSubstr("times are seconds")));
}

TEST(PhoneJson, RejectsMalformedJson) {
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[{\"phone\": \"a\", \"start\": 0, \"end\": 1,}]", "j.json")),
              HasSubstr("j.json:1: expected a quoted key"));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[{\"phone\": \"a\", \"phone\": \"b\"}]", "j.json")),
              HasSubstr("appears twice"));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("[1] [2]", "j.json")), HasSubstr("after the JSON value"));
  EXPECT_THAT(ErrorOf(ParsePhoneJson("{\"phones\": 3}", "j.json")),
              HasSubstr("expected an array of phones"));
}

// ---- speech marks ----

TEST(SpeechMarks, TimesEachPhonemeToTheNextOnsetAndTheLastByTheOption) {
  const std::string text =
      "{\"time\":0,\"type\":\"sentence\",\"start\":0,\"end\":11,\"value\":\"Hello world\"}\n"
      "{\"time\":6,\"type\":\"word\",\"start\":0,\"end\":5,\"value\":\"Hello\"}\n"
      "{\"time\":6,\"type\":\"phoneme\",\"value\":\"hh\"}\n"
      "{\"time\":6,\"type\":\"viseme\",\"value\":\"k\"}\n"
      "{\"time\":86,\"type\":\"phoneme\",\"value\":\"ah\"}\n"
      "\n"
      "{\"time\":146,\"type\":\"phoneme\",\"value\":\"l\"}\n";
  SpeechMarkOptions options;
  options.last_phone_ms = 75;
  const auto r = ParseSpeechMarks(text, "a.marks", options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 4u);
  EXPECT_EQ((*r)[0].label, "");  // silence before the first onset
  EXPECT_EQ((*r)[0].end, 6 * kMs);
  EXPECT_EQ((*r)[1].label, "hh");
  EXPECT_EQ((*r)[1].end, 86 * kMs);
  EXPECT_EQ((*r)[1].line, 3);
  EXPECT_EQ((*r)[3].label, "l");
  EXPECT_EQ((*r)[3].start, 146 * kMs);
  EXPECT_EQ((*r)[3].end, 221 * kMs);
  EXPECT_EQ((*r)[3].line, 7);
}

TEST(SpeechMarks, UsesVisemesWhenThereAreNoPhonemesAndDefaultsTheLastTo100Ms) {
  const auto r = ParseSpeechMarks(
      "{\"time\":0,\"type\":\"viseme\",\"value\":\"p\"}\n{\"time\":50,\"type\":\"viseme\","
      "\"value\":\"a\"}\n",
      "v.marks");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0].label, "p");
  EXPECT_EQ((*r)[1].end, 150 * kMs);
}

TEST(SpeechMarks, WritesSegmentsThatReadBackIdentically) {
  const std::vector<LabelSegment> segs = HelloWorld();
  SpeechMarkOptions options;
  options.last_phone_ms = 300;  // the last segment's length, which marks do not carry
  const auto r = ParseSpeechMarks(FormatSpeechMarks(segs), "round.marks", options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectSameTiming(*r, segs);
}

TEST(SpeechMarks, RejectsEmptyFilesAndFilesWithoutPhoneTiming) {
  EXPECT_THAT(ErrorOf(ParseSpeechMarks("", "e.marks")), HasSubstr("e.marks:1: no speech marks"));
  EXPECT_THAT(ErrorOf(ParseSpeechMarks("\n\n", "e.marks")), HasSubstr("no speech marks"));
  EXPECT_THAT(
      ErrorOf(ParseSpeechMarks("{\"time\":0,\"type\":\"word\",\"value\":\"hi\"}\n", "w.marks")),
      AllOf(HasSubstr("w.marks:1:"), HasSubstr("no phoneme or viseme marks")));
}

TEST(SpeechMarks, RejectsATruncatedLine) {
  EXPECT_THAT(ErrorOf(ParseSpeechMarks("{\"time\":0,\"type\":\"phoneme\",\"value\":\"a\"}\n"
                                       "{\"time\":80,\"type\":\"phon",
                                       "t.marks")),
              AllOf(HasSubstr("t.marks:2:"), HasSubstr("truncated")));
}

TEST(SpeechMarks, RejectsSecondsNegativeTimesAndDecreasingTimes) {
  EXPECT_THAT(
      ErrorOf(ParseSpeechMarks("{\"time\":0.25,\"type\":\"phoneme\",\"value\":\"a\"}", "s.marks")),
      AllOf(HasSubstr("s.marks:1:"), HasSubstr("seconds given?")));
  EXPECT_THAT(
      ErrorOf(ParseSpeechMarks("{\"time\":-5,\"type\":\"phoneme\",\"value\":\"a\"}", "s.marks")),
      HasSubstr("negative"));
  EXPECT_THAT(ErrorOf(ParseSpeechMarks("{\"time\":80,\"type\":\"phoneme\",\"value\":\"a\"}\n"
                                       "{\"time\":40,\"type\":\"phoneme\",\"value\":\"b\"}\n",
                                       "s.marks")),
              AllOf(HasSubstr("s.marks:2:"), HasSubstr("time order")));
  EXPECT_THAT(ErrorOf(ParseSpeechMarks("{\"time\":\"80\",\"type\":\"phoneme\",\"value\":\"a\"}",
                                       "s.marks")),
              HasSubstr("\"time\" is a string"));
}

TEST(SpeechMarks, RejectsZeroLengthPhonemesUnknownTypesAndBadLastDurations) {
  EXPECT_THAT(ErrorOf(ParseSpeechMarks("{\"time\":0,\"type\":\"phoneme\",\"value\":\"a\"}\n"
                                       "{\"time\":0,\"type\":\"phoneme\",\"value\":\"b\"}\n",
                                       "z.marks")),
              AllOf(HasSubstr("z.marks:2:"), HasSubstr("0 ms")));
  EXPECT_THAT(
      ErrorOf(ParseSpeechMarks("{\"time\":0,\"type\":\"phone\",\"value\":\"a\"}", "z.marks")),
      HasSubstr("unknown speech-mark type \"phone\""));
  SpeechMarkOptions options;
  options.last_phone_ms = -1;
  EXPECT_THAT(ErrorOf(ParseSpeechMarks("{\"time\":0,\"type\":\"phoneme\",\"value\":\"a\"}",
                                       "z.marks", options)),
              HasSubstr("must be positive"));
}

// ---- choosing the reader ----

TEST(PhoneInput, PicksTheReaderByExtension) {
  EXPECT_EQ(PhoneFileFormatFor("a.lab"), PhoneFileFormat::kHtk);
  EXPECT_EQ(PhoneFileFormatFor("a.TextGrid"), PhoneFileFormat::kTextGrid);
  EXPECT_EQ(PhoneFileFormatFor("a.pho"), PhoneFileFormat::kPho);
  EXPECT_EQ(PhoneFileFormatFor("a.json"), PhoneFileFormat::kJson);
  EXPECT_EQ(PhoneFileFormatFor("a.marks"), PhoneFileFormat::kSpeechMarks);
  EXPECT_EQ(PhoneFileFormatFor("a.jsonl"), PhoneFileFormat::kSpeechMarks);
  EXPECT_EQ(PhoneFileFormatFor("a.txt"), PhoneFileFormat::kHtk);
  EXPECT_EQ(PhoneFileFormatFor("A.PHO"), PhoneFileFormat::kPho);
  EXPECT_EQ(PhoneFileFormatFor("a.TEXTGRID"), PhoneFileFormat::kTextGrid);
}

TEST(PhoneInput, ReadsAPhoFileAndMapsItsEspeakSymbols) {
  namespace fs = std::filesystem;
  const fs::path path =
      fs::temp_directory_path() / ("lipcart_phone_input_" + std::to_string(getpid()) + ".pho");
  ASSERT_TRUE(WriteTextFile(path, "_ 100\nh 50\n@ 50\nl 50\noU 100\n_: 100\n").ok());
  PhoneInputOptions options;
  options.phone_map = "espeak";
  const auto r = ReadPhoneInput(path, options);
  fs::remove(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  std::vector<std::string> labels;
  for (const auto& s : *r) labels.push_back(s.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"", "hh", "ax", "l", "ow", "sil"}));
  EXPECT_EQ(r->back().end, 450 * kMs);
}

TEST(PhoneInput, NamesTheMissingFileAndAnUnknownMap) {
  const auto missing = ReadPhoneInput("/nonexistent/x.pho");
  EXPECT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("/nonexistent/x.pho"));
  PhoneInputOptions options;
  options.phone_map = "klingon";
  const auto bad = ReadPhoneInput("/nonexistent/x.pho", options);
  EXPECT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("no built-in phone map 'klingon'"));
}

}  // namespace
}  // namespace lipcart
