#include "lipcart/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <functional>
#include <string>

namespace lipcart {
namespace {

constexpr double kPi = 3.14159265358979323846;
const FrameRate kNtsc{60000, 1001};

// One marker whose x follows f(t), y = 2 f(t), z = -f(t) + 5.
MarkerTrack Track(int frames, double rate_hz, const std::function<double(double)>& f) {
  MarkerTrack t;
  t.marker_names = {"UL"};
  t.rate_hz = rate_hz;
  t.positions.resize(frames, 3);
  for (int i = 0; i < frames; ++i) {
    const double v = f(i / rate_hz);
    t.positions.row(i) << v, 2 * v, 5 - v;
  }
  return t;
}

// Largest |x| of column 0 over frames whose time is in [t0, t1].
double PeakBetween(const MarkerTrack& t, double t0, double t1) {
  double peak = 0;
  for (int i = 0; i < t.num_frames(); ++i) {
    const double time = i / t.rate_hz;
    if (time >= t0 && time <= t1) peak = std::max(peak, std::abs(t.positions(i, 0)));
  }
  return peak;
}

TEST(ResampleTrack, KeepsAConstantTrackConstantWhenDownsamplingAndUpsampling) {
  for (const double rate : {500.0, 100.0, 30.0}) {
    const Result<MarkerTrack> r =
        ResampleTrack(Track(300, rate, [](double) { return 12.5; }), kNtsc);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    for (int i = 0; i < r->num_frames(); ++i) {
      ASSERT_NEAR(r->positions(i, 0), 12.5, 1e-12) << rate << " Hz, frame " << i;
      ASSERT_NEAR(r->positions(i, 1), 25.0, 1e-12) << rate << " Hz, frame " << i;
      ASSERT_NEAR(r->positions(i, 2), -7.5, 1e-12) << rate << " Hz, frame " << i;
    }
  }
}

TEST(ResampleTrack, ReproducesALinearRampAtExactNtscFrameTimesAwayFromTheEdges) {
  // 100 Hz -> 59.94 Hz: sigma = 0.5 / 59.94 s = 0.834 source samples, 4 sigma -> 4 taps each
  // side, plus 2 for the cubic: frames more than 0.1 s from either end are interior.
  const auto ramp = [](double t) { return 3.0 + 40.0 * t; };
  const MarkerTrack in = Track(200, 100.0, ramp);
  const Result<MarkerTrack> r = ResampleTrack(in, kNtsc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  int checked = 0;
  for (int n = 0; n < r->num_frames(); ++n) {
    const double t = n * 1001.0 / 60000.0;
    if (t < 0.1 || t > 1.99 - 0.1) continue;
    ASSERT_NEAR(r->positions(n, 0), ramp(t), 1e-9) << "frame " << n;
    ASSERT_NEAR(r->positions(n, 2), 5 - ramp(t), 1e-9) << "frame " << n;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(ResampleTrack, KeepsA2HzSineAt500HzWithin2PercentOfItsAmplitude) {
  const auto sine = [](double t) { return std::sin(2 * kPi * 2.0 * t); };
  const Result<MarkerTrack> r = ResampleTrack(Track(1500, 500.0, sine), kNtsc);  // 3 s
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const double peak = PeakBetween(*r, 0.2, 2.8);
  EXPECT_GT(peak, 0.98);
  EXPECT_LE(peak, 1.0);
  for (int n = 0; n < r->num_frames(); ++n) {
    const double t = kNtsc.FrameSeconds(n);
    if (t < 0.2 || t > 2.8) continue;
    ASSERT_NEAR(r->positions(n, 0), sine(t), 0.02) << "frame " << n;
  }
}

// The low-pass is a Gaussian with sigma = 0.5 / 59.94 s, whose gain at f Hz is
// exp(-2 pi^2 f^2 sigma^2): 0.424 at 25 Hz (above its -3 dB point of 22 Hz, just below the
// new Nyquist rate of 29.97 Hz) and 0.111 at 40 Hz.
double GaussianGain(double hz) {
  const double sigma = 0.5 / kNtsc.hz();
  return std::exp(-2 * kPi * kPi * hz * hz * sigma * sigma);
}

TEST(ResampleTrack, AttenuatesA25HzSineAt100HzByTheGaussianGain) {
  const auto sine = [](double t) { return std::sin(2 * kPi * 25.0 * t); };
  const Result<MarkerTrack> r = ResampleTrack(Track(400, 100.0, sine), kNtsc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const double peak = PeakBetween(*r, 0.2, 3.8);
  EXPECT_NEAR(peak, GaussianGain(25.0), 0.01);
  EXPECT_LT(peak, 0.45);
}

TEST(ResampleTrack, StronglyAttenuatesA40HzSineAboveTheNewNyquistRate) {
  // Unfiltered, 40 Hz would alias to a full-size 19.94 Hz wave at 59.94 Hz.
  const auto sine = [](double t) { return std::sin(2 * kPi * 40.0 * t); };
  const Result<MarkerTrack> r = ResampleTrack(Track(400, 100.0, sine), kNtsc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_LT(PeakBetween(*r, 0.2, 3.8), GaussianGain(40.0) + 0.01);
}

TEST(ResampleTrack, ProducesExactlyTheFramesUpToTheLastSourceSample) {
  struct Case {
    int frames;
    double rate_hz;
    FrameRate target;
    int expected;
  };
  const Case cases[] = {
      {966, 500.0, kNtsc, 116},          // 1.930 s * 59.94 = 115.68 -> frames 0..115
      {262, 100.0, kNtsc, 157},          // 2.61 s -> 156.44
      {101, 100.0, {50, 1}, 51},         // 1 s exactly -> frame 50 lands on the last sample
      {3, 120000.0 / 1001.0, kNtsc, 2},  // last sample exactly at NTSC frame 1
      {1, 100.0, kNtsc, 1},              // a single sample gives a single frame
      {10, 30.0, {60, 1}, 19},           // upsampling: 0.3 s at 60 Hz -> frames 0..18
  };
  for (const Case& c : cases) {
    const Result<MarkerTrack> r =
        ResampleTrack(Track(c.frames, c.rate_hz, [](double t) { return t; }), c.target);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->num_frames(), c.expected) << c.frames << " frames at " << c.rate_hz << " Hz";
    EXPECT_DOUBLE_EQ(r->rate_hz, c.target.hz());
    EXPECT_EQ(r->marker_names, (std::vector<std::string>{"UL"}));
  }
}

TEST(ResampleTrack, CopiesTheInputExactlyWhenTheRatesAgree) {
  const auto wiggle = [](double t) { return std::sin(37 * t) * 10 + t * t; };
  const MarkerTrack ntsc = Track(50, 60000.0 / 1001.0, wiggle);
  const Result<MarkerTrack> same = ResampleTrack(ntsc, kNtsc);
  ASSERT_TRUE(same.ok()) << same.status().ToString();
  EXPECT_EQ(same->positions, ntsc.positions);

  // A TRC header rounds 59.94005994005994 to 59.94005994; that is still "the same rate".
  MarkerTrack rounded = ntsc;
  rounded.rate_hz = 59.94005994;
  const Result<MarkerTrack> r = ResampleTrack(rounded, kNtsc);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->positions, ntsc.positions);
  EXPECT_DOUBLE_EQ(r->rate_hz, kNtsc.hz());
}

TEST(ResampleTrack, UpsamplingPassesThroughTheSourceSamples) {
  const auto wiggle = [](double t) { return std::sin(5 * t) * 10 + 3 * t; };
  const MarkerTrack in = Track(30, 30.0, wiggle);
  const Result<MarkerTrack> r = ResampleTrack(in, FrameRate{60, 1});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->num_frames(), 59);
  for (int k = 0; k < in.num_frames(); ++k) {
    EXPECT_DOUBLE_EQ(r->positions(2 * k, 0), in.positions(k, 0)) << "sample " << k;
  }
  // Midpoints lie on the Catmull-Rom curve: (-p0 + 9 p1 + 9 p2 - p3) / 16.
  const auto& p = in.positions;
  EXPECT_NEAR(r->positions(11, 0), (-p(4, 0) + 9 * p(5, 0) + 9 * p(6, 0) - p(7, 0)) / 16, 1e-12);
}

TEST(ResampleTrack, RejectsEmptyTracksAndBadRates) {
  MarkerTrack empty;
  empty.marker_names = {"UL"};
  empty.rate_hz = 100;
  empty.positions.resize(0, 3);
  const Result<MarkerTrack> a = ResampleTrack(empty, kNtsc);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(a.status().message(), "cannot resample an empty track");

  MarkerTrack zero_rate = Track(10, 100, [](double t) { return t; });
  zero_rate.rate_hz = 0;
  const Result<MarkerTrack> b = ResampleTrack(zero_rate, kNtsc);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(b.status().message().find("non-positive rate"), std::string::npos);

  const Result<MarkerTrack> c =
      ResampleTrack(Track(10, 100, [](double t) { return t; }), FrameRate{0, 1});
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().message(), "invalid target frame rate 0/1");

  // A rate 10^4 times off is a broken header, not something to filter for hours.
  MarkerTrack absurd = Track(10, 1e9, [](double t) { return t; });
  const Result<MarkerTrack> d = ResampleTrack(absurd, kNtsc);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kOutOfRange);
  absurd.rate_hz = 1e-3;
  EXPECT_EQ(ResampleTrack(absurd, kNtsc).status().code(), StatusCode::kOutOfRange);
}

TEST(ResampleTrack, ResamplesAnHourOf58MarkersToTheExactFrameGrid) {
  MarkerTrack in;
  for (int m = 0; m < 58; ++m) {
    in.marker_names.push_back(std::string("M").append(std::to_string(m)));
  }
  in.rate_hz = 100.0;
  in.positions = Eigen::VectorXd::LinSpaced(3600 * 100, -50, 50).replicate(1, 3 * 58);
  const Result<MarkerTrack> r = ResampleTrack(in, kNtsc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->num_frames(), 215784);  // floor(3599.99 s * 59.94) + 1 = 215783 + 1
  EXPECT_NEAR(r->positions(100000, 17), -50 + 100.0 * (100000 * 1001.0 / 600.0) / 359999, 1e-9);
}

}  // namespace
}  // namespace lipcart
