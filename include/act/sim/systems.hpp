// act/sim/systems.hpp: the two camera systems compared by the simulator, behind its
// System interface (simulator.hpp): ACT (act::cinematographer::Cinematographer) and the
// Active Track baseline (act::cinematographer::ActiveTrack). Both fly
// act::planning::MinSnapSegment<double>. The status of each frame (status_code.hpp: the
// enums themselves, no text per frame) is the system's decision and, where one exists, the
// reason underneath it; as text, e.g.
//   "new_view", "held_view(gated_ambiguous)", "plan_rejected(enters_safety_sphere)".
#pragma once

#include <act/cinematographer/active_track.hpp>
#include <act/cinematographer/cinematographer.hpp>
#include <act/sim/simulator.hpp>


namespace act::sim {

using Segment = planning::MinSnapSegment<double>;

template <>
struct PlanTraits<Segment> {
  static double duration(const Segment& s) { return s.duration(); }
  /// Past its end a segment holds its end state (clamped time): with the planner's default
  /// rest end condition that is hovering at the viewpoint.
  static void sample(const Segment& s, double tau, DroneState& out) { out = s.state(tau); }
};

/// ACT in the simulator.
template <typename Refiner = refinement::PolynomialRefiner<double>>
class ActSystem {
 public:
  using Core = cinematographer::Cinematographer<double, Refiner>;
  explicit ActSystem(const typename Core::Params& p = {}, const typename Core::RefinerParams& refiner = {})
      : core_(p, refiner) {}
  /// The limits its plans keep (the simulator counts violations of these).
  const planning::DynamicLimits<double>& limits() const noexcept { return core_.params().planning.limits; }

  void reset(const DroneState&, double gimbal_pitch) { core_.reset(gimbal_pitch); }

  SystemCommand<Segment> step(double t, const SkeletonFrame<double>& measured, const DroneState& now) {
    core_.update(t, measured, now, out_);
    SystemCommand<Segment> c;
    c.gimbal_pitch = out_.gimbal_pitch;
    c.gimbal_yaw = out_.gimbal_yaw;
    c.retries = out_.retries;
    using S = cinematographer::CinematographerStatus;
    // An escape replaced the plan: its reason is the escape search's, and plan_status (of the
    // replaced plan) says nothing about the escape segment's timing.
    const bool stretched = out_.has_segment() && out_.status != S::escape &&
                           out_.plan_status == planning::PlanStatus::ok_after_stretch;
    if (out_.status == S::escape)
      c.status = status_code(out_.status, out_.escape_status);
    else if (out_.status == S::held_view || out_.status == S::view_skipped)
      c.status = status_code(out_.status, out_.view_status);
    else if (out_.status == S::plan_rejected || out_.status == S::retreat || out_.status == S::fallback)
      c.status = status_code(out_.status, out_.plan_status);
    else
      c.status = status_code(out_.status);
    c.status.stretched = stretched;
    // The reachable mode's minimal-time segment (the stretches failed): "new_view(minimal_time)".
    if (out_.has_segment() && out_.status != S::escape && out_.timing == cinematographer::SegmentTiming::minimal_time)
      c.status = status_code(out_.status, out_.timing);
    if (out_.has_segment()) c.target = out_.target;
    else if (out_.replan_tried || out_.status == S::view_skipped) c.target = out_.viewpoint.position;
    if (out_.has_segment()) c.plan = &out_.segment;
    return c;
  }
  const Core& core() const noexcept { return core_; }
  const typename Core::Output& last_output() const noexcept { return out_; }

 private:
  Core core_;
  typename Core::Output out_;
};

/// The Active Track baseline in the simulator. reset() needs the subject's first pose, so
/// the simulator's reset(state, gimbal) is preceded by set_first_pose().
class ActiveTrackSystem {
 public:
  explicit ActiveTrackSystem(const cinematographer::ActiveTrackParams<double>& p = {}) : core_(p) {}
  /// The limits its plans keep (the simulator counts violations of these).
  const planning::DynamicLimits<double>& limits() const noexcept { return core_.params().planning.limits; }
  void set_first_pose(const SkeletonFrame<double>& f) { first_ = f; }
  void reset(const DroneState& s, double gimbal_pitch) { core_.reset(s, first_, gimbal_pitch); }

  SystemCommand<Segment> step(double t, const SkeletonFrame<double>& measured, const DroneState& now) {
    core_.update(t, measured, now, out_);
    SystemCommand<Segment> c;
    c.gimbal_pitch = out_.gimbal_pitch;
    c.gimbal_yaw = out_.gimbal_yaw;
    c.retries = out_.retries;
    using A = cinematographer::ActiveTrackStatus;
    const bool stretched =
        out_.status == A::following && out_.plan_status == planning::PlanStatus::ok_after_stretch;
    if (out_.status == A::escape)
      c.status = status_code(out_.status, out_.escape_status);
    else if (out_.status == A::plan_rejected)
      c.status = status_code(out_.status, out_.plan_status);
    else
      c.status = status_code(out_.status);
    c.status.stretched = stretched;
    if (out_.status != cinematographer::ActiveTrackStatus::no_subject) c.target = out_.target;
    if (out_.has_segment()) c.plan = &out_.segment;
    return c;
  }
  const cinematographer::ActiveTrack<double>& core() const noexcept { return core_; }

 private:
  cinematographer::ActiveTrack<double> core_;
  cinematographer::ActiveTrackOutput<double> out_;
  SkeletonFrame<double> first_;
};

}  // namespace act::sim
