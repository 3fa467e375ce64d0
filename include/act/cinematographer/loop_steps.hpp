// act/cinematographer/loop_steps.hpp: the per-frame steps the single-subject ACT loop
// (cinematographer.hpp) and the group's (group.hpp) share, written once.
//
// The group loop is the single loop with several refiners and several spheres: with one
// subject in target mode it must be the single loop step for step (test_group_cinematographer
// checks it bit for bit). Its frame checks, subject velocity, heading, gimbal command and the
// whole of step 4 (the segment to the viewpoint, then the retreat to the current bearing, then
// the planner's fallback, else keep flying: Sec. IV.B and docs/cinematographer.md) were a copy
// of the single loop's, so a change to one (a new reason, a new retreat rule) could miss the
// other. Here is the one copy. What differs between the loops goes through step 4's `Steps`
// (replan_to_view): how a segment is planned (the single loop's reachable mode and its
// minimal-time search; the group's note of whose sphere rejected it), the reachable mode's
// carrot, the retreat's direction and placement. Step 5, the look-ahead escape, is
// look_ahead.hpp (shared with Active Track as well).
//
// Every function is noexcept and allocation-free (fixed-size Eigen values, no containers).
#pragma once

#include <act/cinematographer/gimbal.hpp>
#include <act/cinematographer/planning_mode.hpp>
#include <act/core/skeleton.hpp>
#include <act/planning/replanner.hpp>
#include <act/planning/safety_guard.hpp>
#include <act/refinement/refine_status.hpp>
#include <act/viewpoint/viewpoint_selector.hpp>

#include <cmath>
#include <cstddef>
#include <limits>

namespace act::cinematographer {

namespace steps {

// `Params` is CinematographerParams<Scalar>, `Output` CinematographerOutput<Scalar> and `HeadingT`
// Heading (cinematographer.hpp, which includes this header before defining them).

/// The planner the loops call for the segment to the viewpoint and the retreat: the user's
/// parameters without the fallback (that one is tried last, by a second planner, after the retreat).
template <typename Scalar>
planning::ReplanParams<Scalar> without_fallback(planning::ReplanParams<Scalar> p) noexcept {
  p.fallback = planning::Fallback::none;
  return p;
}

/// Starts a frame's output: every reason of the last frame cleared (a field this frame does
/// not reach must not keep last frame's), the gimbal held, the plan starting at `now`. Then the
/// frame's checks: a finite drone state (else invalid_drone_state), and `now` finite, not
/// before the capture and not before the last accepted frame's `now` (else rejected_time).
/// Returns whether the frame goes on.
template <typename Scalar, typename Output>
bool begin_frame(Scalar t_capture, Scalar now, Scalar last_now, const planning::DroneState<Scalar>& drone, Scalar gimbal,
                 Scalar pan, Output& out) noexcept {
  using Status = decltype(out.status);
  out.status = Status::no_subject;
  out.plan_status = planning::PlanStatus::invalid_input;
  out.retreat_status = planning::PlanStatus::invalid_input;
  out.view_status = viewpoint::ViewpointStatus::invalid_input;
  out.refine_code = refinement::RefineCode::ok;
  out.replan_tried = false;
  out.retries = 0;
  out.timing = SegmentTiming::paper_stretch;
  out.guard = planning::GuardVerdict::no_subject;
  out.predicted_clearance = std::numeric_limits<Scalar>::infinity();
  out.escape_status = planning::EscapeStatus::invalid_input;
  out.escape_limit_scale = 1;
  out.gimbal_pitch = gimbal;
  out.gimbal_yaw = std::isfinite(pan) ? pan : drone.yaw;
  out.refined_joints = 0;
  out.model_joints = 0;
  out.start_time = now;
  if (!drone.all_finite()) {
    out.status = Status::invalid_drone_state;
    return false;
  }
  // A plan starts at `now`: never before the measurement, never before the last plan.
  if (!std::isfinite(now) || !(now >= t_capture) || now < last_now) {
    out.status = Status::rejected_time;
    return false;
  }
  return true;
}

/// The subject's velocity for the safety sphere (Sec. IV.B: the sphere around the subject's
/// predicted motion): the model's mean velocity at `t` over the joints refined now, clamped to
/// `max_speed` (a non-finite or zero one: zero). No model: zero. `velocity` is scratch.
template <typename Scalar, typename Refiner>
Eigen::Matrix<Scalar, 3, 1> subject_velocity(const Refiner& refiner, Scalar t, const SkeletonFrame<Scalar>& refined,
                                             Scalar max_speed, SkeletonFrame<Scalar>& velocity) noexcept {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  Vec3 v = Vec3::Zero();
  if (!refiner.predict_velocity(t, velocity)) return v;
  int n = 0;
  for (int j = 0; j < kJointCount; ++j)
    if (velocity.valid.test(static_cast<std::size_t>(j)) && refined.valid.test(static_cast<std::size_t>(j)) &&
        velocity.positions.col(j).allFinite()) {
      v += velocity.positions.col(j);
      ++n;
    }
  if (n > 0) v /= Scalar(n);
  const Scalar s = v.norm();
  if (!(s <= max_speed)) v = s > 0 && std::isfinite(s) ? Vec3(v * (max_speed / s)) : Vec3::Zero();
  return v;
}

/// The target yaw of a segment: the viewpoint's (Heading::paper) or the bearing of the
/// predicted subject from the drone now (face_subject; reached within T_yaw, re-aimed every frame).
template <typename Scalar, typename HeadingT>
Scalar target_yaw(HeadingT heading, Scalar view_yaw, const Eigen::Matrix<Scalar, 3, 1>& drone,
                  const Eigen::Matrix<Scalar, 3, 1>& subject) noexcept {
  if (heading == HeadingT::paper) return view_yaw;
  const Eigen::Matrix<Scalar, 3, 1> b = subject - drone;
  return b.head(2).norm() > Scalar(1e-6) ? std::atan2(b.y(), b.x()) : view_yaw;
}

/// The gimbal command of the frame (gimbal.hpp), kept in `gimbal` / `pan` and reported in `out`.
template <typename Scalar, typename Params, typename Output>
void aim(const Eigen::Matrix<Scalar, 3, 1>& camera, const Eigen::Matrix<Scalar, 3, 1>& centre, const Params& p,
         Scalar& gimbal, Scalar& pan, Output& out) noexcept {
  aim_gimbal<Scalar>(camera, centre, p.gimbal_min_pitch, p.gimbal_max_pitch, gimbal, pan);
  out.gimbal_pitch = gimbal;
  if (std::isfinite(pan)) out.gimbal_yaw = pan;
}

/// The paper mode's retreat direction: the current bearing `off` from the subject (its
/// azimuth and elevation) at the view's radius, within the pitch and height limits.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> bearing_direction(const Eigen::Matrix<Scalar, 3, 1>& off, const Eigen::Matrix<Scalar, 3, 1>& centre,
                                              Scalar radius, const viewpoint::ViewpointParams<Scalar>& vp) noexcept {
  bool pc = false, hc = false;
  const Scalar az = std::atan2(off.y(), off.x());
  return viewpoint::detail::limit_direction<Scalar>(Eigen::Matrix<Scalar, 3, 1>(off.normalized()), centre, radius, az, vp, pc,
                                                    hc);
}

/// Step 4 of both loops, from the request `in` to the viewpoint already in out.viewpoint:
///  a. the segment to the view (new_view / held_view);
///  b. if it was rejected by the sphere or the limits (not by the planner's start checks) and
///     p.retreat_on_rejection: one retreat segment to the current bearing at the view's radius
///     (retreat; out.retreat_status), away from a subject that comes at the drone;
///  c. the planner's own fallback (free end, or a braking segment) to the view (fallback): a
///     stop in front of an approaching subject is certified only for the segment's duration;
///  d. none: plan_rejected, keep flying the current segment.
/// The gimbal is aimed one frame (`dt`) ahead from where the drone will be at `centre_next`.
/// `plan` is where Steps' planning calls write. `Steps` (the loop's own policy) has
///   PlanStatus plan(const ReplanInput&)                         the segment to a view or retreat target
///   void on_way(const ReplanInput&, Output&)                    after (a), before its verdict (the carrot)
///   Vec3 retreat_direction(const Vec3& off, const Vec3& centre, PlanStatus primary, const Viewpoint&)
///   Vec3 place(const Vec3& target)                              where a retreat target is flown to
///   PlanStatus fallback(const ReplanInput&, PlanStatus primary) the fallback planner's answer (c)
template <typename Scalar, typename Params, typename Output, typename Steps>
void replan_to_view(const Params& p, const planning::DroneState<Scalar>& drone,
                    const Eigen::Matrix<Scalar, 3, 1>& centre_next, Scalar dt, const planning::ReplanInput<Scalar>& in,
                    const planning::ReplanOutput<Scalar>& plan, Steps& st, Scalar& gimbal, Scalar& pan,
                    Output& out) noexcept {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Status = decltype(out.status);
  out.replan_tried = true;
  out.target = in.target_position;
  out.plan_status = st.plan(in);
  out.retries = plan.retries;
  st.on_way(in, out);
  if (planning::has_segment(out.plan_status)) {
    out.segment = plan.segment;
    out.status = out.viewpoint.held ? Status::held_view : Status::new_view;
    aim(out.segment.position(dt), centre_next, p, gimbal, pan, out);
    return;
  }
  const planning::PlanStatus primary = out.plan_status;
  if (p.retreat_on_rejection && (primary == planning::PlanStatus::enters_safety_sphere ||
                                 primary == planning::PlanStatus::below_floor ||
                                 primary == planning::PlanStatus::infeasible_after_retries ||
                                 primary == planning::PlanStatus::no_feasible_time)) {
    const Vec3 off = drone.position - centre_next;
    if (off.norm() > Scalar(1e-6)) {
      const Vec3 dir = st.retreat_direction(off, centre_next, primary, out.viewpoint);
      planning::ReplanInput<Scalar> back = in;
      back.target_position = st.place(Vec3(centre_next + out.viewpoint.radius * dir));
      back.target_yaw = target_yaw(p.heading, std::atan2(-dir.y(), -dir.x()), drone.position, centre_next);
      out.retreat_status = st.plan(back);
      if (planning::has_segment(out.retreat_status)) {
        out.target = back.target_position;
        out.retries = plan.retries;
        out.segment = plan.segment;
        out.status = Status::retreat;
        aim(out.segment.position(dt), centre_next, p, gimbal, pan, out);
        return;
      }
    }
  }
  // Only the fallback runs: the primary policy has answered `primary` above.
  if (p.planning.fallback != planning::Fallback::none) {
    const planning::PlanStatus fs = st.fallback(in, primary);
    if (planning::has_segment(fs)) {
      out.plan_status = fs;
      out.target = plan.segment.position(plan.segment.duration());
      out.retries = plan.retries;
      out.segment = plan.segment;
      out.status = Status::fallback;
      aim(out.segment.position(dt), centre_next, p, gimbal, pan, out);
      return;
    }
  }
  out.status = Status::plan_rejected;
  aim(Vec3(drone.position + drone.velocity * dt), centre_next, p, gimbal, pan, out);
}

}  // namespace steps
}  // namespace act::cinematographer
