// Resampling marker tracks to the model frame rate.
//
// Method: when the source rate is higher than the target, each coordinate is first
// low-passed with a Gaussian whose standard deviation is 0.5 / target_rate seconds (about
// a -3 dB point at 0.37 x the target rate, so little aliasing survives). Then each target frame
// n, at exactly n*den/num seconds, is read from the (filtered) samples with a uniform
// Catmull-Rom cubic, which is C1-smooth and passes through the source samples. Samples beyond
// either end repeat the end sample. Output frames cover [0, last source sample time].
#pragma once

#include "lipcart/marker_track.h"
#include "lipcart/status.h"
#include "lipcart/timing.h"

namespace lipcart {

// Fails on an empty track or a non-positive source rate.
Result<MarkerTrack> ResampleTrack(const MarkerTrack& track, FrameRate target);

}  // namespace lipcart
