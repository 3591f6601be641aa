// Evaluation metrics have known answers on constructed frames, and `EvaluateModel` scores
// whatever the corpus files hold now.
#include "lipcart/evaluation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "lipcart/refspeaker/reference_speaker.h"
#include "lipcart/trainer.h"
#include "lipcart/trc.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;

// Three markers UL, LL, JAW over `n` frames; the lips open and close along y.
Eigen::MatrixXd LipFrames(int n) {
  Eigen::MatrixXd f(n, 9);
  for (int i = 0; i < n; ++i) {
    const double open = 4 + 3 * std::sin(0.3 * i);
    f.row(i) << 0.1 * i, 5 + 0.3 * open, 10, -0.2 * i, -5 - 0.7 * open, 9, 0, -30 - open, 0;
  }
  return f;
}

FrameLayout UlLlLayout() {
  FrameLayout l;
  l.upper_lip = 0;
  l.lower_lip = 1;
  l.vertical_axis = 1;
  l.mouth_markers = {0, 1};
  return l;
}

// One phone "aa" covering every frame at 100 Hz.
std::vector<TimedPhone> OnePhone(int frames) {
  return {{DefaultEnglishPhoneSet().Find("aa").value(), 0, frames * 100000}};
}

TEST(Metrics, ATrackEqualToTheSynthesizedOneGivesZeroErrorAndCorrelationOne) {
  const Eigen::MatrixXd real = LipFrames(50);
  TrackMetrics m;
  ASSERT_TRUE(m.Add("u", real, real, UlLlLayout(), OnePhone(50), DefaultEnglishPhoneSet(),
                    FrameRate{100, 1})
                  .ok());
  EXPECT_EQ(m.all.Rmse(), 0);
  EXPECT_EQ(m.mouth.Rmse(), 0);
  EXPECT_EQ(m.aperture.Rmse(), 0);
  EXPECT_DOUBLE_EQ(m.PooledApertureCorrelation(), 1.0);
  EXPECT_DOUBLE_EQ(m.MeanApertureCorrelation(), 1.0);
  EXPECT_EQ(m.frames(), 50);
}

TEST(Metrics, AConstantOffsetGivesThatRmse) {
  const Eigen::MatrixXd real = LipFrames(40);
  TrackMetrics shifted;
  ASSERT_TRUE(shifted
                  .Add("u", real, real.array() + 2.0, UlLlLayout(), OnePhone(40),
                       DefaultEnglishPhoneSet(), FrameRate{100, 1})
                  .ok());
  EXPECT_NEAR(shifted.all.Rmse(), 2.0, 1e-12);
  EXPECT_NEAR(shifted.mouth.Rmse(), 2.0, 1e-12);
  EXPECT_NEAR(shifted.aperture.Rmse(), 0.0, 1e-12);  // both lips moved together
  EXPECT_NEAR(shifted.PooledApertureCorrelation(), 1.0, 1e-12);

  // Raising only the upper lip by 3 mm opens the mouth by 3 mm.
  Eigen::MatrixXd raised = real;
  raised.col(1).array() += 3.0;
  TrackMetrics opened;
  ASSERT_TRUE(opened
                  .Add("u", real, raised, UlLlLayout(), OnePhone(40), DefaultEnglishPhoneSet(),
                       FrameRate{100, 1})
                  .ok());
  EXPECT_NEAR(opened.aperture.Rmse(), 3.0, 1e-12);
  EXPECT_NEAR(opened.all.Rmse(), std::sqrt(9.0 / 9.0), 1e-12);  // one of 9 columns off by 3
  EXPECT_NEAR(opened.mouth.Rmse(), std::sqrt(9.0 / 6.0), 1e-12);
}

TEST(Metrics, ApertureIsUpperMinusLowerAlongTheVerticalAxisOnly) {
  Eigen::MatrixXd f(1, 6);
  f << 3, 5, 100, -7, -5, -40;                          // UL (3, 5, 100), LL (-7, -5, -40)
  EXPECT_DOUBLE_EQ(LipAperture(f, 0, 1, 1)(0), 10.0);   // y
  EXPECT_DOUBLE_EQ(LipAperture(f, 0, 1, 2)(0), 140.0);  // z as the vertical axis
  EXPECT_DOUBLE_EQ(LipAperture(f, 1, 0, 1)(0), -10.0);
}

TEST(Metrics, ErrorIsSplitByTheClassOfThePhoneEachFrameIsIn) {
  const PhoneSet& ps = DefaultEnglishPhoneSet();
  // 10 frames each of sil, b, aa, f, t at 100 Hz.
  std::vector<TimedPhone> phones;
  for (const char* name : {"sil", "b", "aa", "f", "t"}) {
    const Ticks start = phones.empty() ? 0 : phones.back().end;
    phones.push_back({ps.Find(name).value(), start, start + 1000000});
  }
  const Eigen::MatrixXd real = LipFrames(50);
  Eigen::MatrixXd pred = real;
  pred.middleRows(10, 10).array() += 1.0;  // wrong only during /b/
  TrackMetrics m;
  ASSERT_TRUE(m.Add("u", real, pred, UlLlLayout(), phones, ps, FrameRate{100, 1}).ok());
  const auto cls = [&](PhoneClass c) { return m.by_class[static_cast<size_t>(c)]; };
  EXPECT_EQ(cls(PhoneClass::kBilabial).frames, 10);
  EXPECT_NEAR(cls(PhoneClass::kBilabial).all.Rmse(), 1.0, 1e-12);
  for (PhoneClass c : {PhoneClass::kSilence, PhoneClass::kVowel, PhoneClass::kLabiodental,
                       PhoneClass::kOtherConsonant}) {
    EXPECT_EQ(cls(c).frames, 10) << PhoneClassName(c);
    EXPECT_EQ(cls(c).all.Rmse(), 0) << PhoneClassName(c);
  }
  EXPECT_EQ(m.by_place[static_cast<size_t>(Place::kAlveolar)].frames, 10);
  EXPECT_EQ(m.by_place[static_cast<size_t>(Place::kBilabial)].frames, 10);
  EXPECT_NEAR(m.all.Rmse(), std::sqrt(10.0 / 50.0), 1e-12);
}

TEST(Metrics, MouthMarkersAreFoundByNameAndIncludeTheLipCentres) {
  const std::vector<std::string> names = {"UL",         "LL",        "JAW", "LIP_CORNER_L",
                                          "ChinBottom", "mouthLeft", "TT",  "NoseTip"};
  EXPECT_EQ(DefaultMouthMarkers(names, 0, 1), (std::vector<int>{0, 1, 3, 4, 5}));
  auto found = FindMarkers(names, {"TT", "UL"}, "x.trc");
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(*found, (std::vector<int>{6, 0}));
  auto missing = FindMarkers(names, {"UL", "Nose"}, "x.trc");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("'Nose' is not in x.trc"), std::string::npos);
}

TEST(Metrics, CorrelationIsUndefinedForAConstantSeriesAndSignedOtherwise) {
  Eigen::VectorXd a(4), b(4), c = Eigen::VectorXd::Constant(4, 2.0);
  a << 1, 2, 3, 4;
  b << 8, 6, 4, 2;
  EXPECT_NEAR(PearsonCorrelation(a, b), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(PearsonCorrelation(a, c)));
}

TEST(Metrics, EachFrameBelongsToThePhoneItsTimeFallsIn) {
  const PhoneSet& ps = DefaultEnglishPhoneSet();
  const std::vector<TimedPhone> phones = {{ps.silence(), 0, 250000},
                                          {ps.Find("m").value(), 250000, 400000}};
  // 100 Hz: frames at 0, 10, 20 ms are in sil, 30 ms in m, 40 ms is past the end.
  EXPECT_EQ(FramePhones(phones, FrameRate{100, 1}, 5), (std::vector<int>{0, 0, 0, 1, -1}));
}

class EvaluateModelFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lipcart_eval_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    for (int i = 0; i < 15; ++i) {
      char id[16];
      std::snprintf(id, sizeof id, "u%04d", i);
      auto u = refspeaker::Speak(id, refspeaker::RandomPhoneSequence(6, 40 + i), 40 + i);
      ASSERT_TRUE(u.ok()) << u.status().ToString();
      ASSERT_TRUE(refspeaker::WriteUtterance(*u, dir_).ok());
    }
    auto corpus = Load();
    ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
    TrainingOptions options;
    options.dims = 10;
    auto model = Train(*corpus, DefaultEnglishPhoneSet(),
                       DefaultQuestions(DefaultEnglishPhoneSet()), options, 1);
    ASSERT_TRUE(model.ok()) << model.status().ToString();
    synth_ = std::make_shared<const Synthesizer>(std::make_shared<const Model>(*model));
  }
  void TearDown() override { fs::remove_all(dir_); }
  Result<Corpus> Load() { return LoadCorpus(dir_, DefaultEnglishPhoneSet(), CorpusOptions{}); }

  fs::path dir_;
  std::shared_ptr<const Synthesizer> synth_;
};

TEST_F(EvaluateModelFiles, NumbersAreRecomputedFromTheFilesNotStored) {
  auto before = EvaluateModel(synth_, Load().value(), EvalOptions{});
  ASSERT_TRUE(before.ok()) << before.status().ToString();
  EXPECT_EQ(before->utterances, 3);  // u0000, u0005, u0010

  // Move one lip sample of a test utterance by 20 mm on disk.
  auto track = ReadTrcFile(dir_ / "u0005.trc");
  ASSERT_TRUE(track.ok());
  track->positions(40, 3 * track->FindMarker("LowerLipCenter") + 1) += 20.0;
  ASSERT_TRUE(WriteTrcFile(*track, dir_ / "u0005.trc").ok());

  auto after = EvaluateModel(synth_, Load().value(), EvalOptions{});
  ASSERT_TRUE(after.ok()) << after.status().ToString();
  for (size_t v = 0; v < after->variants.size(); ++v) {
    const TrackMetrics& b = before->variants[v].metrics;
    const TrackMetrics& a = after->variants[v].metrics;
    EXPECT_GT(a.all.Rmse(), b.all.Rmse()) << after->variants[v].key;
    EXPECT_GT(a.aperture.Rmse(), b.aperture.Rmse()) << after->variants[v].key;
  }
}

TEST_F(EvaluateModelFiles, ScoresTheMethodAndEveryBaselineOnTheSameFrames) {
  auto e = EvaluateModel(synth_, Load().value(), EvalOptions{});
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  ASSERT_EQ(e->variants.size(), 5u);
  EXPECT_EQ(e->variants.front().key, "trees_catmull_rom");
  EXPECT_EQ(e->variants.back().key, "mean_pose");
  for (const auto& v : e->variants) {
    EXPECT_EQ(v.metrics.frames(), e->variants.front().metrics.frames()) << v.key;
  }
  EXPECT_LT(e->variants.front().metrics.all.Rmse(), e->variants.back().metrics.all.Rmse());
  EXPECT_TRUE(std::isnan(e->variants.back().metrics.PooledApertureCorrelation()));
  EXPECT_GT(e->variants.front().metrics.PooledApertureCorrelation(), 0.5);
  EXPECT_EQ(e->upper_lip, "UpperLipCenter");
  EXPECT_NE(std::find(e->mouth_markers.begin(), e->mouth_markers.end(), "LipCornerL"),
            e->mouth_markers.end());
  EXPECT_EQ(std::find(e->mouth_markers.begin(), e->mouth_markers.end(), "NoseTip"),
            e->mouth_markers.end());

  // The method's RMSE is the one SynthesisError reports.
  ErrorSums sums;
  const Corpus corpus = Load().value();
  for (const auto& u : corpus.utterances) {
    if (IsTestUtterance(u.id)) sums.Add(SynthesisError(synth_, u).value());
  }
  EXPECT_NEAR(sums.Rmse(), e->variants.front().metrics.all.Rmse(), 1e-9);
}

TEST_F(EvaluateModelFiles, BadInputIsAnErrorThatSaysWhatWasWrong) {
  EvalOptions unknown_mouth;
  unknown_mouth.mouth_markers = {"UpperLipCenter", "Snout"};
  auto e = EvaluateModel(synth_, Load().value(), unknown_mouth);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("'Snout'"), std::string::npos) << e.status().ToString();

  // A corpus without test ids.
  auto corpus = Load().value();
  std::erase_if(corpus.utterances, [](const Utterance& u) { return IsTestUtterance(u.id); });
  e = EvaluateModel(synth_, corpus, EvalOptions{});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("no test utterances"), std::string::npos);

  // Drop one marker from every file: the corpus no longer matches the model.
  for (const auto& entry : fs::directory_iterator(dir_)) {
    if (entry.path().extension() != ".trc") continue;
    auto t = ReadTrcFile(entry.path()).value();
    t.marker_names.pop_back();
    t.positions.conservativeResize(Eigen::NoChange, t.positions.cols() - 3);
    ASSERT_TRUE(WriteTrcFile(t, entry.path()).ok());
  }
  e = EvaluateModel(synth_, Load().value(), EvalOptions{});
  ASSERT_FALSE(e.ok());
  const std::string last = synth_->model().marker_names.back();
  EXPECT_NE(e.status().message().find("missing: " + last), std::string::npos)
      << e.status().ToString();
}

}  // namespace
}  // namespace lipcart
