#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/labels.h"

namespace lipcart {
namespace {

using ::testing::HasSubstr;

// A long-form TextGrid as Praat writes it: a words tier, then a phones tier (line numbers
// matter to the tests below: the phones intervals' xmin lines are 30, 34 and 38).
const char kLong[] = R"(File type = "ooTextFile"
Object class = "TextGrid"

xmin = 0 
xmax = 0.9 
tiers? <exists> 
size = 3 
item []: 
    item [1]:
        class = "IntervalTier" 
        name = "words" 
        xmin = 0 
        xmax = 0.9 
        intervals: size = 2 
        intervals [1]:
            xmin = 0 
            xmax = 0.3 
            text = "" 
        intervals [2]:
            xmin = 0.3 
            xmax = 0.9 
            text = "say ""hi""" 
    item [2]:
        class = "IntervalTier" 
        name = "phones" 
        xmin = 0 
        xmax = 0.9 
        intervals: size = 3 
        intervals [1]:
            xmin = 0 
            xmax = 0.3 
            text = "" 
        intervals [2]:
            xmin = 0.3 
            xmax = 0.612345678 
            text = "s" 
        intervals [3]:
            xmin = 0.612345678 
            xmax = 0.9 
            text = "ʃeɪ" 
    item [3]:
        class = "TextTier" 
        name = "events" 
        xmin = 0 
        xmax = 0.9 
        points: size = 1 
        points [1]:
            number = 0.5 
            mark = "click" 
)";

// The same grid in Praat's short text form (without the words tier).
const char kShort[] = R"(File type = "ooTextFile"
Object class = "TextGrid"

0
0.9
<exists>
2
"TextTier"
"events"
0
0.9
1
0.5
"click"
"IntervalTier"
"Phonemes"
0
0.9
3
0
0.3
""
0.3
0.612345678
"s"
0.612345678
0.9
"ʃeɪ"
)";

std::string ErrorOf(std::string_view text) {
  const Result<std::vector<LabelSegment>> r = ParseTextGrid(text, "a.TextGrid");
  EXPECT_FALSE(r.ok());
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  return r.status().message();
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

void ExpectPhones(const Result<std::vector<LabelSegment>>& r) {
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].start, 0);
  EXPECT_EQ((*r)[0].end, 3000000);
  EXPECT_EQ((*r)[0].label, "");     // empty intervals are kept; callers treat them as silence
  EXPECT_EQ((*r)[1].end, 6123457);  // 0.612345678 s rounded to the nearest 100 ns
  EXPECT_EQ((*r)[1].label, "s");
  EXPECT_EQ((*r)[2].start, 6123457);
  EXPECT_EQ((*r)[2].end, 9000000);
  EXPECT_EQ((*r)[2].label, "ʃeɪ");
}

TEST(TextGrid, ReadsThePhonesTierOfTheLongForm) {
  const Result<std::vector<LabelSegment>> r = ParseTextGrid(kLong, "a.TextGrid");
  ExpectPhones(r);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ((*r)[0].line, 30);
  EXPECT_EQ((*r)[2].line, 38);
}

TEST(TextGrid, ReadsTheShortFormAndMatchesTierNamesCaseInsensitively) {
  const Result<std::vector<LabelSegment>> r = ParseTextGrid(kShort, "a.TextGrid");
  ExpectPhones(r);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ((*r)[1].line, 23);
}

TEST(TextGrid, AcceptsWindowsLineEndingsAndAUtf8Bom) {
  std::string crlf = "\xEF\xBB\xBF";
  for (const char c : std::string(kLong))
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ExpectPhones(ParseTextGrid(crlf, "a.TextGrid"));
}

TEST(TextGrid, UnescapesDoubledQuotesInTheOnlyIntervalTier) {
  // Without a phones tier, the single interval tier is the phone tier.
  const std::string grid = std::string(kLong).substr(0, std::string(kLong).find("    item [2]:"));
  const Result<std::vector<LabelSegment>> r =
      ParseTextGrid(Replace(grid, "size = 3 ", "size = 1 "), "a.TextGrid");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[1].label, "say \"hi\"");
}

TEST(TextGrid, ConvertsUtf16WithAByteOrderMark) {
  // Encode the short form as UTF-16 little and big endian (all its characters are in the BMP).
  std::u32string code_points;
  const std::string utf8 = kShort;
  for (size_t i = 0; i < utf8.size();) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    const int len = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    char32_t cp = len == 1 ? c : c & (0x7F >> len);
    for (int k = 1; k < len; ++k) cp = cp << 6 | (utf8[i + k] & 0x3F);
    code_points += cp;
    i += len;
  }
  for (const bool big : {false, true}) {
    std::string bytes = big ? "\xFE\xFF" : "\xFF\xFE";
    for (const char32_t cp : code_points) {
      const char hi = static_cast<char>(cp >> 8), lo = static_cast<char>(cp & 0xFF);
      bytes += big ? hi : lo;
      bytes += big ? lo : hi;
    }
    ExpectPhones(ParseTextGrid(bytes, "a.TextGrid"));
  }
}

TEST(TextGrid, RejectsUtf16WithoutAByteOrderMarkWithAClearMessage) {
  const std::string bytes("F\0i\0l\0e\0", 8);
  EXPECT_EQ(ErrorOf(bytes),
            "a.TextGrid:1: UTF-16 TextGrid without a byte-order mark is not supported; save as "
            "UTF-8");
  EXPECT_EQ(ErrorOf(std::string("\xFF\xFE\x00\xD8", 4)),
            "a.TextGrid:1: malformed UTF-16 TextGrid; save it as UTF-8");
}

TEST(TextGrid, RejectsAmbiguousTiersListingTheirNames) {
  const std::string grid = Replace(kLong, "name = \"phones\"", "name = \"syllables\"");
  EXPECT_EQ(ErrorOf(grid),
            "a.TextGrid:7: no phone tier: expected an IntervalTier named phones, phone, phonemes, "
            "segments or phon, or exactly one IntervalTier; found 2 (\"words\", \"syllables\")");
}

TEST(TextGrid, RejectsANonNumberWhereATimeBelongsNamingTheLine) {
  EXPECT_EQ(ErrorOf(Replace(kLong, "xmax = 0.612345678", "xmax = soon")),
            "a.TextGrid:35: expected tier 2 interval 2 xmax (a number), found soon");
  EXPECT_EQ(ErrorOf(Replace(kShort, "\n0.612345678\n\"s\"", "\nsoon\n\"s\"")),
            "a.TextGrid:24: expected tier 2 interval 2 xmax (a number), found soon");
}

TEST(TextGrid, RejectsATruncatedFile) {
  const std::string s = kLong;
  EXPECT_EQ(ErrorOf(s.substr(0, s.find("        intervals [3]:"))),
            "a.TextGrid:36: file ends where tier 2 interval 3 xmin was expected");
}

TEST(TextGrid, RejectsGapsOverlapsAndEmptyIntervalsNamingTheLine) {
  EXPECT_EQ(ErrorOf(Replace(kLong, "xmin = 0.612345678", "xmin = 0.7")),
            "a.TextGrid:38: gap before the interval starting at 0.7 s: the previous one (line "
            "34) ends at 0.6123457 s; intervals must be contiguous");
  EXPECT_EQ(ErrorOf(Replace(kLong, "xmin = 0.612345678", "xmin = 0.5")),
            "a.TextGrid:38: interval starting at 0.5 s overlaps the previous one (line 34)");
  EXPECT_EQ(ErrorOf(Replace(Replace(kLong, "xmax = 0.612345678", "xmax = 0.3"),
                            "xmin = 0.612345678", "xmin = 0.3")),
            "a.TextGrid:34: interval xmax 0.3 s is not after its xmin 0.3 s");
}

TEST(TextGrid, RejectsFilesThatAreNotTextGrids) {
  EXPECT_EQ(ErrorOf(""), "a.TextGrid:1: empty file");
  EXPECT_EQ(ErrorOf("hello\n"),
            "a.TextGrid:1: not a Praat text file: expected File type = \"ooTextFile\"");
  EXPECT_EQ(ErrorOf("File type = \"ooTextFile\"\nObject class = \"Sound\"\n"),
            "a.TextGrid:2: Object class is \"Sound\", expected \"TextGrid\"");
  EXPECT_EQ(ErrorOf("ooBinaryFile\x08TextGrid"),
            "a.TextGrid:1: binary TextGrid not supported; save it as a text file");
}

TEST(TextGrid, RejectsAnUnterminatedString) {
  EXPECT_EQ(ErrorOf(Replace(kLong, "mark = \"click\" ", "mark = \"click ")),
            "a.TextGrid:49: unterminated string");
}

TEST(TextGrid, RejectsAPhoneTierWithoutIntervals) {
  const std::string s = kShort;
  const std::string grid =
      s.substr(0, s.find("\"IntervalTier\"")) + "\"IntervalTier\"\n\"phones\"\n0\n0.9\n0\n";
  EXPECT_EQ(ErrorOf(grid), "a.TextGrid:16: phone tier \"phones\" has no intervals");
}

TEST(TextGrid, ReadFileNamesThePathInErrors) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "bad.TextGrid";
  ASSERT_TRUE(WriteTextFile(path, Replace(kLong, "xmin = 0.612345678", "xmin = 0.7")).ok());
  const Result<std::vector<LabelSegment>> r = ReadTextGridFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind(path.string() + ":38: gap", 0), 0u) << r.status().message();
  std::filesystem::remove(path);
  const Result<std::vector<LabelSegment>> missing = ReadTextGridFile("/nonexistent/a.TextGrid");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kIoError);
  EXPECT_THAT(missing.status().message(), HasSubstr("/nonexistent/a.TextGrid"));
}

}  // namespace
}  // namespace lipcart
