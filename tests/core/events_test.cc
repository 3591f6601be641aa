#include "lipcart/events.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lipcart {
namespace {

TEST(FindExtrema, FindsThePeaksAndTroughsOfASine) {
  // sin(2 pi t / 40): maxima at 10, 50, 90; minima at 30, 70.
  std::vector<double> x(100);
  for (int i = 0; i < 100; ++i) x[i] = 5.0 * std::sin(2 * M_PI * i / 40.0);
  const auto ext = FindExtrema(x.data(), 100, 0.5);
  ASSERT_EQ(ext.size(), 5u);
  const int frames[] = {10, 30, 50, 70, 90};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(ext[k].frame, frames[k]);
    EXPECT_EQ(ext[k].is_max, k % 2 == 0);
    EXPECT_NEAR(ext[k].prominence, 10.0, 1e-9);
  }
}

TEST(FindExtrema, IgnoresWigglesSmallerThanTheExcursion) {
  // A single hump with 0.1 mm ripple on it: only the hump is an event.
  std::vector<double> x(60);
  for (int i = 0; i < 60; ++i) {
    x[i] = 4.0 * std::exp(-0.5 * std::pow((i - 30) / 6.0, 2)) + 0.1 * ((i % 2) ? 1 : -1);
  }
  const auto ext = FindExtrema(x.data(), 60, 0.5);
  ASSERT_EQ(ext.size(), 1u);
  EXPECT_TRUE(ext[0].is_max);
  EXPECT_NEAR(ext[0].frame, 30, 1);
  EXPECT_TRUE(FindExtrema(x.data(), 60, 10.0).empty());
}

TEST(FindExtrema, NeverReportsTheEndFramesOfAMonotoneTrack) {
  std::vector<double> x(30);
  for (int i = 0; i < 30; ++i) x[i] = i;
  EXPECT_TRUE(FindExtrema(x.data(), 30, 0.5).empty());
}

TEST(ChooseEvent, PicksTheMostProminentEventInsideThePhone) {
  std::vector<Extremum> upper = {{12, true, 3, 0.8}, {18, false, 1, 2.5}};
  std::vector<Extremum> lower = {{15, false, -5, 6.0}, {40, true, 0, 9.0}};
  EXPECT_EQ(ChooseEvent(upper, lower, 10, 20, EventRule::kMostProminent), 15);
  EXPECT_EQ(ChooseEvent(upper, lower, 10, 14, EventRule::kMostProminent), 12);
  EXPECT_EQ(ChooseEvent(upper, lower, 16, 20, EventRule::kNearestCentre), 18);
  EXPECT_EQ(ChooseEvent(upper, lower, 10, 20, EventRule::kNearestCentre), 15);
  EXPECT_FALSE(ChooseEvent(upper, lower, 20, 39, EventRule::kMostProminent).has_value());
}

}  // namespace
}  // namespace lipcart
