// Held-out evaluation of a model: the method and its baselines on the same frames.
#include <algorithm>

#include "lipcart/evaluation.h"

namespace lipcart {

Status CheckCorpusMatchesModel(const Corpus& corpus, const Model& model) {
  if (corpus.marker_names == model.marker_names) return Status::Ok();
  const auto has = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  std::string missing, extra;
  int n_missing = 0, n_extra = 0;
  for (const auto& m : model.marker_names) {
    if (has(corpus.marker_names, m) || ++n_missing > 5) continue;
    missing += (missing.empty() ? "" : ", ") + m;
  }
  for (const auto& m : corpus.marker_names) {
    if (has(model.marker_names, m) || ++n_extra > 5) continue;
    extra += (extra.empty() ? "" : ", ") + m;
  }
  std::string msg = "corpus markers do not match model '" + model.name + "' (" +
                    std::to_string(model.marker_names.size()) + " markers; the corpus has " +
                    std::to_string(corpus.marker_names.size()) + ")";
  if (n_missing) msg += "; missing: " + missing + (n_missing > 5 ? ", ..." : "");
  if (n_extra) msg += "; not in the model: " + extra + (n_extra > 5 ? ", ..." : "");
  if (!n_missing && !n_extra) msg += "; same markers in a different order";
  return InvalidArgumentError(msg);
}

Result<Eigen::MatrixXd> SynthesizeForUtterance(std::shared_ptr<const Synthesizer> synthesizer,
                                               const Utterance& utterance,
                                               const SynthesisOptions& options) {
  const auto dims = static_cast<Eigen::Index>(synthesizer->model().output_dims());
  LIPCART_ASSIGN_OR_RETURN(auto frames, SynthesizeFrames(synthesizer, utterance.phones, options));
  const Eigen::Index n = std::min<Eigen::Index>(static_cast<Eigen::Index>(frames.size()) / dims,
                                                utterance.track.num_frames());
  using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::MatrixXd(Eigen::Map<const RowMajorF>(frames.data(), n, dims).cast<double>());
}

Result<ModelEvaluation> EvaluateModel(std::shared_ptr<const Synthesizer> synthesizer,
                                      const Corpus& corpus, const EvalOptions& options) {
  const Model& model = synthesizer->model();
  LIPCART_RETURN_IF_ERROR(CheckCorpusMatchesModel(corpus, model));
  ModelEvaluation out;
  FrameLayout layout;
  layout.upper_lip = corpus.upper_lip;
  layout.lower_lip = corpus.lower_lip;
  layout.vertical_axis = corpus.vertical_axis;
  if (options.mouth_markers.empty()) {
    layout.mouth_markers =
        DefaultMouthMarkers(corpus.marker_names, layout.upper_lip, layout.lower_lip);
  } else {
    LIPCART_ASSIGN_OR_RETURN(
        layout.mouth_markers,
        FindMarkers(corpus.marker_names, options.mouth_markers, "the corpus (--mouth-markers)"));
  }
  if (layout.mouth_markers.empty()) {
    return InvalidArgumentError(
        "no marker name contains Lip, Mouth, Corner or Chin; name the "
        "mouth markers with --mouth-markers");
  }
  for (int m : layout.mouth_markers) {
    out.mouth_markers.push_back(corpus.marker_names[static_cast<size_t>(m)]);
  }
  out.upper_lip = corpus.marker_names[static_cast<size_t>(layout.upper_lip)];
  out.lower_lip = corpus.marker_names[static_cast<size_t>(layout.lower_lip)];
  out.vertical_axis = layout.vertical_axis;

  SynthesisOptions method = options.synthesis, linear = method, root = method, root_linear;
  linear.interpolation = Interpolation::kLinear;
  root.max_tree_depth = 0;
  root_linear = root;
  root_linear.interpolation = Interpolation::kLinear;
  struct Run {
    const char* key;
    const char* label;
    const char* short_label;
    const SynthesisOptions* synthesis;  // null: the mean pose
  };
  const Run runs[] = {
      {"trees_catmull_rom", "trees + Catmull-Rom (the method)", "trees CR", &method},
      {"trees_linear", "trees + linear", "trees linear", &linear},
      {"per_phone_catmull_rom", "per-phone target + Catmull-Rom", "phone CR", &root},
      {"per_phone_linear", "per-phone target + linear", "phone linear", &root_linear},
      {"mean_pose", "mean pose", "mean pose", nullptr},
  };
  for (const Run& r : runs) out.variants.push_back({r.key, r.label, r.short_label, {}});

  for (const auto& u : corpus.utterances) {
    if (options.test_split_only && !IsTestUtterance(u.id)) continue;
    ++out.utterances;
    if (u.phones.empty()) return InvalidArgumentError(u.id + ": no phones");
    // Every variant is scored on the same frames: those both the track and synthesis cover.
    const Eigen::Index rows = std::min<Eigen::Index>(
        u.track.num_frames(), model.frame_rate.FramesCovering(u.phones.back().end));
    for (size_t v = 0; v < std::size(runs); ++v) {
      Eigen::MatrixXd predicted;
      if (runs[v].synthesis) {
        auto frames = SynthesizeForUtterance(synthesizer, u, *runs[v].synthesis);
        if (!frames.ok()) return frames.status().WithContext(u.id);
        predicted = std::move(frames).value();
        if (predicted.rows() < rows) return InternalError(u.id + ": synthesis ended early");
      } else {
        predicted = model.klt.mean.transpose().replicate(u.track.num_frames(), 1);
      }
      if (options.align_predictions.enabled()) {
        MarkerTrack t{model.marker_names, corpus.frame_rate.hz(), std::move(predicted)};
        auto moved = StabiliseTrack(options.align_predictions, &t);
        if (!moved.ok()) return moved.status().WithContext(u.id + " (aligning predictions)");
        predicted = std::move(t.positions);
      }
      LIPCART_RETURN_IF_ERROR(out.variants[v].metrics.Add(u.id, u.track.positions.topRows(rows),
                                                          predicted.topRows(rows), layout, u.phones,
                                                          model.phones, corpus.frame_rate));
    }
  }
  if (out.utterances == 0) {
    return InvalidArgumentError(options.test_split_only
                                    ? "no test utterances (ids whose number is divisible by 5) "
                                      "in the corpus; use --split all"
                                    : "the corpus has no utterances");
  }
  return out;
}

}  // namespace lipcart
