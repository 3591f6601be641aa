// Expression screening (the paper's conclusion d, automated): smiles, grins and the like
// move the face in ways the phones do not explain, and training on them blurs the targets.
// A first model trained on the whole corpus stands for speech-driven motion; where the
// expression markers (cheeks, nasolabial folds, brows, mouth corners) stray far from what it
// synthesizes, for long enough, the stretch is flagged and excluded from the final training.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/corpus.h"
#include "lipcart/synthesizer.h"

namespace lipcart {

struct ExpressionScreenOptions {
  bool enabled = false;              // off by default: see docs/evaluation.md for the evidence
  std::vector<std::string> markers;  // empty: DefaultExpressionMarkers
  double threshold_mm = 1.0;         // mm: smoothed residual RMS at which a frame is flagged
  double window_s = 0.25;            // s: centred moving average of the per-frame residual
  double min_length_s = 0.15;        // s: shorter flagged runs are noise, not expressions
  double merge_s = 0.25;             // s: flagged runs closer than this become one stretch
  double margin_s = 0.25;            // s: also excluded on either side (expressions ramp)
};

// One flagged stretch of one utterance.
struct ExpressionStretch {
  int utterance = 0;         // index into the corpus
  Ticks start = 0, end = 0;  // the flagged frames [start, end), before the margin
  double peak_mm = 0;        // largest smoothed residual inside
};

// Markers whose name contains Cheek, Nasolabial, Brow or Corner (any case): they move with
// expressions and, unlike the lips and jaw, only a little with speech.
std::vector<int> DefaultExpressionMarkers(const std::vector<std::string>& names);

// Per frame of `u`: the RMS over the markers' coordinates of recorded minus synthesized, then
// a centred moving average over `window_s`. Frames synthesis does not cover are 0.
Result<Eigen::VectorXd> ExpressionResidual(std::shared_ptr<const Synthesizer> speech,
                                           const Utterance& u, const std::vector<int>& markers,
                                           double window_s);

// Flags stretches in every utterance of `corpus` against the speech model `speech` (trained
// on the same corpus, in the same head frame). Fails on unknown marker names or bad options.
Result<std::vector<ExpressionStretch>> ScreenExpressions(std::shared_ptr<const Synthesizer> speech,
                                                         const Corpus& corpus,
                                                         const ExpressionScreenOptions& options);

// Adds each stretch, widened by `margin_s`, to its utterance's excluded spans.
void ExcludeExpressions(const std::vector<ExpressionStretch>& stretches, double margin_s,
                        Corpus* corpus);

// A ground-truth span of an expression (the reference speaker writes them to <id>.expr).
struct LabelledSpan {
  Ticks start = 0, end = 0;
  std::string label;
};

// `<id>.expr` text: one `start end label` line per span, HTK 100 ns units; blank lines and
// lines starting with '#' are skipped. Errors name `source` and the line.
Result<std::vector<LabelledSpan>> ParseExpressionSpans(std::string_view text,
                                                       std::string_view source);
std::string FormatExpressionSpans(const std::vector<LabelledSpan>& spans);

// Detected stretches against the truth, per utterance (both indexed by utterance).
struct DetectionScore {
  int detected = 0, detected_hits = 0;  // stretches, and those overlapping a true span
  int truth = 0, truth_found = 0;       // true spans, and those overlapping a detection
  int64_t detected_frames = 0, truth_frames = 0, both_frames = 0;
  double precision() const { return detected ? double(detected_hits) / detected : 1.0; }
  double recall() const { return truth ? double(truth_found) / truth : 1.0; }
  double frame_precision() const {
    return detected_frames ? double(both_frames) / double(detected_frames) : 1.0;
  }
  double frame_recall() const {
    return truth_frames ? double(both_frames) / double(truth_frames) : 1.0;
  }
};
// Stretches score by overlap; frames (at `rate`) by whether their time lies in a span.
DetectionScore ScoreDetections(const std::vector<std::vector<LabelledSpan>>& detected,
                               const std::vector<std::vector<LabelledSpan>>& truth, FrameRate rate);

}  // namespace lipcart
