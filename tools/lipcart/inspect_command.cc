// `lipcart inspect`: a model's summary and trees, as text or Graphviz.
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "lipcart/labels.h"
#include "lipcart/model_io.h"

namespace lipcart::cli {
namespace {

struct InspectArgs {
  std::string model, dot, tree;
  bool questions = false;
};

int RunInspect(const InspectArgs& a) {
  std::string path;
  auto model = LoadModelOrDefault(a.model, &path);
  if (!model.ok()) return Fail(model.status());
  const Model& m = *model;
  std::printf("model %s (version %s) from %s\n", m.name.c_str(), m.version.c_str(), path.c_str());
  std::printf("  frame rate   %lld/%lld = %.5f Hz\n", static_cast<long long>(m.frame_rate.num),
              static_cast<long long>(m.frame_rate.den), m.frame_rate.hz());
  std::printf("  markers      %zu, KLT %d -> %d dims, %.3f%% variance explained\n",
              m.marker_names.size(), m.klt.input_dims(), m.dims(),
              100.0 * m.klt.VarianceExplained());
  std::printf("  phones       %d, questions %zu, trees %zu\n", m.phones.size(), m.questions.size(),
              m.trees.size());
  std::printf("  trained on   %lld utterances, %lld frames, %lld phones; corpus hash %016llx\n",
              static_cast<long long>(m.summary.utterances),
              static_cast<long long>(m.summary.frames), static_cast<long long>(m.summary.phones),
              static_cast<unsigned long long>(m.summary.corpus_hash));
  if (m.head_frame.enabled()) {
    std::string names;
    for (const auto& n : m.head_frame.rigid_markers) names += (names.empty() ? "" : ",") + n;
    std::printf("  head frame   stabilised on %s (frames are in the head frame)\n", names.c_str());
  }
  if (a.questions) std::printf("%s", FormatHtkQuestions(m.questions, m.phones).c_str());
  bool found = a.tree.empty();
  for (const auto& t : m.trees) {
    if (!a.tree.empty() && t.name != a.tree) continue;
    found = true;
    std::printf("%s", TreeToText(t, m.questions).c_str());
    if (!a.dot.empty()) {
      namespace fs = std::filesystem;
      std::error_code ec;
      fs::create_directories(a.dot, ec);
      if (ec)
        return Fail(IoError("cannot create --dot directory '" + a.dot + "': " + ec.message()));
      std::string safe = t.name;
      for (char& c : safe) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
      }
      if (auto st = WriteTextFile(fs::path(a.dot) / (safe + ".dot"), TreeToDot(t, m.questions));
          !st.ok()) {
        return Fail(st);
      }
    }
  }
  if (!found) return Fail(NotFoundError("--tree '" + a.tree + "' is not in the model"));
  if (!a.dot.empty()) std::printf("wrote Graphviz files to %s/\n", a.dot.c_str());
  return 0;
}

}  // namespace

void AddInspectCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand("inspect", "Print a model's summary and trees");
  cmd->add_option("model", args->model, "Model file (default: the bundled default model)");
  cmd->add_option("--dot", args->dot, "Write one Graphviz <tree>.dot per tree into this directory");
  cmd->add_option("--tree", args->tree, "Only this tree (a phone name or back-off class)");
  cmd->add_flag("--questions", args->questions, "Also print the question set in HTK QS syntax");
  cmd->callback([args, exit_code] { *exit_code = RunInspect(*args); });
}

}  // namespace lipcart::cli
