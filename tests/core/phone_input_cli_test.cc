// `lipcart synth --phones FILE --phone-map MAP`: every new format and map, written to time
// "hello world" exactly like models/samples/hello_world.lab, gives byte-identical frames.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "lipcart/labels.h"
#include "test_cli.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;

using testing::CliResult;
using testing::Lipcart;

class PhoneInputCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("lipcart_phone_input_cli_" + std::to_string(getpid()) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Model() {
    return std::string(LIPCART_SOURCE_DIR) + "/models/default/model.lcm";
  }

  // Synthesizes `phones` (with extra flags) to CSV and returns the file's text.
  std::string Synth(const std::string& phones, const std::string& flags) {
    const std::string out = Path(fs::path(phones).filename().string() + ".csv");
    const CliResult r =
        Lipcart("synth --model " + Model() + " --phones " + phones + " " + flags + " --out " + out);
    EXPECT_EQ(r.status, 0) << r.output;
    auto text = ReadTextFile(out);
    return text.ok() ? *text : "";
  }
  std::string Reference() {
    return Synth(std::string(LIPCART_SOURCE_DIR) + "/models/samples/hello_world.lab", "");
  }
  std::string Write(const std::string& name, const std::string& text) {
    EXPECT_TRUE(WriteTextFile(Path(name), text).ok());
    return Path(name);
  }

  fs::path dir_;
};

TEST_F(PhoneInputCli, EspeakPhoFileGivesTheSameFramesAsTheHtkLabels) {
  const std::string pho = Write("hw.pho",
                                "; hello world, espeak-ng mnemonics\n_ 250\nh 80 50 110\nV 60\n"
                                "l 80\noU 170\nw 80\n3: 160\nl 80\nd 100\n_: 300\n");
  const std::string ref = Reference();
  ASSERT_FALSE(ref.empty());
  EXPECT_EQ(Synth(pho, "--phone-map espeak"), ref);
}

TEST_F(PhoneInputCli, FestivalJsonListGivesTheSameFramesAsTheHtkLabels) {
  const std::string json = Write("hw.json",
                                 "[{\"phone\":\"pau\",\"start\":0,\"end\":0.25},{\"phone\":\"hh\","
                                 "\"start\":0.25,\"end\":0.33},"
                                 "{\"phone\":\"ah\",\"start\":0.33,\"end\":0.39},{\"phone\":\"l\","
                                 "\"start\":0.39,\"end\":0.47},"
                                 "{\"phone\":\"ow\",\"start\":0.47,\"end\":0.64},{\"phone\":\"w\","
                                 "\"start\":0.64,\"end\":0.72},"
                                 "{\"phone\":\"er\",\"start\":0.72,\"end\":0.88},{\"phone\":\"l\","
                                 "\"start\":0.88,\"end\":0.96},"
                                 "{\"phone\":\"d\",\"start\":0.96,\"end\":1.06},{\"phone\":\"pau\","
                                 "\"start\":1.06,\"end\":1.36}]");
  EXPECT_EQ(Synth(json, "--phone-map festival"), Reference());
}

TEST_F(PhoneInputCli, TimitSpeechMarksWithAClosureGiveTheSameFramesAsTheHtkLabels) {
  std::string marks;
  for (const auto& [ms, phone] : std::initializer_list<std::pair<int, const char*>>{{250, "hh"},
                                                                                    {330, "ah"},
                                                                                    {390, "l"},
                                                                                    {470, "ow"},
                                                                                    {640, "w"},
                                                                                    {720, "er"},
                                                                                    {880, "l"},
                                                                                    {960, "dcl"},
                                                                                    {1010, "d"},
                                                                                    {1060, "h#"}}) {
    marks +=
        "{\"time\":" + std::to_string(ms) + ",\"type\":\"phoneme\",\"value\":\"" + phone + "\"}\n";
  }
  const std::string path =
      Write("hw.marks", "{\"time\":250,\"type\":\"word\",\"value\":\"hello\"}\n" + marks);
  EXPECT_EQ(Synth(path, "--phone-map timit --last-phone-ms 300"), Reference());
}

TEST_F(PhoneInputCli, IpaJsonGivesTheSameFramesAsTheHtkLabels) {
  const std::string json = Write(
      "hw.json",
      "{\"units\":\"ms\",\"phones\":[{\"phone\":\"\",\"start\":0,\"end\":250},"
      "{\"phone\":\"h\",\"start\":250,\"end\":330},{\"phone\":\"ˈʌ\",\"start\":330,\"end\":390},"
      "{\"phone\":\"l\",\"start\":390,\"end\":470},{\"phone\":\"oʊ\",\"start\":470,\"end\":640},"
      "{\"phone\":\"w\",\"start\":640,\"end\":720},{\"phone\":\"ɝː\",\"start\":720,\"end\":880},"
      "{\"phone\":\"ɫ\",\"start\":880,\"end\":960},{\"phone\":\"d\",\"start\":960,\"end\":1060},"
      "{\"phone\":\"|\",\"start\":1060,\"end\":1360}]}");
  EXPECT_EQ(Synth(json, "--phone-map ipa"), Reference());
}

TEST_F(PhoneInputCli, AnUnknownSymbolExitsTwoNamingTheFileLineAndSymbol) {
  const std::string pho = Write("bad.pho", "_ 100\nh 80\nXY 60\n");
  const CliResult r = Lipcart("synth --model " + Model() + " --phones " + pho +
                              " --phone-map espeak --out " + Path("x.trc"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(pho + ":3:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'XY'"), std::string::npos) << r.output;
}

TEST_F(PhoneInputCli, AnUnknownPhoneMapIsRejectedBeforeReading) {
  const CliResult r = Lipcart("synth --model " + Model() + " --phones /nonexistent.pho " +
                              "--phone-map klingon --out " + Path("x.trc"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("klingon"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace lipcart
