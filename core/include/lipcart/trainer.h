// Training: corpus -> KLT -> lip events -> per-phone targets -> regression trees -> Model.
#pragma once

#include <vector>

#include "lipcart/corpus.h"
#include "lipcart/model.h"
#include "lipcart/questions.h"
#include "lipcart/status.h"

namespace lipcart {

// One training target: the phone, its neighbours, and K coefficients + relative time.
struct PhoneTarget {
  PhoneId phone, left, right;
  int32_t utterance;      // index into the corpus
  bool from_event;        // false when the phone centre was used
  Eigen::VectorXd value;  // K + 1, relative time unscaled in [0, 1]
};

// Indices of the utterances the KLT is fitted on: every utterance i for which
// floor((i + 1) f) > floor(i f), i.e. evenly spread, deterministic, floor(n f) of them
// (at least one).
std::vector<int> KltUtterances(int num_utterances, double fraction);

// The per-phone targets of a corpus under a fitted KLT (paper, section 4). Phones that
// overlap an utterance's excluded spans give none (exclusion.h); the KLT is fitted without
// the frames inside those spans.
std::vector<PhoneTarget> ExtractTargets(const Corpus& corpus, const Klt& klt,
                                        const TrainingOptions& options, PhoneId silence);

// Trains a model. `options.frame_rate`, lip names and vertical axis must match the corpus
// (they are taken from it). Threads: up to `threads` trees grow in parallel (0 = hardware).
Result<Model> Train(const Corpus& corpus, const PhoneSet& phones, const QuestionSet& questions,
                    const TrainingOptions& options, int threads = 0);

}  // namespace lipcart
