#include "lipcart/expression_screen.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "lipcart/evaluation.h"
#include "text_util.h"

namespace lipcart {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

Ticks SecondsToTicks(double s) {
  return static_cast<Ticks>(std::llround(s * static_cast<double>(kTicksPerSecond)));
}

bool ParseTicks(std::string_view s, Ticks* out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size() && *out >= 0;
}

// Flags per frame for spans [start, end) over frames 0 .. n-1.
std::vector<bool> FramesIn(const std::vector<LabelledSpan>& spans, FrameRate rate, int n) {
  std::vector<bool> in(static_cast<size_t>(n), false);
  for (const auto& s : spans) {
    for (int f = 0; f < n; ++f) {
      const double t = rate.FrameSeconds(f);
      if (t >= TicksToSeconds(s.start) && t < TicksToSeconds(s.end)) in[size_t(f)] = true;
    }
  }
  return in;
}

}  // namespace

std::vector<int> DefaultExpressionMarkers(const std::vector<std::string>& names) {
  std::vector<int> out;
  for (size_t m = 0; m < names.size(); ++m) {
    const std::string n = Lower(names[m]);
    for (const char* key : {"cheek", "nasolabial", "brow", "corner"}) {
      if (n.find(key) != std::string::npos) {
        out.push_back(static_cast<int>(m));
        break;
      }
    }
  }
  return out;
}

Result<Eigen::VectorXd> ExpressionResidual(std::shared_ptr<const Synthesizer> speech,
                                           const Utterance& u, const std::vector<int>& markers,
                                           double window_s) {
  LIPCART_ASSIGN_OR_RETURN(Eigen::MatrixXd synth,
                           SynthesizeForUtterance(speech, u, SynthesisOptions{}));
  const int frames = u.track.num_frames();
  const auto rows = static_cast<int>(synth.rows());
  Eigen::VectorXd raw = Eigen::VectorXd::Zero(frames);
  for (int f = 0; f < rows; ++f) {
    double ss = 0;
    for (int m : markers) {
      ss += (u.track.positions.row(f).segment<3>(3 * m) - synth.row(f).segment<3>(3 * m))
                .squaredNorm();
    }
    raw(f) = std::sqrt(ss / (3.0 * static_cast<double>(std::max<size_t>(1, markers.size()))));
  }
  // Centred moving average: an expression lasts, a single noisy frame does not.
  const int half = std::max(0, static_cast<int>(std::lround(0.5 * window_s * u.track.rate_hz)));
  Eigen::VectorXd smooth = Eigen::VectorXd::Zero(frames);
  for (int f = 0; f < rows; ++f) {
    const int a = std::max(0, f - half), b = std::min(rows - 1, f + half);
    smooth(f) = raw.segment(a, b - a + 1).mean();
  }
  return smooth;
}

Result<std::vector<ExpressionStretch>> ScreenExpressions(std::shared_ptr<const Synthesizer> speech,
                                                         const Corpus& corpus,
                                                         const ExpressionScreenOptions& options) {
  for (double v : {options.threshold_mm, options.window_s, options.min_length_s, options.merge_s,
                   options.margin_s}) {
    if (!(v >= 0) || !std::isfinite(v)) {
      return InvalidArgumentError("expression screening options must be finite and >= 0");
    }
  }
  std::vector<int> markers;
  if (options.markers.empty()) {
    markers = DefaultExpressionMarkers(corpus.marker_names);
    if (markers.empty()) {
      return InvalidArgumentError(
          "no marker name contains Cheek, Nasolabial, Brow or Corner; name the expression "
          "markers with --screen-markers");
    }
  } else {
    LIPCART_ASSIGN_OR_RETURN(markers, FindMarkers(corpus.marker_names, options.markers,
                                                  "the corpus (--screen-markers)"));
  }
  const FrameRate rate = corpus.frame_rate;
  std::vector<ExpressionStretch> out;
  for (size_t ui = 0; ui < corpus.utterances.size(); ++ui) {
    const Utterance& u = corpus.utterances[ui];
    auto residual = ExpressionResidual(speech, u, markers, options.window_s);
    if (!residual.ok()) return residual.status().WithContext(u.id);
    const Eigen::VectorXd& r = *residual;
    // Runs of flagged frames [a, b), merged across short breaks, then the short ones dropped.
    std::vector<std::pair<int, int>> runs;
    for (int f = 0; f < r.size(); ++f) {
      if (r(f) < options.threshold_mm) continue;
      int b = f;
      while (b < r.size() && r(b) >= options.threshold_mm) ++b;
      if (!runs.empty() && (f - runs.back().second) / rate.hz() < options.merge_s) {
        runs.back().second = b;
      } else {
        runs.emplace_back(f, b);
      }
      f = b;
    }
    for (const auto& [a, b] : runs) {
      if ((b - a) / rate.hz() < options.min_length_s) continue;
      ExpressionStretch s;
      s.utterance = static_cast<int>(ui);
      s.start = SecondsToTicks(rate.FrameSeconds(a));
      s.end = SecondsToTicks(rate.FrameSeconds(b));
      s.peak_mm = r.segment(a, b - a).maxCoeff();
      out.push_back(s);
    }
  }
  return out;
}

void ExcludeExpressions(const std::vector<ExpressionStretch>& stretches, double margin_s,
                        Corpus* corpus) {
  const Ticks margin = SecondsToTicks(margin_s);
  for (const auto& s : stretches) {
    char why[96];
    std::snprintf(why, sizeof why, "expression (residual up to %.2f mm)", s.peak_mm);
    corpus->utterances[static_cast<size_t>(s.utterance)].excluded.push_back(
        {std::max<Ticks>(0, s.start - margin), s.end + margin, why});
  }
}

Result<std::vector<LabelledSpan>> ParseExpressionSpans(std::string_view text,
                                                       std::string_view source) {
  std::vector<LabelledSpan> out;
  text::LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_no = lines.line_no();
    const std::vector<std::string_view> f = text::SplitBlanks(line);
    if (f.empty() || f[0].front() == '#') continue;
    LabelledSpan s;
    if (f.size() != 3 || !ParseTicks(f[0], &s.start) || !ParseTicks(f[1], &s.end) ||
        s.end <= s.start) {
      return text::LineError(source, line_no,
                             "expected 'start end label' with 0 <= start < end (100 ns units)");
    }
    s.label = std::string(f[2]);
    out.push_back(std::move(s));
  }
  return out;
}

std::string FormatExpressionSpans(const std::vector<LabelledSpan>& spans) {
  std::string out = "# expression spans: start end label (HTK 100 ns units)\n";
  for (const auto& s : spans) {
    out += std::to_string(s.start) + " " + std::to_string(s.end) + " " + s.label + "\n";
  }
  return out;
}

DetectionScore ScoreDetections(const std::vector<std::vector<LabelledSpan>>& detected,
                               const std::vector<std::vector<LabelledSpan>>& truth,
                               FrameRate rate) {
  DetectionScore score;
  const auto overlaps = [](const LabelledSpan& a, const std::vector<LabelledSpan>& in) {
    return std::any_of(in.begin(), in.end(),
                       [&](const LabelledSpan& b) { return a.start < b.end && b.start < a.end; });
  };
  const size_t n = std::max(detected.size(), truth.size());
  static const std::vector<LabelledSpan> kNone;
  for (size_t u = 0; u < n; ++u) {
    const auto& d = u < detected.size() ? detected[u] : kNone;
    const auto& t = u < truth.size() ? truth[u] : kNone;
    score.detected += static_cast<int>(d.size());
    score.truth += static_cast<int>(t.size());
    for (const auto& s : d) score.detected_hits += overlaps(s, t);
    for (const auto& s : t) score.truth_found += overlaps(s, d);
    Ticks last = 0;
    for (const auto* v : {&d, &t}) {
      for (const auto& s : *v) last = std::max(last, s.end);
    }
    const auto frames = static_cast<int>(rate.FramesCovering(last));
    const std::vector<bool> in_d = FramesIn(d, rate, frames), in_t = FramesIn(t, rate, frames);
    for (int f = 0; f < frames; ++f) {
      score.detected_frames += in_d[size_t(f)];
      score.truth_frames += in_t[size_t(f)];
      score.both_frames += in_d[size_t(f)] && in_t[size_t(f)];
    }
  }
  return score;
}

}  // namespace lipcart
