#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/labels.h"

namespace lipcart {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(std::string_view text) {
  const Result<std::vector<LabelSegment>> r = ParseHtkLabels(text, "a.lab");
  EXPECT_FALSE(r.ok());
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  return r.status().message();
}

TEST(HtkLabels, ParsesStartEndLabelWithLineNumbers) {
  const Result<std::vector<LabelSegment>> r =
      ParseHtkLabels("0 3500000 sil\n3500000 4200000 dh\n4200000 5000000 ih\n", "a.lab");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].start, 0);
  EXPECT_EQ((*r)[0].end, 3500000);
  EXPECT_EQ((*r)[0].label, "sil");
  EXPECT_EQ((*r)[0].line, 1);
  EXPECT_EQ((*r)[1].label, "dh");
  EXPECT_EQ((*r)[2].start, 4200000);
  EXPECT_EQ((*r)[2].end, 5000000);
  EXPECT_EQ((*r)[2].line, 3);
}

TEST(HtkLabels, IgnoresScoresCommentsBlankLinesAndCarriageReturns) {
  const std::string text =
      "# aligned by hand\r\n"
      "\r\n"
      "0 100 sil -12.5 extra\r\n"
      "   # indented comment\n"
      "100\t250\tb   # trailing comment\n"
      "\t\n"
      "250 300 #\n";  // MRPA writes silence as '#': a label, not a comment
  const Result<std::vector<LabelSegment>> r = ParseHtkLabels(text, "a.lab");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].label, "sil");
  EXPECT_EQ((*r)[0].line, 3);
  EXPECT_EQ((*r)[1].label, "b");
  EXPECT_EQ((*r)[1].start, 100);
  EXPECT_EQ((*r)[1].end, 250);
  EXPECT_EQ((*r)[1].line, 5);
  EXPECT_EQ((*r)[2].label, "#");
}

TEST(HtkLabels, AllowsTheFirstSegmentToStartAfterZero) {
  const Result<std::vector<LabelSegment>> r = ParseHtkLabels("500 900 a\n900 1000 b\n", "a.lab");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->front().start, 500);
}

TEST(HtkLabels, KeepsUtf8Labels) {
  const Result<std::vector<LabelSegment>> r = ParseHtkLabels("0 10 \xCA\x83\n", "a.lab");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->front().label, "\xCA\x83");
}

TEST(HtkLabels, RejectsLinesWithFewerThanThreeColumns) {
  EXPECT_EQ(ErrorOf("0 100 sil\n100 200\n"), "a.lab:2: expected 'start end label', found 2 fields");
  EXPECT_EQ(ErrorOf("sil\n"), "a.lab:1: expected 'start end label', found 1 field");
}

TEST(HtkLabels, RejectsNonIntegerTimes) {
  EXPECT_EQ(ErrorOf("0 100 a\n100 2.5e2 b\n"),
            "a.lab:2: end time '2.5e2' is not an integer number of 100 ns units");
  EXPECT_EQ(ErrorOf("zero 100 a\n"),
            "a.lab:1: start time 'zero' is not an integer number of 100 ns units");
  EXPECT_EQ(ErrorOf("0 99999999999999999999 a\n"),
            "a.lab:1: end time '99999999999999999999' is not an integer number of 100 ns units");
}

TEST(HtkLabels, RejectsNegativeTimes) {
  EXPECT_EQ(ErrorOf("-100 100 a\n"), "a.lab:1: start time -100 is negative");
}

TEST(HtkLabels, RejectsEndNotAfterStart) {
  EXPECT_EQ(ErrorOf("0 100 a\n100 100 b\n"), "a.lab:2: segment end 100 is not after its start 100");
  EXPECT_EQ(ErrorOf("300 200 a\n"), "a.lab:1: segment end 200 is not after its start 300");
}

TEST(HtkLabels, RejectsUnsortedSegments) {
  EXPECT_EQ(ErrorOf("100 200 a\n0 100 b\n"),
            "a.lab:2: segments are not sorted: this one starts at 0, before the previous "
            "segment (line 1) starts at 100");
}

TEST(HtkLabels, RejectsOverlappingSegments) {
  EXPECT_EQ(ErrorOf("0 200 a\n# x\n150 300 b\n"),
            "a.lab:3: segment starting at 150 overlaps the previous segment (line 1), which "
            "ends at 200");
}

TEST(HtkLabels, RejectsGapsBetweenSegments) {
  EXPECT_EQ(ErrorOf("0 200 a\n250 300 b\n"),
            "a.lab:2: gap between the previous segment's end 200 (line 1) and this segment's "
            "start 250; segments must be contiguous");
}

TEST(HtkLabels, RejectsFilesWithoutSegments) {
  EXPECT_EQ(ErrorOf(""), "a.lab:1: no label segments (empty label file)");
  EXPECT_EQ(ErrorOf("# only\n\n# comments\n"), "a.lab:3: no label segments (empty label file)");
}

TEST(HtkLabels, FormatWritesOneSegmentPerLineAndRoundTrips) {
  const std::vector<LabelSegment> in = {{0, 3500000, "sil", 0}, {3500000, 4200000, "dh", 0}};
  const std::string text = FormatHtkLabels(in);
  EXPECT_EQ(text, "0 3500000 sil\n3500000 4200000 dh\n");
  const Result<std::vector<LabelSegment>> r = ParseHtkLabels(text, "x.lab");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ((*r)[i].start, in[i].start);
    EXPECT_EQ((*r)[i].end, in[i].end);
    EXPECT_EQ((*r)[i].label, in[i].label);
  }
}

TEST(HtkLabels, ReadFileNamesThePathInErrors) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "htk_bad.lab";
  ASSERT_TRUE(WriteTextFile(path, "0 10 a\n20 30 b\n").ok());
  const Result<std::vector<LabelSegment>> r = ReadHtkLabelFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind(path.string() + ":2: gap", 0), 0u) << r.status().message();
  std::filesystem::remove(path);

  const Result<std::vector<LabelSegment>> missing = ReadHtkLabelFile("/nonexistent/x.lab");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kIoError);
  EXPECT_THAT(missing.status().message(), HasSubstr("/nonexistent/x.lab"));
}

TEST(TextFile, ReadsBackExactlyWhatWasWrittenIncludingNulBytes) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "text_rt.bin";
  const std::string data("a\0b\r\n\xFF", 6);
  ASSERT_TRUE(WriteTextFile(path, data).ok());
  const Result<std::string> r = ReadTextFile(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(*r, data);
  std::filesystem::remove(path);
}

TEST(TextFile, ReadingADirectoryIsAnIoError) {
  const Result<std::string> r = ReadTextFile(::testing::TempDir());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  EXPECT_THAT(r.status().message(), HasSubstr("is a directory"));
}

}  // namespace
}  // namespace lipcart
