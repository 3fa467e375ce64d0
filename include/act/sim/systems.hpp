// act/sim/systems.hpp: the two camera systems compared by the simulator, behind its
// System interface (simulator.hpp): ACT (act::cinematographer::Cinematographer) and the
// Active Track baseline (act::cinematographer::ActiveTrack). Both fly
// act::planning::MinSnapSegment<double>. The status string of each frame names the
// system's decision and, where one exists, the reason underneath it, e.g.
//   "new_view", "held_view(gated_ambiguous)", "plan_rejected(enters_safety_sphere)".
#pragma once

#include <act/cinematographer/active_track.hpp>
#include <act/cinematographer/cinematographer.hpp>
#include <act/sim/simulator.hpp>

#include <string>

namespace act::sim {

using Segment = planning::MinSnapSegment<double>;

template <>
struct PlanTraits<Segment> {
  static double duration(const Segment& s) { return s.duration(); }
  /// Past its end a segment holds its end state (clamped time): with the planner's default
  /// rest end condition that is hovering at the viewpoint.
  static void sample(const Segment& s, double tau, DroneState& out) { out = s.state(tau); }
};

namespace detail {
inline std::string_view view_reason(viewpoint::ViewpointStatus s) noexcept {
  switch (s) {
    case viewpoint::ViewpointStatus::gated_ambiguous: return "gated_ambiguous";
    case viewpoint::ViewpointStatus::degenerate_pose: return "degenerate_pose";
    case viewpoint::ViewpointStatus::invalid_input: return "invalid_input";
    default: return "";
  }
}
}  // namespace detail

/// ACT in the simulator.
template <typename Refiner = PolynomialRefiner<double>>
class ActSystem {
 public:
  using Core = cinematographer::Cinematographer<double, Refiner>;
  explicit ActSystem(const typename Core::Params& p = {}) : core_(p) {}

  void reset(const DroneState&, double gimbal_pitch) { core_.reset(gimbal_pitch); }

  SystemCommand<Segment> step(double t, const SkeletonFrame<double>& measured, const DroneState& now) {
    core_.update(t, measured, now, out_);
    SystemCommand<Segment> c;
    c.gimbal_pitch = out_.gimbal_pitch;
    c.gimbal_yaw = out_.gimbal_yaw;
    c.retries = out_.retries;
    using S = cinematographer::CinematographerStatus;
    status_ = std::string(cinematographer::to_string(out_.status));
    if (out_.status == S::held_view || out_.status == S::view_skipped)
      status_ += "(" + std::string(detail::view_reason(out_.view_status)) + ")";
    if (out_.status == S::plan_rejected || out_.status == S::retreat || out_.status == S::fallback)
      status_ += "(" + std::string(planning::to_string(out_.plan_status)) + ")";
    if (out_.has_segment() && out_.plan_status == planning::PlanStatus::ok_after_stretch) status_ += "(stretched)";
    c.status = status_;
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
  std::string status_;
};

/// The Active Track baseline in the simulator. reset() needs the subject's first pose, so
/// the simulator's reset(state, gimbal) is preceded by set_first_pose().
class ActiveTrackSystem {
 public:
  explicit ActiveTrackSystem(const cinematographer::ActiveTrackParams<double>& p = {}) : core_(p) {}
  void set_first_pose(const SkeletonFrame<double>& f) { first_ = f; }
  void reset(const DroneState& s, double gimbal_pitch) { core_.reset(s, first_, gimbal_pitch); }

  SystemCommand<Segment> step(double t, const SkeletonFrame<double>& measured, const DroneState& now) {
    core_.update(t, measured, now, out_);
    SystemCommand<Segment> c;
    c.gimbal_pitch = out_.gimbal_pitch;
    c.gimbal_yaw = out_.gimbal_yaw;
    c.retries = out_.retries;
    status_ = std::string(cinematographer::to_string(out_.status));
    if (out_.status == cinematographer::ActiveTrackStatus::plan_rejected)
      status_ += "(" + std::string(planning::to_string(out_.plan_status)) + ")";
    if (out_.has_segment() && out_.plan_status == planning::PlanStatus::ok_after_stretch) status_ += "(stretched)";
    c.status = status_;
    if (out_.status != cinematographer::ActiveTrackStatus::no_subject) c.target = out_.target;
    if (out_.has_segment()) c.plan = &out_.segment;
    return c;
  }
  const cinematographer::ActiveTrack<double>& core() const noexcept { return core_; }

 private:
  cinematographer::ActiveTrack<double> core_;
  cinematographer::ActiveTrackOutput<double> out_;
  SkeletonFrame<double> first_;
  std::string status_;
};

}  // namespace act::sim
