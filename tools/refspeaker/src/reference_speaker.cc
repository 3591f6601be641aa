#include "lipcart/refspeaker/reference_speaker.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>
#include <utility>

#include "coarticulation.h"
#include "lipcart/expression_screen.h"
#include "lipcart/trc.h"
#include "nuisance.h"
#include "random.h"

namespace lipcart::refspeaker {
namespace {

Status ValidateOptions(const SpeakerOptions& o) {
  auto bad = [](const char* field, double v) {
    return InvalidArgumentError(std::string("SpeakerOptions.") + field + " = " + std::to_string(v) +
                                " is out of range");
  };
  if (!o.rate.valid()) return InvalidArgumentError("SpeakerOptions.rate is not a valid rate");
  if (!(o.sensor_noise_mm >= 0 && o.sensor_noise_mm <= 10)) {
    return bad("sensor_noise_mm", o.sensor_noise_mm);
  }
  if (!(o.head_rotation_deg >= 0 && o.head_rotation_deg <= 30)) {
    return bad("head_rotation_deg", o.head_rotation_deg);
  }
  if (!(o.head_translation_mm >= 0 && o.head_translation_mm <= 100)) {
    return bad("head_translation_mm", o.head_translation_mm);
  }
  if (!(o.smile_probability >= 0 && o.smile_probability <= 1)) {
    return bad("smile_probability", o.smile_probability);
  }
  if (!(o.rate_spread >= 0 && o.rate_spread <= 0.5)) return bad("rate_spread", o.rate_spread);
  if (!(o.strength_spread >= 0 && o.strength_spread <= 0.5)) {
    return bad("strength_spread", o.strength_spread);
  }
  if (!(o.jitter >= 0 && o.jitter <= 0.5)) return bad("jitter", o.jitter);
  if (!(o.max_seconds > 0)) return bad("max_seconds", o.max_seconds);
  return Status::Ok();
}

// Checks the phones and resolves them to ids of the default set.
Result<std::vector<PhoneId>> ResolvePhones(const std::vector<LabelSegment>& phones) {
  if (phones.empty()) return InvalidArgumentError("no phones to speak");
  const PhoneSet& set = DefaultEnglishPhoneSet();
  std::vector<PhoneId> ids;
  ids.reserve(phones.size());
  for (size_t i = 0; i < phones.size(); ++i) {
    const LabelSegment& s = phones[i];
    const std::string where = "phone " + std::to_string(i) + " '" + s.label + "'";
    const auto id = set.Find(s.label);
    if (!id) return InvalidArgumentError(where + " is not in the default English phone set");
    if (s.start < 0 || s.end <= s.start) {
      return InvalidArgumentError(where + " has an empty or negative interval [" +
                                  std::to_string(s.start) + ", " + std::to_string(s.end) + ")");
    }
    if (i > 0 && s.start != phones[i - 1].end) {
      return InvalidArgumentError(where + " starts at " + std::to_string(s.start) +
                                  " but the previous phone ends at " +
                                  std::to_string(phones[i - 1].end));
    }
    ids.push_back(*id);
  }
  return ids;
}

// Multiplies every boundary by `scale`, keeping integer ticks and non-empty segments.
std::vector<LabelSegment> ScaleLabels(const std::vector<LabelSegment>& phones, double scale) {
  std::vector<LabelSegment> out = phones;
  if (scale == 1.0) return out;
  Ticks prev_end = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const Ticks start =
        i == 0 ? std::llround(static_cast<double>(phones[i].start) * scale) : prev_end;
    const Ticks end = std::max(
        start + 1, static_cast<Ticks>(std::llround(static_cast<double>(phones[i].end) * scale)));
    out[i].start = start;
    out[i].end = prev_end = end;
  }
  return out;
}

// Gestures of every phone, with per-utterance strength and per-occurrence jitter.
std::vector<Gesture> PlanGestures(const std::vector<LabelSegment>& labels,
                                  const std::vector<PhoneId>& ids, double strength, double jitter,
                                  Rng& rng) {
  const ParamVector rest = RestPose();
  std::vector<Gesture> gestures;
  gestures.reserve(labels.size() * 2 + 1);
  // Time before the first label is silence.
  if (labels.front().start > 0) {
    const PhoneArticulation& a = ArticulationOf(DefaultEnglishPhoneSet().silence());
    const double end = TicksToSeconds(labels.front().start);
    gestures.push_back(
        {0.5 * end, 0.25 * end, a.target[0], a.dominance, a.rate_anticipatory, a.rate_carryover});
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    const PhoneArticulation& a = ArticulationOf(ids[i]);
    const double start = TicksToSeconds(labels[i].start);
    const double length = TicksToSeconds(labels[i].end) - start;
    // One timing jitter per occurrence: where in the phone its extreme falls varies.
    const double shift = length * rng.ClampedNormal(0.0, jitter, -0.2, 0.2);
    for (int k = 0; k < a.num_targets; ++k) {
      Gesture g;
      g.center_s = start + length * a.center_fraction[k] + shift;
      g.plateau_s = 0.5 * a.plateau_fraction * length;
      g.dominance = a.dominance;
      g.rate_anticipatory = a.rate_anticipatory;
      g.rate_carryover = a.rate_carryover;
      for (int p = 0; p < kNumParams; ++p) {
        const ParamInfo& info = GetParamInfo(p);
        double v = a.target[k][p];
        if (info.scales_with_strength) v = rest[p] + strength * (v - rest[p]);
        v += jitter * info.jitter_scale * rng.Normal();
        g.target[p] = std::clamp(v, info.min, info.max);
      }
      gestures.push_back(g);
    }
  }
  return gestures;
}

std::vector<Span> ToSpans(const std::vector<Bump>& bumps) {
  std::vector<Span> spans;
  for (const Bump& b : bumps) {
    spans.push_back(
        {std::llround(b.start_s * kTicksPerSecond), std::llround(b.end_s * kTicksPerSecond)});
  }
  return spans;
}

}  // namespace

SpeakerOptions SpeakerOptions::NoiseFree() {
  SpeakerOptions o;
  o.sensor_noise_mm = 0.0;
  o.head_rotation_deg = 0.0;
  o.head_translation_mm = 0.0;
  return o;
}

Result<Utterance> Speak(std::string id, const std::vector<LabelSegment>& phones, uint64_t seed,
                        const SpeakerOptions& options) {
  LIPCART_RETURN_IF_ERROR(ValidateOptions(options));
  LIPCART_ASSIGN_OR_RETURN(std::vector<PhoneId> ids, ResolvePhones(phones));

  Utterance u;
  u.id = std::move(id);
  Rng timing(seed, Stream::kTiming);
  u.duration_scale = timing.ClampedNormal(1.0, options.rate_spread, 0.7, 1.4);
  u.labels = ScaleLabels(phones, u.duration_scale);
  const Ticks end = u.labels.back().end;
  if (TicksToSeconds(end) > options.max_seconds) {
    return OutOfRangeError("utterance lasts " + std::to_string(TicksToSeconds(end)) +
                           " s, more than max_seconds = " + std::to_string(options.max_seconds));
  }
  const int64_t frames = options.rate.FramesCovering(end);
  const double hz = options.rate.hz();
  const double duration_s = static_cast<double>(frames) / hz;

  Rng targets(seed, Stream::kTargets);
  u.strength = targets.ClampedNormal(1.0, options.strength_spread, 0.6, 1.4);
  const std::vector<Gesture> gestures =
      PlanGestures(u.labels, ids, u.strength, options.jitter, targets);
  BlendGestures(gestures, options.rate, frames, CoarticulationOptions{}, &u.articulation);

  std::vector<double> blink(static_cast<size_t>(frames)), smile(static_cast<size_t>(frames));
  if (options.blinks) {
    Rng rng(seed, Stream::kBlinks);
    const std::vector<Bump> bumps = DrawBlinks(duration_s, rng);
    SampleBumps(bumps, hz, &blink);
    u.blinks = ToSpans(bumps);
  }
  {
    Rng rng(seed, Stream::kSmile);
    const std::vector<Bump> bumps = DrawSmiles(duration_s, options.smile_probability, rng);
    SampleBumps(bumps, hz, &smile);
    u.smiles = ToSpans(bumps);
  }
  Rng head_rng(seed, Stream::kHead);
  const HeadMotion head(options.head_rotation_deg, options.head_translation_mm, head_rng);
  const bool move_head = options.head_rotation_deg > 0 || options.head_translation_mm > 0;
  Rng noise(seed, Stream::kNoise);
  const double noise_sd = options.sensor_noise_mm;

  // Filled row-major (one frame contiguous), copied to the track's layout once at the end.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(frames,
                                                                              3 * kNumMarkers);
  static const FaceRig* const kRig = new FaceRig();
  FacePose pose;
  ParamVector params;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  for (int64_t f = 0; f < frames; ++f) {
    for (int p = 0; p < kNumParams; ++p) params[p] = u.articulation(f, p);
    kRig->Pose(params, smile[static_cast<size_t>(f)], blink[static_cast<size_t>(f)], &pose);
    if (move_head) head.At(options.rate.FrameSeconds(f), &rotation, &translation);
    double* row = rows.row(f).data();
    for (int m = 0; m < kNumMarkers; ++m) {
      const Eigen::Vector3d q =
          move_head ? Eigen::Vector3d(rotation * pose[static_cast<size_t>(m)] + translation)
                    : pose[static_cast<size_t>(m)];
      for (int a = 0; a < 3; ++a) {
        row[3 * m + a] = noise_sd > 0 ? q[a] + noise_sd * noise.Normal() : q[a];
      }
    }
  }
  u.track.marker_names = MarkerNames();
  u.track.rate_hz = hz;
  u.track.positions = rows;
  return u;
}

Status WriteUtterance(const Utterance& u, const std::filesystem::path& dir) {
  if (u.id.empty() || u.id.find_first_of("/\\") != std::string::npos || u.id == "." ||
      u.id == "..") {
    return InvalidArgumentError("utterance id '" + u.id + "' is not a plain file name");
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return IoError("cannot create directory " + dir.string() + ": " + ec.message());
  LIPCART_RETURN_IF_ERROR(WriteTrcFile(u.track, dir / (u.id + ".trc")));
  // The smiles' ground truth, for scoring expression screening; corpus loaders skip it.
  std::vector<LabelledSpan> smiles;
  for (const Span& s : u.smiles) smiles.push_back({s.start, s.end, "smile"});
  LIPCART_RETURN_IF_ERROR(WriteTextFile(dir / (u.id + ".expr"), FormatExpressionSpans(smiles)));
  return WriteTextFile(dir / (u.id + ".lab"), FormatHtkLabels(u.labels));
}

}  // namespace lipcart::refspeaker
