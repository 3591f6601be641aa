#include "lipcart/spline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lipcart {
namespace {

const std::vector<double> kTimes = {0.1, 0.25, 0.3, 0.7, 1.2};
const std::vector<float> kValues = {1, -1, 4, 0, 2, 5, -3, 1, 0, 0};  // 2 dims

float At(double t, int d, Interpolation mode = Interpolation::kCatmullRom) {
  float out[2];
  EvaluateSpline(kTimes.data(), kValues.data(), nullptr, kTimes.size(), 2, t, mode, out);
  return out[d];
}

TEST(CatmullRom, PassesThroughItsControlPoints) {
  for (size_t i = 0; i < kTimes.size(); ++i) {
    for (int d = 0; d < 2; ++d) EXPECT_FLOAT_EQ(At(kTimes[i], d), kValues[i * 2 + d]);
  }
}

TEST(CatmullRom, HasAContinuousFirstDerivativeAtEveryKnot) {
  // Second-order one-sided differences; a kink would differ by the size of the slopes.
  const double h = 1e-3;
  for (size_t i = 0; i < kTimes.size(); ++i) {
    for (int d = 0; d < 2; ++d) {
      const double t = kTimes[i];
      const double left = (3 * At(t, d) - 4 * At(t - h, d) + At(t - 2 * h, d)) / (2 * h);
      const double right = (-3 * At(t, d) + 4 * At(t + h, d) - At(t + 2 * h, d)) / (2 * h);
      EXPECT_NEAR(left, right, 0.2 + 1e-2 * std::abs(left)) << "knot " << i << " dim " << d;
    }
  }
}

TEST(CatmullRom, UsesTheNonUniformCentralDifferenceAsTangent) {
  // Tangent at knot 2 = (p3 - p1) / (t3 - t1); dim 0: (-3 - 4) / (0.7 - 0.25).
  const double h = 1e-4, t = kTimes[2];
  const double slope = (-3 * At(t, 0) + 4 * At(t + h, 0) - At(t + 2 * h, 0)) / (2 * h);
  EXPECT_NEAR(slope, (-3.0 - 4.0) / (0.7 - 0.25), 0.05);
}

TEST(CatmullRom, HoldsTheEndValuesOutsideTheKnots) {
  EXPECT_FLOAT_EQ(At(0.0, 0), 1.0f);
  EXPECT_FLOAT_EQ(At(-5.0, 1), -1.0f);
  EXPECT_FLOAT_EQ(At(3.0, 0), 0.0f);
  // Zero end tangents: the curve leaves the first knot flat.
  const double h = 1e-5;
  EXPECT_NEAR((At(kTimes[0] + h, 0) - At(kTimes[0], 0)) / h, 0.0, 0.01);
}

TEST(CatmullRom, FlatKnotsHoldTheirValueBetweenThem) {
  const double times[4] = {0, 1, 2, 3};
  const float values[4] = {5, 1, 1, 7};
  const uint8_t flat[4] = {0, 1, 1, 0};
  float out;
  for (double t = 1; t <= 2; t += 0.05) {
    EvaluateSpline(times, values, flat, 4, 1, t, Interpolation::kCatmullRom, &out);
    EXPECT_FLOAT_EQ(out, 1.0f) << t;
  }
  EvaluateSpline(times, values, nullptr, 4, 1, 1.5, Interpolation::kCatmullRom, &out);
  EXPECT_LT(out, 0.9f);  // without the flags the curve dips between the equal knots
}

TEST(LinearInterpolation, IsPiecewiseLinearBetweenKnots) {
  EXPECT_FLOAT_EQ(At(0.5, 0, Interpolation::kLinear), 0.5f * (2 + -3));
  EXPECT_FLOAT_EQ(At(0.175, 1, Interpolation::kLinear), 0.5f * (-1 + 0));
}

TEST(EvaluateSpline, GivesTheSameValueWhateverTheSegmentHint) {
  float a[2], b[2];
  for (double t = 0; t < 1.4; t += 0.01) {
    EvaluateSpline(kTimes.data(), kValues.data(), nullptr, 5, 2, t, Interpolation::kCatmullRom, a,
                   0);
    EvaluateSpline(kTimes.data(), kValues.data(), nullptr, 5, 2, t, Interpolation::kCatmullRom, b,
                   3);
    EXPECT_EQ(a[0], b[0]);
    EXPECT_EQ(a[1], b[1]);
  }
}

TEST(EvaluateSpline, ReturnsTheSingleKnotEverywhere) {
  const double t = 0.3;
  const float v[3] = {1, 2, 3};
  float out[3];
  EvaluateSpline(&t, v, nullptr, 1, 3, 7.0, Interpolation::kCatmullRom, out);
  EXPECT_EQ(out[2], 3.0f);
}

}  // namespace
}  // namespace lipcart
