// `lipcart train` corpus conditioning end to end: the report says what was filled,
// excluded and removed, and bad conditioning input exits with status 2 and says why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <limits>
#include <string>

#include "lipcart/trc.h"
#include "test_cli.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::Lipcart;

class ConditioningCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("lipcart_conditioning_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    const CliResult gen =
        Lipcart("corpus synth --out " + Corpus() + " --utterances 30 --smile-probability 0.2");
    ASSERT_EQ(gen.status, 0) << gen.output;
    // A long gap (1 s) in one marker of one utterance, and a short one (3 samples) elsewhere.
    const fs::path trc = fs::path(Corpus()) / "utt00003.trc";
    auto track = ReadTrcFile(trc);
    ASSERT_TRUE(track.ok());
    const int corner = track->FindMarker("LipCornerL"), brow = track->FindMarker("BrowMidR");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int f = 100; f < 160; ++f) track->positions.row(f).segment<3>(3 * corner).setConstant(nan);
    for (int f = 20; f < 23; ++f) track->positions.row(f).segment<3>(3 * brow).setConstant(nan);
    ASSERT_TRUE(WriteTrcFile(*track, trc).ok());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string Corpus() { return (dir_ / "corpus").string(); }
  static std::string Train(const std::string& flags) {
    return "train --corpus " + Corpus() + " --out " + (dir_ / "m.lcm").string() + " " + flags;
  }
  static fs::path dir_;
};
fs::path ConditioningCli::dir_;

TEST_F(ConditioningCli, TrainReportsFilledGapsAndWarnsAboutALongOneNamingFileMarkerAndTime) {
  const CliResult r = Lipcart(Train(""));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string file = (fs::path(Corpus()) / "utt00003.trc").string();
  for (const std::string& want :
       {"warning: " + file + ": marker LipCornerL missing from 1.668 s to 2.653 s (60 samples",
        std::string("gaps: 1 filled (3 samples), 1 too long and excluded"),
        std::string("excluded from training: 1 spans,")}) {
    EXPECT_NE(r.output.find(want), std::string::npos) << r.output << "\nshould contain " << want;
  }
}

TEST_F(ConditioningCli, ACorpusThatLosesTooManyFramesIsAnError) {
  const CliResult r = Lipcart(Train("--max-excluded 0.001"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("more than the allowed 0.1% (--max-excluded)"), std::string::npos)
      << r.output;
}

TEST_F(ConditioningCli, AGapLongerThanMaxGapFramesIsExcludedAndAShorterOneFilled) {
  const CliResult r = Lipcart(Train("--max-gap 60"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("gaps: 2 filled (63 samples), 0 too long"), std::string::npos)
      << r.output;
}

TEST_F(ConditioningCli, RigidMarkersAreCheckedAndAMovingOneIsNamedInAWarning) {
  const CliResult moving = Lipcart(Train("--rigid Forehead,NoseBridge,TempleL,LipCornerR"));
  ASSERT_EQ(moving.status, 0) << moving.output;
  EXPECT_NE(moving.output.find("warning: --rigid marker LipCornerR is not rigid"),
            std::string::npos)
      << moving.output;
  // The good markers are not blamed for the fit the moving one spoiled.
  for (const char* good : {"Forehead", "NoseBridge", "TempleL"}) {
    EXPECT_EQ(moving.output.find(std::string("warning: --rigid marker ") + good), std::string::npos)
        << moving.output;
  }
  EXPECT_NE(moving.output.find("head motion removed"), std::string::npos);

  const CliResult unknown = Lipcart(Train("--rigid Forehead,Nope,TempleL"));
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.output.find("--rigid: rigid marker 'Nope' is not a corpus marker"),
            std::string::npos)
      << unknown.output;
  const CliResult two = Lipcart(Train("--rigid Forehead,TempleL"));
  EXPECT_EQ(two.status, 2);
  EXPECT_NE(two.output.find("at least 3 markers, got 2"), std::string::npos) << two.output;
}

TEST_F(ConditioningCli, ScreeningReportsWhatItExcludedAndScoresItAgainstTheGeneratorsTruth) {
  const CliResult r = Lipcart(Train("--rigid Forehead,NoseBridge,TempleL,TempleR --screen"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("expression screening (threshold 1.00 mm):"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("screening against <id>.expr:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stretches precision"), std::string::npos) << r.output;
  const CliResult bad = Lipcart(Train("--screen --screen-markers CheekMidL,Nope"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("marker 'Nope'"), std::string::npos) << bad.output;
}

TEST_F(ConditioningCli, EvalInAnotherModelsHeadFrameNeedsAModelWithOne) {
  const std::string plain = (dir_ / "plain.lcm").string(), rigid = (dir_ / "rigid.lcm").string();
  ASSERT_EQ(Lipcart("train --corpus " + Corpus() + " --out " + plain).status, 0);
  ASSERT_EQ(Lipcart("train --corpus " + Corpus() + " --out " + rigid +
                    " --rigid Forehead,NoseBridge,TempleL,TempleR")
                .status,
            0);
  const CliResult ok =
      Lipcart("eval --model " + plain + " --corpus " + Corpus() + " --head-frame " + rigid);
  EXPECT_EQ(ok.status, 0) << ok.output;
  const CliResult bad =
      Lipcart("eval --model " + rigid + " --corpus " + Corpus() + " --head-frame " + plain);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("that model has no head frame"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace lipcart
