// Corpus conditioning: gaps filled or excluded at load, exclusions in training, head
// stabilisation of a generated face, and expression screening of a planted smile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <limits>

#include "lipcart/corpus.h"
#include "lipcart/exclusion.h"
#include "lipcart/expression_screen.h"
#include "lipcart/refspeaker/reference_speaker.h"
#include "lipcart/trainer.h"
#include "lipcart/trc.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Utterance Generated(const std::string& id, uint64_t seed,
                    const refspeaker::SpeakerOptions& options = {}) {
  auto u = refspeaker::Speak(id, refspeaker::RandomPhoneSequence(8, seed), seed, options);
  EXPECT_TRUE(u.ok()) << u.status().ToString();
  auto phones = LabelsToPhones(u->labels, DefaultEnglishPhoneSet(), id);
  Utterance out;
  out.id = id;
  out.track = std::move(u->track);
  out.phones = std::move(phones).value();
  return out;
}

class ConditioningDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lipcart_conditioning_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ConditioningDir, LoadingFillsAShortGapAndExcludesALongOneNamingMarkerAndTime) {
  auto u = refspeaker::Speak("s0001", refspeaker::RandomPhoneSequence(8, 3), 3);
  ASSERT_TRUE(u.ok());
  const int corner = u->track.FindMarker("LipCornerL"), cheek = u->track.FindMarker("CheekMidR");
  const Eigen::MatrixXd original = u->track.positions;
  for (int f = 40; f < 43; ++f) u->track.positions.row(f).segment<3>(3 * cheek).setConstant(kNaN);
  for (int f = 100; f < 160; ++f) u->track.positions(f, 3 * corner + 1) = kNaN;
  ASSERT_TRUE(refspeaker::WriteUtterance(*u, dir_).ok());
  // The generator's .expr side file is there, and the loader ignores it.
  ASSERT_TRUE(fs::exists(dir_ / "s0001.expr"));

  auto corpus = LoadCorpus(dir_, DefaultEnglishPhoneSet(), CorpusOptions{});
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  const Utterance& loaded = corpus->utterances[0];
  ASSERT_EQ(loaded.gaps.size(), 2u);
  EXPECT_TRUE(loaded.track.positions.allFinite());
  // Marker order: LipCornerL comes before CheekMidR in the generator's list or after; find each.
  const MarkerGap* shortgap = nullptr;
  const MarkerGap* longgap = nullptr;
  for (const auto& g : loaded.gaps) (g.filled ? shortgap : longgap) = &g;
  ASSERT_TRUE(shortgap && longgap);
  EXPECT_EQ(shortgap->marker, "CheekMidR");
  EXPECT_EQ(longgap->marker, "LipCornerL");
  EXPECT_EQ(longgap->samples(), 60);
  // The short fill is close to what was removed (noise is 0.1 mm per coordinate).
  const double err =
      (loaded.track.positions.block(40, 3 * cheek, 3, 3) - original.block(40, 3 * cheek, 3, 3))
          .cwiseAbs()
          .maxCoeff();
  EXPECT_LT(err, 0.6);
  ASSERT_EQ(loaded.excluded.size(), 1u);
  const double rate = 60000.0 / 1001.0;
  EXPECT_NEAR(TicksToSeconds(loaded.excluded[0].start), 99 / rate, 1e-6);
  EXPECT_NEAR(TicksToSeconds(loaded.excluded[0].end), 160 / rate, 1e-6);
  EXPECT_NE(loaded.excluded[0].reason.find("LipCornerL"), std::string::npos);
}

TEST(ExtractTargets, DropsPhonesOverlappingAnExcludedSpanAndKeepsTheirNeighboursContext) {
  std::vector<Utterance> utts;
  for (int i = 0; i < 8; ++i) utts.push_back(Generated("u" + std::to_string(i), 40 + i));
  auto corpus = MakeCorpus(utts, CorpusOptions{});
  ASSERT_TRUE(corpus.ok());
  TrainingOptions options;
  auto model = Train(*corpus, DefaultEnglishPhoneSet(), DefaultQuestions(DefaultEnglishPhoneSet()),
                     options, 1);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const PhoneId sil = DefaultEnglishPhoneSet().silence();
  const auto all = ExtractTargets(*corpus, model->klt, options, sil);

  // Exclude exactly phone 4 of utterance 0 (a span strictly inside it).
  Utterance& u0 = corpus->utterances[0];
  const TimedPhone dropped = u0.phones[4];
  u0.excluded.push_back({dropped.start + 10, dropped.end - 10, "test"});
  const auto fewer = ExtractTargets(*corpus, model->klt, options, sil);
  ASSERT_EQ(fewer.size() + 1, all.size());
  int u0_targets = 0;
  for (const auto& t : fewer) u0_targets += t.utterance == 0;
  // The phone after the dropped one still has the dropped phone as its left context.
  std::vector<const PhoneTarget*> of_u0;
  for (const auto& t : fewer) {
    if (t.utterance == 0) of_u0.push_back(&t);
  }
  ASSERT_EQ(static_cast<int>(of_u0.size()), static_cast<int>(u0.phones.size()) - 1);
  EXPECT_EQ(of_u0[4]->phone, u0.phones[5].phone);
  EXPECT_EQ(of_u0[4]->left, dropped.phone);
  EXPECT_EQ(of_u0[3]->right, dropped.phone);
  EXPECT_EQ(u0_targets, static_cast<int>(of_u0.size()));

  const ExclusionTotals totals = CountExclusions(*corpus);
  EXPECT_EQ(totals.excluded_phones, 1);
  EXPECT_GT(totals.excluded_frames, 0);
  EXPECT_TRUE(CheckExcludedShare(*corpus, 0.2).ok());
  const Status too_much = CheckExcludedShare(*corpus, 0.0);
  EXPECT_EQ(too_much.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(too_much.message().find("--max-excluded"), std::string::npos);
  // Training still works, with the excluded frames out of the KLT fit.
  EXPECT_TRUE(Train(*corpus, DefaultEnglishPhoneSet(), DefaultQuestions(DefaultEnglishPhoneSet()),
                    options, 1)
                  .ok());
}

Eigen::Matrix3d Rotation(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A noise-free generated face, moved by a planted rigid motion, comes back exactly (up to the
// one constant transform between the planted frame and the fitted reference).
TEST(StabiliseCorpus, RecoversAPlantedRigidMotionOfAGeneratedFaceExactly) {
  const Utterance still = Generated("u1", 7, refspeaker::SpeakerOptions::NoiseFree());
  Utterance moved = still;
  const int frames = still.track.num_frames(), markers = still.track.num_markers();
  for (int f = 0; f < frames; ++f) {
    const double s = f / still.track.rate_hz;
    const Eigen::Matrix3d r =
        Rotation(0.03 * std::sin(1.1 * s), 0.02 * std::cos(0.7 * s), 0.01 * s);
    const Eigen::Vector3d t(2.0 * std::sin(0.5 * s), -1.0 + 0.3 * s, 1.5 * std::cos(0.9 * s));
    for (int m = 0; m < markers; ++m) {
      auto xyz = moved.track.positions.row(f).segment<3>(3 * m);
      xyz = (r * xyz.transpose() + t).transpose();
    }
  }
  auto corpus = MakeCorpus({moved}, CorpusOptions{});
  ASSERT_TRUE(corpus.ok());
  HeadFrame head;
  auto report = StabiliseCorpus({"Forehead", "TempleL", "TempleR", "NoseBridge"}, &*corpus, &head);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_GT(report->motion[0].rms_rotation_deg, 1.0);
  for (double s : report->spread_mm) EXPECT_LT(s, 1e-6);
  const MarkerTrack& back = corpus->utterances[0].track;
  // The constant transform from the still face to the stabilised one, from frame 0.
  Eigen::Matrix3Xd a(3, markers), b(3, markers);
  for (int m = 0; m < markers; ++m) {
    a.col(m) = still.track.positions.row(0).segment<3>(3 * m).transpose();
    b.col(m) = back.positions.row(0).segment<3>(3 * m).transpose();
  }
  const RigidTransform x = FitRigid(a, b);
  double worst = 0;
  for (int f = 0; f < frames; ++f) {
    for (int m = 0; m < markers; ++m) {
      const Eigen::Vector3d p = still.track.positions.row(f).segment<3>(3 * m).transpose();
      const Eigen::Vector3d q = back.positions.row(f).segment<3>(3 * m).transpose();
      worst = std::max(worst, (x.rotation * p + x.translation - q).norm());
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(StabiliseCorpus, NamesAnUnknownRigidMarkerAndRejectsFewerThanThree) {
  auto corpus = MakeCorpus({Generated("u1", 7)}, CorpusOptions{});
  ASSERT_TRUE(corpus.ok());
  HeadFrame head;
  auto unknown = StabiliseCorpus({"Forehead", "Tmple", "NoseBridge"}, &*corpus, &head);
  EXPECT_EQ(unknown.status().code(), StatusCode::kNotFound);
  EXPECT_NE(unknown.status().message().find("rigid marker 'Tmple' is not a corpus marker"),
            std::string::npos);
  auto two = StabiliseCorpus({"Forehead", "NoseBridge"}, &*corpus, &head);
  EXPECT_EQ(two.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(two.status().message().find("at least 3"), std::string::npos);
}

TEST(StabiliseCorpus, ReportsALargeSpreadForAMarkerThatIsNotRigid) {
  auto corpus = MakeCorpus({Generated("u1", 7), Generated("u2", 8)}, CorpusOptions{});
  ASSERT_TRUE(corpus.ok());
  HeadFrame head;
  auto r = StabiliseCorpus({"Forehead", "TempleL", "TempleR", "NoseBridge", "LowerLipCenter"},
                           &*corpus, &head);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->spread_mm.size(), 5u);
  for (int i = 0; i < 4; ++i) EXPECT_LT(r->spread_mm[size_t(i)], r->spread_mm[4]) << i;
  EXPECT_GT(r->spread_mm[4], 1.0);
  // Only the lip is named, although it spoiled the fit of the others too.
  ASSERT_EQ(r->not_rigid.size(), 1u);
  EXPECT_EQ(r->not_rigid[0].marker, "LowerLipCenter");
  auto other = MakeCorpus({Generated("u1", 7)}, CorpusOptions{});
  ASSERT_TRUE(other.ok());
  auto rigid = StabiliseCorpus({"Forehead", "TempleL", "TempleR", "NoseBridge"}, &*other, &head);
  ASSERT_TRUE(rigid.ok());
  for (double s : rigid->spread_mm) EXPECT_LT(s, 0.5);  // sensor noise only
}

TEST(ExpressionSpans, RoundTripAndNameTheBadLine) {
  const std::vector<LabelledSpan> spans = {{100, 2000, "smile"}, {5000, 9000, "smile"}};
  auto back = ParseExpressionSpans(FormatExpressionSpans(spans), "a.expr");
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[1].start, 5000);
  EXPECT_EQ((*back)[1].label, "smile");
  EXPECT_TRUE(ParseExpressionSpans(FormatExpressionSpans({}), "a.expr")->empty());
  auto bad = ParseExpressionSpans("# c\n10 5 smile\n", "a.expr");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("a.expr:2:"), std::string::npos);
}

TEST(ScoreDetections, CountsOverlapsAndFrames) {
  const FrameRate rate;
  const Ticks s = kTicksPerSecond;
  // Utterance 0: one hit and one false alarm; utterance 1: one missed truth.
  const std::vector<std::vector<LabelledSpan>> found = {{{0, s, "a"}, {3 * s, 4 * s, "a"}}, {}};
  const std::vector<std::vector<LabelledSpan>> truth = {{{s / 2, 2 * s, "t"}}, {{0, s, "t"}}};
  const DetectionScore d = ScoreDetections(found, truth, rate);
  EXPECT_EQ(d.detected, 2);
  EXPECT_EQ(d.detected_hits, 1);
  EXPECT_EQ(d.truth, 2);
  EXPECT_EQ(d.truth_found, 1);
  EXPECT_DOUBLE_EQ(d.precision(), 0.5);
  EXPECT_DOUBLE_EQ(d.recall(), 0.5);
  EXPECT_NEAR(d.frame_precision(), 0.25, 0.02);  // 0.5 s of 2 s flagged is smile
  EXPECT_NEAR(d.frame_recall(), 0.5 / 2.5, 0.02);
}

// One utterance with a smile among many without: screening flags that smile.
TEST(ScreenExpressions, FlagsAPlantedSmileAndLittleElse) {
  refspeaker::SpeakerOptions calm;
  calm.smile_probability = 0;
  refspeaker::SpeakerOptions smiling;
  smiling.smile_probability = 1;
  std::vector<Utterance> utts;
  for (int i = 0; i < 40; ++i)
    utts.push_back(Generated("c" + std::to_string(100 + i), 60 + i, calm));
  auto smiler = refspeaker::Speak("smiler", refspeaker::RandomPhoneSequence(10, 5), 5, smiling);
  ASSERT_TRUE(smiler.ok());
  ASSERT_EQ(smiler->smiles.size(), 1u);
  const refspeaker::Span truth = smiler->smiles[0];
  Utterance u;
  u.id = "smiler";  // sorts last
  u.track = smiler->track;
  u.phones = LabelsToPhones(smiler->labels, DefaultEnglishPhoneSet(), "smiler").value();
  utts.push_back(std::move(u));
  auto corpus = MakeCorpus(std::move(utts), CorpusOptions{});
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  HeadFrame head;
  ASSERT_TRUE(
      StabiliseCorpus({"Forehead", "TempleL", "TempleR", "NoseBridge"}, &*corpus, &head).ok());
  auto model = Train(*corpus, DefaultEnglishPhoneSet(), DefaultQuestions(DefaultEnglishPhoneSet()),
                     TrainingOptions{}, 1);
  ASSERT_TRUE(model.ok());
  auto speech = std::make_shared<const Synthesizer>(std::make_shared<const Model>(*model));
  auto stretches = ScreenExpressions(speech, *corpus, ExpressionScreenOptions{});
  ASSERT_TRUE(stretches.ok()) << stretches.status().ToString();
  int hits = 0, others = 0;
  for (const auto& s : *stretches) {
    const bool is_smiler = corpus->utterances[size_t(s.utterance)].id == "smiler";
    if (is_smiler && s.start < truth.end && truth.start < s.end) ++hits;
    if (!is_smiler) ++others;
  }
  EXPECT_EQ(hits, 1);
  EXPECT_LE(others, 1);
  const size_t before = corpus->utterances.back().excluded.size();
  ExcludeExpressions(*stretches, 0.25, &*corpus);
  EXPECT_GT(CountExclusions(*corpus).excluded_phones, 0);
  EXPECT_GE(corpus->utterances.back().excluded.size(), before + 1);
}

}  // namespace
}  // namespace lipcart
