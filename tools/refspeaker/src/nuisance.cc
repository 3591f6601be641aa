#include "nuisance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lipcart::refspeaker {
namespace {

constexpr double kPi = 3.14159265358979323846;

double RaisedCosine(double x) { return 0.5 - 0.5 * std::cos(kPi * x); }  // x in [0, 1]

}  // namespace

double Bump::At(double t) const {
  if (t <= start_s || t >= end_s) return 0.0;
  if (t < start_s + rise_s) return peak * RaisedCosine((t - start_s) / rise_s);
  if (t > end_s - fall_s) return peak * RaisedCosine((end_s - t) / fall_s);
  return peak;
}

std::vector<Bump> DrawBlinks(double duration_s, Rng& rng) {
  std::vector<Bump> blinks;
  for (double t = rng.Uniform(0.3, 3.0); t < duration_s; t += rng.Uniform(3.0, 6.0)) {
    Bump b;
    const double length = rng.Uniform(0.12, 0.18);
    b.start_s = t;
    b.end_s = t + length;
    b.rise_s = 0.4 * length;  // lids close faster than they open
    b.fall_s = 0.5 * length;
    blinks.push_back(b);
  }
  return blinks;
}

std::vector<Bump> DrawSmiles(double duration_s, double probability, Rng& rng) {
  // Draw everything unconditionally so later draws do not depend on the outcome.
  const bool smiles = rng.Bernoulli(probability);
  const double length = std::min(rng.Uniform(0.5, 2.0), duration_s);
  const double start = rng.Uniform(0.0, std::max(0.0, duration_s - length));
  const double peak = rng.Uniform(0.6, 1.0);
  if (!smiles || length <= 0.0) return {};
  Bump b;
  b.start_s = start;
  b.end_s = start + length;
  b.rise_s = b.fall_s = std::min(0.25, length / 3.0);
  b.peak = peak;
  return {b};
}

void SampleBumps(const std::vector<Bump>& bumps, double rate_hz, std::vector<double>* out) {
  std::fill(out->begin(), out->end(), 0.0);
  const auto n = static_cast<int64_t>(out->size());
  for (const Bump& b : bumps) {
    const int64_t f0 = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(b.start_s * rate_hz)));
    const int64_t f1 =
        std::min<int64_t>(n - 1, static_cast<int64_t>(std::floor(b.end_s * rate_hz)));
    for (int64_t f = f0; f <= f1; ++f) {
      (*out)[static_cast<size_t>(f)] += b.At(static_cast<double>(f) / rate_hz);
    }
  }
}

HeadMotion::HeadMotion(double rotation_deg, double translation_mm, Rng& rng) {
  for (size_t a = 0; a < axes_.size(); ++a) {
    const double peak = a < 3 ? rotation_deg * kPi / 180.0 : translation_mm;
    std::array<double, 3> w{};
    double total = 0.0;
    for (double& x : w) total += x = rng.Uniform(0.2, 1.0);
    for (size_t k = 0; k < 3; ++k) {
      axes_[a][k] = {peak * w[k] / total, rng.Uniform(0.05, 0.6), rng.Uniform(0.0, 2.0 * kPi)};
    }
  }
}

void HeadMotion::At(double t, Eigen::Matrix3d* rotation, Eigen::Vector3d* translation) const {
  double v[6];
  for (size_t a = 0; a < axes_.size(); ++a) {
    v[a] = 0.0;
    for (const Sine& s : axes_[a]) v[a] += s.amplitude * std::sin(2.0 * kPi * s.hz * t + s.phase);
  }
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(v[1], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(v[0], Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  *rotation = r;
  // Rotate about the pivot: p' = R (p - pivot) + pivot + T.
  *translation = pivot_ - r * pivot_ + Eigen::Vector3d(v[3], v[4], v[5]);
}

}  // namespace lipcart::refspeaker
