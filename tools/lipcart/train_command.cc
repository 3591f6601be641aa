// `lipcart train`: corpus directory -> model file, with a training report.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "commands.h"
#include "lipcart/corpus.h"
#include "lipcart/evaluation.h"
#include "lipcart/labels.h"
#include "lipcart/model_io.h"
#include "lipcart/trainer.h"
#include "train_conditioning.h"

namespace lipcart::cli {
namespace {

struct TrainArgs {
  std::string corpus, out, questions, name = "lipcart-model", rate = "60000/1001";
  std::string vertical_axis = "y", criterion = "weighted", event_rule = "prominent", split = "all";
  int threads = 0;
  int max_gap_frames = 6;  // model frames: the longest gap that is filled (0.1 s at 59.94 Hz)
  ConditioningOptions conditioning;
  TrainingOptions options;
};

void PrintReport(const Model& m, double load_seconds) {
  const auto& s = m.summary;
  std::printf("training report\n");
  std::printf("  utterances          %lld (KLT fitted on %lld, %lld frames)\n",
              static_cast<long long>(s.utterances), static_cast<long long>(s.klt_utterances),
              static_cast<long long>(s.klt_frames));
  std::printf("  frames              %lld at %.5f Hz (%.1f s of speech)\n",
              static_cast<long long>(s.frames), m.frame_rate.hz(), s.frames / m.frame_rate.hz());
  std::printf("  markers             %zu (%d dims -> %d KLT dims)\n", m.marker_names.size(),
              m.output_dims(), m.dims());
  std::printf("  variance explained  %.4f%%\n", 100.0 * m.klt.VarianceExplained());
  std::printf(
      "  phones              %lld targets, %lld at a lip event (%.1f%%), rest at the centre\n",
      static_cast<long long>(s.phones), static_cast<long long>(s.phones_with_event),
      s.phones ? 100.0 * static_cast<double>(s.phones_with_event) / static_cast<double>(s.phones)
               : 0.0);
  int nodes = 0, leaves = 0;
  for (const auto& t : m.trees) {
    nodes += static_cast<int>(t.nodes.size());
    leaves += t.NumLeaves();
  }
  std::printf("  trees               %zu (%d nodes, %d leaves)\n", m.trees.size(), nodes, leaves);
  std::printf("  %-8s %7s %6s %6s  %s\n", "tree", "targets", "leaves", "depth", "serves");
  for (const auto& t : m.trees) {
    std::string serves;
    for (PhoneId p : t.serves) serves += (serves.empty() ? "" : " ") + m.phones.name(p);
    if (serves.size() > 48) serves = serves.substr(0, 45) + "...";
    std::printf("  %-8s %7d %6d %6d  %s\n", t.name.c_str(), t.nodes[0].count, t.NumLeaves(),
                t.Depth(), serves.c_str());
  }
  std::string backed_off;
  for (PhoneId p = 0; p < m.phones.size(); ++p) {
    const auto& tree = m.trees[static_cast<size_t>(m.tree_for_phone[static_cast<size_t>(p)])];
    if (tree.serves.size() != 1) backed_off += " " + m.phones.name(p) + "->" + tree.name;
  }
  if (!backed_off.empty()) std::printf("  back-off           %s\n", backed_off.c_str());
  std::printf("  corpus hash         %016llx\n", static_cast<unsigned long long>(s.corpus_hash));
  std::printf("  time                %.2f s loading, %.2f s training\n", load_seconds, s.seconds);
}

int RunTrain(TrainArgs& a) {
  CorpusOptions copt;
  if (!ParseFrameRate(a.rate.c_str(), &copt.frame_rate)) {
    return Fail(InvalidArgumentError("--rate '" + a.rate +
                                     "' is not a frame rate like 59.94 or 60000/1001"));
  }
  const std::map<std::string, int> axes = {{"x", 0}, {"y", 1}, {"z", 2}};
  if (!axes.count(a.vertical_axis))
    return Fail(InvalidArgumentError("--vertical-axis must be x, y or z"));
  copt.vertical_axis = axes.at(a.vertical_axis);
  copt.upper_lip = a.options.upper_lip;
  copt.lower_lip = a.options.lower_lip;
  copt.gaps.max_gap_s = a.max_gap_frames / copt.frame_rate.hz();
  a.options.tree.criterion =
      a.criterion == "sum-of-means" ? SplitCriterion::kSumOfMeans : SplitCriterion::kWeighted;
  a.options.event_rule =
      a.event_rule == "centre" ? EventRule::kNearestCentre : EventRule::kMostProminent;

  const PhoneSet& phones = DefaultEnglishPhoneSet();
  QuestionSet questions = DefaultQuestions(phones);
  if (!a.questions.empty()) {
    auto text = ReadTextFile(a.questions);
    if (!text.ok()) return Fail(text.status());
    auto parsed = ParseHtkQuestions(*text, a.questions, phones);
    if (!parsed.ok()) return Fail(parsed.status());
    questions = std::move(parsed).value();
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto corpus = LoadCorpus(a.corpus, phones, copt);
  if (!corpus.ok()) return Fail(corpus.status());
  if (a.split == "train") {
    auto& utts = corpus->utterances;
    std::erase_if(utts, [](const Utterance& u) { return IsTestUtterance(u.id); });
    if (utts.empty())
      return Fail(InvalidArgumentError("no training utterances left after --split train"));
  }
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  HeadFrame head;
  if (auto st = ConditionCorpus(a.conditioning, a.corpus, phones, questions, a.options, a.threads,
                                &*corpus, &head);
      !st.ok()) {
    return Fail(st);
  }
  auto model = Train(*corpus, phones, questions, a.options, a.threads);
  if (!model.ok()) return Fail(model.status());
  model->head_frame = head;
  model->name = a.name;
  PrintReport(*model, load_s);
  if (auto st = WriteModelFile(*model, a.out); !st.ok()) return Fail(st);
  std::printf("wrote %s\n", a.out.c_str());
  return 0;
}

}  // namespace

void AddTrainCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd =
      app.add_subcommand("train", "Train a model from a corpus directory of .trc + .lab/.TextGrid");
  cmd->add_option("--corpus", args->corpus, "Corpus directory")->required();
  cmd->add_option("--out", args->out, "Model file to write")->required();
  cmd->add_option("--name", args->name, "Model name stored in the file")->capture_default_str();
  cmd->add_option("--dims", args->options.dims, "KLT dimensions")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--min-leaf", args->options.tree.min_leaf, "Minimum targets per tree cluster")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--klt-fraction", args->options.klt_fraction,
                  "Share of utterances the KLT is fitted on")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--questions", args->questions,
                  "HTK QS question file (default: generated from phone features)");
  cmd->add_option("--upper-lip", args->options.upper_lip, "Upper-lip centre marker")
      ->capture_default_str();
  cmd->add_option("--lower-lip", args->options.lower_lip, "Lower-lip centre marker")
      ->capture_default_str();
  cmd->add_option("--vertical-axis", args->vertical_axis, "Vertical axis: x, y or z")
      ->capture_default_str();
  cmd->add_option("--rate", args->rate, "Model frame rate, e.g. 59.94 or 60000/1001")
      ->capture_default_str();
  cmd->add_option("--time-scale", args->options.time_scale,
                  "Weight of relative time against KLT units (mm)")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 1e9));
  cmd->add_option("--min-excursion", args->options.min_event_excursion_mm,
                  "Lip event hysteresis (mm)")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1000.0));
  cmd->add_option("--split-criterion", args->criterion, "weighted or sum-of-means")
      ->capture_default_str()
      ->check(CLI::IsMember({"weighted", "sum-of-means"}));
  cmd->add_option("--min-gain", args->options.tree.min_relative_gain,
                  "Minimum relative impurity drop per split")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--event-rule", args->event_rule, "prominent or centre")
      ->capture_default_str()
      ->check(CLI::IsMember({"prominent", "centre"}));
  cmd->add_flag("--remove-used-questions", args->options.tree.remove_used_questions,
                "Never ask a question twice on one path");
  cmd->add_option("--split", args->split,
                  "all, or train (leave out the test set: ids with number mod 5 == 0)")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "train"}));
  auto& c = args->conditioning;
  cmd->add_option("--rigid", c.rigid,
                  "Head-stabilise on these rigid markers (comma-separated, at least 3) first")
      ->delimiter(',');
  cmd->add_option("--rigid-tolerance", c.rigid_tolerance_mm,
                  "Warn when a --rigid marker strays more than this from the head frame (mm RMS)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--max-gap", args->max_gap_frames,
                  "Fill runs of missing samples up to this many model frames; exclude longer ones")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--max-excluded", c.max_excluded,
                  "Fail when more than this share of the frames is excluded (gaps, expressions)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--screen", c.screen.enabled,
                "Exclude expressions (smiles...): stretches where cheeks, brows and mouth corners "
                "stray from a first model's synthesis");
  cmd->add_option("--screen-threshold", c.screen.threshold_mm,
                  "Expression residual (mm RMS, smoothed) that flags a stretch")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--screen-markers", c.screen.markers,
                  "Expression markers (default: names with Cheek, Nasolabial, Brow, Corner)")
      ->delimiter(',');
  cmd->add_option("--threads", args->threads, "Tree-growing threads (0 = all cores)")
      ->capture_default_str();
  cmd->callback([args, exit_code] { *exit_code = RunTrain(*args); });
}

}  // namespace lipcart::cli
