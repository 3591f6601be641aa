// The reference speaker's face: 58 named markers in a head frame and the smooth deformation
// fields that move them from articulatory parameters, a smile and a blink.
//
// Head frame, mm: origin at the tip of the upper central incisors; x lateral (+ = speaker's
// left), y vertical (+ = up), z forward (out of the mouth).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "lipcart/refspeaker/articulation.h"

namespace lipcart::refspeaker {

inline constexpr int kNumMarkers = 58;

// Exactly kNumMarkers unique names, in track column order.
const std::vector<std::string>& MarkerNames();

// Marker positions of one frame.
using FacePose = std::array<Eigen::Vector3d, kNumMarkers>;

struct FaceRigOptions {
  Eigen::Vector3d jaw_hinge{0.0, 25.0, -82.0};  // mm: jaw rotation axis (along x) passes here
  double jaw_slide_mm_per_deg = 0.12;           // condyle slides forward as the jaw opens, mm/deg
  double lip_press_mm = 2.5;                    // overlap commanded at full closure, mm
  double clamp_softness_mm = 0.3;               // smooth-clamp width for the inner-lip gap, mm
  double upper_share = 0.35;  // fraction of a gap change taken by the upper lip (rest: lower)
};

class FaceRig {
 public:
  explicit FaceRig(const FaceRigOptions& options = {});

  // Neutral face: all parameters at zero, no smile, eyes open.
  const FacePose& neutral() const { return neutral_; }

  // Face for parameters `p`, smile amount 0..1 and blink (eyelid closure) 0..1, in the head
  // frame. Inner upper lip y >= inner lower lip y holds for every lip column.
  void Pose(const ParamVector& p, double smile, double blink, FacePose* out) const;

 private:
  struct Rig {       // per-marker deformation weights, fixed at construction
    int region;      // face region (see face_geometry.cc)
    double side;     // +1 on the speaker's left, -1 right, 0 midline
    double lateral;  // |x| / half mouth width, clamped to 0..1 (lip markers)
    double midline;  // 1 - lateral^2: lip markers move most at the midline
    double jaw;      // fraction of the jaw rotation the marker follows
  };
  FaceRigOptions options_;
  FacePose neutral_;
  std::vector<Rig> rig_;
  // Marker indices of the five lip columns (centre, two per side), inner and outer.
  std::array<int, 5> upper_inner_, lower_inner_, upper_outer_, lower_outer_;
};

}  // namespace lipcart::refspeaker
