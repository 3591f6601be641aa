// The paper's section-7 claims measured on recorded tracks, without a model:
//   (a) how much of the face a KLT of 5..30 dimensions keeps (fitted on a quarter of the
//       utterances, scored on the rest);
//   (b) how well one target per phone, taken from the track itself at a whole-face event
//       and interpolated with the library's spline, reproduces the track ("oracle
//       resynthesis"), Catmull-Rom against linear and event against phone-centre targets;
//   (c) the same with events found on the two lip-centre vertical tracks only, as the
//       trainer does.
// Utterances are scored one by one, so their marker sets may differ.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/corpus.h"
#include "lipcart/evaluation.h"
#include "lipcart/events.h"
#include "lipcart/spline.h"

namespace lipcart {

// Where each phone's target frame comes from.
enum class TargetSource : uint8_t {
  kPhoneCentre = 0,    // the frame at the phone's centre, interpolated between frames
  kFaceComponent = 1,  // extrema of the utterance's own first principal component
  kFaceSpeed = 2,      // minima of the whole-face frame-to-frame speed
  kLipEvents = 3,      // lip-centre vertical extrema (FindExtrema + ChooseEvent)
};
const char* TargetSourceName(TargetSource s);

struct OracleOptions {
  FrameRate frame_rate;  // tracks are at this rate (59.94 Hz)
  std::string upper_lip = "UpperLipCenter";
  std::string lower_lip = "LowerLipCenter";
  int vertical_axis = 1;
  double min_excursion_mm = 0.5;         // hysteresis for lip and principal-component extrema
  double min_speed_excursion_mm = 0.05;  // hysteresis for speed minima, mm per frame
  EventRule event_rule = EventRule::kMostProminent;
  std::vector<int> klt_dims = {5, 10, 20, 30};
  double klt_fraction = 0.25;
  std::vector<std::string> mouth_markers;  // empty: DefaultMouthMarkers per utterance
};

// One target per phone: full frame vectors (minus `offset`, the track mean, so floats keep
// their precision) at strictly increasing times in seconds.
struct OracleKnots {
  Eigen::VectorXd offset;
  std::vector<double> times;
  std::vector<float> values;      // times.size() x offset.size(), row-major
  std::vector<uint8_t> at_event;  // per knot: 1 at an event, 0 at a phone centre
  int64_t from_event = 0;         // knots at an event
};

// The targets of one utterance whose track is at `rate`. Phones with no event inside them
// (or kPhoneCentre) use their centre.
OracleKnots OracleTargets(const Utterance& utterance, TargetSource source, int upper_lip,
                          int lower_lip, FrameRate rate, const OracleOptions& options);

// The tangent a Catmull-Rom spline gives an event knot. An event is an extremum of a lip
// centre's vertical track, so there the lips' vertical velocity is zero; a Catmull-Rom tangent
// (the chord between the neighbours) is not, and the curve overshoots the extremum.
enum class EventTangent : uint8_t {
  kCatmullRom,  // the chord slope, as at every other knot
  kLipsLevel,   // zero in the two lips' vertical coordinates, Catmull-Rom in the rest
  kZero,        // zero in every coordinate: a diagnostic, since the jaw and tongue still move
};

// Frames 0..frames-1 of the spline through the knots (EvaluateSpline, as synthesis uses).
// `lip_coordinates` are the value columns kLipsLevel keeps level (3 x marker + vertical axis).
Eigen::MatrixXd ResynthesizeKnots(const OracleKnots& knots, int frames, FrameRate rate,
                                  Interpolation mode,
                                  EventTangent tangent = EventTangent::kCatmullRom,
                                  const std::vector<int>& lip_coordinates = {});

// (a): one row per requested dimension.
struct KltRow {
  int dims = 0;
  bool skipped = false;                    // dims > 3 x markers
  double variance_explained_fit = 0;       // on the fitted quarter (the paper's number)
  double variance_explained_held_out = 0;  // 1 - residual / total, on the rest
  double rmse_mm = 0;                      // held-out reconstruction error
};
struct KltClaim {
  std::string note;  // why (a) was skipped, empty when it ran
  int fit_utterances = 0, held_out_utterances = 0;
  int input_dims = 0;
  std::vector<KltRow> rows;
};

struct OracleVariant {
  std::string key, label, short_label;
  TargetSource source;
  Interpolation interpolation;
  EventTangent event_tangent = EventTangent::kCatmullRom;
  TrackMetrics metrics;
  int64_t knots = 0, from_event = 0;
};

struct OracleReport {
  int utterances = 0;
  int64_t phones = 0;
  std::vector<std::string> mouth_markers;  // names used in any utterance, first-seen order
  KltClaim klt;
  std::vector<OracleVariant> variants;
};

// All claims on `utterances` (tracks at options.frame_rate). Fails when a lip or mouth
// marker is missing from an utterance, naming it.
Result<OracleReport> RunOracle(const std::vector<Utterance>& utterances, const PhoneSet& phones,
                               const OracleOptions& options);

// (a) alone.
KltClaim MeasureKlt(const std::vector<Utterance>& utterances, const OracleOptions& options);

}  // namespace lipcart
