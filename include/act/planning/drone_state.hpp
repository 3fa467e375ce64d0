// act/planning/drone_state.hpp: the state a segment starts from and the limits it respects.
//
// Frames and units (act/core/frames.hpp): world W = ENU (x east, y north, z up), metres,
// seconds. Yaw is ENU yaw (from east, counter-clockwise seen from above), radians. The
// planner treats yaw as a continuous (unwrapped) quantity along a segment; any real value
// is accepted at the start, and targets are reached along the shortest angle.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace act::planning {

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

/// Full flat-output state of the drone at one instant: position and its first three
/// derivatives, yaw and its first three derivatives. The min-snap segment (k = 4) is
/// continuous up to jerk, so re-planning from the state of the segment being flown keeps
/// the commanded trajectory C^3 across re-plans (Sec. IV.B).
template <typename S>
struct DroneState {
  Vec3<S> position = Vec3<S>::Zero();      ///< m, W
  Vec3<S> velocity = Vec3<S>::Zero();      ///< m/s, W
  Vec3<S> acceleration = Vec3<S>::Zero();  ///< m/s^2, W
  Vec3<S> jerk = Vec3<S>::Zero();          ///< m/s^3, W
  S yaw = S(0);                            ///< rad, ENU yaw, unwrapped (any real value)
  S yaw_rate = S(0);                       ///< rad/s
  S yaw_acceleration = S(0);               ///< rad/s^2
  S yaw_jerk = S(0);                       ///< rad/s^3

  /// True when every component is finite (the per-frame path rejects anything else).
  bool all_finite() const noexcept {
    return position.allFinite() && velocity.allFinite() && acceleration.allFinite() && jerk.allFinite() &&
           std::isfinite(yaw) && std::isfinite(yaw_rate) && std::isfinite(yaw_acceleration) &&
           std::isfinite(yaw_jerk);
  }
};

/// Dynamic limits of Sec. IV.B. The paper sets vmax = 1.5 m/s and amax = 2.5 m/s^2 on the
/// Euclidean norms; it gives no yaw limit, act adds one (configurable) because a gimbal-less
/// camera turns with the body and a yaw rate of more than ~90 deg/s blurs the footage.
template <typename S>
struct DynamicLimits {
  S max_speed = S(1.5);             ///< m/s, bound on |v(t)| (Euclidean, 3-D)
  S max_acceleration = S(2.5);      ///< m/s^2, bound on |a(t)|
  S max_yaw_rate = S(1.5);          ///< rad/s, bound on |yaw'(t)|
  S max_yaw_acceleration = S(3.0);  ///< rad/s^2, only used by the trapezoidal timing of yaw
};

}  // namespace act::planning
