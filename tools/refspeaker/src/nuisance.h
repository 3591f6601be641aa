// The parts of a recording that are not speech: blinks, smiles and rigid head motion.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "random.h"

namespace lipcart::refspeaker {

// A raised-cosine bump: 0 at start_s, `peak` from start_s + rise_s to end_s - fall_s, 0 at end_s.
struct Bump {
  double start_s = 0.0;
  double end_s = 0.0;
  double rise_s = 0.0;
  double fall_s = 0.0;
  double peak = 1.0;
  double At(double t) const;
};

// Blinks every 3-6 s (the first within 0.3-3 s), each 120-180 ms, closing faster than opening.
std::vector<Bump> DrawBlinks(double duration_s, Rng& rng);

// With `probability`, one smile of 0.5-2 s (shortened to fit), amplitude 0.6-1, ramps of up
// to 0.25 s. Empty otherwise.
std::vector<Bump> DrawSmiles(double duration_s, double probability, Rng& rng);

// Sum of bumps sampled at every frame time into `out` (size = frames).
void SampleBumps(const std::vector<Bump>& bumps, double rate_hz, std::vector<double>* out);

// Slow rigid head motion: per axis a sum of three sines of 0.05-0.6 Hz with weights summing
// to one, so each rotation angle stays within +-rotation_deg and each translation within
// +-translation_mm. Rotation is about a pivot near the top of the neck.
class HeadMotion {
 public:
  HeadMotion(double rotation_deg, double translation_mm, Rng& rng);
  // Head-frame point p appears at rotation * p + translation at time t.
  void At(double t, Eigen::Matrix3d* rotation, Eigen::Vector3d* translation) const;

 private:
  struct Sine {
    double amplitude, hz, phase;
  };
  std::array<std::array<Sine, 3>, 6> axes_{};  // pitch, yaw, roll (rad), x, y, z (mm)
  Eigen::Vector3d pivot_{0.0, -70.0, -90.0};   // mm, head frame
};

}  // namespace lipcart::refspeaker
