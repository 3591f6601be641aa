// `lipcart eval` end to end: the report, JSON, the plot, the oracle, and bad input that
// exits with status 2 and a message naming what was wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "lipcart/labels.h"
#include "lipcart/trc.h"
#include "test_cli.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;

using testing::CliResult;
using testing::Lipcart;

class EvalCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("lipcart_eval_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const CliResult gen = Lipcart("corpus synth --out " + Path("corpus") + " --utterances 30");
    ASSERT_EQ(gen.status, 0) << gen.output;
    const CliResult train =
        Lipcart("train --corpus " + Path("corpus") + " --out " + Path("m.lcm") + " --split train");
    ASSERT_EQ(train.status, 0) << train.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string Path(const std::string& name) { return (dir_ / name).string(); }
  static std::string Eval(const std::string& more) {
    return "eval --model " + Path("m.lcm") + " --corpus " + Path("corpus") + " " + more;
  }

  static fs::path dir_;
};
fs::path EvalCli::dir_;

TEST_F(EvalCli, ReportsTheMethodAndEveryBaselineOnTheTestSplit) {
  const CliResult r = Lipcart(Eval(""));
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* field :
       {"6 utterances (split test)", "mouth markers (24)", "trees + Catmull-Rom (the method)",
        "trees + linear", "per-phone target + Catmull-Rom", "per-phone target + linear",
        "mean pose", "bilabial", "labiodental", "lip aperture: UpperLipCenter - LowerLipCenter"}) {
    EXPECT_NE(r.output.find(field), std::string::npos) << field << "\n" << r.output;
  }
}

TEST_F(EvalCli, JsonHasEveryNumber) {
  const CliResult r = Lipcart(Eval("--json --mouth-markers UpperLipCenter,LowerLipCenter"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.front(), '{');
  for (const char* key :
       {"\"mode\": \"model\"", "\"trees_catmull_rom\": {", "\"per_phone_linear\": {",
        "\"mean_pose\": {", "\"aperture_correlation\": ", "\"mouth_rmse_mm\": ",
        "\"mouth_markers\": [\"UpperLipCenter\", \"LowerLipCenter\"]", "\"bilabial\": {",
        "\"ratio_to_mean_pose\": "}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(r.output.find(": nan"), std::string::npos);  // undefined numbers are null
}

TEST_F(EvalCli, PlotWritesAnSvgOfTheChosenUtterance) {
  const CliResult r = Lipcart(Eval("--plot " + Path("p.svg") + " --utterance utt00007"));
  ASSERT_EQ(r.status, 0) << r.output;
  auto svg = ReadTextFile(Path("p.svg"));
  ASSERT_TRUE(svg.ok());
  EXPECT_NE(svg->find("Utterance utt00007"), std::string::npos);
  EXPECT_NE(svg->find("UpperLipCenter synthesized"), std::string::npos);
  const CliResult first = Lipcart(Eval("--plot " + Path("q.svg")));
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("utterance utt00000"), std::string::npos);  // first test id
}

TEST_F(EvalCli, OracleNeedsNoModelAndMeasuresTheClaims) {
  const CliResult r =
      Lipcart("eval --oracle --corpus " + Path("corpus") + " --plot " + Path("o.svg"));
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* field :
       {"30 utterances (split all)", "(a) KLT of 174 dims", "     20 ",
        "face PC1 extrema + Catmull-Rom", "phone centre + linear", "lip extrema + Catmull-Rom"}) {
    EXPECT_NE(r.output.find(field), std::string::npos) << field << "\n" << r.output;
  }
  EXPECT_TRUE(fs::exists(Path("o.svg")));
}

TEST_F(EvalCli, BadInputExitsWith2AndSaysWhatWasWrong) {
  // A corpus whose files lack one of the model's markers.
  fs::create_directories(Path("fewer"));
  for (const char* id : {"utt00000", "utt00001"}) {
    auto t = ReadTrcFile(Path(std::string("corpus/") + id + ".trc")).value();
    t.marker_names.pop_back();
    t.positions.conservativeResize(Eigen::NoChange, t.positions.cols() - 3);
    ASSERT_TRUE(WriteTrcFile(t, Path(std::string("fewer/") + id + ".trc")).ok());
    fs::copy_file(Path(std::string("corpus/") + id + ".lab"),
                  Path(std::string("fewer/") + id + ".lab"), fs::copy_options::overwrite_existing);
  }
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"eval --model " + Path("m.lcm") + " --corpus " + Path("nowhere"), "does not exist"},
      {"eval --oracle --corpus " + Path("nowhere"), "does not exist"},
      {Eval("--plot " + Path("x.svg") + " --utterance nosuch"), "--utterance 'nosuch'"},
      {Eval("--mouth-markers UpperLipCenter,Snout"), "marker 'Snout' is not in the corpus"},
      {"eval --model " + Path("m.lcm") + " --corpus " + Path("fewer"),
       "corpus markers do not match model"},
      {"eval --oracle --corpus " + Path("corpus") + " --upper-lip UL", "'UL' is not in"},
      {"eval --oracle --model " + Path("m.lcm") + " --corpus " + Path("corpus"), "no model"},
      {Eval("--vertical-axis q"), "--vertical-axis"},
  };
  for (const auto& c : cases) {
    const CliResult r = Lipcart(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos)
        << r.output << "\nshould contain " << c.expect;
  }
}

}  // namespace
}  // namespace lipcart
