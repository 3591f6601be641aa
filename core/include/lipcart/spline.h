// Catmull-Rom interpolation through non-uniformly spaced knots.
//
// Segment [t_i, t_i+1] is the cubic Hermite curve between p_i and p_i+1 with tangents
//   m_i = (p_i+1 - p_i-1) / (t_i+1 - t_i-1)          (interior knots)
//   m_0 = m_last = 0                                   (end knots)
// It passes through every knot and has a continuous first derivative. Before the first
// knot the curve holds p_0 and after the last it holds p_last; with zero end tangents the
// hold joins with a continuous derivative too. Knots flagged `flat` also get a zero
// tangent, so two equal flat knots hold their value between them (used for rests in long
// silences). Knot times must strictly increase.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lipcart {

enum class Interpolation : uint8_t { kCatmullRom = 0, kLinear = 1 };

// Evaluates dims-dimensional knots at time t. `times` has n entries; knot i's value is
// values[i * dims .. i * dims + dims). `flat` is null or has n entries (non-zero = zero
// tangent). Writes dims floats to out. Requires n >= 1. `segment_hint` speeds up monotone
// sweeps: pass the value it returned last time (or 0).
size_t EvaluateSpline(const double* times, const float* values, const uint8_t* flat, size_t n,
                      size_t dims, double t, Interpolation mode, float* out,
                      size_t segment_hint = 0);

// Hermite weights for s in [0, 1]: value = h00 p0 + h10 h m0 + h01 p1 + h11 h m1.
struct HermiteWeights {
  double h00, h10, h01, h11;
};
HermiteWeights Hermite(double s);

}  // namespace lipcart
