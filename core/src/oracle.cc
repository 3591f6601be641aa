#include "lipcart/oracle.h"

#include <algorithm>
#include <cmath>

#include "lipcart/klt.h"

namespace lipcart {
namespace {

// The frame at fractional position `pos` (linear between frames), as ExtractTargets reads
// a phone centre.
Eigen::VectorXd FrameAt(const Eigen::MatrixXd& frames, double pos) {
  const double clamped = std::clamp(pos, 0.0, static_cast<double>(frames.rows() - 1));
  const auto f0 = static_cast<Eigen::Index>(std::floor(clamped));
  const Eigen::Index f1 = std::min<Eigen::Index>(f0 + 1, frames.rows() - 1);
  const double w = clamped - static_cast<double>(f0);
  return ((1 - w) * frames.row(f0) + w * frames.row(f1)).transpose();
}

// Extrema of the utterance's own first principal component (whole face, in mm).
std::vector<Extremum> ComponentExtrema(const Eigen::MatrixXd& frames, double min_excursion) {
  if (frames.rows() < 3) return {};
  auto klt = FitKlt(frames, 1);
  if (!klt.ok()) return {};
  const Eigen::VectorXd pc1 = klt->Project(frames).col(0);
  return FindExtrema(pc1.data(), static_cast<int>(pc1.size()), min_excursion);
}

// Minima of the whole-face speed |x[f+1] - x[f-1]| / 2 (mm per frame): moments where the
// face stops, i.e. turns at an extreme position.
std::vector<Extremum> SpeedMinima(const Eigen::MatrixXd& frames, double min_excursion) {
  const Eigen::Index n = frames.rows();
  if (n < 3) return {};
  Eigen::VectorXd speed(n);
  for (Eigen::Index f = 1; f + 1 < n; ++f) {
    speed(f) = 0.5 * (frames.row(f + 1) - frames.row(f - 1)).norm();
  }
  speed(0) = speed(1);
  speed(n - 1) = speed(n - 2);
  std::vector<Extremum> all = FindExtrema(speed.data(), static_cast<int>(n), min_excursion);
  std::erase_if(all, [](const Extremum& e) { return e.is_max; });
  return all;
}

}  // namespace

const char* TargetSourceName(TargetSource s) {
  switch (s) {
    case TargetSource::kPhoneCentre:
      return "phone centre";
    case TargetSource::kFaceComponent:
      return "face PC1 extrema";
    case TargetSource::kFaceSpeed:
      return "face speed minima";
    case TargetSource::kLipEvents:
      return "lip extrema";
  }
  return "?";
}

OracleKnots OracleTargets(const Utterance& utterance, TargetSource source, int upper_lip,
                          int lower_lip, FrameRate rate, const OracleOptions& options) {
  const Eigen::MatrixXd& pos = utterance.track.positions;
  const int frames = static_cast<int>(pos.rows());
  OracleKnots k;
  k.offset = pos.colwise().mean().transpose();
  if (frames == 0) return k;
  std::vector<Extremum> first, second;
  switch (source) {
    case TargetSource::kPhoneCentre:
      break;
    case TargetSource::kFaceComponent:
      first = ComponentExtrema(pos, options.min_excursion_mm);
      break;
    case TargetSource::kFaceSpeed:
      first = SpeedMinima(pos, options.min_speed_excursion_mm);
      break;
    case TargetSource::kLipEvents: {
      const Eigen::VectorXd up = pos.col(3 * upper_lip + options.vertical_axis);
      const Eigen::VectorXd lo = pos.col(3 * lower_lip + options.vertical_axis);
      first = FindExtrema(up.data(), frames, options.min_excursion_mm);
      second = FindExtrema(lo.data(), frames, options.min_excursion_mm);
      break;
    }
  }
  const double hz = rate.hz();
  const auto push = [&](double t, const Eigen::VectorXd& frame, bool at_event) {
    if (!k.times.empty() && t <= k.times.back()) return;  // knots must strictly increase
    k.times.push_back(t);
    k.at_event.push_back(at_event ? 1 : 0);
    k.from_event += at_event ? 1 : 0;
    for (Eigen::Index d = 0; d < frame.size(); ++d) {
      k.values.push_back(static_cast<float>(frame(d) - k.offset(d)));
    }
  };
  for (const TimedPhone& p : utterance.phones) {
    const double start = TicksToSeconds(p.start), end = TicksToSeconds(p.end);
    // Frames whose time lies in [start, end), as in ExtractTargets.
    const auto lo = static_cast<int32_t>(std::ceil(start * hz - 1e-9));
    const auto hi = static_cast<int32_t>(std::ceil(end * hz - 1e-9)) - 1;
    const auto event = source != TargetSource::kPhoneCentre && lo <= hi && hi < frames
                           ? ChooseEvent(first, second, lo, hi, options.event_rule)
                           : std::nullopt;
    if (event) {
      push(rate.FrameSeconds(*event), pos.row(*event).transpose(), true);
    } else {
      const double centre = 0.5 * (start + end);
      push(centre, FrameAt(pos, centre * hz), false);
    }
  }
  return k;
}

Eigen::MatrixXd ResynthesizeKnots(const OracleKnots& knots, int frames, FrameRate rate,
                                  Interpolation mode, EventTangent tangent,
                                  const std::vector<int>& lip_coordinates) {
  const auto dims = static_cast<size_t>(knots.offset.size());
  Eigen::MatrixXd out(frames, static_cast<Eigen::Index>(dims));
  if (knots.times.empty()) {
    out.rowwise() = knots.offset.transpose();
    return out;
  }
  // Each coordinate's spline is independent of the others, so "zero tangent in the lips'
  // coordinates only" is the flat-knot spline in those columns and the plain one elsewhere.
  const bool any_flat = mode == Interpolation::kCatmullRom && tangent != EventTangent::kCatmullRom;
  std::vector<uint8_t> level_column(dims, tangent == EventTangent::kZero ? 1 : 0);
  if (tangent == EventTangent::kLipsLevel) {
    for (int c : lip_coordinates) level_column.at(static_cast<size_t>(c)) = 1;
  }
  std::vector<float> plain(dims), flat(dims);
  size_t hint = 0, flat_hint = 0;
  for (int f = 0; f < frames; ++f) {
    const double t = rate.FrameSeconds(f);
    hint = EvaluateSpline(knots.times.data(), knots.values.data(), nullptr, knots.times.size(),
                          dims, t, mode, plain.data(), hint);
    if (any_flat) {
      flat_hint = EvaluateSpline(knots.times.data(), knots.values.data(), knots.at_event.data(),
                                 knots.times.size(), dims, t, mode, flat.data(), flat_hint);
    }
    for (size_t d = 0; d < dims; ++d) {
      const float v = any_flat && level_column[d] ? flat[d] : plain[d];
      out(f, static_cast<Eigen::Index>(d)) =
          static_cast<double>(v) + knots.offset(static_cast<Eigen::Index>(d));
    }
  }
  return out;
}

Result<OracleReport> RunOracle(const std::vector<Utterance>& utterances, const PhoneSet& phones,
                               const OracleOptions& options) {
  if (utterances.empty()) return InvalidArgumentError("no utterances to evaluate");
  if (options.vertical_axis < 0 || options.vertical_axis > 2) {
    return InvalidArgumentError("vertical axis must be 0 (x), 1 (y) or 2 (z)");
  }
  OracleReport report;
  report.utterances = static_cast<int>(utterances.size());
  report.klt = MeasureKlt(utterances, options);
  struct Spec {
    const char* key;
    const char* short_label;
    TargetSource source;
    Interpolation mode;
    EventTangent tangent = EventTangent::kCatmullRom;
  };
  constexpr auto kCr = Interpolation::kCatmullRom;
  constexpr auto kLin = Interpolation::kLinear;
  const Spec specs[] = {
      {"face_events_catmull_rom", "PC1 CR", TargetSource::kFaceComponent, kCr},
      {"face_events_linear", "PC1 lin", TargetSource::kFaceComponent, kLin},
      {"speed_events_catmull_rom", "speed CR", TargetSource::kFaceSpeed, kCr},
      {"speed_events_linear", "speed lin", TargetSource::kFaceSpeed, kLin},
      {"phone_centre_catmull_rom", "centre CR", TargetSource::kPhoneCentre, kCr},
      {"phone_centre_linear", "centre lin", TargetSource::kPhoneCentre, kLin},
      {"lip_events_catmull_rom", "lips CR", TargetSource::kLipEvents, kCr},
      {"lip_events_linear", "lips lin", TargetSource::kLipEvents, kLin},
      {"lip_events_catmull_rom_lips_level", "lips CR level", TargetSource::kLipEvents, kCr,
       EventTangent::kLipsLevel},
      {"lip_events_catmull_rom_flat", "lips CR flat", TargetSource::kLipEvents, kCr,
       EventTangent::kZero},
  };
  for (const Spec& s : specs) {
    const char* tangent = s.tangent == EventTangent::kLipsLevel ? ", lips level at events"
                          : s.tangent == EventTangent::kZero    ? ", flat at events"
                                                                : "";
    const std::string label = std::string(TargetSourceName(s.source)) +
                              (s.mode == kLin ? " + linear" : " + Catmull-Rom") + tangent;
    report.variants.push_back({s.key, label, s.short_label, s.source, s.mode, s.tangent, {}, 0, 0});
  }
  for (const Utterance& u : utterances) {
    const auto& names = u.track.marker_names;
    const std::string source = u.id + ".trc";
    LIPCART_ASSIGN_OR_RETURN(const auto upper,
                             FindMarkers(names, {options.upper_lip}, source + " (--upper-lip)"));
    LIPCART_ASSIGN_OR_RETURN(const auto lower,
                             FindMarkers(names, {options.lower_lip}, source + " (--lower-lip)"));
    const int lips[2] = {upper[0], lower[0]};
    const std::vector<int> lip_coordinates = {3 * lips[0] + options.vertical_axis,
                                              3 * lips[1] + options.vertical_axis};
    FrameLayout layout;
    layout.upper_lip = lips[0];
    layout.lower_lip = lips[1];
    layout.vertical_axis = options.vertical_axis;
    if (options.mouth_markers.empty()) {
      layout.mouth_markers = DefaultMouthMarkers(names, lips[0], lips[1]);
    } else {
      LIPCART_ASSIGN_OR_RETURN(layout.mouth_markers, FindMarkers(names, options.mouth_markers,
                                                                 source + " (--mouth-markers)"));
    }
    for (int m : layout.mouth_markers) {
      const std::string& n = names[static_cast<size_t>(m)];
      auto& used = report.mouth_markers;
      if (std::find(used.begin(), used.end(), n) == used.end()) used.push_back(n);
    }
    report.phones += static_cast<int64_t>(u.phones.size());
    if (u.phones.empty()) return InvalidArgumentError(u.id + ": no phones");
    const int rows = static_cast<int>(std::min<int64_t>(
        u.track.num_frames(), options.frame_rate.FramesCovering(u.phones.back().end)));
    const Eigen::MatrixXd real = u.track.positions.topRows(rows);
    for (auto& v : report.variants) {
      const OracleKnots knots =
          OracleTargets(u, v.source, lips[0], lips[1], options.frame_rate, options);
      v.knots += static_cast<int64_t>(knots.times.size());
      v.from_event += knots.from_event;
      const Eigen::MatrixXd predicted = ResynthesizeKnots(
          knots, rows, options.frame_rate, v.interpolation, v.event_tangent, lip_coordinates);
      LIPCART_RETURN_IF_ERROR(
          v.metrics.Add(u.id, real, predicted, layout, u.phones, phones, options.frame_rate));
    }
  }
  return report;
}

}  // namespace lipcart
