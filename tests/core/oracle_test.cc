// The oracle (paper, section 7) on constructed tracks with known answers, and on the real
// EMA recordings in ../shared/real-samples when they are there.
#include "lipcart/oracle.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "lipcart/refspeaker/reference_speaker.h"
#include "lipcart/trc.h"

#ifndef LIPCART_SOURCE_DIR
#error "LIPCART_SOURCE_DIR must name the repository root"
#endif

namespace lipcart {
namespace {

namespace fs = std::filesystem;

constexpr FrameRate k100Hz{100, 1};

OracleOptions UlLl() {
  OracleOptions o;
  o.frame_rate = k100Hz;
  o.upper_lip = "UL";
  o.lower_lip = "LL";
  return o;
}

// A track made by the library's Catmull-Rom spline from one knot per phone. Interior
// phones' knots alternate high/low on both lips with equal neighbours, so each knot has a
// zero tangent and is exactly a lip extremum on a frame; the two silences' knots sit at
// their centres. Every other coordinate takes arbitrary values at the knots.
Utterance SplineUtterance(int interior_phones, uint64_t seed) {
  const PhoneSet& ps = DefaultEnglishPhoneSet();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-2.0, 2.0);
  Utterance u;
  u.id = "spline";
  u.track.marker_names = {"UL", "LL", "JAW"};
  u.track.rate_hz = 100;
  const char* names[] = {"aa", "b", "iy", "m", "ow", "f", "ae", "p"};
  std::vector<double> times;
  std::vector<float> values;
  auto knot = [&](double t, int k) {
    const double s = k % 2 ? 3.0 : -3.0;
    times.push_back(t);
    for (double v : {jitter(rng), 6 + s, 10 + jitter(rng), jitter(rng), -20 - 1.5 * s,
                     9 + jitter(rng), jitter(rng), -35 - s + jitter(rng), jitter(rng)}) {
      values.push_back(static_cast<float>(v));
    }
  };
  u.phones.push_back({ps.silence(), 0, 2000000});  // 0.2 s, knot at its centre (frame 10)
  knot(0.10, 0);
  for (int i = 0; i < interior_phones; ++i) {
    const Ticks start = u.phones.back().end, end = start + 1200000;  // 12 frames each
    u.phones.push_back({ps.Find(names[i % 8]).value(), start, end});
    knot(TicksToSeconds(start) + 0.05, i + 1);  // an interior frame
  }
  const Ticks start = u.phones.back().end;
  u.phones.push_back({ps.silence(), start, start + 2000000});
  knot(TicksToSeconds(start) + 0.10, interior_phones + 1);

  const auto frames = static_cast<int>(k100Hz.FramesCovering(u.phones.back().end));
  u.track.positions.resize(frames, 9);
  float out[9];
  for (int f = 0; f < frames; ++f) {
    EvaluateSpline(times.data(), values.data(), nullptr, times.size(), 9, k100Hz.FrameSeconds(f),
                   Interpolation::kCatmullRom, out);
    for (int d = 0; d < 9; ++d) u.track.positions(f, d) = out[d];
  }
  return u;
}

const OracleVariant& Variant(const OracleReport& r, const std::string& key) {
  for (const auto& v : r.variants) {
    if (v.key == key) return v;
  }
  ADD_FAILURE() << "no variant " << key;
  return r.variants.front();
}

TEST(Oracle, ReproducesATrackTheSplineBuiltFromKnotsAtPhoneEvents) {
  const Utterance u = SplineUtterance(12, 3);
  auto report = RunOracle({u}, DefaultEnglishPhoneSet(), UlLl());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  const OracleVariant& lips = Variant(*report, "lip_events_catmull_rom");
  EXPECT_EQ(lips.knots, 14);
  EXPECT_EQ(lips.from_event, 12);  // every interior phone; the silences use their centres
  EXPECT_LT(lips.metrics.all.Rmse(), 1e-4);
  EXPECT_LT(lips.metrics.aperture.Rmse(), 1e-4);
  EXPECT_GT(lips.metrics.PooledApertureCorrelation(), 1 - 1e-9);
  // The same knots joined by straight lines, or phone-centre knots, are not the track.
  EXPECT_GT(Variant(*report, "lip_events_linear").metrics.all.Rmse(), 0.05);
  EXPECT_GT(Variant(*report, "phone_centre_catmull_rom").metrics.all.Rmse(), 0.05);
}

TEST(Oracle, LipsLevelAtEventsStopsOvershootInTheLipsAndLeavesTheOtherCoordinatesCatmullRom) {
  // Three markers (9 coordinates); y (1, 4) are the lips. The event knots 1 (a maximum) and
  // 2 (a minimum) have unequal neighbours, so plain Catmull-Rom overshoots both.
  OracleKnots k;
  k.offset = Eigen::VectorXd::Zero(9);
  k.times = {0.10, 0.30, 0.45, 0.70};
  k.at_event = {0, 1, 1, 0};
  const float lip[4] = {0, 10, 6, 14};
  for (int i = 0; i < 4; ++i) {
    for (int d = 0; d < 9; ++d) {
      const bool is_lip = d == 1 || d == 4;
      k.values.push_back(is_lip ? lip[i] * (d == 4 ? -1.0f : 1.0f) : static_cast<float>(i * d % 5));
    }
  }
  const int frames = 80;
  const Eigen::MatrixXd plain = ResynthesizeKnots(k, frames, k100Hz, Interpolation::kCatmullRom);
  const Eigen::MatrixXd level = ResynthesizeKnots(k, frames, k100Hz, Interpolation::kCatmullRom,
                                                  EventTangent::kLipsLevel, {1, 4});
  // Between the two events (frames 30..45) the level curve stays inside [6, 10]; plain leaves it.
  const auto between = [](const Eigen::MatrixXd& m, int c) { return m.col(c).segment(30, 16); };
  EXPECT_GT(between(plain, 1).maxCoeff(), 10.05);
  EXPECT_LT(between(plain, 1).minCoeff(), 5.99);
  EXPECT_LE(between(level, 1).maxCoeff(), 10.0 + 1e-5);
  EXPECT_GE(between(level, 1).minCoeff(), 6.0 - 1e-5);
  EXPECT_GE(between(level, 4).minCoeff(), -10.0 - 1e-5);
  // The event frames 30 and 45 are the level curve's extrema, as in the track they came from.
  EXPECT_TRUE(level(29, 1) <= level(30, 1) && level(31, 1) <= level(30, 1));
  EXPECT_TRUE(level(44, 1) >= level(45, 1) && level(46, 1) >= level(45, 1));
  EXPECT_FALSE(plain(29, 1) <= plain(30, 1) && plain(31, 1) <= plain(30, 1));
  for (int d : {0, 2, 3, 5, 6, 7, 8}) EXPECT_EQ(level.col(d), plain.col(d)) << "column " << d;
  // Linear interpolation has no tangents to change.
  EXPECT_EQ(ResynthesizeKnots(k, frames, k100Hz, Interpolation::kLinear, EventTangent::kLipsLevel,
                              {1, 4}),
            ResynthesizeKnots(k, frames, k100Hz, Interpolation::kLinear));
}

TEST(Oracle, KnotsAreWholeFramesAtTheEventTimes) {
  const Utterance u = SplineUtterance(4, 5);
  const OracleKnots k = OracleTargets(u, TargetSource::kLipEvents, 0, 1, k100Hz, UlLl());
  ASSERT_EQ(k.times.size(), 6u);
  EXPECT_NEAR(k.times[1], 0.25, 1e-12);  // frame 25, inside the first interior phone
  EXPECT_EQ(k.at_event, (std::vector<uint8_t>{0, 1, 1, 1, 1, 0}));
  for (int d = 0; d < 9; ++d) {
    EXPECT_NEAR(k.values[9 + static_cast<size_t>(d)] + k.offset(d), u.track.positions(25, d), 1e-5);
  }
  const OracleKnots centres = OracleTargets(u, TargetSource::kPhoneCentre, 0, 1, k100Hz, UlLl());
  EXPECT_EQ(centres.from_event, 0);
  EXPECT_NEAR(centres.times[1], 0.26, 1e-12);  // [0.20, 0.32)
}

TEST(Oracle, MeasuresKltDimensionsOnlyWhenUtterancesShareMarkers) {
  // Rank-2 data: two latent tracks mixed into 9 coordinates.
  std::vector<Utterance> utts;
  for (int i = 0; i < 8; ++i) {
    Utterance u = SplineUtterance(6, 10 + static_cast<uint64_t>(i));
    const Eigen::MatrixXd& p = u.track.positions;
    Eigen::MatrixXd mix = Eigen::MatrixXd::Zero(2, 9);
    mix.row(0) << 1, 2, 0, 0, 1, 0, 3, 0, 1;
    mix.row(1) << 0, 1, 1, 2, 0, 1, 0, 1, 0;
    u.track.positions = p.leftCols(2) * mix;
    utts.push_back(std::move(u));
  }
  OracleOptions o = UlLl();
  o.klt_dims = {1, 2, 5, 30};
  const KltClaim claim = MeasureKlt(utts, o);
  ASSERT_TRUE(claim.note.empty()) << claim.note;
  EXPECT_EQ(claim.fit_utterances, 2);
  EXPECT_EQ(claim.held_out_utterances, 6);
  ASSERT_EQ(claim.rows.size(), 4u);
  EXPECT_LT(claim.rows[0].variance_explained_held_out, 0.999);
  EXPECT_NEAR(claim.rows[1].variance_explained_held_out, 1.0, 1e-9);
  EXPECT_NEAR(claim.rows[2].rmse_mm, 0.0, 1e-6);
  EXPECT_TRUE(claim.rows[3].skipped);  // 30 > 9 input dims

  utts[3].track.marker_names[2] = "TT";
  EXPECT_NE(MeasureKlt(utts, o).note.find("marker sets differ"), std::string::npos);
}

TEST(Oracle, AMissingLipMarkerIsAnErrorNamingTheUtterance) {
  Utterance u = SplineUtterance(3, 1);
  u.id = "f07";
  u.track.marker_names[1] = "LowerLip";
  auto report = RunOracle({u}, DefaultEnglishPhoneSet(), UlLl());
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.status().message().find("'LL' is not in f07.trc (--lower-lip)"),
            std::string::npos)
      << report.status().ToString();
}

TEST(Oracle, LoadsUtterancesWithDifferentMarkerSetsOneByOne) {
  const fs::path dir = fs::temp_directory_path() / ("lipcart_oracle_" + std::to_string(getpid()));
  fs::remove_all(dir);
  for (int i = 0; i < 2; ++i) {
    auto u =
        refspeaker::Speak("r" + std::to_string(i + 1), refspeaker::RandomPhoneSequence(3, 7), 7);
    ASSERT_TRUE(u.ok());
    if (i == 1) {  // drop the last marker
      u->track.marker_names.pop_back();
      u->track.positions.conservativeResize(Eigen::NoChange, u->track.positions.cols() - 3);
    }
    ASSERT_TRUE(refspeaker::WriteUtterance(*u, dir).ok());
  }
  auto utts = LoadUtterances(dir, DefaultEnglishPhoneSet(), CorpusOptions{}, false);
  ASSERT_TRUE(utts.ok()) << utts.status().ToString();
  ASSERT_EQ(utts->size(), 2u);
  EXPECT_EQ((*utts)[0].track.num_markers(), 58);
  EXPECT_EQ((*utts)[1].track.num_markers(), 57);
  auto report = RunOracle(*utts, DefaultEnglishPhoneSet(), OracleOptions{});
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_FALSE(report->klt.note.empty());
  EXPECT_FALSE(LoadUtterances(dir, DefaultEnglishPhoneSet(), CorpusOptions{}, true).ok());
  EXPECT_FALSE(LoadUtterances(dir / "none", DefaultEnglishPhoneSet(), CorpusOptions{}, false).ok());
  fs::remove_all(dir);
}

// Paper 7b/7c on real recordings: one target per phone at the lip events, Catmull-Rom.
TEST(Oracle, OnTheRealEmaSamplesLipEventTargetsReproduceTheApertureWithCorrelationAbove09) {
  const fs::path dir = fs::path(LIPCART_SOURCE_DIR) / ".." / "shared" / "real-samples";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) GTEST_SKIP() << dir << " is absent";
  CorpusOptions copt;
  copt.upper_lip = "UL";
  copt.lower_lip = "LL";
  auto utts = LoadUtterances(dir, DefaultEnglishPhoneSet(), copt, false);
  ASSERT_TRUE(utts.ok()) << utts.status().ToString();
  OracleOptions o;
  o.upper_lip = "UL";
  o.lower_lip = "LL";
  auto report = RunOracle(*utts, DefaultEnglishPhoneSet(), o);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_FALSE(report->klt.note.empty());  // the files' marker sets differ
  for (const auto& v : report->variants) {
    EXPECT_TRUE(std::isfinite(v.metrics.all.Rmse())) << v.key;
    std::printf("%-44s RMSE %.4f mm, aperture RMSE %.4f mm, r %.4f\n", v.label.c_str(),
                v.metrics.all.Rmse(), v.metrics.aperture.Rmse(),
                v.metrics.PooledApertureCorrelation());
  }
  const TrackMetrics& cr = Variant(*report, "lip_events_catmull_rom").metrics;
  const TrackMetrics& lin = Variant(*report, "lip_events_linear").metrics;
  RecordProperty("aperture_r_catmull_rom", std::to_string(cr.PooledApertureCorrelation()));
  RecordProperty("aperture_r_linear", std::to_string(lin.PooledApertureCorrelation()));
  EXPECT_GE(cr.PooledApertureCorrelation(), 0.9);
  EXPECT_GE(cr.MeanApertureCorrelation(), 0.9);
  // Over all markers the spline beats straight lines. On the aperture plain Catmull-Rom
  // overshoots the extremum knots (docs/evaluation.md); with the lips level at their events
  // it beats straight lines on the aperture too, and still over all markers.
  EXPECT_LT(cr.all.Rmse(), lin.all.Rmse());
  const TrackMetrics& level = Variant(*report, "lip_events_catmull_rom_lips_level").metrics;
  EXPECT_GE(level.PooledApertureCorrelation(), 0.9);
  EXPECT_LT(level.aperture.Rmse(), lin.aperture.Rmse());
  EXPECT_GT(level.PooledApertureCorrelation(), lin.PooledApertureCorrelation());
  EXPECT_LT(level.all.Rmse(), lin.all.Rmse());
  EXPECT_LE(level.all.Rmse(), cr.all.Rmse());
}

}  // namespace
}  // namespace lipcart
