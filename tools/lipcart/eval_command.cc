// `lipcart eval`: held-out error of a model against recorded utterances, with baselines
// computed in the same run on the same frames; or, with --oracle, the paper's section-7
// claims measured on the recordings themselves (no model). --plot draws one utterance's lip
// tracks, recorded against synthesized, as SVG.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "commands.h"
#include "eval_report.h"
#include "lipcart/corpus.h"
#include "lipcart/evaluation.h"
#include "lipcart/expression_screen.h"
#include "lipcart/model_io.h"
#include "lipcart/oracle.h"
#include "lipcart/svg_plot.h"

namespace lipcart::cli {
namespace {

struct EvalArgs {
  std::string model, corpus, split, plot, utterance, upper_lip, lower_lip, vertical_axis;
  std::string head_frame;  // model file whose head frame the comparison is made in
  std::string plot_targets = "lips";
  std::vector<std::string> mouth_markers;
  bool json = false, oracle = false, per_utterance = false, without_expressions = false;
  double min_excursion = 0.5;
  SynthesisOptions options;
};

Result<int> AxisIndex(const std::string& name) {
  static const std::map<std::string, int> axes = {{"x", 0}, {"y", 1}, {"z", 2}};
  const auto it = axes.find(name);
  if (it == axes.end()) {
    return InvalidArgumentError("--vertical-axis must be x, y or z, not '" + name + "'");
  }
  return it->second;
}

// The utterance to plot: --utterance, else the first of the evaluated split.
Result<const Utterance*> PlotUtterance(const std::vector<Utterance>& all, const EvalArgs& a,
                                       bool test_only) {
  for (const auto& u : all) {
    if (a.utterance.empty() ? !test_only || IsTestUtterance(u.id) : u.id == a.utterance) {
      return &u;
    }
  }
  if (a.utterance.empty()) return InvalidArgumentError("no utterance to plot in the split");
  std::string some;
  for (size_t i = 0; i < all.size() && i < 5; ++i) some += (i ? ", " : "") + all[i].id;
  return NotFoundError("--utterance '" + a.utterance + "' is not in " + a.corpus + " (" +
                       std::to_string(all.size()) + " utterances: " + some +
                       (all.size() > 5 ? ", ..." : "") + ")");
}

// Figure 2: upper and lower lip vertical tracks, recorded (solid) and synthesized (dashed).
Status WritePlot(const std::string& path, const Utterance& u, const Eigen::MatrixXd& synthesized,
                 const std::string& what, int upper, int lower, int axis, const PhoneSet& phones,
                 FrameRate rate, const OracleKnots* knots) {
  LipPlot plot;
  const auto& names = u.track.marker_names;
  const std::string& un = names[static_cast<size_t>(upper)];
  const std::string& ln = names[static_cast<size_t>(lower)];
  plot.title = "Utterance " + u.id + ": " + un + " and " + ln + " vertical, recorded vs " + what;
  const int n = static_cast<int>(synthesized.rows());
  for (int f = 0; f < n; ++f) plot.times.push_back(rate.FrameSeconds(f));
  struct Track {
    std::string label, colour;
    bool dashed;
    const Eigen::MatrixXd* frames;
    int marker;
  };
  const Eigen::MatrixXd recorded = u.track.positions.topRows(n);
  for (const Track& t : {Track{un + " recorded", "#1f5fbf", false, &recorded, upper},
                         Track{un + " synthesized", "#1f5fbf", true, &synthesized, upper},
                         Track{ln + " recorded", "#c0392b", false, &recorded, lower},
                         Track{ln + " synthesized", "#c0392b", true, &synthesized, lower}}) {
    PlotSeries s{t.label, t.colour, t.dashed, {}, {}, {}};
    const Eigen::VectorXd col = t.frames->col(3 * t.marker + axis);
    s.values.assign(col.data(), col.data() + col.size());
    if (t.dashed && knots) {
      const auto dims = static_cast<size_t>(knots->offset.size());
      const auto c = static_cast<size_t>(3 * t.marker + axis);
      for (size_t i = 0; i < knots->times.size(); ++i) {
        s.dot_times.push_back(knots->times[i]);
        s.dot_values.push_back(knots->values[i * dims + c] + knots->offset(Eigen::Index(c)));
      }
    }
    plot.series.push_back(std::move(s));
  }
  for (const auto& p : u.phones) {
    plot.phones.push_back({phones.name(p.phone), TicksToSeconds(p.start), TicksToSeconds(p.end)});
  }
  plot.y_label = std::string("vertical position, ") + "xyz"[axis] + " (mm)";
  // About 200 pixels per second keeps the phone labels apart.
  const double seconds = plot.phones.empty() ? 1.0 : plot.phones.back().end_s;
  plot.width = static_cast<int>(std::clamp(200.0 * seconds + 100.0, 900.0, 2400.0));
  return WriteTextFile(path, RenderLipPlotSvg(plot));
}

int RunOracle(const EvalArgs& a) {
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  OracleOptions o;
  o.upper_lip = a.upper_lip.empty() ? o.upper_lip : a.upper_lip;
  o.lower_lip = a.lower_lip.empty() ? o.lower_lip : a.lower_lip;
  auto axis = AxisIndex(a.vertical_axis.empty() ? "y" : a.vertical_axis);
  if (!axis.ok()) return Fail(axis.status());
  o.vertical_axis = *axis;
  o.min_excursion_mm = a.min_excursion;
  o.mouth_markers = a.mouth_markers;
  CorpusOptions copt;
  copt.frame_rate = o.frame_rate;
  copt.vertical_axis = o.vertical_axis;
  const std::string split = a.split.empty() ? "all" : a.split;
  auto utterances = LoadUtterances(a.corpus, phones, copt, split == "test");
  if (!utterances.ok()) return Fail(utterances.status());
  // Resolve the plot's utterance first, so a bad --utterance fails before the long part.
  const Utterance* u = nullptr;
  if (!a.plot.empty()) {
    auto found = PlotUtterance(*utterances, a, false);
    if (!found.ok()) return Fail(found.status());
    u = *found;
  }
  auto report = RunOracle(*utterances, phones, o);
  if (!report.ok()) return Fail(report.status());
  const ReportContext ctx{.model_path = "",
                          .corpus = a.corpus,
                          .split = split,
                          .rate_hz = o.frame_rate.hz(),
                          .vertical_axis = std::string(1, "xyz"[o.vertical_axis]),
                          .per_utterance = a.per_utterance || utterances->size() <= 10};
  if (a.json) {
    std::printf("%s\n", OracleJson(*report, o, ctx).c_str());
  } else {
    PrintOracleText(*report, o, ctx);
  }
  if (!u) return 0;
  static const std::map<std::string, TargetSource> sources = {
      {"lips", TargetSource::kLipEvents},
      {"face", TargetSource::kFaceComponent},
      {"speed", TargetSource::kFaceSpeed},
      {"centre", TargetSource::kPhoneCentre}};
  const TargetSource source = sources.at(a.plot_targets);
  const auto& names = u->track.marker_names;
  auto lips = FindMarkers(names, {o.upper_lip, o.lower_lip}, u->id + ".trc");
  if (!lips.ok()) return Fail(lips.status());
  const OracleKnots knots = OracleTargets(*u, source, (*lips)[0], (*lips)[1], o.frame_rate, o);
  const int rows = static_cast<int>(
      std::min<int64_t>(u->track.num_frames(), o.frame_rate.FramesCovering(u->phones.back().end)));
  const Eigen::MatrixXd synth =
      ResynthesizeKnots(knots, rows, o.frame_rate, Interpolation::kCatmullRom);
  const std::string what =
      std::string("oracle Catmull-Rom from ") + TargetSourceName(source) + " targets (dots)";
  if (auto st = WritePlot(a.plot, *u, synth, what, (*lips)[0], (*lips)[1], o.vertical_axis, phones,
                          o.frame_rate, &knots);
      !st.ok()) {
    return Fail(st);
  }
  std::fflush(stdout);
  std::fprintf(stderr, "wrote %s (utterance %s)\n", a.plot.c_str(), u->id.c_str());
  return 0;
}

int RunModel(const EvalArgs& a) {
  std::string path;
  auto model = LoadModelOrDefault(a.model, &path);
  if (!model.ok()) return Fail(model.status());
  CorpusOptions copt;
  copt.frame_rate = model->frame_rate;
  copt.upper_lip = a.upper_lip.empty() ? model->training.upper_lip : a.upper_lip;
  copt.lower_lip = a.lower_lip.empty() ? model->training.lower_lip : a.lower_lip;
  copt.vertical_axis = model->training.vertical_axis;
  if (!a.vertical_axis.empty()) {
    auto axis = AxisIndex(a.vertical_axis);
    if (!axis.ok()) return Fail(axis.status());
    copt.vertical_axis = *axis;
  }
  auto corpus = LoadCorpus(a.corpus, model->phones, copt);
  if (!corpus.ok()) {
    return Fail(corpus.status().WithContext("corpus " + a.corpus + " for model " + path));
  }
  EvalOptions eopt;
  HeadFrame frame = model->head_frame;
  if (!a.head_frame.empty()) {
    // Compare in another model's head frame, e.g. a model trained without --rigid against
    // one trained with it: recordings and predictions are both aligned to that frame.
    auto other = ReadModelFile(a.head_frame);
    if (!other.ok()) return Fail(other.status().WithContext("--head-frame"));
    if (!other->head_frame.enabled()) {
      return Fail(InvalidArgumentError("--head-frame " + a.head_frame +
                                       ": that model has no head frame (trained without --rigid)"));
    }
    frame = other->head_frame;
    const bool same = model->head_frame.rigid_markers == frame.rigid_markers &&
                      model->head_frame.reference == frame.reference;
    if (!same) eopt.align_predictions = frame;
  }
  if (frame.enabled()) {
    // The model lives in its head frame; compare there (the mean pose too).
    if (auto st = StabiliseCorpus(frame, &*corpus); !st.ok()) return Fail(st);
  }
  if (a.without_expressions) {
    // Ground truth for measuring only: the speech-only frames a screen is meant to protect.
    std::string bad;
    std::erase_if(corpus->utterances, [&](const Utterance& u) {
      const auto expr = std::filesystem::path(a.corpus) / (u.id + ".expr");
      auto text = ReadTextFile(expr);
      if (!text.ok()) {
        bad = expr.string() + " is missing (--without-expressions needs <id>.expr files)";
        return false;
      }
      auto spans = ParseExpressionSpans(*text, expr.string());
      if (!spans.ok()) bad = spans.status().message();
      return spans.ok() && !spans->empty();
    });
    if (!bad.empty()) return Fail(InvalidArgumentError(bad));
  }
  const std::string split = a.split.empty() ? "test" : a.split;
  eopt.test_split_only = split == "test";
  eopt.mouth_markers = a.mouth_markers;
  eopt.synthesis = a.options;
  auto synth = std::make_shared<const Synthesizer>(std::make_shared<const Model>(*model));
  // Resolve the plot's utterance first, so a bad --utterance fails before the long part.
  const Utterance* plot_utterance = nullptr;
  if (!a.plot.empty()) {
    auto u = PlotUtterance(corpus->utterances, a, eopt.test_split_only);
    if (!u.ok()) return Fail(u.status());
    plot_utterance = *u;
  }
  auto eval = EvaluateModel(synth, *corpus, eopt);
  if (!eval.ok()) return Fail(eval.status());
  const ReportContext ctx{.model_path = path,
                          .corpus = a.corpus,
                          .split = split,
                          .rate_hz = model->frame_rate.hz(),
                          .vertical_axis = std::string(1, "xyz"[corpus->vertical_axis]),
                          .per_utterance = a.per_utterance};
  if (a.json) {
    std::printf("%s\n", ModelJson(*eval, ctx).c_str());
  } else {
    PrintModelText(*eval, ctx);
  }
  if (!plot_utterance) return 0;
  auto frames = SynthesizeForUtterance(synth, *plot_utterance, a.options);
  if (!frames.ok()) return Fail(frames.status().WithContext(plot_utterance->id));
  if (auto st = WritePlot(a.plot, *plot_utterance, *frames, "trees + Catmull-Rom (the method)",
                          corpus->upper_lip, corpus->lower_lip, corpus->vertical_axis,
                          model->phones, model->frame_rate, nullptr);
      !st.ok()) {
    return Fail(st);
  }
  std::fflush(stdout);
  std::fprintf(stderr, "wrote %s (utterance %s)\n", a.plot.c_str(), plot_utterance->id.c_str());
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "Held-out error of a model with baselines, or (--oracle) the paper's claims");
  cmd->add_option("--model", args->model, "Model file (default: the bundled default model)");
  cmd->add_option("--corpus", args->corpus, "Corpus directory")->required();
  cmd->add_option("--split", args->split,
                  "test (ids with number mod 5 == 0) or all; default test, all with --oracle")
      ->check(CLI::IsMember({"test", "all"}));
  cmd->add_flag("--json", args->json, "Print every number as JSON");
  cmd->add_flag("--without-expressions", args->without_expressions,
                "Leave out utterances whose <id>.expr ground truth lists an expression");
  cmd->add_option("--head-frame", args->head_frame,
                  "Compare in this model's head frame (recordings and predictions aligned to "
                  "it), e.g. to score a model trained without --rigid in a stabilised frame");
  cmd->add_option("--mouth-markers", args->mouth_markers,
                  "Comma-separated mouth markers (default: names with Lip, Mouth, Corner, Chin, "
                  "plus the lip centres)")
      ->delimiter(',');
  cmd->add_option("--plot", args->plot, "Write an SVG of one utterance's lip tracks");
  cmd->add_option("--utterance", args->utterance,
                  "Utterance id to plot (default: the first of the split)");
  cmd->add_flag("--oracle", args->oracle,
                "No model: KLT dimension and one-target-per-phone resynthesis from the "
                "recordings themselves");
  cmd->add_option("--upper-lip", args->upper_lip,
                  "Upper-lip centre marker (default: the "
                  "model's, or UpperLipCenter)");
  cmd->add_option("--lower-lip", args->lower_lip, "Lower-lip centre marker");
  cmd->add_option("--vertical-axis", args->vertical_axis, "x, y or z (default: the model's, or y)");
  cmd->add_option("--min-excursion", args->min_excursion, "Oracle event hysteresis (mm)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--plot-targets", args->plot_targets, "Oracle plot: lips, face, speed, centre")
      ->capture_default_str()
      ->check(CLI::IsMember({"lips", "face", "speed", "centre"}));
  cmd->add_flag("--per-utterance", args->per_utterance,
                "Report every utterance (the oracle does when there are at most 10)");
  cmd->add_option("--silence-hold", args->options.silence_hold_min_s, "As in synth")
      ->capture_default_str();
  cmd->add_option("--gain", args->options.articulation_gain, "As in synth")->capture_default_str();
  cmd->callback([args, exit_code] {
    if (args->oracle && !args->model.empty()) {
      *exit_code = Fail(InvalidArgumentError("--oracle uses no model; drop --model"));
      return;
    }
    *exit_code = args->oracle ? RunOracle(*args) : RunModel(*args);
  });
}

}  // namespace lipcart::cli
