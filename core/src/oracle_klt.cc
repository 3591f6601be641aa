// The oracle's loader (one utterance at a time) and claim (a), the KLT dimension.
#include <algorithm>
#include <map>

#include "lipcart/klt.h"
#include "lipcart/oracle.h"
#include "lipcart/trainer.h"

namespace lipcart {
namespace {

// Stacks the frames of the chosen utterances, markers in `names` order.
Eigen::MatrixXd StackFrames(const std::vector<Utterance>& utterances, const std::vector<int>& which,
                            const std::vector<std::string>& names) {
  Eigen::Index rows = 0;
  for (int u : which) rows += utterances[static_cast<size_t>(u)].track.num_frames();
  Eigen::MatrixXd out(rows, static_cast<Eigen::Index>(3 * names.size()));
  Eigen::Index row = 0;
  for (int u : which) {
    const MarkerTrack& t = utterances[static_cast<size_t>(u)].track;
    for (size_t m = 0; m < names.size(); ++m) {
      out.block(row, static_cast<Eigen::Index>(3 * m), t.num_frames(), 3) =
          t.positions.middleCols(3 * t.FindMarker(names[m]), 3);
    }
    row += t.num_frames();
  }
  return out;
}

}  // namespace

KltClaim MeasureKlt(const std::vector<Utterance>& utterances, const OracleOptions& options) {
  KltClaim claim;
  if (utterances.size() < 2) {
    claim.note = "needs at least two utterances (a quarter to fit, the rest to score)";
    return claim;
  }
  const auto& names = utterances.front().track.marker_names;
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  for (const Utterance& u : utterances) {
    std::vector<std::string> s = u.track.marker_names;
    std::sort(s.begin(), s.end());
    if (s != sorted) {
      claim.note = "marker sets differ between utterances (" + utterances.front().id + " has " +
                   std::to_string(names.size()) + ", " + u.id + " has " + std::to_string(s.size()) +
                   "), so no common KLT exists";
      return claim;
    }
  }
  claim.input_dims = static_cast<int>(3 * names.size());
  const std::vector<int> fit =
      KltUtterances(static_cast<int>(utterances.size()), options.klt_fraction);
  std::vector<int> rest;
  for (int i = 0; i < static_cast<int>(utterances.size()); ++i) {
    if (!std::binary_search(fit.begin(), fit.end(), i)) rest.push_back(i);
  }
  claim.fit_utterances = static_cast<int>(fit.size());
  claim.held_out_utterances = static_cast<int>(rest.size());
  if (rest.empty()) {
    claim.note = "no utterances left to score after the KLT fraction";
    return claim;
  }
  int max_dims = 0;
  for (int d : options.klt_dims) {
    if (d >= 1 && d <= claim.input_dims) max_dims = std::max(max_dims, d);
  }
  const Eigen::MatrixXd fit_frames = StackFrames(utterances, fit, names);
  Result<Klt> klt = InternalError("not fitted");
  if (max_dims > 0) klt = FitKlt(fit_frames, max_dims);
  if (max_dims > 0 && !klt.ok()) {
    claim.note = "KLT fit failed: " + klt.status().message();
    return claim;
  }
  const Eigen::MatrixXd held = StackFrames(utterances, rest, names);
  const Eigen::MatrixXd centred =
      max_dims > 0 ? Eigen::MatrixXd(held.rowwise() - klt->mean.transpose()) : held;
  const double total = centred.squaredNorm();
  for (int d : options.klt_dims) {
    KltRow row;
    row.dims = d;
    if (d < 1 || d > claim.input_dims) {
      row.skipped = true;
      claim.rows.push_back(row);
      continue;
    }
    const Eigen::MatrixXd basis = klt->basis.leftCols(d);
    const Eigen::MatrixXd residual = centred - (centred * basis) * basis.transpose();
    const double sse = residual.squaredNorm();
    row.variance_explained_fit =
        klt->total_variance > 0 ? klt->variances.head(d).sum() / klt->total_variance : 1.0;
    row.variance_explained_held_out = total > 0 ? 1.0 - sse / total : 1.0;
    row.rmse_mm = std::sqrt(sse / static_cast<double>(std::max<Eigen::Index>(1, held.size())));
    claim.rows.push_back(row);
  }
  return claim;
}

}  // namespace lipcart
