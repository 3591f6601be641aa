// Reads the real EMA recordings in ../shared/real-samples (see its README.md; the data are
// not copied into the repo) and checks them against the README's table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/resample.h"
#include "lipcart/trc.h"

#ifndef LIPCART_SOURCE_DIR
#error "LIPCART_SOURCE_DIR must name the repository root"
#endif

namespace lipcart {
namespace {

namespace fs = std::filesystem;

struct Expected {
  double rate_hz;
  int frames;
  std::vector<std::string> markers;
};

// The README's Files table.
const std::map<std::string, Expected>& ExpectedSamples() {
  static const auto* table = new std::map<std::string, Expected>{
      {"fsew0_001", {500, 966, {"UL", "LL", "JAW", "TT", "TB", "TD", "VEL", "UI", "BN"}}},
      {"F01_B01_S01_R01_N",
       {100, 262, {"UL", "LL", "LIP_CORNER_L", "JAW", "JAW_L", "TT", "TB", "TD"}}},
      {"F01_B01_S01_R01_F", {100, 209, {"UL", "LL", "LIP_CORNER_L", "JAW", "TT", "TB", "TD"}}},
      {"M01_B01_S01_R01_N",
       {100, 270, {"UL", "LL", "LIP_CORNER_L", "JAW", "JAW_L", "TT", "TB", "TD"}}},
      {"M04_B02_S44_R01_N", {100, 255, {"UL", "LL", "JAW", "TT", "TB", "TD"}}},
  };
  return *table;
}

// README: lowercase ARPAbet without stress digits, silence = sil.
const std::set<std::string>& Arpabet() {
  static const auto* set = [] {
    auto* s = new std::set<std::string>;
    std::istringstream in(
        "aa ae ah ao aw ay b ch d dh eh er ey f g hh ih iy jh k l m n ng ow oy p r s sh t th "
        "uh uw v w y z zh sil");
    for (std::string p; in >> p;) s->insert(p);
    return s;
  }();
  return *set;
}

fs::path SamplesDir() { return fs::path(LIPCART_SOURCE_DIR) / ".." / "shared" / "real-samples"; }

std::vector<fs::path> TrcFiles() {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(SamplesDir(), ec)) {
    if (entry.path().extension() == ".trc") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Largest and smallest distance between UL and LL over all frames.
std::pair<double, double> LipDistanceRange(const MarkerTrack& t) {
  const int ul = t.FindMarker("UL"), ll = t.FindMarker("LL");
  const Eigen::MatrixXd d = t.positions.middleCols(3 * ul, 3) - t.positions.middleCols(3 * ll, 3);
  const Eigen::VectorXd norms = d.rowwise().norm();
  return {norms.minCoeff(), norms.maxCoeff()};
}

TEST(RealSamples, EveryTrcMatchesTheReadmeTableAndItsLabels) {
  if (!fs::is_directory(SamplesDir())) GTEST_SKIP() << SamplesDir() << " is absent";
  const std::vector<fs::path> files = TrcFiles();
  ASSERT_FALSE(files.empty()) << "no .trc files in " << SamplesDir();
  std::set<std::string> seen;
  for (const fs::path& trc : files) {
    SCOPED_TRACE(trc.string());
    const std::string id = trc.stem().string();
    const Result<MarkerTrack> track = ReadTrcFile(trc);
    ASSERT_TRUE(track.ok()) << track.status().ToString();
    EXPECT_GE(track->FindMarker("UL"), 0);
    EXPECT_GE(track->FindMarker("LL"), 0);

    const auto expected = ExpectedSamples().find(id);
    ASSERT_NE(expected, ExpectedSamples().end()) << id << " is not in the README table";
    seen.insert(id);
    EXPECT_DOUBLE_EQ(track->rate_hz, expected->second.rate_hz);
    EXPECT_EQ(track->num_frames(), expected->second.frames);
    EXPECT_EQ(track->marker_names, expected->second.markers);

    // README: lips 16-36 mm apart overall; y is vertical, so the upper lip is above the lower.
    const auto [closest, widest] = LipDistanceRange(*track);
    EXPECT_GT(closest, 15.0);
    EXPECT_LT(widest, 37.0);
    const int ul = track->FindMarker("UL"), ll = track->FindMarker("LL");
    EXPECT_GT(track->positions.col(3 * ul + 1).mean(), track->positions.col(3 * ll + 1).mean());

    fs::path lab = trc;
    lab.replace_extension(".lab");
    const Result<std::vector<LabelSegment>> labels = ReadHtkLabelFile(lab);
    ASSERT_TRUE(labels.ok()) << labels.status().ToString();
    ASSERT_FALSE(labels->empty());
    EXPECT_EQ(labels->front().start, 0);
    EXPECT_EQ(labels->front().label, "sil");
    // Duration = frames / rate (frame k, 1-based, at (k-1)/rate); labels never run past it.
    const Ticks duration = std::llround(track->num_frames() / track->rate_hz * kTicksPerSecond);
    EXPECT_LE(labels->back().end, duration);
    for (const LabelSegment& seg : *labels) {
      EXPECT_TRUE(Arpabet().count(seg.label)) << "label '" << seg.label << "' line " << seg.line;
    }

    const FrameRate ntsc{60000, 1001};
    const Result<MarkerTrack> resampled = ResampleTrack(*track, ntsc);
    ASSERT_TRUE(resampled.ok()) << resampled.status().ToString();
    const double last_time = (track->num_frames() - 1) / track->rate_hz;
    EXPECT_EQ(resampled->num_frames(), static_cast<int>(std::floor(last_time * ntsc.hz())) + 1);
    EXPECT_EQ(resampled->marker_names, track->marker_names);
    EXPECT_TRUE(resampled->positions.allFinite());
    const auto [r_closest, r_widest] = LipDistanceRange(*resampled);
    EXPECT_GE(r_closest, closest - 0.5);  // filtering can only narrow the range, up to rounding
    EXPECT_LE(r_widest, widest + 0.5);
  }
  EXPECT_EQ(seen.size(), ExpectedSamples().size()) << "some README samples are missing";
}

TEST(RealSamples, Fsew0HasTheReadmeLabelsAndIsClippedToTheTrack) {
  const fs::path lab = SamplesDir() / "fsew0_001.lab";
  if (!fs::exists(lab)) GTEST_SKIP() << lab << " is absent";
  const Result<std::vector<LabelSegment>> labels = ReadHtkLabelFile(lab);
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();
  ASSERT_EQ(labels->size(), 16u);
  EXPECT_EQ((*labels)[1].start, 3500000);  // README: `3500000 4200000 dh` = 0.35-0.42 s
  EXPECT_EQ((*labels)[1].end, 4200000);
  EXPECT_EQ((*labels)[1].label, "dh");
  EXPECT_EQ(labels->back().end, 19320000);  // last sil cut at the 1.932 s track end

  const Result<MarkerTrack> track = ReadTrcFile(SamplesDir() / "fsew0_001.trc");
  ASSERT_TRUE(track.ok()) << track.status().ToString();
  // First row of the file: UL = (0, 4.945648, 8.144984); MOCHA is midsagittal, so x is 0.
  EXPECT_DOUBLE_EQ(track->positions(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(track->positions(0, 1), 4.945648);
  EXPECT_DOUBLE_EQ(track->positions(0, 2), 8.144984);
  EXPECT_EQ(track->positions.col(3 * track->FindMarker("LL")).cwiseAbs().maxCoeff(), 0.0);
}

TEST(RealSamples, FormatTrcReproducesEveryRealFile) {
  if (!fs::is_directory(SamplesDir())) GTEST_SKIP() << SamplesDir() << " is absent";
  for (const fs::path& trc : TrcFiles()) {
    SCOPED_TRACE(trc.string());
    const Result<MarkerTrack> track = ReadTrcFile(trc);
    ASSERT_TRUE(track.ok()) << track.status().ToString();
    const Result<MarkerTrack> again = ParseTrc(FormatTrc(*track, trc.filename().string()), "copy");
    ASSERT_TRUE(again.ok()) << again.status().ToString();
    EXPECT_EQ(again->marker_names, track->marker_names);
    EXPECT_DOUBLE_EQ(again->rate_hz, track->rate_hz);
    EXPECT_LE((again->positions - track->positions).cwiseAbs().maxCoeff(), 1e-6);

    // The rows were written with 6 decimals too, so from the marker-name line on (line 4)
    // our output is byte-identical to the file.
    const Result<std::string> original = ReadTextFile(trc);
    ASSERT_TRUE(original.ok()) << original.status().ToString();
    const std::string ours = FormatTrc(*track, trc.filename().string());
    EXPECT_EQ(ours.substr(ours.find("Frame#")), original->substr(original->find("Frame#")));
  }
}

}  // namespace
}  // namespace lipcart
