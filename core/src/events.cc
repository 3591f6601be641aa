#include "lipcart/events.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace lipcart {

std::vector<Extremum> FindExtrema(const double* track, int num_frames, double min_excursion_mm) {
  std::vector<Extremum> out;
  if (num_frames < 3) return out;
  // A zero threshold would turn every sample-to-sample wiggle into an event.
  min_excursion_mm = std::max(min_excursion_mm, 1e-6);
  // Hysteresis: follow the running maximum (or minimum); once the signal has moved back by
  // min_excursion_mm, the candidate is confirmed and we start following the opposite kind.
  int dir = 0;  // 0 = undecided, +1 = looking for a maximum, -1 = looking for a minimum
  int cand = 0;
  int lo = 0, hi = 0;  // undecided phase: running min and max
  for (int i = 1; i < num_frames; ++i) {
    const double v = track[i];
    if (dir == 0) {
      if (v < track[lo]) lo = i;
      if (v > track[hi]) hi = i;
      if (track[hi] - track[lo] >= min_excursion_mm) {
        // The earlier of the two was the first extremum only if it is not frame 0.
        if (lo < hi) {
          if (lo > 0) out.push_back({lo, false, track[lo], 0});
          dir = +1;
          cand = hi;
        } else {
          if (hi > 0) out.push_back({hi, true, track[hi], 0});
          dir = -1;
          cand = lo;
        }
      }
      continue;
    }
    if (dir > 0) {
      if (v > track[cand]) {
        cand = i;
      } else if (track[cand] - v >= min_excursion_mm) {
        out.push_back({cand, true, track[cand], 0});
        dir = -1;
        cand = i;
      }
    } else {
      if (v < track[cand]) {
        cand = i;
      } else if (v - track[cand] >= min_excursion_mm) {
        out.push_back({cand, false, track[cand], 0});
        dir = +1;
        cand = i;
      }
    }
  }
  // The unconfirmed candidate at the end is an extremum only if the track turned after it.
  if (dir != 0 && cand < num_frames - 1) {
    const double swing = std::abs(track[num_frames - 1] - track[cand]);
    if (swing > 0 && swing >= 0.5 * min_excursion_mm) {
      out.push_back({cand, dir > 0, track[cand], 0});
    }
  }
  for (size_t k = 0; k < out.size(); ++k) {
    double p = std::numeric_limits<double>::infinity();
    if (k > 0) p = std::min(p, std::abs(out[k].value - out[k - 1].value));
    if (k + 1 < out.size()) p = std::min(p, std::abs(out[k].value - out[k + 1].value));
    if (!std::isfinite(p)) p = min_excursion_mm;
    out[k].prominence = p;
  }
  return out;
}

std::optional<int32_t> ChooseEvent(const std::vector<Extremum>& upper,
                                   const std::vector<Extremum>& lower, int32_t first, int32_t last,
                                   EventRule rule) {
  std::optional<int32_t> best;
  double best_score = 0;
  const double centre = 0.5 * (first + last);
  for (const auto* list : {&upper, &lower}) {
    for (const Extremum& e : *list) {
      if (e.frame < first || e.frame > last) continue;
      // Higher is better for both rules; ties keep the earlier (upper-lip) event.
      const double score = rule == EventRule::kMostProminent
                               ? e.prominence
                               : -std::abs(static_cast<double>(e.frame) - centre);
      if (!best || score > best_score) {
        best = e.frame;
        best_score = score;
      }
    }
  }
  return best;
}

}  // namespace lipcart
