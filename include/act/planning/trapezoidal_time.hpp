// act/planning/trapezoidal_time.hpp: the segment duration of Sec. IV.B.
//
// The paper takes T from the segment length with a trapezoidal velocity profile [18]:
// accelerate at amax, cruise at vmax, decelerate at amax, rest to rest. For a length d:
//   d >= vmax^2 / amax:  T = d / vmax + vmax / amax      (trapezoid)
//   otherwise:           T = 2 sqrt(d / amax)           (triangle, peak speed sqrt(d amax))
// act applies the same profile to the yaw angle with the yaw-rate and yaw-acceleration
// limits and uses the longer of the two, so a pure turn in place also gets a duration.
// The profile ignores the start velocity (as the paper does); the time-stretch loop or
// the exact minimal-time search take care of the rest.
#pragma once

#include <algorithm>
#include <cmath>

namespace act::planning {

/// Rest-to-rest time to travel `distance` (>= 0) with speed and acceleration limits.
template <typename S>
S trapezoidal_time(S distance, S max_speed, S max_acceleration) noexcept {
  distance = std::abs(distance);
  if (distance <= S(0)) return S(0);
  if (distance >= max_speed * max_speed / max_acceleration) return distance / max_speed + max_speed / max_acceleration;
  return S(2) * std::sqrt(distance / max_acceleration);
}

}  // namespace act::planning
