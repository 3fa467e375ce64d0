// act/cinematographer/cinematographer.hpp: the paper's per-frame camera loop (Sec. IV, Fig. 6).
//
// One update per camera frame (25 Hz on the paper's stereo rig):
//   1. refine     the measured 3D skeleton through the temporal model (Sec. III.B: the
//                 polynomial predictor + voter by default, or act::refinement::KalmanRefiner);
//   2. predict    the pose at the next frame, t + 1/camera_rate (Sec. IV: "we predict the
//                 human pose in the next frame ... and then calculate the best viewpoint");
//   3. select     the next best viewpoint of that pose (Sec. IV.A, Eq. 4-6, with the gate
//                 and the pitch and height limits);
//   4. re-plan    one min-snap segment from the drone's current state (fixed up to jerk, so
//                 the flown path stays C^3) to that viewpoint, certified against the limits
//                 and the safety sphere around the subject's predicted motion (Sec. IV.B).
// It returns the segment to fly (or none: keep flying the current one, the paper's "do not
// move the camera"), the gimbal pitch that centres the predicted subject from where the drone
// will be at the next frame, and a status with its reason.
//
// Choices the paper leaves open (documented in docs/cinematographer.md):
//  * A held viewpoint (Eq. 6 gate, degenerate pose) keeps its direction around the moving
//    subject (ViewpointSelector's HoldMode::direction) and IS re-planned to, so the camera
//    keeps its angle on a walking subject instead of being left behind
//    (`replan_held_views = false` is the literal "do not move").
//  * The safety sphere is checked against the subject centre predicted with the model's
//    velocity at t (constant velocity over the segment, clamped to max_subject_speed).
//  * When the segment to the viewpoint is rejected, one retreat segment to the current bearing
//    at the same radius is tried before keeping the old one (`retreat_on_rejection`).
//  * Gimbal: pitch of the line from the drone's position at the next frame (on the segment
//    it will fly) to the predicted subject centre, within the gimbal's range.
//  * Look-ahead safety (`escape_on_danger`, act's addition): after the decision above, the
//    plan to be flown (the new segment, or the one being flown, then hovering at its end)
//    is checked against the subject's predicted centre over `escape.horizon`; if it comes
//    within r_s + margin, an escape segment that gains clearance replaces it (status escape;
//    planning/safety_guard.hpp). A subject lost by perception is guarded for
//    `escape.subject_memory` seconds from its last motion. The guard assumes the caller flies
//    the segments it is handed.
//
// The frame checks, the subject's velocity, the heading, the gimbal command and step 4 (the
// view, the retreat, the fallback) are the group loop's too: one copy, loop_steps.hpp.
//
// Memory: fixed after construction (the refiner's windows, the selector's history, one
// segment). update() is noexcept and allocation-free; parameters are validated once by
// the constructor, which throws act::InvalidParameter naming the field.
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>
#include <act/cinematographer/gimbal.hpp>
#include <act/cinematographer/look_ahead.hpp>
#include <act/cinematographer/loop_steps.hpp>
#include <act/cinematographer/planning_mode.hpp>
#include <act/planning/replanner.hpp>
#include <act/planning/safety_guard.hpp>
#include <act/refinement/polynomial_refiner.hpp>
#include <act/viewpoint/viewpoint_selector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

namespace act::cinematographer {

/// Where the drone's body points (the yaw axis of each segment).
enum class Heading : std::uint8_t {
  paper,         ///< to the viewpoint's yaw, over the segment's T (Sec. IV.B: one segment in x, y, z, yaw)
  face_subject,  ///< act's: to the bearing of the predicted subject from the drone. With
                 ///< planning.yaw_timing = own (the yaw on its own trapezoidal time) a body-fixed camera
                 ///< (the stereo rig) keeps the subject in view while a long position segment is flown
};

constexpr std::string_view to_string(Heading h) noexcept { return h == Heading::paper ? "paper" : "face_subject"; }

/// Every parameter of the loop but the refiner's (the refiner's own Params, given to the
/// Cinematographer beside these), defaulting to the paper's values.
template <typename Scalar = double>
struct CinematographerParams {
  Scalar camera_rate_hz = 25;  ///< frame rate of the perception (Sec. V: 25 fps stereo); the prediction horizon is one frame
  /// Sec. IV.A: r0 = 3 m, k = 0.4, epsilon threshold 1.5, pitch in [-45, +15] deg, min height 0.3 m.
  viewpoint::ViewpointParams<Scalar> viewpoint{};
  /// Sec. IV.B: vmax 1.5 m/s, amax 2.5 m/s^2, T stretched x1.2 at most 5 times, safety radius 2 m, min-snap (k = 4).
  planning::ReplanParams<Scalar> planning{};
  bool replan_held_views = true;        ///< re-plan to a held (gated / degenerate) view; false: keep flying
  Heading heading = Heading::paper;     ///< the body's yaw target; its timing is planning.yaw_timing
  /// When the segment to the viewpoint is rejected (limits after the stretches, or the safety
  /// sphere), re-plan once to the "retreat" viewpoint: the current bearing from the subject at
  /// the same radius (within the pitch and height limits). Not in the paper, whose answer is
  /// to keep flying: a subject walking at the drone then walks into it (docs/cinematographer.md).
  bool retreat_on_rejection = true;
  /// Look-ahead safety (not in the paper): escape when the plan to be flown comes within
  /// r_s + escape.margin of the subject's predicted centre within escape.horizon.
  bool escape_on_danger = true;
  /// Its parameters; the escapes' floor is viewpoint.ground_z + viewpoint.min_height.
  planning::EscapeParams<Scalar> escape{};
  Scalar max_subject_speed = 12;        ///< m/s, clamp of the velocity used for the safety sphere
  Scalar gimbal_min_pitch = deg(Scalar(-90));  ///< rad, gimbal range (Zenmuse X3: -90 .. +30 deg)
  Scalar gimbal_max_pitch = deg(Scalar(30));
  int min_refined_joints = 3;           ///< fewer refined joints: no subject this frame
  /// paper: Sec. IV as published; reachable: act's planning to the view the drone can reach
  /// (planning_mode.hpp, its ideas switched by `reachable`).
  PlanningMode planning_mode = PlanningMode::paper;
  ReachableParams<Scalar> reachable{};

  void validate() const {
    validate_loop_params(camera_rate_hz, max_subject_speed, gimbal_min_pitch, gimbal_max_pitch);
    viewpoint.validate();
    planning.validate();
    escape.validate();
    if (!(viewpoint.r0 > planning.safety_radius))
      throw InvalidParameter("viewpoint.r0", "must be > planning.safety_radius: every viewpoint would be inside the sphere");
    if (!(viewpoint.min_pitch >= gimbal_min_pitch && viewpoint.max_pitch <= gimbal_max_pitch))
      throw InvalidParameter("viewpoint.min_pitch", "the viewpoint pitch range must lie within the gimbal's range");
    if (min_refined_joints < 1 || min_refined_joints > kJointCount)
      throw InvalidParameter("min_refined_joints", "must be in [1, 13]");
    reachable.validate();
    if (planning_mode == PlanningMode::reachable && !(reachable.gate_release >= viewpoint.epsilon_threshold))
      throw InvalidParameter("reachable.gate_release", "must be >= viewpoint.epsilon_threshold (the gate's hysteresis)");
  }
};

/// What one update did. The first two carry a new segment.
enum class CinematographerStatus : std::uint8_t {
  new_view,            ///< fresh best view (Eq. 5, maybe clamped), segment re-planned
  held_view,           ///< view skipped (gate / degenerate pose), re-planned to the held direction
  retreat,             ///< the segment to the viewpoint was rejected (plan_status says why);
                       ///< re-planned to the current bearing at the viewpoint's radius
  fallback,            ///< viewpoint and retreat rejected; the planner's fallback segment (plan_status)
  escape,              ///< the plan would come within r_s + margin over the horizon: escape segment
                       ///< (escape_status; plan_status / retreat_status say what was rejected or replaced)
  plan_rejected,       ///< no segment (see plan_status): keep flying the current one
  view_skipped,        ///< held view and replan_held_views == false: keep flying the current one
  no_subject,          ///< too few joints after refinement and no model: keep flying, gimbal held
  rejected_time,       ///< t_capture not finite or not after the previous frame, or now not finite,
                       ///< before t_capture or before the previous frame's now: nothing changed
  invalid_drone_state, ///< NaN/inf in the drone state: nothing planned
};

constexpr std::string_view to_string(CinematographerStatus s) noexcept {
  switch (s) {
    case CinematographerStatus::new_view: return "new_view";
    case CinematographerStatus::held_view: return "held_view";
    case CinematographerStatus::retreat: return "retreat";
    case CinematographerStatus::fallback: return "fallback";
    case CinematographerStatus::escape: return "escape";
    case CinematographerStatus::plan_rejected: return "plan_rejected";
    case CinematographerStatus::view_skipped: return "view_skipped";
    case CinematographerStatus::no_subject: return "no_subject";
    case CinematographerStatus::rejected_time: return "rejected_time";
    case CinematographerStatus::invalid_drone_state: return "invalid_drone_state";
  }
  return "unknown";
}

constexpr bool has_segment(CinematographerStatus s) noexcept {
  return s == CinematographerStatus::new_view || s == CinematographerStatus::held_view ||
         s == CinematographerStatus::retreat || s == CinematographerStatus::fallback ||
         s == CinematographerStatus::escape;
}

template <typename Scalar = double>
struct CinematographerOutput {
  CinematographerStatus status = CinematographerStatus::no_subject;
  planning::PlanStatus plan_status = planning::PlanStatus::invalid_input;      ///< of the segment to the viewpoint
  planning::PlanStatus retreat_status = planning::PlanStatus::invalid_input;   ///< of the retreat, when tried
  Eigen::Matrix<Scalar, 3, 1> target = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< where the segment goes
  viewpoint::ViewpointStatus view_status = viewpoint::ViewpointStatus::invalid_input;
  refinement::RefineCode refine_code = refinement::RefineCode::ok;
  bool replan_tried = false;
  planning::MinSnapSegment<Scalar> segment;  ///< valid when has_segment(status); starts at start_time
  /// s, absolute start of `segment`: the update's `now` (fly it with TimedPlan::replace(segment, start_time))
  Scalar start_time = 0;
  int retries = 0;                          ///< planner stretches (Sec. IV.B)
  /// How `segment` was timed: the paper's stretches, or (reachable mode) the minimal T >= T0.
  SegmentTiming timing = SegmentTiming::paper_stretch;
  /// Look-ahead (escape_on_danger): verdict, the predicted clearance (m) of the plan before
  /// any escape (+inf when not checked), and the escape search's status when one ran.
  planning::GuardVerdict guard = planning::GuardVerdict::no_subject;
  Scalar predicted_clearance = std::numeric_limits<Scalar>::infinity();
  planning::EscapeStatus escape_status = planning::EscapeStatus::invalid_input;
  /// An escape's limits over the filming ones (EscapeOutput::limit_scale; > 1: faster than
  /// filming, EscapeParams::limit_scale or the emergency stage); 1 otherwise.
  Scalar escape_limit_scale = 1;
  Scalar gimbal_pitch = 0;                  ///< rad, up positive, to hold until the next frame
  /// rad, ENU: the pan (world yaw of the optical axis) that centres the predicted subject, for
  /// a 3-axis gimbal (the paper's Zenmuse X3 pans); a pitch-only gimbal ignores it and films
  /// along the body yaw of the segment.
  Scalar gimbal_yaw = 0;
  viewpoint::Viewpoint<Scalar> viewpoint;   ///< the viewpoint aimed at (valid when replan_tried or held)
  int refined_joints = 0;                   ///< valid joints after refinement
  int model_joints = 0;                     ///< of those, taken from the model (outlier, missing, NaN)

  bool has_segment() const noexcept { return cinematographer::has_segment(status); }
};

/// The paper's loop. Refiner: act::refinement::PolynomialRefiner (default) or act::refinement::KalmanRefiner.
template <typename Scalar = double, typename Refiner = refinement::PolynomialRefiner<Scalar>>
class Cinematographer {
 public:
  using Params = CinematographerParams<Scalar>;
  using RefinerParams = typename Refiner::Params;
  using Frame = SkeletonFrame<Scalar>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using State = planning::DroneState<Scalar>;
  using Output = CinematographerOutput<Scalar>;

  /// `refiner`: the refiner's parameters (PolynomialRefinerParams: Sec. III.B, N = 15, n = 5,
  /// w = 200, voter threshold 0.5 m per joint); refiner().params() returns them.
  explicit Cinematographer(const Params& p = {}, const RefinerParams& refiner = {})
      : p_((p.validate(), p)),
        refiner_(refiner),
        selector_(selector_params(p)),
        planner_(steps::without_fallback(p.planning)),
        fallback_planner_(p.planning),
        guard_(p.escape, p.planning.limits, p.planning.safety_radius, p.viewpoint.ground_z + p.viewpoint.min_height,
               p.planning.certify_depth) {}

  const Params& params() const noexcept { return p_; }
  /// The look-ahead guard (its subject prediction and escape parameters), e.g. to record the
  /// escape searches of a run (bench/planning).
  const planning::SafetyGuard<Scalar>& safety_guard() const noexcept { return guard_; }

  /// Forgets every history (refiner windows, speed estimate, previous viewpoint, gimbal).
  void reset(Scalar gimbal_pitch = 0) noexcept {
    last_now_ = -std::numeric_limits<Scalar>::infinity();
    refiner_.reset();
    selector_.reset();
    reach_.reset();
    guard_.reset();
    gimbal_ = gimbal_pitch;
    pan_ = std::numeric_limits<Scalar>::quiet_NaN();
  }

  /// One frame, planned at the instant it was measured (no perception latency: the
  /// simulator's model). Same as update(t, measured, t, drone, out).
  void update(Scalar t, const Frame& measured, const State& drone, Output& out) noexcept {
    update(t, measured, t, drone, out);
  }

  /// One frame with perception latency (the flight seam, docs/onboard.md):
  ///  * `t_capture` the time the skeleton was measured (the stereo pair's capture stamp; s,
  ///    strictly increasing): the refiner's window and the subject's motion are on this clock;
  ///  * `now` (>= t_capture, non-decreasing) the time the new segment starts: the subject is
  ///    predicted from t_capture to now + 1/camera_rate for the viewpoint and to now for the
  ///    safety sphere, and out.segment starts at now (out.start_time);
  ///  * `drone` the state at `now` of the plan being flown (TimedPlan::reference(now)), the
  ///    reference the autopilot tracks, not its estimate (timed_plan.hpp says why).
  /// noexcept, no allocation; the result always has a finite gimbal pitch.
  void update(Scalar t_capture, const Frame& measured, Scalar now, const State& drone, Output& out) noexcept {
    // This frame's reasons only; a bad drone state or time refuses the frame (loop_steps.hpp).
    if (!steps::begin_frame(t_capture, now, last_now_, drone, gimbal_, pan_, out)) return;
    // 1. Refine (on the capture clock).
    const refinement::RefineStatus rs = refiner_.update(t_capture, measured, refined_);
    out.refine_code = rs.code;
    if (!rs.ok()) {
      out.status = CinematographerStatus::rejected_time;
      return;
    }
    last_now_ = now;
    decide(t_capture, now, drone, rs, out);
    // 5. Look-ahead over the plan just decided (or the one being flown), from now.
    look_ahead(p_.escape_on_danger, guard_, guard_result_, now, Scalar(1) / p_.camera_rate_hz, drone,
               CinematographerStatus::escape, p_.gimbal_min_pitch, p_.gimbal_max_pitch, gimbal_, pan_, out);
  }

  Output update(Scalar t, const Frame& measured, const State& drone) noexcept {
    Output o;
    update(t, measured, drone, o);
    return o;
  }

  const Frame& refined() const noexcept { return refined_; }
  const Frame& predicted() const noexcept { return predicted_; }
  const Refiner& refiner() const noexcept { return refiner_; }
  const viewpoint::ViewpointSelector<Scalar>& selector() const noexcept { return selector_; }
  const planning::Replanner<Scalar>& planner() const noexcept { return planner_; }
  /// The look-ahead of the last update (verdict, clearances, the escape searched).
  const planning::GuardResult<Scalar>& guard_result() const noexcept { return guard_result_; }

 private:
  /// Steps 2-4: predict, select the viewpoint, re-plan (with the retreat and the fallback).
  /// `t` is the capture time of the refined pose, `now` the start of the plan.
  void decide(Scalar t, Scalar now, const State& drone, const refinement::RefineStatus& rs, Output& out) noexcept {
    out.refined_joints = static_cast<int>(refined_.valid.count());
    for (refinement::JointRefinement r : rs.joints) out.model_joints += refinement::uses_model(r) ? 1 : 0;

    // 2. Predict the next frame after now (the model may be missing at start-up: then the refined pose).
    const Scalar dt = Scalar(1) / p_.camera_rate_hz;
    if (!refiner_.predict(now + dt, predicted_) || static_cast<int>(predicted_.valid.count()) < p_.min_refined_joints)
      predicted_ = refined_;
    Vec3 centre_now;
    if (static_cast<int>(predicted_.valid.count()) < p_.min_refined_joints || !centroid(refined_, centre_now)) {
      out.status = CinematographerStatus::no_subject;  // the guard extrapolates the last subject seen
      return;
    }
    // Subject motion for the safety sphere: the model's mean joint velocity at t.
    const Vec3 v = steps::subject_velocity(refiner_, t, refined_, p_.max_subject_speed, velocity_);
    guard_.observe(t, centre_now, v);
    // The safety sphere is certified from the plan's start: the subject there, at constant velocity.
    centre_now += v * (now - t);

    // 3. Viewpoint of the predicted pose, from the current camera.
    out.viewpoint = selector_.update(predicted_, now + dt, CameraPose<Scalar>{drone.position, drone.yaw});
    const bool reach = p_.planning_mode == PlanningMode::reachable;
    // Near the subject the reachable mode's step and carrot give way to the paper's retreat.
    const bool near = reach && p_.reachable.near_margin > 0 &&
                      (drone.position - centre_now).norm() < p_.planning.safety_radius + p_.escape.margin + p_.reachable.near_margin;
    if (reach) reach_.shape(now, out.viewpoint, drone, p_.viewpoint, p_.reachable, p_.planning.limits.max_acceleration);
    out.view_status = out.viewpoint.status;
    const Vec3 centre_next = out.viewpoint.subject_centre;
    if (out.viewpoint.held && !p_.replan_held_views) {
      out.status = CinematographerStatus::view_skipped;
      steps::aim(Vec3(drone.position + drone.velocity * dt), centre_next, p_, gimbal_, pan_, out);
      return;
    }

    // 4. Re-plan from the flown state (loop_steps.hpp: the view, the retreat, the fallback).
    planning::ReplanInput<Scalar> in;
    in.start = drone;
    in.target_position = out.viewpoint.position;
    in.target_yaw = steps::target_yaw(p_.heading, out.viewpoint.yaw, drone.position, centre_next);
    in.subject.position = centre_now;
    in.subject.velocity = v;
    in.subject.acceleration.setZero();
    // Reachable mode: the view around the centre predicted at the segment's arrival.
    const Vec3 lead = reach ? ReachableView<Scalar>::lead(v, planner_.initial_duration(in), dt, p_.reachable) : Vec3::Zero();
    if (reach) in.target_position = lift(Vec3(in.target_position + lead));
    ReplanSteps st{*this, out, drone, reach, near, lead};
    steps::replan_to_view(p_, drone, centre_next, dt, in, plan_, st, gimbal_, pan_, out);
  }

  /// Step 4's policy (loop_steps.hpp, replan_to_view): the paper's planner, or the reachable
  /// mode's (minimal-time search, carrot, step and elevation of the retreat, the lead).
  struct ReplanSteps {
    Cinematographer& c;
    Output& out;
    const State& drone;
    bool reach, near;
    Vec3 lead;

    planning::PlanStatus plan(const planning::ReplanInput<Scalar>& in) noexcept {
      return reach ? ReachableView<Scalar>::plan(c.planner_, in, c.p_.reachable, c.plan_, out.timing)
                   : c.planner_.update(in, c.plan_);
    }
    /// Reachable mode, carrot: the segment to the view passed (limits and sphere); fly one to a
    /// nearer point on the way instead, if that is certified too.
    void on_way(const planning::ReplanInput<Scalar>& in, Output& o) noexcept {
      if (!(reach && !near && c.p_.reachable.carrot && planning::has_segment(o.plan_status))) return;
      planning::ReplanInput<Scalar> nearer = in;
      nearer.target_position = ReachableView<Scalar>::carrot(in.target_position, drone, c.p_.planning.limits.max_acceleration,
                                                             c.p_.reachable);
      if (nearer.target_position != in.target_position && planning::has_segment(c.planner_.update(nearer, c.carrot_plan_))) {
        c.plan_ = c.carrot_plan_;
        o.target = nearer.target_position;
        o.retries = c.plan_.retries;
      }
    }
    /// The retreat stays on the current bearing (away from a subject that comes at the drone);
    /// the reachable mode turns it toward the view (step, elevation), the paper's retreat near the subject.
    Vec3 retreat_direction(const Vec3& off, const Vec3& centre, planning::PlanStatus primary,
                           const viewpoint::Viewpoint<Scalar>& view) const noexcept {
      if (!reach) return steps::bearing_direction<Scalar>(off, centre, view.radius, c.p_.viewpoint);
      return ReachableView<Scalar>::retreat_direction(off, view.direction, centre, view.radius, c.p_.viewpoint, c.p_.reachable,
                                                      !near && primary != planning::PlanStatus::enters_safety_sphere);
    }
    Vec3 place(const Vec3& target) const noexcept { return reach ? c.lift(Vec3(target + lead)) : target; }
    planning::PlanStatus fallback(const planning::ReplanInput<Scalar>& in, planning::PlanStatus primary) noexcept {
      return c.fallback_planner_.update_fallback(in, primary, c.plan_);
    }
  };

  /// The selector's parameters: the paper's, or with the Eq. 6 gate left to the reachable
  /// mode's hysteresis (ReachableView::shape applies it).
  static viewpoint::ViewpointParams<Scalar> selector_params(const Params& p) noexcept {
    viewpoint::ViewpointParams<Scalar> v = p.viewpoint;
    if (p.planning_mode == PlanningMode::reachable && p.reachable.hysteresis) v.epsilon_threshold = 1;
    return v;
  }

  /// A led target kept at the viewpoint's minimum height (the lead may point down).
  Vec3 lift(Vec3 x) const noexcept {
    x.z() = std::max(x.z(), p_.viewpoint.ground_z + p_.viewpoint.min_height);
    return x;
  }

  Params p_;
  Scalar last_now_ = -std::numeric_limits<Scalar>::infinity();  ///< `now` of the last accepted frame
  Refiner refiner_;
  viewpoint::ViewpointSelector<Scalar> selector_;  ///< its gate off in the reachable mode with hysteresis
  ReachableView<Scalar> reach_;                    ///< the reachable mode's state (planning_mode.hpp)
  planning::Replanner<Scalar> planner_;           ///< the user's planning parameters without the fallback
  planning::Replanner<Scalar> fallback_planner_;  ///< with it: tried after the retreat
  planning::SafetyGuard<Scalar> guard_;           ///< look-ahead and escape (escape_on_danger)
  planning::GuardResult<Scalar> guard_result_;
  planning::ReplanOutput<Scalar> plan_;
  planning::ReplanOutput<Scalar> carrot_plan_;  ///< reachable mode, carrot: the segment to the nearer point
  Frame refined_, predicted_, velocity_;
  Scalar gimbal_ = 0;
  Scalar pan_ = std::numeric_limits<Scalar>::quiet_NaN();  ///< last pan command; NaN: none yet
};

}  // namespace act::cinematographer
