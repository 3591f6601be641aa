#include "lipcart/gap_fill.h"

#include <cmath>

namespace lipcart {
namespace {

// A marker's sample is missing when any of its coordinates is NaN: a lost marker loses all
// three, and a half-known position is no position.
bool Missing(const MarkerTrack& t, int f, int m) {
  return !t.positions.row(f).segment<3>(3 * m).allFinite();
}

Eigen::Vector3d At(const MarkerTrack& t, int f, int m) {
  return t.positions.row(f).segment<3>(3 * m).transpose();
}

// Slope per sample (forward in time) at the anchor `f`, from the samples beyond it, away
// from the gap (`dir` = -1 for a left anchor, +1 for a right one): the least-squares quadratic
// through four samples, which is exact for quadratics and damps sensor noise; fewer samples
// give a plain difference, none a flat join.
Eigen::Vector3d OutsideSlope(const MarkerTrack& t, int f, int m, int dir, int frames) {
  const auto present = [&](int k) {
    const int g = f + dir * k;
    return g >= 0 && g < frames && !Missing(t, g, m);
  };
  const auto x = [&](int k) { return At(t, f + dir * k, m); };
  if (present(1) && present(2) && present(3)) {
    const Eigen::Vector3d away = (-21 * x(0) + 13 * x(1) + 17 * x(2) - 9 * x(3)) / 20.0;
    return dir * away;
  }
  if (present(1)) return dir * (x(1) - x(0));
  return Eigen::Vector3d::Zero();
}

void FillRun(MarkerTrack* t, int m, int first, int last) {
  const int frames = t->num_frames();
  const int left = first - 1, right = last + 1;
  for (int f = first; f <= last; ++f) {
    Eigen::Vector3d v;
    if (left < 0) {
      v = At(*t, right, m);
    } else if (right >= frames) {
      v = At(*t, left, m);
    } else {
      const double span = right - left;
      const double s = (f - left) / span, s2 = s * s, s3 = s2 * s;
      const Eigen::Vector3d p0 = At(*t, left, m), p1 = At(*t, right, m);
      const Eigen::Vector3d m0 = OutsideSlope(*t, left, m, -1, frames) * span;
      const Eigen::Vector3d m1 = OutsideSlope(*t, right, m, +1, frames) * span;
      v = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
          (s3 - s2) * m1;
    }
    t->positions.row(f).segment<3>(3 * m) = v.transpose();
  }
}

}  // namespace

Result<std::vector<MarkerGap>> FillGaps(MarkerTrack* track, const GapFillOptions& options) {
  if (!(options.max_gap_s >= 0) || !std::isfinite(options.max_gap_s)) {
    return InvalidArgumentError("maximum gap must be a finite number of seconds >= 0");
  }
  if (track->positions.array().isInf().any()) {
    return InvalidArgumentError("track has infinite samples");
  }
  std::vector<MarkerGap> gaps;
  const int frames = track->num_frames();
  if (track->positions.allFinite()) return gaps;
  for (int m = 0; m < track->num_markers(); ++m) {
    // Find the runs first, so a marker with no samples fails before anything is written.
    std::vector<MarkerGap> runs;
    for (int f = 0; f < frames; ++f) {
      if (!Missing(*track, f, m)) continue;
      MarkerGap g;
      g.marker = track->marker_names[static_cast<size_t>(m)];
      g.first = f;
      while (f + 1 < frames && Missing(*track, f + 1, m)) ++f;
      g.last = f;
      g.start_s = g.first / track->rate_hz;
      g.end_s = g.last / track->rate_hz;
      g.filled = g.samples() / track->rate_hz <= options.max_gap_s + 1e-9;
      runs.push_back(g);
    }
    if (runs.size() == 1 && runs[0].samples() == frames) {
      return InvalidArgumentError("marker " + runs[0].marker + " has no samples");
    }
    for (const MarkerGap& g : runs) FillRun(track, m, g.first, g.last);
    gaps.insert(gaps.end(), runs.begin(), runs.end());
  }
  return gaps;
}

}  // namespace lipcart
