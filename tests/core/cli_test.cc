// The offline `lipcart` tool end to end, as a user runs it: generate, train, synthesize,
// inspect; and bad input gets exit status 2 with a message naming what was wrong.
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

class LipcartCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, possibly at the same time.
    dir_ = fs::temp_directory_path() / ("lipcart_cli_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const CliResult gen =
        Lipcart("corpus synth --out " + (dir_ / "corpus").string() + " --utterances 40");
    ASSERT_EQ(gen.status, 0) << gen.output;
    const CliResult train = Lipcart("train --corpus " + (dir_ / "corpus").string() + " --out " +
                                    Model() + " --name cli-test");
    ASSERT_EQ(train.status, 0) << train.output;
    train_report_ = train.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string Model() { return (dir_ / "m.lcm").string(); }
  static std::string Path(const std::string& name) { return (dir_ / name).string(); }

  static fs::path dir_;
  static std::string train_report_;
};
fs::path LipcartCli::dir_;
std::string LipcartCli::train_report_;

TEST_F(LipcartCli, TrainPrintsAReport) {
  for (const char* field : {"utterances          40", "variance explained", "phones ", "trees ",
                            "corpus hash", "training"}) {
    EXPECT_NE(train_report_.find(field), std::string::npos) << field << "\n" << train_report_;
  }
}

TEST_F(LipcartCli, SynthWritesTrcAndCsvWithTheModelsMarkers) {
  const std::string lab = std::string(LIPCART_SOURCE_DIR) + "/models/samples/hello_world.lab";
  ASSERT_EQ(
      Lipcart("synth --model " + Model() + " --phones " + lab + " --out " + Path("h.trc")).status,
      0);
  ASSERT_EQ(
      Lipcart("synth --model " + Model() + " --phones " + lab + " --out " + Path("h.csv")).status,
      0);
  auto track = ReadTrcFile(Path("h.trc"));
  ASSERT_TRUE(track.ok()) << track.status().ToString();
  EXPECT_EQ(track->num_markers(), 58);
  EXPECT_EQ(track->num_frames(), 82);  // hello_world.lab ends at 1.36 s: floor(81.5) + 1
  EXPECT_NE(std::find(track->marker_names.begin(), track->marker_names.end(), "UpperLipCenter"),
            track->marker_names.end());
  auto csv = ReadTextFile(Path("h.csv"));
  ASSERT_TRUE(csv.ok());
  EXPECT_EQ(csv->rfind("time,", 0), 0u);
  EXPECT_EQ(std::count(csv->begin(), csv->end(), '\n'), 83);  // header + 82 frames
}

TEST_F(LipcartCli, InspectPrintsTreesAndWritesGraphviz) {
  const CliResult r = Lipcart("inspect " + Model() + " --tree aa --dot " + Path("dot"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("model cli-test"), std::string::npos);
  EXPECT_NE(r.output.find("tree aa:"), std::string::npos);
  auto dot = ReadTextFile(Path("dot/aa.dot"));
  ASSERT_TRUE(dot.ok());
  EXPECT_NE(dot->find("digraph \"aa\""), std::string::npos);
}

TEST_F(LipcartCli, BadInputExitsWith2AndSaysWhatWasWrong) {
  ASSERT_TRUE(WriteTextFile(Path("bad.lab"), "0 100000 sil\n100000 200000 qq\n").ok());
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"synth --model " + Model() + " --phones " + Path("bad.lab") + " --out " + Path("x.trc"),
       "bad.lab:2: unknown phone 'qq'"},
      {"synth --model " + Model() + " --phones " + Path("bad.lab") + " --out " + Path("x.wav"),
       "unknown extension '.wav'; track files can be .trc .csv .json .c3d .gltf .glb"},
      {"train --corpus " + Path("nowhere") + " --out " + Path("y.lcm"), "does not exist"},
      {"train --corpus " + Path("corpus") + " --out " + Path("y.lcm") + " --upper-lip Nope",
       "lip marker 'Nope' (--upper-lip)"},
      {"train --corpus " + Path("corpus") + " --out " + Path("y.lcm") + " --dims 500", "--dims"},
      {"inspect " + Model() + " --tree nosuchphone", "--tree 'nosuchphone'"},
  };
  for (const auto& c : cases) {
    const CliResult r = Lipcart(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.output.find(c.expect), std::string::npos)
        << r.output << "\nshould contain " << c.expect;
  }
}

TEST_F(LipcartCli, CorruptModelIsRejectedWithoutACrash) {
  auto bytes = ReadTextFile(Model());
  ASSERT_TRUE(bytes.ok());
  std::string corrupt = *bytes;
  corrupt[corrupt.size() / 2] ^= 0x40;
  ASSERT_TRUE(WriteTextFile(Path("corrupt.lcm"), corrupt).ok());
  const CliResult r = Lipcart("inspect " + Path("corrupt.lcm"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("DATA_LOSS"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace lipcart
