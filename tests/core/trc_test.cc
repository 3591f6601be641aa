#include "lipcart/trc.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/labels.h"

namespace lipcart {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// Header of a 2-marker TRC in the layout OpenSim writes; data rows start on line 7.
std::string Header(const std::string& frames = "2", const std::string& markers = "2",
                   const std::string& units = "mm", const std::string& rate = "100.00") {
  return "PathFileType\t4\t(X/Y/Z)\ta.trc\n"
         "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
         "OrigNumFrames\n" +
         rate + "\t" + rate + "\t" + frames + "\t" + markers + "\t" + units + "\t" + rate +
         "\t1\t" + frames +
         "\n"
         "Frame#\tTime\tUL\t\t\tLL\t\t\n"
         "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
         "\n";
}

const char kRows[] =
    "1\t0.000000\t0.000000\t4.945648\t8.144984\t1.5\t-18.457891\t10.492417\n"
    "2\t0.010000\t0.100000\t5.000000\t8.000000\t1.25\t-18.0\t10.0\n";

std::string ErrorOf(std::string_view text) {
  const Result<MarkerTrack> r = ParseTrc(text, "a.trc");
  EXPECT_FALSE(r.ok());
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  return r.status().message();
}

MarkerTrack MakeTrack(int frames, int markers, double rate_hz) {
  MarkerTrack t;
  for (int m = 0; m < markers; ++m) {
    t.marker_names.push_back(std::string("M").append(std::to_string(m)));
  }
  t.rate_hz = rate_hz;
  t.positions.resize(frames, 3 * markers);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < 3 * markers; ++c) {
      t.positions(f, c) = std::sin(0.01 * f + c) * 40.0 + 0.001 * c;
    }
  }
  return t;
}

TEST(TrcParser, ReadsNamesRateAndSamplesOfTheOpenSimLayout) {
  const Result<MarkerTrack> r = ParseTrc(Header() + kRows, "a.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->marker_names, (std::vector<std::string>{"UL", "LL"}));
  EXPECT_DOUBLE_EQ(r->rate_hz, 100.0);
  ASSERT_EQ(r->num_frames(), 2);
  ASSERT_EQ(r->positions.cols(), 6);
  EXPECT_DOUBLE_EQ(r->positions(0, 1), 4.945648);
  EXPECT_DOUBLE_EQ(r->positions(0, 3), 1.5);
  EXPECT_DOUBLE_EQ(r->positions(1, 4), -18.0);
  EXPECT_EQ(r->FindMarker("LL"), 1);
  EXPECT_EQ(r->FindMarker("JAW"), -1);
}

TEST(TrcParser, ConvertsCentimetresAndMetresToMillimetres) {
  const Result<MarkerTrack> cm = ParseTrc(Header("2", "2", "cm") + kRows, "a.trc");
  const Result<MarkerTrack> m = ParseTrc(Header("2", "2", "m") + kRows, "a.trc");
  ASSERT_TRUE(cm.ok()) << cm.status().ToString();
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_DOUBLE_EQ(cm->positions(0, 3), 15.0);
  EXPECT_DOUBLE_EQ(m->positions(0, 3), 1500.0);
}

TEST(TrcParser, RejectsUnknownUnitsNamingTheUnit) {
  EXPECT_EQ(ErrorOf(Header("2", "2", "inch") + kRows),
            "a.trc:3: unsupported Units 'inch' (expected mm, cm or m)");
}

TEST(TrcParser, AcceptsWindowsLineEndings) {
  std::string text = Header() + kRows;
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Result<MarkerTrack> r = ParseTrc(crlf, "a.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->marker_names, (std::vector<std::string>{"UL", "LL"}));
  EXPECT_DOUBLE_EQ(r->positions(1, 5), 10.0);
}

TEST(TrcParser, AcceptsRunsOfSpacesAndTabsBetweenDataFields) {
  const std::string rows =
      "1   0.0 \t 0  1  2\t\t3 4 5   \n"
      "2\t0.01\t+6\t7\t8\t9\t10\t11e0\n";
  const Result<MarkerTrack> r = ParseTrc(Header() + rows, "a.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->positions(0, 5), 5.0);
  EXPECT_DOUBLE_EQ(r->positions(1, 0), 6.0);
  EXPECT_DOUBLE_EQ(r->positions(1, 5), 11.0);
}

TEST(TrcParser, UsesDataRateAndToleratesRoundedTimeColumn) {
  const std::string rows =
      "1\t0.0000001\t0\t1\t2\t3\t4\t5\n"
      "2\t0.0169\t0\t1\t2\t3\t4\t5\n";
  const Result<MarkerTrack> r = ParseTrc(Header("2", "2", "mm", "59.94") + rows, "a.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->rate_hz, 59.94);
}

TEST(TrcParser, RejectsNonNumericTimeNamingFileAndLine) {
  const std::string rows = "1\t0.0\t0\t1\t2\t3\t4\t5\n2\tsoon\t0\t1\t2\t3\t4\t5\n";
  EXPECT_EQ(ErrorOf(Header() + rows), "a.trc:8: Time 'soon' is not a finite number");
}

TEST(TrcParser, ReadsNanAsAMissingSample) {
  const std::string rows = "1\t0.0\t0\t1\t2\t3\t4\t5\n2\t0.01\t0\t1\t2\t3\tNaN\t5\n";
  const Result<MarkerTrack> t = ParseTrc(Header() + rows, "a.trc");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_TRUE(std::isnan(t->positions(1, 4)));
  EXPECT_EQ(t->positions(1, 5), 5.0);
}

// Motion-capture exporters leave a marker's fields empty in frames where it was not seen.
TEST(TrcParser, ReadsEmptyTabSeparatedFieldsAsMissingSamples) {
  const std::string rows = "1\t0.0\t\t\t\t3\t4\t5\n2\t0.01\t0\t1\t2\t3\t4\t5\t\n";
  const Result<MarkerTrack> t = ParseTrc(Header() + rows, "a.trc");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isnan(t->positions(0, c))) << c;
  EXPECT_EQ(t->positions(0, 3), 3.0);
  EXPECT_EQ(t->positions(1, 2), 2.0);  // a trailing tab is not a column
}

TEST(TrcParser, StillRejectsAMalformedNumberInATabSeparatedRowWithMissingFields) {
  const std::string rows = "1\t0.0\t\t\t\t3\t4x\t5\n2\t0.01\t0\t1\t2\t3\t4\t5\n";
  EXPECT_EQ(ErrorOf(Header() + rows), "a.trc:7: marker LL y: '4x' is not a number");
}

TEST(TrcParser, RejectsInfiniteSampleNamingFileAndLine) {
  const std::string rows = "1\t0.0\t0\t1\t-inf\t3\t4\t5\n2\t0.01\t0\t1\t2\t3\t4\t5\n";
  EXPECT_EQ(ErrorOf(Header() + rows), "a.trc:7: marker UL z is infinite");
}

TEST(TrcParser, RejectsUnparseableNumberNamingFileLineAndMarker) {
  const std::string rows = "1\t0.0\t0\t1\t2\t3\t4\t5\n2\t0.01\t0\t1\t2\t3,5\t4\t5\n";
  EXPECT_EQ(ErrorOf(Header() + rows), "a.trc:8: marker LL x: '3,5' is not a number");
}

TEST(TrcParser, RejectsMissingValueInASpaceSeparatedRowAsAColumnCountError) {
  const std::string rows = "1 0.0 0 1 2 3  5\n2\t0.01\t0\t1\t2\t3\t4\t5\n";
  EXPECT_EQ(ErrorOf(Header() + rows),
            "a.trc:7: expected 8 columns (Frame#, Time and 3 x 2 markers), found 7");
}

TEST(TrcParser, RejectsExtraColumnNamingFileAndLine) {
  const std::string rows = "1\t0.0\t0\t1\t2\t3\t4\t5\n2\t0.01\t0\t1\t2\t3\t4\t5\t6\n";
  EXPECT_EQ(ErrorOf(Header() + rows),
            "a.trc:8: expected 8 columns (Frame#, Time and 3 x 2 markers), found 9");
}

TEST(TrcParser, RejectsNonIntegerFrameNumber) {
  const std::string rows = "1\t0.0\t0\t1\t2\t3\t4\t5\nx2\t0.01\t0\t1\t2\t3\t4\t5\n";
  EXPECT_EQ(ErrorOf(Header() + rows), "a.trc:8: Frame# 'x2' is not an integer");
}

TEST(TrcParser, RejectsDuplicateMarkerNames) {
  std::string text = Header() + kRows;
  text.replace(text.find("LL\t"), 2, "UL");
  EXPECT_EQ(ErrorOf(text), "a.trc:4: duplicate marker name 'UL'");
}

TEST(TrcParser, RejectsEmptyAndBlankFiles) {
  EXPECT_EQ(ErrorOf(""), "a.trc:1: empty file");
  EXPECT_EQ(ErrorOf(" \r\n\n\t\n"), "a.trc:1: empty file");
}

TEST(TrcParser, RejectsMissingHeaderLinesNamingTheMissingLine) {
  const std::string header = Header();
  // Keep only the first three lines.
  size_t cut = 0;
  for (int i = 0; i < 3; ++i) cut = header.find('\n', cut) + 1;
  EXPECT_EQ(ErrorOf(header.substr(0, cut)),
            "a.trc:4: missing marker-name line (Frame# Time ...); file ends early");
  EXPECT_THAT(ErrorOf("PathFileType\t4\t(X/Y/Z)\ta.trc\n"),
              StartsWith("a.trc:2: missing header key line"));
}

TEST(TrcParser, RejectsFileThatIsNotATrc) {
  EXPECT_EQ(ErrorOf("hello\n1\n2\n3\n4\n5\n"),
            "a.trc:1: not a TRC file: the first line must start with PathFileType");
  std::string v3 = Header() + kRows;
  v3.replace(v3.find("\t4\t"), 3, "\t3\t");
  EXPECT_EQ(ErrorOf(v3), "a.trc:1: unsupported PathFileType (expected 4)");
}

TEST(TrcParser, RejectsMissingHeaderField) {
  std::string text = Header() + kRows;
  text.replace(text.find("Units"), 5, "Unitz");
  EXPECT_EQ(ErrorOf(text), "a.trc:2: header has no Units field");
}

TEST(TrcParser, RejectsHeaderValueLineShorterThanKeyLine) {
  std::string text = Header() + kRows;
  text.replace(text.find("\t1\t2\n"), 5, "\t1\n");
  EXPECT_EQ(ErrorOf(text), "a.trc:3: expected 8 header values under the keys of line 2, found 7");
}

TEST(TrcParser, RejectsZeroFrames) {
  EXPECT_EQ(ErrorOf(Header("0")), "a.trc:3: NumFrames is 0; the track has no frames");
}

TEST(TrcParser, RejectsNonIntegerNumFrames) {
  EXPECT_EQ(ErrorOf(Header("2.5") + kRows),
            "a.trc:3: NumFrames '2.5' is not a non-negative integer");
}

TEST(TrcParser, RejectsNonPositiveOrNonNumericRate) {
  EXPECT_EQ(ErrorOf(Header("2", "2", "mm", "0") + kRows),
            "a.trc:3: DataRate '0' is not a positive number");
  EXPECT_EQ(ErrorOf(Header("2", "2", "mm", "-100") + kRows),
            "a.trc:3: DataRate '-100' is not a positive number");
  EXPECT_EQ(ErrorOf(Header("2", "2", "mm", "fast") + kRows),
            "a.trc:3: DataRate 'fast' is not a positive number");
}

TEST(TrcParser, RejectsNumFramesLargerThanTheData) {
  EXPECT_EQ(ErrorOf(Header("3") + kRows),
            "a.trc:3: header NumFrames is 3 but the file has 2 data rows");
}

TEST(TrcParser, RejectsAbsurdNumFramesWithoutAllocatingForIt) {
  EXPECT_EQ(ErrorOf(Header("999999999999") + kRows),
            "a.trc:3: header NumFrames is 999999999999 but the file has 2 data rows");
}

TEST(TrcParser, RejectsMoreDataRowsThanNumFrames) {
  EXPECT_EQ(ErrorOf(Header("1") + kRows),
            "a.trc:8: more data rows than the header's NumFrames (1)");
}

TEST(TrcParser, RejectsNumMarkersDisagreeingWithTheNames) {
  EXPECT_EQ(ErrorOf(Header("2", "3") + kRows),
            "a.trc:4: header NumMarkers is 3 but this line names 2 markers");
  EXPECT_EQ(ErrorOf(Header("2", "0") + kRows), "a.trc:3: NumMarkers '0' is not a positive integer");
}

TEST(TrcParser, RejectsAxisLineWithWrongLabelCount) {
  std::string text = Header() + kRows;
  text.replace(text.find("\tZ2"), 3, "");
  EXPECT_EQ(ErrorOf(text), "a.trc:5: expected 6 axis labels (X1 Y1 Z1 ...), found 5");
}

TEST(TrcParser, ReadsAnyNumberOfMarkersAtAnyRate) {
  const MarkerTrack in = MakeTrack(7, 58, 59.94005994);
  const Result<MarkerTrack> r = ParseTrc(FormatTrc(in, "big.trc"), "big.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->num_markers(), 58);
  EXPECT_EQ(r->num_frames(), 7);
  EXPECT_EQ(r->marker_names[57], "M57");
  EXPECT_DOUBLE_EQ(r->rate_hz, 59.94005994);
}

TEST(TrcParser, LoadsThirtyMinutesOf58MarkersAt60Hz) {
  const MarkerTrack in = MakeTrack(30 * 60 * 60, 58, 60.0);
  const Result<MarkerTrack> r = ParseTrc(FormatTrc(in, "long.trc"), "long.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->num_frames(), 108000);
  EXPECT_NEAR(r->positions(107999, 173), in.positions(107999, 173), 1e-6);
}

TEST(FormatTrc, WritesTheOpenSimLayoutExactly) {
  MarkerTrack t;
  t.marker_names = {"UL", "LL"};
  t.rate_hz = 500;
  t.positions.resize(2, 6);
  t.positions << 0, 4.945648, 8.144984, -0.0, -18.4578914, 10.5, 1, 2, 3, 4, 5, -1e-9;
  EXPECT_EQ(FormatTrc(t, "fsew0_001.trc"),
            "PathFileType\t4\t(X/Y/Z)\tfsew0_001.trc\n"
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
            "OrigDataStartFrame\tOrigNumFrames\n"
            "500.000000\t500.000000\t2\t2\tmm\t500.000000\t1\t2\n"
            "Frame#\tTime\tUL\t\t\tLL\t\t\n"
            "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
            "\n"
            "1\t0.000000\t0.000000\t4.945648\t8.144984\t0.000000\t-18.457891\t10.500000\n"
            "2\t0.002000\t1.000000\t2.000000\t3.000000\t4.000000\t5.000000\t0.000000\n");
}

TEST(FormatTrc, RoundTripsThroughParseWithinOneMicrometre) {
  const MarkerTrack in = MakeTrack(50, 5, 100.0);
  const Result<MarkerTrack> r = ParseTrc(FormatTrc(in, "x.trc"), "x.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->marker_names, in.marker_names);
  EXPECT_DOUBLE_EQ(r->rate_hz, 100.0);
  ASSERT_EQ(r->positions.rows(), 50);
  EXPECT_LE((r->positions - in.positions).cwiseAbs().maxCoeff(), 0.5e-6 + 1e-12);
}

TEST(FormatTrc, KeepsAnNtscRateExactThroughARoundTrip) {
  const double ntsc = 60000.0 / 1001.0;
  const MarkerTrack in = MakeTrack(3, 1, ntsc);
  const std::string text = FormatTrc(in, "x.trc");
  EXPECT_NE(text.find("\n59.94005994005994\t59.94005994005994\t3\t1\tmm\t"), std::string::npos)
      << text;
  const Result<MarkerTrack> r = ParseTrc(text, "x.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->rate_hz, ntsc);
  EXPECT_NE(text.find("\n2\t0.016683\t"), std::string::npos);  // Time = 1 / 59.94
}

TEST(FormatTrc, IsByteIdenticalForTheSameInput) {
  const MarkerTrack in = MakeTrack(20, 3, 59.94);
  EXPECT_EQ(FormatTrc(in, "a.trc"), FormatTrc(in, "a.trc"));
  EXPECT_EQ(FormatMarkerCsv(in), FormatMarkerCsv(in));
}

TEST(FormatMarkerCsv, WritesTimeAndOneColumnPerAxis) {
  MarkerTrack t;
  t.marker_names = {"UL", "LL"};
  t.rate_hz = 60000.0 / 1001.0;
  t.positions.resize(2, 6);
  t.positions << 1, 2, 3, 4, 5, 6, 0.1234564, -7, 8.5, 9, 10, 11;
  EXPECT_EQ(FormatMarkerCsv(t),
            "time,UL_x,UL_y,UL_z,LL_x,LL_y,LL_z\n"
            "0.000000000,1.000000,2.000000,3.000000,4.000000,5.000000,6.000000\n"
            "0.016683333,0.123456,-7.000000,8.500000,9.000000,10.000000,11.000000\n");
}

TEST(TrcFiles, WriteThenReadRoundTripsAndNamesTheFileOnLineOne) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "trc_test";
  std::filesystem::create_directories(dir);
  const MarkerTrack in = MakeTrack(10, 2, 120.0);
  ASSERT_TRUE(WriteTrcFile(in, dir / "take1.trc").ok());
  const Result<std::string> text = ReadTextFile(dir / "take1.trc");
  ASSERT_TRUE(text.ok());
  EXPECT_THAT(*text, StartsWith("PathFileType\t4\t(X/Y/Z)\ttake1.trc\n"));
  const Result<MarkerTrack> r = ReadTrcFile(dir / "take1.trc");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_LE((r->positions - in.positions).cwiseAbs().maxCoeff(), 1e-6);

  ASSERT_TRUE(WriteMarkerCsvFile(in, dir / "take1.csv").ok());
  const Result<std::string> csv = ReadTextFile(dir / "take1.csv");
  ASSERT_TRUE(csv.ok());
  EXPECT_EQ(*csv, FormatMarkerCsv(in));
  std::filesystem::remove_all(dir);
}

TEST(TrcFiles, ParseErrorsNameThePathOfTheFile) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "trc_test_bad.trc";
  ASSERT_TRUE(WriteTextFile(path, Header("5") + kRows).ok());
  const Result<MarkerTrack> r = ReadTrcFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            path.string() + ":3: header NumFrames is 5 but the file has 2 data rows");
  std::filesystem::remove(path);
}

TEST(TrcFiles, MissingFileIsAnIoErrorNamingThePath) {
  const Result<MarkerTrack> r = ReadTrcFile("/nonexistent/dir/none.trc");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  EXPECT_THAT(r.status().message(), HasSubstr("/nonexistent/dir/none.trc"));
  const Status w = WriteTrcFile(MakeTrack(1, 1, 100), "/nonexistent/dir/out.trc");
  EXPECT_EQ(w.code(), StatusCode::kIoError);
  EXPECT_THAT(w.message(), HasSubstr("/nonexistent/dir/out.trc"));
}

}  // namespace
}  // namespace lipcart
