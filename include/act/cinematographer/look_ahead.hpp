// act/cinematographer/look_ahead.hpp: the last step of both camera loops (ACT and Active
// Track): the look-ahead safety over the plan just decided (planning/safety_guard.hpp).
//
// The plan is the loop's new segment (out.has_segment()) or, without one, the segment being
// flown. On an escape the escape segment replaces it, with its end point as the target, and
// the gimbal is re-aimed one frame ahead (from the escape segment) at the subject's predicted
// centre. Whatever is finally handed over is committed to the guard.
#pragma once

#include <act/cinematographer/gimbal.hpp>
#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/planning/safety_guard.hpp>

#include <cmath>

namespace act::cinematographer {

/// The parameters both loops have (CinematographerParams, ActiveTrackParams), checked by one
/// rule each: the frame rate, the clamp of the subject's speed and the gimbal's pitch range.
template <typename Scalar>
void validate_loop_params(Scalar camera_rate_hz, Scalar max_subject_speed, Scalar gimbal_min_pitch,
                          Scalar gimbal_max_pitch) {
  if (!(camera_rate_hz > 0) || !std::isfinite(camera_rate_hz))
    throw InvalidParameter("camera_rate_hz", "must be finite and > 0");
  if (!(max_subject_speed >= 0) || !std::isfinite(max_subject_speed))
    throw InvalidParameter("max_subject_speed", "must be finite and >= 0");
  const Scalar half_pi = frames::pi<Scalar>() / 2;
  if (!(gimbal_min_pitch >= -half_pi && gimbal_min_pitch <= gimbal_max_pitch && gimbal_max_pitch <= half_pi))
    throw InvalidParameter("gimbal_min_pitch", "need -pi/2 <= gimbal_min_pitch <= gimbal_max_pitch <= pi/2");
}

/// `Output` has status, segment, target, retries, guard, predicted_clearance, escape_status,
/// escape_limit_scale, gimbal_pitch, gimbal_yaw and has_segment(); `escape` is the loop's own escape status.
template <typename Scalar, typename Output, typename Status>
void look_ahead(bool enabled, planning::SafetyGuard<Scalar>& guard, planning::GuardResult<Scalar>& result, Scalar t,
                Scalar frame_dt, const planning::DroneState<Scalar>& drone, Status escape, Scalar min_pitch,
                Scalar max_pitch, Scalar& gimbal, Scalar& pan, Output& out) noexcept {
  if (enabled) {
    guard.check(t, drone, out.has_segment() ? &out.segment : nullptr, result);
    out.guard = result.verdict;
    out.predicted_clearance = result.clearance.minimum;
    out.escape_status = result.escape_status;
    if (result.verdict == planning::GuardVerdict::escape) {
      out.status = escape;
      out.segment = result.escape.segment;
      out.target = result.escape.target;
      out.retries = 0;
      out.escape_limit_scale = result.escape.limit_scale;
      planning::SubjectPrediction<Scalar> next;
      if (guard.predict(t + frame_dt, next))
        aim_gimbal<Scalar>(out.segment.position(frame_dt), next.position, min_pitch, max_pitch, gimbal, pan);
      out.gimbal_pitch = gimbal;
      if (std::isfinite(pan)) out.gimbal_yaw = pan;
    }
  }
  if (out.has_segment()) guard.commit(t, out.segment);
}

}  // namespace act::cinematographer
