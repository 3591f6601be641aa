// Excluded spans (long marker gaps, expressions) and what they take out of training. The
// rule: a phone whose interval overlaps an excluded span yields no target, and the frames
// inside a span are left out of the KLT fit; the utterance's other phones keep their targets
// and their context labels from the original phone sequence.
#pragma once

#include <vector>

#include "lipcart/corpus.h"

namespace lipcart {

// True when [start, end) overlaps an excluded span of `u`.
bool OverlapsExcluded(const Utterance& u, Ticks start, Ticks end);

// One flag per frame of `u.track`: true when the frame's time lies in no excluded span.
std::vector<bool> KeptFrames(const Utterance& u, FrameRate rate);

struct ExclusionTotals {
  int64_t frames = 0, excluded_frames = 0;  // excluded: inside a span
  int64_t phones = 0, excluded_phones = 0;  // excluded: overlapping a span
  int64_t spans = 0;
  double excluded_share() const {
    return frames ? static_cast<double>(excluded_frames) / static_cast<double>(frames) : 0.0;
  }
};
ExclusionTotals CountExclusions(const Corpus& corpus);

// Fails when more than `max_share` (0..1) of the corpus's frames are excluded: a corpus
// that is mostly gaps or expressions should be fixed, not silently trained on what is left.
Status CheckExcludedShare(const Corpus& corpus, double max_share);

}  // namespace lipcart
