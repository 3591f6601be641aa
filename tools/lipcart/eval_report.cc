#include "eval_report.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

namespace lipcart::cli {
namespace {

// A minimal JSON writer: commas and quoting are handled here, NaN becomes null.
class Json {
 public:
  Json& Open(char c) {
    Separate();
    out_ += c;
    first_.push_back(true);
    return *this;
  }
  Json& Close(char c) {
    out_ += c;
    first_.pop_back();
    return *this;
  }
  Json& Key(std::string_view k) {
    Separate();
    Quote(k);
    out_ += ": ";
    after_key_ = true;
    return *this;
  }
  Json& Str(std::string_view v) {
    Separate();
    Quote(v);
    return *this;
  }
  Json& Num(double v) {
    Separate();
    if (!std::isfinite(v)) {
      out_ += "null";
      return *this;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    out_ += buf;
    return *this;
  }
  Json& Int(int64_t v) {
    Separate();
    out_ += std::to_string(v);
    return *this;
  }
  Json& Bool(bool v) {
    Separate();
    out_ += v ? "true" : "false";
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  void Separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) out_ += ", ";
    first_.back() = false;
  }
  void Quote(std::string_view s) {
    out_ += '"';
    for (char c : s) {
      if (c == '"' || c == '\\') {
        out_ += '\\';
        out_ += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out_ += buf;
      } else {
        out_ += c;
      }
    }
    out_ += '"';
  }
  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

void StringList(Json& j, const std::vector<std::string>& v) {
  j.Open('[');
  for (const auto& s : v) j.Str(s);
  j.Close(']');
}

std::string LowerPlace(int p) {
  std::string s = PlaceName(static_cast<Place>(p));
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void ClassJson(Json& j, const ClassErrors& c) {
  j.Open('{').Key("frames").Int(c.frames);
  j.Key("rmse_mm").Num(c.frames ? c.all.Rmse() : NAN);
  j.Key("mouth_rmse_mm").Num(c.frames ? c.mouth.Rmse() : NAN).Close('}');
}

void MetricsJson(Json& j, const TrackMetrics& m, bool per_utterance) {
  j.Open('{').Key("frames").Int(m.frames());
  j.Key("rmse_mm").Num(m.all.Rmse()).Key("mouth_rmse_mm").Num(m.mouth.Rmse());
  j.Key("aperture_rmse_mm").Num(m.aperture.Rmse());
  j.Key("aperture_correlation").Num(m.PooledApertureCorrelation());
  j.Key("aperture_correlation_mean").Num(m.MeanApertureCorrelation());
  j.Key("recorded_aperture_mean_mm").Num(m.RealApertureMean());
  j.Key("recorded_aperture_sd_mm").Num(m.RealApertureSd());
  j.Key("classes").Open('{');
  for (int c = 0; c < kNumPhoneClasses; ++c) {
    j.Key(PhoneClassName(static_cast<PhoneClass>(c)));
    ClassJson(j, m.by_class[static_cast<size_t>(c)]);
  }
  j.Close('}').Key("places").Open('{');
  for (int p = 1; p < kNumPlaces; ++p) {
    j.Key(LowerPlace(p));
    ClassJson(j, m.by_place[static_cast<size_t>(p)]);
  }
  j.Close('}');
  if (per_utterance) {
    j.Key("utterances").Open('[');
    for (const auto& u : m.utterances) {
      j.Open('{').Key("id").Str(u.id).Key("frames").Int(u.frames);
      j.Key("rmse_mm").Num(u.rmse_mm).Key("mouth_rmse_mm").Num(u.mouth_rmse_mm);
      j.Key("aperture_rmse_mm").Num(u.aperture_rmse_mm);
      j.Key("aperture_correlation").Num(u.aperture_correlation).Close('}');
    }
    j.Close(']');
  }
  j.Close('}');
}

void Context(Json& j, const ReportContext& c) {
  if (!c.model_path.empty()) j.Key("model").Str(c.model_path);
  j.Key("corpus").Str(c.corpus).Key("split").Str(c.split);
  j.Key("rate_hz").Num(c.rate_hz).Key("vertical_axis").Str(c.vertical_axis);
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void MetricsHeader() {
  std::printf("  %-36s %8s %8s %9s %7s %7s\n", "", "RMSE", "mouth", "aperture", "r", "r");
  std::printf("  %-36s %8s %8s %9s %7s %7s\n", "", "all (mm)", "(mm)", "RMSE (mm)", "pooled",
              "mean");
}

// "%7.4f", or "-" when undefined (a constant prediction has no correlation).
std::string Fixed(double v, int width, int decimals = 4) {
  char buf[32];
  if (std::isfinite(v)) {
    std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, v);
  } else {
    std::snprintf(buf, sizeof buf, "%*s", width, "-");
  }
  return buf;
}

void MetricsRow(const std::string& label, const TrackMetrics& m) {
  std::printf("  %-36s %8.4f %8.4f %9.4f %s %s\n", label.c_str(), m.all.Rmse(), m.mouth.Rmse(),
              m.aperture.Rmse(), Fixed(m.PooledApertureCorrelation(), 7).c_str(),
              Fixed(m.MeanApertureCorrelation(), 7).c_str());
}

}  // namespace

void PrintModelText(const ModelEvaluation& e, const ReportContext& c) {
  const TrackMetrics& method = e.variants.front().metrics;
  std::printf("model %s on %s: %d utterances (split %s), %lld frames at %.5f Hz\n",
              c.model_path.c_str(), c.corpus.c_str(), e.utterances, c.split.c_str(),
              static_cast<long long>(method.frames()), c.rate_hz);
  std::printf("mouth markers (%zu): %s\n", e.mouth_markers.size(), Joined(e.mouth_markers).c_str());
  std::printf("lip aperture: %s - %s along %s; recorded mean %.3f mm, sd %.3f mm\n\n",
              e.upper_lip.c_str(), e.lower_lip.c_str(), c.vertical_axis.c_str(),
              method.RealApertureMean(), method.RealApertureSd());
  MetricsHeader();
  for (const auto& v : e.variants) MetricsRow(v.label, v.metrics);
  std::printf("  %-36s %8.4f\n\n", "ratio method / mean pose",
              method.all.Rmse() / e.variants.back().metrics.all.Rmse());
  std::printf("RMSE over all markers (mouth markers in brackets) by the phone a frame is in, mm\n");
  std::printf("  %-16s %7s", "class", "frames");
  for (const auto& v : e.variants) std::printf(" %18s", v.short_label.c_str());
  std::printf("\n");
  const auto row = [&](const char* name, auto get) {
    const ClassErrors& first = get(method);
    if (first.frames == 0) return;
    std::printf("  %-16s %7lld", name, static_cast<long long>(first.frames));
    for (const auto& v : e.variants) {
      const ClassErrors& ce = get(v.metrics);
      std::printf("  %7.4f (%7.4f)", ce.all.Rmse(), ce.mouth.Rmse());
    }
    std::printf("\n");
  };
  for (int k = 0; k < kNumPhoneClasses; ++k) {
    row(PhoneClassName(static_cast<PhoneClass>(k)),
        [k](const TrackMetrics& m) -> const ClassErrors& { return m.by_class[size_t(k)]; });
  }
  std::printf("  consonants by place of articulation:\n");
  for (int p = 1; p < kNumPlaces; ++p) {
    row(LowerPlace(p).c_str(),
        [p](const TrackMetrics& m) -> const ClassErrors& { return m.by_place[size_t(p)]; });
  }
}

std::string ModelJson(const ModelEvaluation& e, const ReportContext& c) {
  Json j;
  // The first keys keep the layout of the earlier summary-only JSON, which
  // tools/eval-split-criteria.sh reads by position.
  const auto rmse = [&e](size_t v) { return e.variants[v].metrics.all.Rmse(); };
  j.Open('{').Key("utterances").Int(e.utterances).Key("rmse_mm").Open('{');
  j.Key("tree").Num(rmse(0)).Key("per_phone").Num(rmse(2)).Key("tree_linear").Num(rmse(1));
  j.Key("mean_pose").Num(rmse(4)).Close('}');
  j.Key("mode").Str("model");
  Context(j, c);
  j.Key("mouth_markers");
  StringList(j, e.mouth_markers);
  j.Key("upper_lip").Str(e.upper_lip).Key("lower_lip").Str(e.lower_lip);
  j.Key("variants").Open('{');
  for (const auto& v : e.variants) {
    j.Key(v.key);
    MetricsJson(j, v.metrics, c.per_utterance);
  }
  j.Close('}');
  j.Key("ratio_to_mean_pose")
      .Num(e.variants.front().metrics.all.Rmse() / e.variants.back().metrics.all.Rmse());
  j.Close('}');
  return j.str();
}

void PrintOracleText(const OracleReport& r, const OracleOptions& o, const ReportContext& c) {
  std::printf("oracle on %s: %d utterances (split %s), %lld phones, resampled to %.5f Hz\n",
              c.corpus.c_str(), r.utterances, c.split.c_str(), static_cast<long long>(r.phones),
              c.rate_hz);
  const TrackMetrics& first = r.variants.front().metrics;
  std::printf("mouth markers: %s\n", Joined(r.mouth_markers).c_str());
  std::printf("lip aperture: %s - %s along %s; recorded mean %.3f mm, sd %.3f mm\n\n",
              o.upper_lip.c_str(), o.lower_lip.c_str(), c.vertical_axis.c_str(),
              first.RealApertureMean(), first.RealApertureSd());
  const KltClaim& k = r.klt;
  if (!k.note.empty()) {
    std::printf("(a) KLT dimensions: skipped: %s\n\n", k.note.c_str());
  } else {
    std::printf("(a) KLT of %d dims fitted on %d utterances, scored on the other %d\n",
                k.input_dims, k.fit_utterances, k.held_out_utterances);
    std::printf("  %5s %22s %22s %12s\n", "dims", "variance explained fit", "held out",
                "RMSE (mm)");
    for (const auto& row : k.rows) {
      if (row.skipped) {
        std::printf("  %5d   skipped: more than %d input dims\n", row.dims, k.input_dims);
      } else {
        std::printf("  %5d %21.4f%% %21.4f%% %12.4f\n", row.dims, 100 * row.variance_explained_fit,
                    100 * row.variance_explained_held_out, row.rmse_mm);
      }
    }
    std::printf("\n");
  }
  std::printf("(b, c) oracle resynthesis: one target per phone taken from the track itself\n");
  std::printf("  %-44s %6s %6s", "targets + interpolation", "knots", "events");
  std::printf(" %8s %8s %9s %7s %7s\n", "RMSE", "mouth", "aperture", "r pool", "r mean");
  for (const auto& v : r.variants) {
    std::printf("  %-44s %6lld %6lld %8.4f %8.4f %9.4f %s %s\n", v.label.c_str(),
                static_cast<long long>(v.knots), static_cast<long long>(v.from_event),
                v.metrics.all.Rmse(), v.metrics.mouth.Rmse(), v.metrics.aperture.Rmse(),
                Fixed(v.metrics.PooledApertureCorrelation(), 7).c_str(),
                Fixed(v.metrics.MeanApertureCorrelation(), 7).c_str());
  }
  if (!c.per_utterance) return;
  std::printf("\nper utterance: aperture correlation r / aperture RMSE (mm)\n  %-20s %6s",
              "utterance", "frames");
  for (const auto& v : r.variants) std::printf(" %15s", v.short_label.c_str());
  std::printf("\n");
  for (size_t u = 0; u < r.variants.front().metrics.utterances.size(); ++u) {
    const UtteranceScore& s0 = r.variants.front().metrics.utterances[u];
    std::printf("  %-20s %6lld", s0.id.c_str(), static_cast<long long>(s0.frames));
    for (const auto& v : r.variants) {
      const UtteranceScore& s = v.metrics.utterances[u];
      std::printf(" %s / %5.3f", Fixed(s.aperture_correlation, 6, 3).c_str(), s.aperture_rmse_mm);
    }
    std::printf("\n");
  }
}

std::string OracleJson(const OracleReport& r, const OracleOptions& o, const ReportContext& c) {
  Json j;
  j.Open('{').Key("mode").Str("oracle");
  Context(j, c);
  j.Key("utterances").Int(r.utterances).Key("phones").Int(r.phones);
  j.Key("upper_lip").Str(o.upper_lip).Key("lower_lip").Str(o.lower_lip);
  j.Key("mouth_markers");
  StringList(j, r.mouth_markers);
  j.Key("klt").Open('{');
  if (!r.klt.note.empty()) j.Key("skipped").Str(r.klt.note);
  j.Key("fit_utterances").Int(r.klt.fit_utterances);
  j.Key("held_out_utterances").Int(r.klt.held_out_utterances);
  j.Key("input_dims").Int(r.klt.input_dims).Key("rows").Open('[');
  for (const auto& row : r.klt.rows) {
    j.Open('{').Key("dims").Int(row.dims).Key("skipped").Bool(row.skipped);
    if (!row.skipped) {
      j.Key("variance_explained_fit").Num(row.variance_explained_fit);
      j.Key("variance_explained_held_out").Num(row.variance_explained_held_out);
      j.Key("rmse_mm").Num(row.rmse_mm);
    }
    j.Close('}');
  }
  j.Close(']').Close('}');
  j.Key("variants").Open('{');
  for (const auto& v : r.variants) {
    j.Key(v.key).Open('{').Key("label").Str(v.label).Key("short_label").Str(v.short_label);
    j.Key("knots").Int(v.knots).Key("knots_at_events").Int(v.from_event);
    j.Key("metrics");
    MetricsJson(j, v.metrics, c.per_utterance);
    j.Close('}');
  }
  j.Close('}').Close('}');
  return j.str();
}

}  // namespace lipcart::cli
