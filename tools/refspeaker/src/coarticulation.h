// Cohen-Massaro coarticulation: every gesture's target is weighted, per parameter, by a
// dominance function that is flat around the gesture's centre and decays exponentially
// with different anticipatory and carry-over rates; the parameter track is the
// dominance-weighted mean of all targets.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lipcart/refspeaker/articulation.h"
#include "lipcart/timing.h"

namespace lipcart::refspeaker {

// One timed target.
struct Gesture {
  double center_s = 0.0;   // s: time of full dominance (middle of the plateau)
  double plateau_s = 0.0;  // s: half-width of the plateau
  ParamVector target{};
  ParamVector dominance{};
  ParamVector rate_anticipatory{};  // 1/s
  ParamVector rate_carryover{};     // 1/s
};

struct CoarticulationOptions {
  double rest_dominance = 1e-3;  // constant pull towards the rest pose (keeps gaps defined)
  double cutoff = 1e-4;          // dominance below cutoff * magnitude is treated as zero
  double smoothing_s = 0.012;    // s: time constant of the zero-phase articulator lag
};

// Frames x kNumParams parameter track at `rate`, clamped to each parameter's range.
// `out` is resized; no other allocation per frame.
void BlendGestures(const std::vector<Gesture>& gestures, const FrameRate& rate, int64_t num_frames,
                   const CoarticulationOptions& options, Eigen::MatrixXd* out);

}  // namespace lipcart::refspeaker
