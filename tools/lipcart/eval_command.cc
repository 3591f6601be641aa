// `lipcart eval`: held-out error of a model against recorded utterances, with baselines
// computed in the same run on the same frames.
#include <cstdio>

#include "commands.h"
#include "lipcart/corpus.h"
#include "lipcart/evaluation.h"
#include "lipcart/model_io.h"

namespace lipcart::cli {
namespace {

struct EvalArgs {
  std::string model, corpus, split = "test";
  bool json = false;
  SynthesisOptions options;
};

int RunEval(const EvalArgs& a) {
  const std::string path = a.model.empty() ? DefaultModelPath() : a.model;
  auto model = ReadModelFile(path);
  if (!model.ok()) return Fail(model.status());
  CorpusOptions copt;
  copt.frame_rate = model->frame_rate;
  copt.upper_lip = model->training.upper_lip;
  copt.lower_lip = model->training.lower_lip;
  copt.vertical_axis = model->training.vertical_axis;
  auto corpus = LoadCorpus(a.corpus, model->phones, copt);
  if (!corpus.ok()) return Fail(corpus.status());
  if (corpus->marker_names != model->marker_names) {
    return Fail(InvalidArgumentError("corpus markers differ from the model's"));
  }
  auto synth = std::make_shared<const Synthesizer>(std::make_shared<const Model>(*model));
  SynthesisOptions context_free = a.options, linear = a.options;
  context_free.max_tree_depth = 0;
  linear.interpolation = Interpolation::kLinear;
  ErrorSums tree, per_phone, lin, mean;
  int used = 0;
  for (const auto& u : corpus->utterances) {
    if (a.split == "test" && !IsTestUtterance(u.id)) continue;
    ++used;
    using Run = std::pair<ErrorSums*, const SynthesisOptions*>;
    for (auto [sums, opt] :
         {Run{&tree, &a.options}, Run{&per_phone, &context_free}, Run{&lin, &linear}}) {
      auto e = SynthesisError(synth, u, *opt);
      if (!e.ok()) return Fail(e.status().WithContext(u.id));
      sums->Add(*e);
    }
    mean.Add(MeanPoseError(*model, u));
  }
  if (used == 0) return Fail(InvalidArgumentError("no utterances in split '" + a.split + "'"));
  if (a.json) {
    std::printf(
        "{\"utterances\": %d, \"rmse_mm\": {\"tree\": %.6f, \"per_phone\": %.6f, "
        "\"tree_linear\": %.6f, \"mean_pose\": %.6f}}\n",
        used, tree.Rmse(), per_phone.Rmse(), lin.Rmse(), mean.Rmse());
    return 0;
  }
  std::printf("%d utterances (split %s), RMSE over all markers, mm\n", used, a.split.c_str());
  std::printf("  %-34s %8.4f\n", "trees + Catmull-Rom (the method)", tree.Rmse());
  std::printf("  %-34s %8.4f\n", "trees + linear interpolation", lin.Rmse());
  std::printf("  %-34s %8.4f\n", "per-phone mean (trees cut to root)", per_phone.Rmse());
  std::printf("  %-34s %8.4f\n", "mean pose", mean.Rmse());
  std::printf("  %-34s %8.4f\n", "ratio method / mean pose", tree.Rmse() / mean.Rmse());
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand("eval", "Held-out error of a model, with baselines");
  cmd->add_option("--model", args->model, "Model file (default: the bundled default model)");
  cmd->add_option("--corpus", args->corpus, "Corpus directory")->required();
  cmd->add_option("--split", args->split, "test (ids with number mod 5 == 0) or all")
      ->capture_default_str()
      ->check(CLI::IsMember({"test", "all"}));
  cmd->add_flag("--json", args->json, "Print JSON");
  cmd->add_option("--silence-hold", args->options.silence_hold_min_s, "As in synth")
      ->capture_default_str();
  cmd->add_option("--gain", args->options.articulation_gain, "As in synth")->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunEval(*args); });
}

}  // namespace lipcart::cli
