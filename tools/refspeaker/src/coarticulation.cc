#include "coarticulation.h"

#include <algorithm>
#include <cmath>

namespace lipcart::refspeaker {
namespace {

// Zero-phase first-order low-pass (forward then backward) of one column: real articulators
// have mass, so the blended targets are followed with a short lag and no corners.
void SmoothColumn(Eigen::Ref<Eigen::VectorXd> x, double alpha) {
  const Eigen::Index n = x.size();
  if (n == 0) return;
  double y = x[0];
  for (Eigen::Index i = 0; i < n; ++i) x[i] = y = y + alpha * (x[i] - y);
  y = x[n - 1];
  for (Eigen::Index i = n - 1; i >= 0; --i) x[i] = y = y + alpha * (x[i] - y);
}

}  // namespace

void BlendGestures(const std::vector<Gesture>& gestures, const FrameRate& rate, int64_t num_frames,
                   const CoarticulationOptions& options, Eigen::MatrixXd* out) {
  const Eigen::Index n = static_cast<Eigen::Index>(num_frames);
  // Numerator and denominator of the weighted mean, seeded with the rest pose.
  Eigen::MatrixXd num(n, kNumParams), den(n, kNumParams);
  const ParamVector rest = RestPose();
  for (int p = 0; p < kNumParams; ++p) {
    num.col(p).setConstant(options.rest_dominance * rest[p]);
    den.col(p).setConstant(options.rest_dominance);
  }
  const double hz = rate.hz();
  const double reach = -std::log(options.cutoff);  // decay lengths until the cutoff

  for (const Gesture& g : gestures) {
    for (int p = 0; p < kNumParams; ++p) {
      const double a = g.dominance[p];
      if (a <= 0.0) continue;
      const double ra = g.rate_anticipatory[p], rc = g.rate_carryover[p];
      const double t0 = g.center_s - g.plateau_s - reach / ra;
      const double t1 = g.center_s + g.plateau_s + reach / rc;
      const Eigen::Index f0 =
          std::max<Eigen::Index>(0, static_cast<Eigen::Index>(std::ceil(t0 * hz)));
      const Eigen::Index f1 =
          std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(std::floor(t1 * hz)));
      const double target = g.target[p];
      for (Eigen::Index f = f0; f <= f1; ++f) {
        const double tau = rate.FrameSeconds(f) - g.center_s;
        const double beyond = std::abs(tau) - g.plateau_s;
        const double d = beyond <= 0.0 ? a : a * std::exp(-(tau < 0.0 ? ra : rc) * beyond);
        num(f, p) += d * target;
        den(f, p) += d;
      }
    }
  }

  out->resize(n, kNumParams);
  *out = num.cwiseQuotient(den);
  const double alpha = 1.0 - std::exp(-1.0 / (hz * options.smoothing_s));
  for (int p = 0; p < kNumParams; ++p) {
    if (options.smoothing_s > 0.0) SmoothColumn(out->col(p), alpha);
    const ParamInfo& info = GetParamInfo(p);
    out->col(p) = out->col(p).cwiseMax(info.min).cwiseMin(info.max);
  }
}

}  // namespace lipcart::refspeaker
