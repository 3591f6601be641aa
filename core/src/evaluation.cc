#include "lipcart/evaluation.h"

#include <algorithm>
#include <cctype>

namespace lipcart {

Result<ErrorSums> SynthesisError(std::shared_ptr<const Synthesizer> synthesizer,
                                 const Utterance& utterance, const SynthesisOptions& options) {
  const Model& model = synthesizer->model();
  if (utterance.track.marker_names != model.marker_names) {
    return InvalidArgumentError(utterance.id + ": markers differ from the model's");
  }
  LIPCART_ASSIGN_OR_RETURN(auto frames, SynthesizeFrames(synthesizer, utterance.phones, options));
  const auto dims = static_cast<Eigen::Index>(model.output_dims());
  const Eigen::Index n = std::min<Eigen::Index>(static_cast<Eigen::Index>(frames.size()) / dims,
                                                utterance.track.num_frames());
  ErrorSums e;
  for (Eigen::Index f = 0; f < n; ++f) {
    for (Eigen::Index d = 0; d < dims; ++d) {
      const double diff = static_cast<double>(frames[static_cast<size_t>(f * dims + d)]) -
                          utterance.track.positions(f, d);
      e.squared_mm2 += diff * diff;
    }
  }
  e.values = n * dims;
  return e;
}

ErrorSums MeanPoseError(const Model& model, const Utterance& utterance) {
  ErrorSums e;
  const Eigen::MatrixXd diff = utterance.track.positions.rowwise() - model.klt.mean.transpose();
  e.squared_mm2 = diff.squaredNorm();
  e.values = diff.size();
  return e;
}

bool IsTestUtterance(const std::string& id) {
  size_t end = id.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(id[end - 1]))) --end;
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(id[begin - 1]))) --begin;
  if (begin == end) return false;
  // Divisibility by 5 only depends on the last digit, so any length of digits works.
  const char last = id[end - 1];
  return last == '0' || last == '5';
}

}  // namespace lipcart
