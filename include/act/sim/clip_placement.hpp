// act/sim/clip_placement.hpp: where a replayed MoCap subject stands in the world of a real
// (or simulated) flight.
//
// act_sim places the drone relative to the clip's first pose (InitialPose: 4 m in front,
// 1.5 m above the centre). On a vehicle the drone is wherever the pilot or the take-off put
// it, so act_onboard does the converse: when filming starts the clip is turned about the
// vertical and shifted so its first pose stands `distance` in front of the drone (along the
// drone's heading, on the ground: the clip's heights are kept) and faces the drone, the same
// relative start as act_sim's. The placement is a rotation about z by `yaw` around the first
// pose's centre `pivot` (clip frame, W axes), then a translation:
//   p_W = Rz(yaw) (p_clip - pivot) + pivot + shift          (z of shift is 0)
// It is written to summary.json so a test can put the subject back where act_onboard filmed it.
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>
#include <act/sim/simulator.hpp>

#include <Eigen/Geometry>

#include <cmath>

namespace act::sim {

struct ClipPlacement {
  double yaw = 0;                                  ///< rad, rotation about z (CCW)
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero(); ///< m, the first pose's centre (clip coordinates)
  Eigen::Vector3d shift = Eigen::Vector3d::Zero(); ///< m, W; shift.z() == 0

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const noexcept {
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * (p - pivot) + pivot + shift;
  }
  /// Every joint of `f` placed (invalid joints stay invalid).
  void apply(const SkeletonFrame<double>& f, SkeletonFrame<double>& out) const noexcept {
    out.valid = f.valid;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (int j = 0; j < kJointCount; ++j) out.positions.col(j) = R * (f.positions.col(j) - pivot) + pivot + shift;
  }
};

/// The placement that puts `first` (the clip's first pose) `distance` m in front of a drone at
/// `drone_position` with body yaw `drone_yaw` (ENU), facing it.
inline ClipPlacement place_in_front(const SkeletonFrame<double>& first, const Eigen::Vector3d& drone_position,
                                    double drone_yaw, double distance) {
  Eigen::Vector3d c;
  if (!centroid(first, c)) throw InvalidParameter("clip", "the first frame has no valid joint");
  if (!(distance > 0) || !std::isfinite(distance)) throw InvalidParameter("distance", "must be finite and > 0");
  const Eigen::Vector3d heading(std::cos(drone_yaw), std::sin(drone_yaw), 0);
  const Eigen::Vector3d facing = subject_facing(first);  // horizontal, unit
  ClipPlacement p;
  // Turn the subject's facing onto -heading (towards the drone).
  p.yaw = std::atan2(-heading.y(), -heading.x()) - std::atan2(facing.y(), facing.x());
  p.pivot = c;
  const Eigen::Vector3d target = drone_position + distance * heading;
  p.shift = Eigen::Vector3d(target.x() - c.x(), target.y() - c.y(), 0);
  return p;
}

}  // namespace act::sim
