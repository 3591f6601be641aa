#include "lipcart/exclusion.h"

#include <cstdio>

namespace lipcart {

bool OverlapsExcluded(const Utterance& u, Ticks start, Ticks end) {
  for (const auto& s : u.excluded) {
    if (s.start < end && start < s.end) return true;
  }
  return false;
}

std::vector<bool> KeptFrames(const Utterance& u, FrameRate rate) {
  std::vector<bool> kept(static_cast<size_t>(u.track.num_frames()), true);
  for (const auto& s : u.excluded) {
    const double a = TicksToSeconds(s.start), b = TicksToSeconds(s.end);
    for (int f = 0; f < u.track.num_frames(); ++f) {
      const double t = rate.FrameSeconds(f);
      if (t >= a && t < b) kept[static_cast<size_t>(f)] = false;
    }
  }
  return kept;
}

ExclusionTotals CountExclusions(const Corpus& corpus) {
  ExclusionTotals t;
  for (const auto& u : corpus.utterances) {
    t.frames += u.track.num_frames();
    t.phones += static_cast<int64_t>(u.phones.size());
    t.spans += static_cast<int64_t>(u.excluded.size());
    if (u.excluded.empty()) continue;
    for (bool k : KeptFrames(u, corpus.frame_rate)) t.excluded_frames += k ? 0 : 1;
    for (const auto& p : u.phones) t.excluded_phones += OverlapsExcluded(u, p.start, p.end);
  }
  return t;
}

Status CheckExcludedShare(const Corpus& corpus, double max_share) {
  const ExclusionTotals t = CountExclusions(corpus);
  if (t.excluded_share() <= max_share) return Status::Ok();
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "%lld of %lld frames (%.1f%%) are excluded (long gaps, expressions), more than "
                "the allowed %.1f%% (--max-excluded)",
                static_cast<long long>(t.excluded_frames), static_cast<long long>(t.frames),
                100.0 * t.excluded_share(), 100.0 * max_share);
  return InvalidArgumentError(buf);
}

}  // namespace lipcart
