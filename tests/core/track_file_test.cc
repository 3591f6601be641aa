#include "lipcart/track_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "lipcart/c3d.h"
#include "lipcart/gltf.h"
#include "lipcart/labels.h"
#include "lipcart/trc.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

MarkerTrack MakeTrack() {
  MarkerTrack t;
  t.rate_hz = 100.0;
  t.marker_names = {"UL", "LL"};
  t.positions.resize(5, 6);
  for (int f = 0; f < 5; ++f) {
    for (int c = 0; c < 6; ++c) t.positions(f, c) = 10.0 * std::cos(0.5 * f + c);
  }
  return t;
}

class TrackFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lipcart_track_file_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Written(const std::string& name, const TrackFileOptions& options = {}) {
    const Status st = WriteTrackFile(track_, dir_ / name, options);
    EXPECT_TRUE(st.ok()) << st.ToString();
    auto text = ReadTextFile(dir_ / name);
    EXPECT_TRUE(text.ok());
    return text.ok() ? *text : "";
  }
  fs::path dir_;
  MarkerTrack track_ = MakeTrack();
};

TEST_F(TrackFileTest, WritesEachFormatWithItsOwnWriterInAnyCase) {
  EXPECT_EQ(Written("a.trc"), FormatTrc(track_, "a.trc"));
  EXPECT_EQ(Written("B.TRC"), FormatTrc(track_, "B.TRC"));
  EXPECT_EQ(Written("a.Csv"), FormatMarkerCsv(track_));
  EXPECT_EQ(Written("a.JSON"), FormatTrackJson(track_));
  EXPECT_EQ(Written("a.c3d"), *FormatC3d(track_));
  EXPECT_EQ(Written("a.gltf"), *FormatGltf(track_, GltfContainer::kGltf));
  EXPECT_EQ(Written("a.GLB"), *FormatGltf(track_, GltfContainer::kGlb));
}

TEST_F(TrackFileTest, PassesThePhonesToTheJsonWriter) {
  TrackFileOptions options;
  options.phones = {{"m", 0.0, 0.04}};
  const std::string text = Written("p.json", options);
  EXPECT_EQ(text, FormatTrackJson(track_, options.phones));
  EXPECT_THAT(text, HasSubstr("{\"phone\":\"m\",\"start\":0,\"end\":0.04}"));
}

TEST_F(TrackFileTest, RejectsAnUnknownExtensionListingTheSupportedOnes) {
  for (const char* name : {"a.xyz", "noext", "a.trc.bak"}) {
    const Status st = WriteTrackFile(track_, dir_ / name);
    ASSERT_FALSE(st.ok()) << name;
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(st.message(), HasSubstr(name));
    for (const auto& ext : SupportedTrackExtensions()) EXPECT_THAT(st.message(), HasSubstr(ext));
    EXPECT_FALSE(fs::exists(dir_ / name)) << "nothing is written for a bad extension";
  }
  EXPECT_THAT(CheckTrackFileExtension("a.xyz").message(), HasSubstr("unknown extension '.xyz'"));
  EXPECT_THAT(CheckTrackFileExtension("noext").message(), HasSubstr("no extension"));
  EXPECT_TRUE(CheckTrackFileExtension("X.GlTf").ok());
}

TEST_F(TrackFileTest, ReportsAnUnwritablePath) {
  const Status st = WriteTrackFile(track_, dir_ / "missing" / "a.json");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), StatusCode::kIoError);
  EXPECT_THAT(st.message(), HasSubstr("missing/a.json"));
}

}  // namespace
}  // namespace lipcart
