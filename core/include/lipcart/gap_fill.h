// Missing marker samples: a marker that the cameras lost for a few frames is NaN there (TRC
// files write it as NaN or as empty fields). Short runs are filled by a smooth interpolation;
// long runs are interpolated too, only to keep the data finite, and reported so that the
// span can be excluded from training.
#pragma once

#include <string>
#include <vector>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"

namespace lipcart {

struct GapFillOptions {
  // s: the longest run of missing samples that is filled; longer runs are excluded. The CLI's
  // --max-gap is in model frames (6 frames at 59.94 Hz = 0.1 s).
  double max_gap_s = 6 * 1001.0 / 60000.0;
};

// One run of consecutive samples in which a marker has at least one NaN coordinate.
struct MarkerGap {
  std::string marker;
  int first = 0, last = 0;        // sample indices, inclusive
  double start_s = 0, end_s = 0;  // times of the first and last missing sample
  bool filled = false;            // false: longer than max_gap_s (to be excluded)

  int samples() const { return last - first + 1; }
};

// Replaces every NaN run of every marker, in place, and returns the runs in marker then time
// order. Inside the track the run is a cubic Hermite between the samples on either side, with
// the slopes measured just outside the run (OutsideSlope in gap_fill.cc), so the fill joins
// the track without a kink; a run
// at either end holds the nearest sample. Fails, naming the marker, when a marker has no
// sample at all, and on infinite values.
Result<std::vector<MarkerGap>> FillGaps(MarkerTrack* track, const GapFillOptions& options);

}  // namespace lipcart
