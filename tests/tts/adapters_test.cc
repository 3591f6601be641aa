// The espeak-ng and Festival adapters, their timing helpers and the phone mapping.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "lipcart/phone_set.h"
#include "lipcart/tts/phones.h"
#include "lipcart/tts/tts.h"
#include "say_test_util.h"

namespace lipcart::tts {
namespace {

void ExpectContiguousToTheAudioEnd(const TtsResult& r) {
  ASSERT_FALSE(r.phones.empty());
  EXPECT_EQ(r.phones.front().start, 0);
  for (size_t i = 0; i < r.phones.size(); ++i) {
    EXPECT_LT(r.phones[i].start, r.phones[i].end) << i;
    if (i > 0) {
      EXPECT_EQ(r.phones[i].start, r.phones[i - 1].end) << i;
    }
  }
  EXPECT_EQ(r.phones.back().end, r.AudioTicks());
}

bool HasSymbol(const TtsResult& r, const std::string& s) {
  for (const auto& p : r.phones) {
    if (p.symbol == s) return true;
  }
  return false;
}

TEST(EspeakAdapter, ReturnsAudioAndMnemonicsThatEndAtTheAudioEnd) {
  auto r = SynthesizeEspeak(testing::kSentence);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->engine, "espeak");
  EXPECT_EQ(r->sample_rate_hz, 22050);
  EXPECT_GT(r->samples.size(), 22050u);  // over a second of speech
  ExpectContiguousToTheAudioEnd(*r);
  EXPECT_TRUE(HasSymbol(*r, "b"));
  EXPECT_TRUE(HasSymbol(*r, "D"));   // "the"
  EXPECT_TRUE(HasSymbol(*r, "3:"));  // "birch"
}

TEST(EspeakAdapter, GivesTheSamePhonesFromTwoThreadsAtOnce) {
  auto reference = SynthesizeEspeak("Hello world");
  ASSERT_TRUE(reference.ok());
  Result<TtsResult> a = InternalError("unset"), b = InternalError("unset");
  std::thread ta([&] { a = SynthesizeEspeak("Hello world"); });
  std::thread tb([&] { b = SynthesizeEspeak("Hello world"); });
  ta.join();
  tb.join();
  ASSERT_TRUE(a.ok() && b.ok());
  // libespeak-ng carries a little state between calls (the lengths differ by a few samples
  // from call to call even on one thread), so the check is the phone sequence and the length.
  auto symbols = [](const TtsResult& r) {
    std::string s;
    for (const auto& p : r.phones) s += p.symbol + " ";
    return s;
  };
  for (const TtsResult* r : {&a.value(), &b.value()}) {
    EXPECT_EQ(symbols(*r), symbols(*reference));
    EXPECT_NEAR(static_cast<double>(r->samples.size()),
                static_cast<double>(reference->samples.size()), 0.01 * reference->samples.size());
    ExpectContiguousToTheAudioEnd(*r);
  }
}

TEST(EspeakAdapter, RejectsEmptyTextAnUnknownVoiceAndABadRate) {
  EXPECT_EQ(SynthesizeEspeak(" \n").status().code(), StatusCode::kInvalidArgument);
  EspeakOptions voice;
  voice.voice = "zz-nonesuch";
  auto v = SynthesizeEspeak("hello", voice);
  EXPECT_EQ(v.status().code(), StatusCode::kNotFound);
  EXPECT_NE(v.status().message().find("zz-nonesuch"), std::string::npos);
  EspeakOptions rate;
  rate.rate_wpm = 5;
  EXPECT_EQ(SynthesizeEspeak("hello", rate).status().code(), StatusCode::kOutOfRange);
  // After the errors the library still works.
  EXPECT_TRUE(SynthesizeEspeak("hello").ok());
}

TEST(FestivalAdapter, ReturnsAudioAndRadioPhonesThatEndAtTheAudioEnd) {
  auto r = SynthesizeFestival(testing::kSentence);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->engine, "festival");
  EXPECT_EQ(r->sample_rate_hz, 16000);
  ExpectContiguousToTheAudioEnd(*r);
  EXPECT_EQ(r->phones.front().symbol, "pau");
  EXPECT_TRUE(HasSymbol(*r, "b"));
  EXPECT_TRUE(HasSymbol(*r, "m"));
}

TEST(FestivalAdapter, PassesQuotesAndBackslashesAsText) {
  auto r = SynthesizeFestival("Say \"hi\" \\ (now)");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(HasSymbol(*r, "hh"));
}

TEST(FestivalAdapter, NamesAMissingExecutable) {
  FestivalOptions o;
  o.executable = "/nonexistent/festival";
  auto r = SynthesizeFestival("hello", o);
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("/nonexistent/festival"), std::string::npos);
}

TEST(FestivalAdapter, ReportsAnInterpreterThatFailsWithItsStderr) {
  const auto fake = testing::FreshDir("fake-festival") / "festival";
  std::ofstream(fake) << "#!/bin/sh\necho 'SIOD ERROR: unbound variable' >&2\nexit 4\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  FestivalOptions o;
  o.executable = fake.string();
  auto r = SynthesizeFestival("hello", o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("exited with status 4"), std::string::npos)
      << r.status().message();
  EXPECT_NE(r.status().message().find("unbound variable"), std::string::npos);
}

TEST(FestivalAdapter, ReportsAnUnknownVoiceAndAVoiceThatIsNotAName) {
  FestivalOptions o;
  o.voice = "no_such_voice";
  auto r = SynthesizeFestival("hello", o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("unbound variable : voice_no_such_voice"), std::string::npos)
      << r.status().message();
  o.voice = "kal_diphone) (system \"true\"";
  EXPECT_EQ(SynthesizeFestival("hello", o).status().code(), StatusCode::kInvalidArgument);
}

TEST(SymbolsFromOnsets, TilesFromZeroToTheEndAndDropsZeroLengthPhones) {
  auto s = SymbolsFromOnsets({{"h", 100}, {"x", 300}, {"@", 300}, {"l", 500}}, 900, "t");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->size(), 4u);       // "" h @ l: x lasted 0 ticks
  EXPECT_EQ((*s)[0].symbol, "");  // leading silence
  EXPECT_EQ((*s)[0].end, 100);
  EXPECT_EQ((*s)[1].symbol, "h");
  EXPECT_EQ((*s)[2].symbol, "@");
  EXPECT_EQ((*s)[2].start, 300);
  EXPECT_EQ((*s)[2].end, 500);
  EXPECT_EQ((*s)[3].symbol, "l");
  EXPECT_EQ((*s)[3].end, 900);
}

TEST(SymbolsFromOnsets, RejectsDecreasingOnsetsAndNoPhones) {
  EXPECT_FALSE(SymbolsFromOnsets({}, 10, "t").ok());
  auto r = SymbolsFromOnsets({{"a", 100}, {"b", 50}}, 200, "t");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("phone 2 ('b') starts before phone 1"), std::string::npos)
      << r.status().message();
}

TEST(FitPhonesToAudio, StretchesTheLastPhoneOrCutsPhonesPastTheEnd) {
  std::vector<TimedSymbol> p = {{"a", 0, 10}, {"b", 10, 20}, {"c", 20, 30}};
  ASSERT_TRUE(FitPhonesToAudio(35, &p).ok());
  EXPECT_EQ(p.back().end, 35);
  ASSERT_TRUE(FitPhonesToAudio(20, &p).ok());
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.back().end, 20);
  EXPECT_FALSE(FitPhonesToAudio(0, &p).ok());
}

TEST(MapToModelPhones, MapsEspeakPausesToSilenceAndNamesAnUnmappableSymbol) {
  TtsResult r;
  r.engine = "espeak";
  r.phones = {{"", 0, 10}, {"b", 10, 20}, {"3:", 20, 30}, {"_:", 30, 40}};
  auto m = MapToModelPhones(r, DefaultEnglishPhoneSet());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->size(), 4u);
  EXPECT_EQ((*m)[0].label, "sil");
  EXPECT_EQ((*m)[1].label, "b");
  EXPECT_EQ((*m)[2].label, "er");
  EXPECT_EQ((*m)[3].label, "sil");
  r.phones.push_back({"_", 40, 41});  // a second pause joins the first
  auto joined = MapToModelPhones(r, DefaultEnglishPhoneSet());
  ASSERT_TRUE(joined.ok());
  ASSERT_EQ(joined->size(), 4u);
  EXPECT_EQ(joined->back().start, 30);
  EXPECT_EQ(joined->back().end, 41);
  r.phones.back() = {"Q~", 40, 50};
  auto bad = MapToModelPhones(r, DefaultEnglishPhoneSet());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'Q~'"), std::string::npos) << bad.status().message();
  EXPECT_NE(bad.status().message().find("espeak phones:5"), std::string::npos)
      << bad.status().message();
}

TEST(MapToModelPhones, MapsFestivalRadioPhonesAndPau) {
  TtsResult r;
  r.engine = "festival";
  r.phones = {{"pau", 0, 10}, {"hh", 10, 20}, {"ax", 20, 30}, {"brth", 30, 40}};
  auto m = MapToModelPhones(r, DefaultEnglishPhoneSet());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ((*m)[0].label, "sil");
  EXPECT_EQ((*m)[1].label, "hh");
  EXPECT_EQ((*m)[3].label, "sil");
}

}  // namespace
}  // namespace lipcart::tts
