// Error measures of synthesized against recorded tracks, on the same frames.
#pragma once

#include <cmath>
#include <vector>

#include "lipcart/corpus.h"
#include "lipcart/synthesizer.h"

namespace lipcart {

struct ErrorSums {
  double squared_mm2 = 0;  // sum over frames and coordinates of squared error
  int64_t values = 0;      // number of coordinates summed

  double Rmse() const { return values ? std::sqrt(squared_mm2 / static_cast<double>(values)) : 0; }
  void Add(const ErrorSums& o) {
    squared_mm2 += o.squared_mm2;
    values += o.values;
  }
};

// Synthesizes `utterance.phones` and compares every frame with the recorded track (which
// must be at the model's rate with the model's markers). Frames beyond either end are
// not compared.
Result<ErrorSums> SynthesisError(std::shared_ptr<const Synthesizer> synthesizer,
                                 const Utterance& utterance, const SynthesisOptions& options = {});

// The error of always predicting the model's mean pose.
ErrorSums MeanPoseError(const Model& model, const Utterance& utterance);

// The fixed train/test split: an utterance is in the test set when the number formed by
// the last run of digits in its id is divisible by 5 (ids without digits are training).
bool IsTestUtterance(const std::string& id);

}  // namespace lipcart
