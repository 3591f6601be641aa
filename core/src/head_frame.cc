#include "lipcart/head_frame.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <set>

namespace lipcart {
namespace {

Result<std::vector<int>> RigidIndices(const MarkerTrack& track,
                                      const std::vector<std::string>& names) {
  std::vector<int> idx;
  for (const auto& n : names) {
    const int m = track.FindMarker(n);
    if (m < 0) return NotFoundError("rigid marker '" + n + "' is not in the track");
    idx.push_back(m);
  }
  return idx;
}

Eigen::Matrix3Xd RigidPoints(const MarkerTrack& track, const std::vector<int>& idx, int frame) {
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) {
    p.col(static_cast<Eigen::Index>(i)) =
        track.positions.row(frame).segment<3>(3 * idx[i]).transpose();
  }
  return p;
}

}  // namespace

RigidTransform FitRigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  const Eigen::Vector3d cf = from.rowwise().mean();
  const Eigen::Vector3d ct = to.rowwise().mean();
  const Eigen::Matrix3d h = (from.colwise() - cf) * (to.colwise() - ct).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  // A reflection is not a head movement: flip the weakest axis instead.
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;
  RigidTransform t;
  t.rotation = svd.matrixV() * d * svd.matrixU().transpose();
  t.translation = ct - t.rotation * cf;
  return t;
}

Result<HeadFrame> FitHeadFrame(const std::vector<const MarkerTrack*>& tracks,
                               const std::vector<std::string>& rigid_markers) {
  if (rigid_markers.size() < 3) {
    return InvalidArgumentError("--rigid needs at least 3 markers, got " +
                                std::to_string(rigid_markers.size()));
  }
  if (std::set<std::string>(rigid_markers.begin(), rigid_markers.end()).size() !=
      rigid_markers.size()) {
    return InvalidArgumentError("--rigid names a marker twice");
  }
  if (tracks.empty()) return InvalidArgumentError("no tracks to fit a head frame to");
  std::vector<std::vector<int>> indices;
  for (const MarkerTrack* t : tracks) {
    LIPCART_ASSIGN_OR_RETURN(auto idx, RigidIndices(*t, rigid_markers));
    if (!t->positions.allFinite()) return InvalidArgumentError("track has non-finite samples");
    indices.push_back(std::move(idx));
  }
  HeadFrame frame;
  frame.rigid_markers = rigid_markers;
  frame.reference = RigidPoints(*tracks[0], indices[0], 0);
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, frame.reference.cols());
    int64_t n = 0;
    for (size_t t = 0; t < tracks.size(); ++t) {
      for (int f = 0; f < tracks[t]->num_frames(); ++f) {
        const Eigen::Matrix3Xd p = RigidPoints(*tracks[t], indices[t], f);
        const RigidTransform x = FitRigid(p, frame.reference);
        sum += (x.rotation * p).colwise() + x.translation;
        ++n;
      }
    }
    frame.reference = sum / static_cast<double>(std::max<int64_t>(n, 1));
  }
  return frame;
}

Result<HeadMotion> StabiliseTrack(const HeadFrame& frame, MarkerTrack* track) {
  LIPCART_ASSIGN_OR_RETURN(auto idx, RigidIndices(*track, frame.rigid_markers));
  const Eigen::Vector3d ref_centroid = frame.reference.rowwise().mean();
  double rot2 = 0, trans2 = 0;
  const int markers = track->num_markers();
  for (int f = 0; f < track->num_frames(); ++f) {
    const Eigen::Matrix3Xd p = RigidPoints(*track, idx, f);
    const RigidTransform x = FitRigid(p, frame.reference);
    const double cos_angle = std::clamp((x.rotation.trace() - 1.0) / 2.0, -1.0, 1.0);
    const double angle = std::acos(cos_angle) * 180.0 / M_PI;
    rot2 += angle * angle;
    trans2 += (p.rowwise().mean() - ref_centroid).squaredNorm();
    for (int m = 0; m < markers; ++m) {
      auto xyz = track->positions.row(f).segment<3>(3 * m);
      xyz = (x.rotation * xyz.transpose() + x.translation).transpose();
    }
  }
  const double n = std::max(1, track->num_frames());
  return HeadMotion{std::sqrt(rot2 / n), std::sqrt(trans2 / n)};
}

Result<std::vector<double>> RigidMarkerSpread(const HeadFrame& frame,
                                              const std::vector<const MarkerTrack*>& tracks) {
  std::vector<double> sum2(frame.rigid_markers.size(), 0.0);
  int64_t n = 0;
  for (const MarkerTrack* t : tracks) {
    LIPCART_ASSIGN_OR_RETURN(auto idx, RigidIndices(*t, frame.rigid_markers));
    for (int f = 0; f < t->num_frames(); ++f) {
      const Eigen::Matrix3Xd p = RigidPoints(*t, idx, f);
      const RigidTransform x = FitRigid(p, frame.reference);
      const Eigen::Matrix3Xd residual =
          ((x.rotation * p).colwise() + x.translation) - frame.reference;
      for (size_t i = 0; i < idx.size(); ++i) {
        sum2[i] += residual.col(static_cast<Eigen::Index>(i)).squaredNorm();
      }
      ++n;
    }
  }
  for (double& v : sum2) v = std::sqrt(v / static_cast<double>(std::max<int64_t>(n, 1)));
  return sum2;
}

Result<std::vector<NotRigid>> FindNotRigidMarkers(const std::vector<const MarkerTrack*>& tracks,
                                                  const std::vector<std::string>& rigid_markers,
                                                  double tolerance_mm) {
  std::vector<NotRigid> out;
  std::vector<std::string> set = rigid_markers;
  while (set.size() > 3) {
    LIPCART_ASSIGN_OR_RETURN(const HeadFrame frame, FitHeadFrame(tracks, set));
    LIPCART_ASSIGN_OR_RETURN(const auto spread, RigidMarkerSpread(frame, tracks));
    const auto worst = std::max_element(spread.begin(), spread.end()) - spread.begin();
    if (spread[static_cast<size_t>(worst)] <= tolerance_mm) break;
    out.push_back({set[static_cast<size_t>(worst)], spread[static_cast<size_t>(worst)]});
    set.erase(set.begin() + worst);
  }
  return out;
}

Status ValidateHeadFrame(const HeadFrame& frame, const std::vector<std::string>& marker_names) {
  if (!frame.enabled()) {
    return frame.reference.size() == 0
               ? Status::Ok()
               : InvalidArgumentError("head frame: reference without rigid markers");
  }
  if (frame.rigid_markers.size() < 3) {
    return InvalidArgumentError("head frame: needs at least 3 rigid markers");
  }
  if (frame.reference.cols() != static_cast<Eigen::Index>(frame.rigid_markers.size())) {
    return InvalidArgumentError("head frame: reference has " +
                                std::to_string(frame.reference.cols()) + " points for " +
                                std::to_string(frame.rigid_markers.size()) + " rigid markers");
  }
  if (!frame.reference.allFinite()) return InvalidArgumentError("head frame: non-finite reference");
  for (const auto& n : frame.rigid_markers) {
    if (std::find(marker_names.begin(), marker_names.end(), n) == marker_names.end()) {
      return InvalidArgumentError("head frame: rigid marker '" + n + "' is not a model marker");
    }
  }
  return Status::Ok();
}

}  // namespace lipcart
