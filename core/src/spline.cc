#include "lipcart/spline.h"

namespace lipcart {

HermiteWeights Hermite(double s) {
  const double s2 = s * s, s3 = s2 * s;
  return {2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2};
}

size_t EvaluateSpline(const double* times, const float* values, const uint8_t* flat, size_t n,
                      size_t dims, double t, Interpolation mode, float* out, size_t segment_hint) {
  if (n == 1 || t <= times[0]) {
    for (size_t d = 0; d < dims; ++d) out[d] = values[d];
    return 0;
  }
  if (t >= times[n - 1]) {
    const float* last = values + (n - 1) * dims;
    for (size_t d = 0; d < dims; ++d) out[d] = last[d];
    return n - 1;
  }
  // Find i with times[i] <= t < times[i + 1], starting from the hint.
  size_t i = segment_hint < n - 1 ? segment_hint : 0;
  if (times[i] > t) i = 0;
  while (times[i + 1] <= t) ++i;

  const double t0 = times[i], t1 = times[i + 1];
  const double h = t1 - t0;
  const double s = (t - t0) / h;
  const float* p0 = values + i * dims;
  const float* p1 = p0 + dims;
  if (mode == Interpolation::kLinear) {
    const float a = static_cast<float>(1 - s), b = static_cast<float>(s);
    for (size_t d = 0; d < dims; ++d) out[d] = a * p0[d] + b * p1[d];
    return i;
  }
  // Tangents scaled by h, so the curve's time is in seconds: m_i * h.
  const HermiteWeights w = Hermite(s);
  const bool slope0 = i > 0 && !(flat && flat[i]);
  const bool slope1 = i + 2 < n && !(flat && flat[i + 1]);
  const float* pm = slope0 ? p0 - dims : nullptr;
  const float* p2 = slope1 ? p1 + dims : nullptr;
  const double k0 = slope0 ? h / (t1 - times[i - 1]) : 0.0;
  const double k1 = slope1 ? h / (times[i + 2] - t0) : 0.0;
  const float a00 = static_cast<float>(w.h00), a01 = static_cast<float>(w.h01);
  const float a10 = static_cast<float>(w.h10 * k0), a11 = static_cast<float>(w.h11 * k1);
  for (size_t d = 0; d < dims; ++d) {
    const float m0 = pm ? p1[d] - pm[d] : 0.0f;
    const float m1 = p2 ? p2[d] - p0[d] : 0.0f;
    out[d] = a00 * p0[d] + a01 * p1[d] + a10 * m0 + a11 * m1;
  }
  return i;
}

}  // namespace lipcart
