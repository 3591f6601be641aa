// Head stabilisation: rigid alignment (Kabsch) of every frame to a reference configuration
// of markers that move only with the head (forehead, temples, nose bridge), so that head
// motion, which phones cannot predict, is removed before the KLT is fitted.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"

namespace lipcart {

struct HeadFrame {
  std::vector<std::string> rigid_markers;  // empty: no stabilisation
  Eigen::Matrix3Xd reference;              // 3 x rigid markers, mm, in the head frame

  bool enabled() const { return !rigid_markers.empty(); }
};

// x_aligned = rotation * x + translation.
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// The proper rotation and translation that best map `from` onto `to` (least squares,
// Kabsch with the reflection fix). Both are 3 x N with N >= 3.
RigidTransform FitRigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to);

// Head motion removed from one track: RMS over frames of the rotation angle and of the
// movement of the rigid markers' centroid.
struct HeadMotion {
  double rms_rotation_deg = 0;
  double rms_translation_mm = 0;
};

// Fits the reference as the mean rigid-marker configuration over `tracks`, after aligning
// each frame to the running estimate (two passes of generalised Procrustes). Fails on fewer
// than 3 markers, unknown or repeated names, or non-finite data.
Result<HeadFrame> FitHeadFrame(const std::vector<const MarkerTrack*>& tracks,
                               const std::vector<std::string>& rigid_markers);

// Aligns every frame of `track` to `frame.reference`. Fails if a rigid marker is missing.
Result<HeadMotion> StabiliseTrack(const HeadFrame& frame, MarkerTrack* track);

// How far each rigid marker strays from its reference position once each frame is fitted
// to the reference: the RMS distance over frames (mm), in `frame.rigid_markers` order. Tracks
// may be aligned already or not. Sensor noise gives about 0.1-0.2 mm; a marker that moves
// with the face (or is mislabelled) gives much more, and spoils the others' fit too.
Result<std::vector<double>> RigidMarkerSpread(const HeadFrame& frame,
                                              const std::vector<const MarkerTrack*>& tracks);

struct NotRigid {
  std::string marker;
  double spread_mm = 0;  // its RigidMarkerSpread when it was found
};
// The markers of `rigid_markers` that are not rigid: while the worst one strays more than
// `tolerance_mm` and more than 3 remain, it is named and the head frame refitted without it,
// so one moving marker does not get the good ones blamed.
Result<std::vector<NotRigid>> FindNotRigidMarkers(const std::vector<const MarkerTrack*>& tracks,
                                                  const std::vector<std::string>& rigid_markers,
                                                  double tolerance_mm);

// Checks sizes, names and finiteness; `marker_names` are the model's markers.
Status ValidateHeadFrame(const HeadFrame& frame, const std::vector<std::string>& marker_names);

}  // namespace lipcart
