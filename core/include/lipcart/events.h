// Lip events: the extreme positions of the upper- and lower-lip centre vertical tracks,
// and the one representative event chosen for each phone.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace lipcart {

struct Extremum {
  int32_t frame = 0;
  bool is_max = false;
  double value = 0;       // mm
  double prominence = 0;  // mm: the smaller rise or fall to the neighbouring extrema
};

// Alternating maxima and minima whose swing to the next opposite extremum is at least
// `min_excursion_mm` (hysteresis peak detection), so sensor noise does not create events.
// Flat tops report their first frame. The first and last frames are never extrema.
std::vector<Extremum> FindExtrema(const double* track, int num_frames, double min_excursion_mm);

enum class EventRule : uint8_t {
  kMostProminent = 0,  // the event with the largest prominence inside the phone
  kNearestCentre = 1,  // the event closest to the phone's centre
};
inline constexpr EventRule kMaxEventRule = EventRule::kNearestCentre;

// The representative event frame for a phone spanning frames [first, last], chosen from
// the extrema of both lip tracks; nullopt when none lies inside.
std::optional<int32_t> ChooseEvent(const std::vector<Extremum>& upper,
                                   const std::vector<Extremum>& lower, int32_t first, int32_t last,
                                   EventRule rule);

}  // namespace lipcart
