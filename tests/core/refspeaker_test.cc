#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/phone_set.h"
#include "lipcart/refspeaker/reference_speaker.h"
#include "lipcart/trc.h"

namespace lipcart::refspeaker {
namespace {

using ::testing::HasSubstr;

// "sil t uw sil" with durations in ms -> contiguous labels from 0.
std::vector<LabelSegment> Phones(const std::string& names, const std::vector<int>& ms) {
  std::istringstream in(names);
  std::vector<LabelSegment> out;
  std::string name;
  Ticks t = 0;
  for (size_t i = 0; in >> name; ++i) {
    const Ticks d = static_cast<Ticks>(ms.at(i)) * (kTicksPerSecond / 1000);
    out.push_back({t, t + d, name, static_cast<int>(i) + 1});
    t += d;
  }
  return out;
}

int Marker(const std::string& name) {
  const auto& names = MarkerNames();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no marker " << name;
  return 0;
}

double Coord(const Utterance& u, int64_t frame, const std::string& marker, int axis) {
  return u.track.positions(frame, 3 * Marker(marker) + axis);
}

// Frame nearest the middle of label i.
int64_t MidFrame(const Utterance& u, size_t i, const SpeakerOptions& o) {
  const LabelSegment& s = u.labels.at(i);
  return o.rate.LastFrameAtOrBefore((s.start + s.end) / 2);
}

double InnerAperture(const Utterance& u, int64_t f) {
  return Coord(u, f, "UpperLipInnerCenter", 1) - Coord(u, f, "LowerLipInnerCenter", 1);
}

// Largest inner aperture during label i.
double PeakAperture(const Utterance& u, size_t i, const SpeakerOptions& o) {
  const LabelSegment& s = u.labels.at(i);
  double peak = -1e9;
  for (int64_t f = o.rate.LastFrameAtOrBefore(s.start) + 1; f <= o.rate.LastFrameAtOrBefore(s.end);
       ++f) {
    peak = std::max(peak, InnerAperture(u, f));
  }
  return peak;
}

double MouthWidth(const Utterance& u, int64_t f) {
  return Coord(u, f, "LipCornerL", 0) - Coord(u, f, "LipCornerR", 0);
}

Utterance MustSpeak(const std::vector<LabelSegment>& phones, uint64_t seed,
                    const SpeakerOptions& o) {
  Result<Utterance> r = Speak("u", phones, seed, o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? std::move(r).value() : Utterance{};
}

TEST(ReferenceSpeaker, HasExactly58UniqueMarkerNamesIncludingTheLipCentres) {
  const auto& names = MarkerNames();
  EXPECT_EQ(names.size(), 58u);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), 58u);
  for (const char* n : {"UpperLipCenter", "LowerLipCenter", "UpperLipInnerCenter",
                        "LowerLipInnerCenter", "LipCornerL", "LipCornerR", "Chin", "NoseTip"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST(ReferenceSpeaker, IsDeterministicPerSeed) {
  const auto phones = RandomPhoneSequence(6, 11);
  const Utterance a = MustSpeak(phones, 5, {});
  const Utterance b = MustSpeak(phones, 5, {});
  const Utterance c = MustSpeak(phones, 6, {});
  ASSERT_GT(a.track.num_frames(), 0);
  EXPECT_TRUE(a.track.positions == b.track.positions);  // bit-identical
  ASSERT_EQ(a.labels.size(), b.labels.size());
  for (size_t i = 0; i < a.labels.size(); ++i) EXPECT_EQ(a.labels[i].end, b.labels[i].end);
  EXPECT_FALSE(a.track.positions.rows() == c.track.positions.rows() &&
               a.track.positions == c.track.positions);
}

TEST(ReferenceSpeaker, CoversEveryFrameUpToTheEndOfTheRescaledLabels) {
  SpeakerOptions o;
  o.rate_spread = 0.2;
  const auto phones = RandomPhoneSequence(5, 3);
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Utterance u = MustSpeak(phones, seed, o);
    ASSERT_EQ(u.labels.size(), phones.size());
    EXPECT_EQ(u.labels.front().start, 0);
    for (size_t i = 0; i < u.labels.size(); ++i) {
      EXPECT_GT(u.labels[i].end, u.labels[i].start);
      if (i > 0) {
        EXPECT_EQ(u.labels[i].start, u.labels[i - 1].end);
      }
      EXPECT_EQ(u.labels[i].label, phones[i].label);
    }
    const double scaled = static_cast<double>(phones.back().end) * u.duration_scale;
    EXPECT_NEAR(static_cast<double>(u.labels.back().end), scaled, 1.0);
    EXPECT_EQ(u.track.num_frames(), o.rate.FramesCovering(u.labels.back().end));
    EXPECT_EQ(u.track.num_markers(), 58);
    EXPECT_EQ(u.articulation.rows(), u.track.num_frames());
    EXPECT_DOUBLE_EQ(u.track.rate_hz, 60000.0 / 1001.0);
  }
}

TEST(ReferenceSpeaker, KeepsTheInputTimingWithoutRateSpread) {
  SpeakerOptions o;
  o.rate_spread = 0.0;
  o.rate = FrameRate{100, 1};
  const auto phones = Phones("sil aa sil", {200, 150, 200});
  const Utterance u = MustSpeak(phones, 1, o);
  EXPECT_EQ(u.labels.back().end, phones.back().end);
  EXPECT_EQ(u.track.num_frames(), 56);  // 0.55 s at 100 Hz, both ends included
  EXPECT_DOUBLE_EQ(u.track.rate_hz, 100.0);
}

TEST(ReferenceSpeaker, TreatsTimeBeforeTheFirstLabelAsRest) {
  const SpeakerOptions o = SpeakerOptions::NoiseFree();
  auto phones = Phones("aa sil", {200, 300});
  for (auto& s : phones) s.start += kTicksPerSecond / 2, s.end += kTicksPerSecond / 2;
  const Utterance u = MustSpeak(phones, 1, o);
  EXPECT_EQ(u.track.num_frames(), o.rate.FramesCovering(u.labels.back().end));
  EXPECT_LT(InnerAperture(u, 0), 1.0);
  EXPECT_GT(PeakAperture(u, 0, o), 8.0);
}

TEST(ReferenceSpeaker, BilabialsCloseTheLipsWhileOpenVowelsOpenThem) {
  const SpeakerOptions o = SpeakerOptions::NoiseFree();
  for (const char* b : {"b", "p", "m"}) {
    for (uint64_t seed = 0; seed < 10; ++seed) {
      const auto phones = Phones(std::string("sil aa ") + b + " aa sil", {300, 150, 80, 150, 300});
      const Utterance u = MustSpeak(phones, seed, o);
      EXPECT_LT(InnerAperture(u, MidFrame(u, 2, o)), 0.5) << b << " seed " << seed;
      EXPECT_GT(PeakAperture(u, 1, o), 8.0) << b << " seed " << seed;
      EXPECT_GT(PeakAperture(u, 3, o), 8.0) << b << " seed " << seed;
    }
  }
}

TEST(ReferenceSpeaker, InnerLipsNeverPassThroughEachOther) {
  const SpeakerOptions o = SpeakerOptions::NoiseFree();
  const char* columns[][2] = {{"UpperLipInnerCenter", "LowerLipInnerCenter"},
                              {"UpperLipInner1L", "LowerLipInner1L"},
                              {"UpperLipInner2L", "LowerLipInner2L"},
                              {"UpperLipInner1R", "LowerLipInner1R"},
                              {"UpperLipInner2R", "LowerLipInner2R"}};
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const Utterance u = MustSpeak(RandomPhoneSequence(8, seed), seed, o);
    for (const auto& c : columns) {
      const int up = Marker(c[0]), lo = Marker(c[1]);
      const Eigen::VectorXd gap =
          u.track.positions.col(3 * up + 1) - u.track.positions.col(3 * lo + 1);
      EXPECT_GE(gap.minCoeff(), 0.0) << c[0] << " seed " << seed;
    }
  }
}

TEST(ReferenceSpeaker, RoundedContextNarrowsTheMouthDuringAConsonant) {
  const SpeakerOptions o = SpeakerOptions::NoiseFree();
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Utterance tuw = MustSpeak(Phones("sil t uw sil", {300, 80, 150, 300}), seed, o);
    const Utterance tiy = MustSpeak(Phones("sil t iy sil", {300, 80, 150, 300}), seed, o);
    const double rounded = MouthWidth(tuw, MidFrame(tuw, 1, o));
    const double spread = MouthWidth(tiy, MidFrame(tiy, 1, o));
    EXPECT_LT(rounded + 5.0, spread) << "seed " << seed;
  }
}

TEST(ReferenceSpeaker, AnticipatesRoundingMoreThanItCarriesItOver) {
  SpeakerOptions o = SpeakerOptions::NoiseFree();
  o.jitter = 0.0;
  o.strength_spread = 0.0;
  const Utterance before = MustSpeak(Phones("sil iy t uw sil", {300, 150, 80, 150, 300}), 1, o);
  const Utterance after = MustSpeak(Phones("sil uw t iy sil", {300, 150, 80, 150, 300}), 1, o);
  const double anticipated = before.articulation(MidFrame(before, 2, o), kRound);
  const double carried = after.articulation(MidFrame(after, 2, o), kRound);
  EXPECT_GT(anticipated, carried + 0.1);
}

TEST(ReferenceSpeaker, OpensTheJawAndRoundsTheLipsByRealisticAmounts) {
  SpeakerOptions o = SpeakerOptions::NoiseFree();
  o.jitter = 0.0;
  o.strength_spread = 0.0;
  o.blinks = false;
  const Utterance u = MustSpeak(Phones("sil aa sil uw sil", {400, 200, 300, 200, 400}), 1, o);
  const int64_t rest = MidFrame(u, 0, o), aa = MidFrame(u, 1, o), uw = MidFrame(u, 3, o);
  const double chin_drop = Coord(u, rest, "Chin", 1) - Coord(u, aa, "Chin", 1);
  EXPECT_GT(chin_drop, 5.0);
  EXPECT_LT(chin_drop, 15.0);
  EXPECT_LT(InnerAperture(u, aa), 20.0);
  const double corner_in = Coord(u, rest, "LipCornerL", 0) - Coord(u, uw, "LipCornerL", 0);
  EXPECT_GT(corner_in, 4.0);
  EXPECT_LT(corner_in, 9.0);
  const double protrusion = Coord(u, uw, "UpperLipCenter", 2) - Coord(u, rest, "UpperLipCenter", 2);
  EXPECT_GT(protrusion, 2.5);
  EXPECT_LT(protrusion, 7.0);
  // Brows, forehead and temples stay put without head motion.
  for (const char* m : {"Forehead", "TempleL", "NoseBridge", "NoseTip"}) {
    for (int a = 0; a < 3; ++a) EXPECT_EQ(Coord(u, rest, m, a), Coord(u, aa, m, a)) << m;
  }
}

TEST(ReferenceSpeaker, HeadMotionMovesAllMarkersRigidly) {
  SpeakerOptions o = SpeakerOptions::NoiseFree();
  o.head_rotation_deg = 3.0;
  o.head_translation_mm = 4.0;
  const Utterance u = MustSpeak(RandomPhoneSequence(10, 2), 2, o);
  const int64_t last = u.track.num_frames() - 1;
  auto point = [&](int64_t f, const char* m) {
    return Eigen::Vector3d(Coord(u, f, m, 0), Coord(u, f, m, 1), Coord(u, f, m, 2));
  };
  EXPECT_GT((point(0, "Forehead") - point(last, "Forehead")).norm(), 0.2);
  for (const char* a : {"Forehead", "TempleL", "TempleR"}) {
    for (const char* b : {"NoseBridge", "NoseTip"}) {
      EXPECT_NEAR((point(0, a) - point(0, b)).norm(), (point(last, a) - point(last, b)).norm(),
                  1e-9);
    }
  }
}

TEST(ReferenceSpeaker, SensorNoiseAndHeadMotionLeaveTheArticulationUnchanged) {
  const auto phones = RandomPhoneSequence(6, 4);
  const Utterance noisy = MustSpeak(phones, 9, {});
  const Utterance clean = MustSpeak(phones, 9, SpeakerOptions::NoiseFree());
  EXPECT_TRUE(noisy.articulation == clean.articulation);
  const double rms = std::sqrt((noisy.track.positions - clean.track.positions).squaredNorm() /
                               static_cast<double>(clean.track.positions.size()));
  EXPECT_GT(rms, 0.05);
}

TEST(ReferenceSpeaker, SmilesPullTheCornersUpOnlyDuringTheSmile) {
  SpeakerOptions o = SpeakerOptions::NoiseFree();
  o.smile_probability = 1.0;
  SpeakerOptions plain = o;
  plain.smile_probability = 0.0;
  const auto phones = RandomPhoneSequence(8, 7);
  const Utterance s = MustSpeak(phones, 3, o);
  const Utterance n = MustSpeak(phones, 3, plain);
  ASSERT_EQ(s.smiles.size(), 1u);
  EXPECT_TRUE(n.smiles.empty());
  const Span& span = s.smiles[0];
  EXPECT_GE(span.end - span.start, kTicksPerSecond / 4);
  EXPECT_LE(span.end - span.start, 2 * kTicksPerSecond);
  const int64_t mid = o.rate.LastFrameAtOrBefore((span.start + span.end) / 2);
  EXPECT_GT(Coord(s, mid, "LipCornerL", 1) - Coord(n, mid, "LipCornerL", 1), 2.0);
  EXPECT_GT(Coord(s, mid, "CheekMidL", 1) - Coord(n, mid, "CheekMidL", 1), 2.0);
  const int64_t outside = span.start > kTicksPerSecond / 2 ? 0 : s.track.num_frames() - 1;
  EXPECT_EQ(Coord(s, outside, "LipCornerL", 1), Coord(n, outside, "LipCornerL", 1));
}

TEST(ReferenceSpeaker, BlinksEveryFewSecondsAndClosesTheEyelids) {
  const SpeakerOptions o = SpeakerOptions::NoiseFree();
  const Utterance u = MustSpeak(Phones("sil aa sil", {10000, 200, 10000}), 4, o);
  ASSERT_GE(u.blinks.size(), 3u);
  ASSERT_LE(u.blinks.size(), 8u);
  for (size_t i = 0; i < u.blinks.size(); ++i) {
    const Span& b = u.blinks[i];
    EXPECT_NEAR(TicksToSeconds(b.end - b.start), 0.15, 0.035);
    if (i > 0) {
      const double gap = TicksToSeconds(b.start - u.blinks[i - 1].start);
      EXPECT_GE(gap, 3.0);
      EXPECT_LE(gap, 6.0);
    }
    const int64_t mid = o.rate.LastFrameAtOrBefore((b.start + b.end) / 2);
    EXPECT_LT(Coord(u, mid, "UpperLidL", 1) - Coord(u, mid, "LowerLidL", 1), 3.0);
  }
  EXPECT_GT(Coord(u, 0, "UpperLidL", 1) - Coord(u, 0, "LowerLidL", 1), 8.0);
}

TEST(ReferenceSpeaker, RejectsAnUnknownPhoneNamingItAndItsIndex) {
  const Result<Utterance> r = Speak("u", Phones("sil aa qq sil", {200, 100, 100, 200}), 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("'qq'"));
  EXPECT_THAT(r.status().message(), HasSubstr("phone 2"));
}

TEST(ReferenceSpeaker, RejectsGapsEmptyInputAndBadOptions) {
  auto phones = Phones("sil aa sil", {200, 100, 200});
  phones[2].start += 10;
  EXPECT_EQ(Speak("u", phones, 1).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Speak("u", {}, 1).status().code(), StatusCode::kInvalidArgument);
  SpeakerOptions o;
  o.sensor_noise_mm = -1.0;
  EXPECT_EQ(Speak("u", Phones("sil", {100}), 1, o).status().code(), StatusCode::kInvalidArgument);
  o = SpeakerOptions{};
  o.max_seconds = 1.0;
  EXPECT_EQ(Speak("u", Phones("sil", {2000}), 1, o).status().code(), StatusCode::kOutOfRange);
}

TEST(ReferenceSpeaker, AcceptsStressDigitsAndSilenceAliases) {
  const Result<Utterance> r =
      Speak("u", Phones("pau AA1 sp B ah0 h#", {200, 100, 50, 80, 90, 200}), 1);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
}

TEST(RandomPhoneSequence, CoversAllCmuPhonesWithContiguousLabels) {
  const PhoneSet& set = DefaultEnglishPhoneSet();
  const std::set<std::string> cmu = {"aa", "ae", "ah", "ao", "aw", "ay", "eh", "er", "ey", "ih",
                                     "iy", "ow", "oy", "uh", "uw", "b",  "ch", "d",  "dh", "f",
                                     "g",  "hh", "jh", "k",  "l",  "m",  "n",  "ng", "p",  "r",
                                     "s",  "sh", "t",  "th", "v",  "w",  "y",  "z",  "zh"};
  ASSERT_EQ(cmu.size(), 39u);
  std::set<std::string> seen;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    const auto labels = RandomPhoneSequence(8, seed);
    ASSERT_GE(labels.size(), 3u);
    EXPECT_EQ(labels.front().start, 0);
    EXPECT_EQ(labels.front().label, "sil");
    EXPECT_EQ(labels.back().label, "sil");
    for (size_t i = 0; i < labels.size(); ++i) {
      const LabelSegment& s = labels[i];
      ASSERT_GT(s.end, s.start);
      if (i > 0) {
        ASSERT_EQ(s.start, labels[i - 1].end);
        EXPECT_NE(s.label, labels[i - 1].label) << "seed " << seed;
      }
      ASSERT_TRUE(set.Find(s.label).has_value()) << s.label;
      const double ms = 1000.0 * TicksToSeconds(s.end - s.start);
      const PhoneKind kind = set.phone(*set.Find(s.label)).features.kind;
      if (kind == PhoneKind::kVowel) {
        EXPECT_GE(ms, 55.0);
        EXPECT_LE(ms, 225.0);
      } else if (kind == PhoneKind::kConsonant && s.label != "dx") {
        EXPECT_GE(ms, 50.0);
        EXPECT_LE(ms, 140.0);
      } else if (i == 0 || i + 1 == labels.size()) {
        EXPECT_GE(ms, 150.0);
        EXPECT_LE(ms, 500.0);
      }
      seen.insert(s.label);
    }
  }
  for (const std::string& p : cmu) EXPECT_TRUE(seen.count(p)) << p << " never drawn";
}

TEST(RandomPhoneSequence, CanReachEveryPhoneOfTheDefaultSet) {
  RandomTextOptions o;
  o.variant_probability = 1.0;
  std::set<std::string> seen;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    for (const auto& s : RandomPhoneSequence(8, seed, o)) seen.insert(s.label);
    for (const auto& s : RandomPhoneSequence(8, seed)) seen.insert(s.label);
  }
  for (const Phone& p : DefaultEnglishPhoneSet().phones()) {
    EXPECT_TRUE(seen.count(p.name)) << p.name << " never drawn";
  }
}

TEST(RandomPhoneSequence, GivesOneSilenceForNoWords) {
  const auto labels = RandomPhoneSequence(0, 1);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0].label, "sil");
}

TEST(RandomPhoneSequence, IsDeterministicPerSeed) {
  const auto a = RandomPhoneSequence(5, 42), b = RandomPhoneSequence(5, 42);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].label, b[i].label);
    EXPECT_EQ(a[i].end, b[i].end);
  }
}

TEST(ReferenceSpeaker, WritesATrcAndAnHtkLabelFileThatReadBack) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("refspeaker_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  const Utterance u = MustSpeak(RandomPhoneSequence(3, 1), 1, {});
  Utterance named = u;
  named.id = "utt001";
  ASSERT_TRUE(WriteUtterance(named, dir / "sub").ok());
  const Result<MarkerTrack> trc = ReadTrcFile(dir / "sub" / "utt001.trc");
  ASSERT_TRUE(trc.ok()) << trc.status().ToString();
  EXPECT_EQ(trc->marker_names, MarkerNames());
  EXPECT_EQ(trc->num_frames(), u.track.num_frames());
  EXPECT_LT((trc->positions - u.track.positions).cwiseAbs().maxCoeff(), 1e-5);
  const Result<std::vector<LabelSegment>> lab = ReadHtkLabelFile(dir / "sub" / "utt001.lab");
  ASSERT_TRUE(lab.ok()) << lab.status().ToString();
  ASSERT_EQ(lab->size(), u.labels.size());
  EXPECT_EQ(lab->back().end, u.labels.back().end);
  named.id = "../escape";
  EXPECT_EQ(WriteUtterance(named, dir).code(), StatusCode::kInvalidArgument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lipcart::refspeaker
