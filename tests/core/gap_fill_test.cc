#include "lipcart/gap_fill.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lipcart {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Two markers moving like speech: a few Hz, several mm, at 59.94 Hz.
MarkerTrack SmoothTrack(int frames) {
  MarkerTrack t;
  t.marker_names = {"LipA", "CheekB"};
  t.rate_hz = 60000.0 / 1001.0;
  t.positions.resize(frames, 6);
  for (int f = 0; f < frames; ++f) {
    const double s = f / t.rate_hz;
    for (int c = 0; c < 6; ++c) {
      t.positions(f, c) =
          10.0 * c + 4.0 * std::sin(2 * M_PI * 2.5 * s + c) + 1.5 * std::cos(2 * M_PI * 0.7 * s);
    }
  }
  return t;
}

void Blank(MarkerTrack* t, int marker, int first, int last) {
  for (int f = first; f <= last; ++f) t->positions.row(f).segment<3>(3 * marker).setConstant(kNaN);
}

TEST(FillGaps, RestoresARemovedShortRunWithinASmallError) {
  const MarkerTrack truth = SmoothTrack(200);
  MarkerTrack t = truth;
  Blank(&t, 0, 80, 85);  // 6 samples = 0.1 s
  auto gaps = FillGaps(&t, GapFillOptions{});
  ASSERT_TRUE(gaps.ok()) << gaps.status().ToString();
  ASSERT_EQ(gaps->size(), 1u);
  EXPECT_EQ((*gaps)[0].marker, "LipA");
  EXPECT_EQ((*gaps)[0].first, 80);
  EXPECT_EQ((*gaps)[0].samples(), 6);
  EXPECT_TRUE((*gaps)[0].filled);
  ASSERT_TRUE(t.positions.allFinite());
  const double max_error = (t.positions - truth.positions).cwiseAbs().maxCoeff();
  // The signal moves up to 4 mm in the gap; a straight line would miss by ~1 mm.
  EXPECT_LT(max_error, 0.1) << max_error;
  // Samples outside the gap are untouched.
  EXPECT_EQ(t.positions.topRows(80), truth.positions.topRows(80));
  EXPECT_EQ(t.positions.rightCols(3), truth.positions.rightCols(3));
}

TEST(FillGaps, TreatsOneNanCoordinateAsTheWholeMarkerMissing) {
  MarkerTrack t = SmoothTrack(50);
  t.positions(20, 4) = kNaN;
  auto gaps = FillGaps(&t, GapFillOptions{});
  ASSERT_TRUE(gaps.ok());
  ASSERT_EQ(gaps->size(), 1u);
  EXPECT_EQ((*gaps)[0].marker, "CheekB");
  EXPECT_TRUE(t.positions.allFinite());
}

TEST(FillGaps, ReportsARunLongerThanTheMaximumAsNotFilledAndKeepsTheTrackFinite) {
  MarkerTrack t = SmoothTrack(300);
  Blank(&t, 1, 100, 159);  // 60 samples, 1 s
  Blank(&t, 0, 10, 12);    // 3 samples
  auto gaps = FillGaps(&t, GapFillOptions{.max_gap_s = 0.1});
  ASSERT_TRUE(gaps.ok());
  ASSERT_EQ(gaps->size(), 2u);
  EXPECT_TRUE((*gaps)[0].filled);
  EXPECT_FALSE((*gaps)[1].filled);
  EXPECT_EQ((*gaps)[1].marker, "CheekB");
  EXPECT_NEAR((*gaps)[1].start_s, 100 * 1001.0 / 60000.0, 1e-12);
  EXPECT_NEAR((*gaps)[1].end_s, 159 * 1001.0 / 60000.0, 1e-12);
  EXPECT_TRUE(t.positions.allFinite());
}

TEST(FillGaps, HoldsTheNearestSampleAtEitherEnd) {
  MarkerTrack t = SmoothTrack(40);
  const Eigen::RowVectorXd first_seen = t.positions.row(3), last_seen = t.positions.row(35);
  Blank(&t, 0, 0, 2);
  Blank(&t, 0, 36, 39);
  ASSERT_TRUE(FillGaps(&t, GapFillOptions{}).ok());
  for (int f = 0; f < 3; ++f) EXPECT_EQ(t.positions.row(f).head(3), first_seen.head(3));
  for (int f = 36; f < 40; ++f) EXPECT_EQ(t.positions.row(f).head(3), last_seen.head(3));
}

TEST(FillGaps, RejectsAMarkerWithNoSamplesNamingIt) {
  MarkerTrack t = SmoothTrack(20);
  Blank(&t, 1, 0, 19);
  auto gaps = FillGaps(&t, GapFillOptions{});
  ASSERT_FALSE(gaps.ok());
  EXPECT_NE(gaps.status().message().find("marker CheekB has no samples"), std::string::npos);
}

TEST(FillGaps, LeavesACompleteTrackAlone) {
  const MarkerTrack truth = SmoothTrack(30);
  MarkerTrack t = truth;
  auto gaps = FillGaps(&t, GapFillOptions{});
  ASSERT_TRUE(gaps.ok());
  EXPECT_TRUE(gaps->empty());
  EXPECT_EQ(t.positions, truth.positions);
}

}  // namespace
}  // namespace lipcart
