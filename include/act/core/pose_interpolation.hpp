// act/core/pose_interpolation.hpp: where a time falls in a time-ordered sequence of poses, and
// the pose between two samples (position linear, attitude by slerp). One implementation for
// the vehicle's live pose history (act/onboard/pose_history.hpp: lock-free rings) and for a
// recorded pose log (act/perception/stereo_recording.hpp: pose_at, the offline replay), so
// that a replay puts a frame where the live run put it. What each does outside the samples or
// across a gap (extrapolate, hold, refuse) is its own; the search and the interpolation are
// shared. noexcept, no allocation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace act {

/// Where t falls among the samples first..last (indices; times strictly increasing).
struct TimeBracket {
  enum class Where : std::uint8_t {
    before,  ///< t < time(first), or t is NaN
    inside,  ///< time(lo) <= t < time(hi), hi = lo + 1 in sample order
    after,   ///< t >= time(last): lo = hi = last, dt = t - time(last) (0: exactly on it)
  };
  Where where = Where::before;
  std::uint64_t lo = 0, hi = 0;
  double t0 = 0, t1 = 0;  ///< time(lo), time(hi)
  double w = 0;           ///< inside: the weight of hi, (t - t0) / (t1 - t0)
  double dt = 0;          ///< after: t - time(last)
};

/// Binary search of t among the samples first..last; `time(i)` gives sample i's time.
template <class TimeOf>
TimeBracket bracket_time(const TimeOf& time, std::uint64_t first, std::uint64_t last, double t) noexcept {
  TimeBracket b;
  if (!(t >= time(first))) return b;
  const double t_last = time(last);
  if (t >= t_last) {
    b.where = TimeBracket::Where::after;
    b.lo = b.hi = last;
    b.t0 = b.t1 = t_last;
    b.dt = t - t_last;
    return b;
  }
  std::uint64_t lo = first, hi = last;  // time(lo) <= t < time(hi)
  while (hi - lo > 1) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (time(mid) <= t) lo = mid;
    else hi = mid;
  }
  b.where = TimeBracket::Where::inside;
  b.lo = lo, b.hi = hi;
  b.t0 = time(lo), b.t1 = time(hi);
  b.w = b.t1 > b.t0 ? (t - b.t0) / (b.t1 - b.t0) : 0.0;
  return b;
}

/// Linear between two samples (positions, velocities, rates) at weight w of b.
inline Eigen::Vector3d lerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w) noexcept { return a + (b - a) * w; }

/// The attitude between two samples at weight w of b: slerp along the shorter arc (Eigen's
/// slerp takes it), renormalised against rounding.
inline Eigen::Quaterniond interpolate_attitude(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double w) noexcept {
  return a.slerp(w, b).normalized();
}

}  // namespace act
