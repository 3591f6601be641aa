// Corpus conditioning for `lipcart train`, between loading and training: report the gaps the
// loader filled or excluded, stabilise the head (--rigid), screen out expressions (--screen),
// and refuse a corpus that lost too much. Prints what it did; warnings go to stderr.
#pragma once

#include <string>
#include <vector>

#include "lipcart/corpus.h"
#include "lipcart/expression_screen.h"
#include "lipcart/questions.h"
#include "lipcart/trainer.h"

namespace lipcart::cli {

struct ConditioningOptions {
  std::vector<std::string> rigid;   // empty: no head stabilisation
  double rigid_tolerance_mm = 0.5;  // mm: RMS spread after alignment that makes a "rigid"
                                    // marker suspect (sensor noise alone gives ~0.2 mm)
  double max_excluded = 0.2;        // share of frames that may be excluded (0..1)
  ExpressionScreenOptions screen;
};

// Conditions `corpus` (loaded from `corpus_dir`) in place and sets `*head` (disabled without
// --rigid). The expression screen trains a first model with `options` and `threads`.
Status ConditionCorpus(const ConditioningOptions& c, const std::string& corpus_dir,
                       const PhoneSet& phones, const QuestionSet& questions,
                       const TrainingOptions& options, int threads, Corpus* corpus,
                       HeadFrame* head);

}  // namespace lipcart::cli
