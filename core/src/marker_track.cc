#include "lipcart/marker_track.h"

namespace lipcart {

int MarkerTrack::FindMarker(const std::string& name) const {
  // Tracks have tens of markers, so a linear scan beats keeping an index in sync.
  for (size_t i = 0; i < marker_names.size(); ++i) {
    if (marker_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace lipcart
