// A sampled 3-D marker track: the in-memory form of a TRC file and of synthesized output.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace lipcart {

struct MarkerTrack {
  std::vector<std::string> marker_names;
  double rate_hz = 0.0;  // samples per second of `positions`
  // frames x (3 * markers), in mm. Column 3*m + a is axis a (0=x, 1=y, 2=z) of marker m.
  // Row f is at time f / rate_hz seconds.
  Eigen::MatrixXd positions;

  int num_markers() const { return static_cast<int>(marker_names.size()); }
  int num_frames() const { return static_cast<int>(positions.rows()); }
  // Index of the marker with this exact name, or -1.
  int FindMarker(const std::string& name) const;
};

}  // namespace lipcart
