// The phone-map tables in models/phonemaps/: each maps a known sentence to the model's
// phones, every target is a phone of the default set, and the timing rules hold.
#include "lipcart/phone_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/phone_set.h"

namespace lipcart {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Symbols 50 ms each, lines 1..n, mapped by `map`; the labels of the result.
std::vector<std::string> MapSymbols(const PhoneMap& map, const std::vector<std::string>& symbols,
                                    std::vector<LabelSegment>* out = nullptr) {
  std::vector<LabelSegment> segs;
  for (size_t i = 0; i < symbols.size(); ++i) {
    segs.push_back({static_cast<Ticks>(i) * 500'000, static_cast<Ticks>(i + 1) * 500'000,
                    symbols[i], static_cast<int>(i + 1)});
  }
  const auto r = map.Apply(segs, "in.lab");
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (!r.ok()) return {};
  std::vector<std::string> labels;
  for (const auto& s : *r) labels.push_back(s.label);
  if (out) *out = *r;
  return labels;
}

PhoneMap Builtin(const char* name) {
  auto m = PhoneMap::Builtin(name);
  EXPECT_TRUE(m.ok()) << m.status().ToString();
  return m.ok() ? std::move(m).value() : PhoneMap();
}

using Phones = std::vector<std::string>;

TEST(PhoneMaps, AllFourTablesAreBuiltIn) {
  EXPECT_THAT(PhoneMap::BuiltinNames(),
              ::testing::UnorderedElementsAre("espeak", "festival", "ipa", "timit"));
}

TEST(PhoneMaps, EveryTargetOfEveryTableIsAPhoneOfTheDefaultSet) {
  for (const std::string& name : PhoneMap::BuiltinNames()) {
    const auto map = PhoneMap::Builtin(name);
    ASSERT_TRUE(map.ok()) << map.status().ToString();
    EXPECT_GE(map->entries().size(), 40u) << name;
    for (const auto& [symbol, entry] : map->entries()) {
      for (const std::string& phone : entry.phones) {
        EXPECT_TRUE(DefaultEnglishPhoneSet().Find(phone).has_value())
            << name << " line " << entry.line << ": '" << symbol << "' -> '" << phone << "'";
      }
    }
  }
}

TEST(PhoneMaps, BuiltInTablesMatchTheFilesInTheRepository) {
  for (const std::string& name : PhoneMap::BuiltinNames()) {
    const auto file =
        LoadPhoneMap(std::string(LIPCART_SOURCE_DIR) + "/models/phonemaps/" + name + ".tsv");
    ASSERT_TRUE(file.ok()) << file.status().ToString();
    ASSERT_TRUE(file->has_value());
    EXPECT_EQ((*file)->entries().size(), Builtin(name.c_str()).entries().size()) << name;
  }
}

TEST(EspeakMap, MapsHelloWorld) {
  EXPECT_EQ(MapSymbols(Builtin("espeak"), {"_:", "h", "@", "l", "oU", "w", "3:", "l", "d", "_:"}),
            (Phones{"sil", "hh", "ax", "l", "ow", "w", "er", "l", "d", "sil"}));
}

TEST(EspeakMap, IsCaseSensitiveBecauseEspeakMnemonicsAre) {
  EXPECT_EQ(MapSymbols(Builtin("espeak"), {"I", "i", "D", "d", "S", "s"}),
            (Phones{"ih", "iy", "dh", "d", "sh", "s"}));
}

TEST(EspeakMap, SplitsAnRColouredVowelEvenlyIntoTwoPhones) {
  std::vector<LabelSegment> out;
  // "car": k A@ -> k aa r, the 50 ms A@ as two 25 ms halves.
  EXPECT_EQ(MapSymbols(Builtin("espeak"), {"k", "A@"}, &out), (Phones{"k", "aa", "r"}));
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].start, 500'000);
  EXPECT_EQ(out[1].end, 750'000);
  EXPECT_EQ(out[2].start, 750'000);
  EXPECT_EQ(out[2].end, 1'000'000);
  EXPECT_EQ(out[2].line, 2);
}

TEST(FestivalMap, MapsHelloWorldAndItsPauses) {
  EXPECT_EQ(
      MapSymbols(Builtin("festival"), {"pau", "hh", "ax", "l", "ow", "w", "er", "l", "d", "pau"}),
      (Phones{"sil", "hh", "ax", "l", "ow", "w", "er", "l", "d", "sil"}));
  EXPECT_EQ(MapSymbols(Builtin("festival"), {"HH", "AX"}), (Phones{"hh", "ax"}));
}

TEST(TimitMap, MapsASentenceAndJoinsEachClosureToItsRelease) {
  // "she had your dark suit": h# sh iy hv ae dcl d y er dcl d aa r kcl k s ux q h#
  std::vector<LabelSegment> out;
  EXPECT_EQ(MapSymbols(Builtin("timit"),
                       {"h#", "sh", "iy", "hv", "ae", "dcl", "d", "y", "er", "dcl", "d", "aa", "r",
                        "kcl", "k", "s", "ux", "q", "h#"},
                       &out),
            (Phones{"sil", "sh", "iy", "hv", "ae", "d", "y", "er", "d", "aa", "r", "k", "s", "ux",
                    "hh", "sil"}));
  // The first d spans its closure (segment 6, from 250 ms) and release (segment 7).
  EXPECT_EQ(out[5].start, 5 * 500'000);
  EXPECT_EQ(out[5].end, 7 * 500'000);
  EXPECT_EQ(out[5].line, 7);
}

TEST(TimitMap, KeepsAClosureWithoutItsReleaseAsTheStopAlone) {
  // "tcl ch" joins (an affricate's closure); "kcl t" does not (an unreleased k before t).
  EXPECT_EQ(MapSymbols(Builtin("timit"), {"tcl", "ch", "ax", "kcl", "tcl", "t", "epi", "pau"}),
            (Phones{"ch", "ax", "k", "t", "sil", "sil"}));
}

TEST(TimitMap, CoversAllSixtyOneTimitLabels) {
  const std::vector<std::string> timit = {
      "b",  "d",  "g",  "p",   "t",   "k",    "bcl", "dcl", "gcl", "pcl", "tcl", "kcl", "dx",
      "q",  "jh", "ch", "s",   "sh",  "z",    "zh",  "f",   "th",  "v",   "dh",  "m",   "n",
      "ng", "em", "en", "eng", "nx",  "l",    "r",   "w",   "y",   "hh",  "hv",  "el",  "iy",
      "ih", "eh", "ey", "ae",  "aa",  "aw",   "ay",  "ah",  "ao",  "oy",  "ow",  "uh",  "uw",
      "ux", "er", "ax", "ix",  "axr", "ax-h", "pau", "epi", "h#"};
  ASSERT_EQ(timit.size(), 61u);
  const PhoneMap map = Builtin("timit");
  for (const std::string& label : timit) EXPECT_NE(map.Find(label), nullptr) << label;
  EXPECT_EQ(map.entries().size(), 61u);
}

TEST(IpaMap, MapsHelloWorldWithStressLengthAndDiacriticsStripped) {
  EXPECT_EQ(MapSymbols(Builtin("ipa"), {"h", "ə", "ˈl", "oʊ", "w", "ɝː", "l", "d̚"}),
            (Phones{"hh", "ax", "l", "ow", "w", "er", "l", "d"}));
}

TEST(IpaMap, KeepsSyllabicAndRhoticMarksThatChangeThePhone) {
  EXPECT_EQ(MapSymbols(Builtin("ipa"), {"n̩", "n", "ə˞", "ɚ", "t͡ʃ", "tʰ", "ɑːɹ", "ŋ̩"}),
            (Phones{"en", "n", "axr", "axr", "ch", "t", "aa", "r", "ng"}));
}

TEST(PhoneMap, NamesTheUnknownSymbolTheFileTheLineAndTheTable) {
  std::vector<LabelSegment> segs = {{0, 100, "h", 4}, {100, 200, "Q!", 5}};
  const auto r = Builtin("espeak").Apply(segs, "speech.pho");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), AllOf(HasSubstr("speech.pho:5:"), HasSubstr("'Q!'"),
                                          HasSubstr("models/phonemaps/espeak.tsv")));
}

TEST(PhoneMap, LeavesEmptySilenceLabelsAlone) {
  EXPECT_EQ(MapSymbols(Builtin("ipa"), {"", "a", ""}), (Phones{"", "aa", ""}));
}

TEST(PhoneMap, RejectsMalformedTables) {
  auto error = [](std::string_view text) {
    const auto r = PhoneMap::Parse(text, "x", "x.tsv");
    EXPECT_FALSE(r.ok());
    return r.ok() ? std::string() : r.status().message();
  };
  EXPECT_THAT(error("a\taa\nb\n"), HasSubstr("x.tsv:2: expected 'symbol<TAB>phones"));
  EXPECT_THAT(error("a\taa\na\tae\n"), HasSubstr("x.tsv:2: symbol 'a' already mapped on line 1"));
  EXPECT_THAT(error("a\t \n"), HasSubstr("x.tsv:1: symbol 'a' maps to no phone"));
  EXPECT_THAT(error("#! shout\n"), HasSubstr("x.tsv:1: unknown directive"));
  EXPECT_THAT(error("# nothing\n"), HasSubstr("no entries"));
}

TEST(PhoneMap, ReadsACustomTableFileWithSplitsAndMerges) {
  namespace fs = std::filesystem;
  const fs::path path =
      fs::temp_directory_path() / ("lipcart_polly_visemes_" + std::to_string(::getpid()) + ".tsv");
  ASSERT_TRUE(WriteTextFile(path,
                            "# Polly visemes, roughly\nsil\tsil\np\tp\tp\na\taa\n"
                            "@\tah r\n")
                  .ok());
  const auto map = LoadPhoneMap(path.string());
  fs::remove(path);
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  ASSERT_TRUE(map->has_value());
  EXPECT_EQ((*map)->name(), path.stem().string());
  std::vector<LabelSegment> out;
  // "p" merges into a following "p" (its third column), "@" splits in two.
  EXPECT_EQ(MapSymbols(**map, {"sil", "p", "p", "a", "@"}, &out),
            (Phones{"sil", "p", "aa", "ah", "r"}));
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[1].start, 500'000);
  EXPECT_EQ(out[1].end, 1'500'000);
}

TEST(PhoneMap, NoneMeansNoMapAndAMissingTableFileIsNamed) {
  const auto none = LoadPhoneMap("none");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  const auto missing = LoadPhoneMap("/nonexistent/mine.tsv");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("/nonexistent/mine.tsv"));
}

}  // namespace
}  // namespace lipcart
