// act/planning/timed_plan.hpp: the plan a drone flies, on the absolute clock: the last
// segment handed over with its start time, or a hover.
//
// The camera loop hands over one MinSnapSegment per frame (Sec. IV.B: "we re-plan a
// trajectory for each frame"), each starting at the frame's "now" from the state of the
// plan being flown (fixed up to jerk, so the flown reference stays C^3). An autopilot loop
// needs the other half: the reference at any time t, at its own rate (setpoints at 50 Hz
// from 25 Hz plans), including after the last segment has ended. TimedPlan is that half.
//
//   reference(t), t < start        the segment's start state (a plan never reaches back)
//   start <= t <= start + T        segment.state(t - start): position, velocity,
//                                  acceleration, jerk, yaw and its rate, acceleration, jerk
//   t > start + T                  hovering at the segment's end point and end yaw, every
//                                  derivative zero (with the planner's default rest end
//                                  condition this is the segment's own end state; after a
//                                  free-end fallback segment it is the stop at its end point)
//   no segment yet                 the hover state given to hover()
//
// Which state to pass to the next re-plan: reference(now), the reference being tracked,
// not the autopilot's estimate. The planner fixes the new segment's start up to jerk to the
// state it is given; from the reference that makes the commanded trajectory continuous, so
// the autopilot's position controller sees no step. From the estimate every tracking error
// and every estimator jump becomes a step in the commanded acceleration and jerk at 25 Hz,
// and a lagging vehicle compounds its lag each frame (docs/sim.md measures it). The estimate
// is for safety checks (geofence, distance to the subject), not for planning.
//
// Time: seconds on the caller's monotonic clock, in Scalar. Segments store time relative to
// their start, so only the absolute start time carries the epoch: with Scalar = float keep
// the epoch recent (e.g. seconds since the session started, not since boot or 1970): float
// resolves 0.24 ms at t = 1 h but 7.8 ms at t = 1 day, and a setpoint stream at 50 Hz
// then jitters visibly. With double (the default) any epoch up to ~10^6 s is sub-nanosecond.
//
// Memory: a value type of fixed size (one segment, one hover state, two times: about 400 bytes
// for double), no allocation. Not thread-safe: an autopilot thread that reads it while the
// camera loop replaces it must take a copy under its own lock (act_onboard double-buffers it).
#pragma once

#include <act/planning/drone_state.hpp>
#include <act/planning/min_snap_segment.hpp>

#include <cmath>
#include <cstdint>
#include <string_view>

namespace act::planning {

/// Where reference(t) comes from.
enum class PlanPhase : std::uint8_t {
  hover,           ///< no segment handed over yet: the hover state
  before_segment,  ///< t earlier than the segment's start: its start state
  on_segment,      ///< within the segment
  after_segment,   ///< past its end: hovering at its end point
};

constexpr std::string_view to_string(PlanPhase p) noexcept {
  switch (p) {
    case PlanPhase::hover: return "hover";
    case PlanPhase::before_segment: return "before_segment";
    case PlanPhase::on_segment: return "on_segment";
    case PlanPhase::after_segment: return "after_segment";
  }
  return "unknown";
}

template <typename S>
class TimedPlan {
 public:
  TimedPlan() = default;

  /// Hover at `at` (position and yaw kept, every derivative zeroed); forgets any segment.
  /// False (nothing changed) when `at` has a NaN/inf.
  bool hover(const DroneState<S>& at) noexcept {
    if (!at.all_finite()) return false;
    hover_ = DroneState<S>{};
    hover_.position = at.position;
    hover_.yaw = at.yaw;
    has_segment_ = false;
    return true;
  }

  /// From `start_time` on, fly `segment` (it should start at reference(start_time), which is
  /// what the camera loop does). False (nothing changed) when start_time or the segment's
  /// duration is not finite, or the duration is not > 0.
  bool replace(const MinSnapSegment<S>& segment, S start_time) noexcept {
    const S T = segment.duration();
    if (!std::isfinite(start_time) || !std::isfinite(T) || !(T > S(0))) return false;
    segment_ = segment;
    start_ = start_time;
    has_segment_ = true;
    return true;
  }

  bool has_segment() const noexcept { return has_segment_; }
  const MinSnapSegment<S>& segment() const noexcept { return segment_; }
  /// Absolute start and end of the segment (s); meaningful when has_segment().
  S start_time() const noexcept { return start_; }
  S end_time() const noexcept { return start_ + segment_.duration(); }

  PlanPhase phase(S t) const noexcept {
    if (!has_segment_) return PlanPhase::hover;
    if (t < start_) return PlanPhase::before_segment;
    return t - start_ <= segment_.duration() ? PlanPhase::on_segment : PlanPhase::after_segment;
  }

  /// The flat-output reference at absolute time t (see the table at the top of this file).
  /// A NaN t gives the hover state, or the hover at the segment's end.
  DroneState<S> reference(S t) const noexcept {
    switch (phase(t)) {
      case PlanPhase::hover: return hover_;
      case PlanPhase::before_segment: return segment_.state(S(0));
      case PlanPhase::on_segment: return segment_.state(t - start_);
      case PlanPhase::after_segment: {
        DroneState<S> s;
        const S T = segment_.duration();
        s.position = segment_.position(T);
        s.yaw = segment_.yaw(T);
        return s;
      }
    }
    return hover_;
  }

 private:
  MinSnapSegment<S> segment_{};
  DroneState<S> hover_{};
  S start_ = S(0);
  bool has_segment_ = false;
};

}  // namespace act::planning
