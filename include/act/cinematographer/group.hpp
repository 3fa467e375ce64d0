// act/cinematographer/group.hpp: the camera loop for several people (issue 14: a dance couple,
// a sparring pair). The paper's loop (cinematographer.hpp) for a fixed-capacity group:
//   1. refine     each subject's measured skeleton through its own refiner (identity = the
//                 index in GroupInput: the caller's tracker keeps it, act/tracking);
//   2. predict    each subject at the next frame and its velocity at the capture time;
//   3. select     the viewpoint: GroupMode::group, the group's view of every known subject
//                 (act/viewpoint/group_view.hpp); GroupMode::target, the paper's view of one
//                 subject (ViewpointSelector), every other known person only an obstacle;
//   4. re-plan    one min-snap segment, certified against the 2 m sphere of every known
//                 subject (planning::ReplanInput::others: the one nearest the drone as the
//                 planner's `subject`, the rest as `others`), with the retreat and the
//                 planner's fallback of the single loop (the same code: loop_steps.hpp);
//   5. look-ahead over every subject (planning::SafetyGuard's slots: slot 0 the filmed
//                 subject in target mode, the others after it; an escape clears them all).
// The gimbal centres the group's centre (group mode) or the target (target mode).
// A subject that disappears (its refiner runs out of model after max_gap) stops counting:
// the group view films those left; in target mode a lost target answers no_subject (keep
// flying, still guarded against everyone for escape.subject_memory).
// With one subject in target mode the loop is the single-subject Cinematographer step for
// step (tests/cinematographer/test_group_cinematographer.cpp checks it bit for bit).
// Memory: fixed after construction (MaxSubjects refiners, selectors, guards); update() is
// noexcept and allocation-free.
#pragma once

#include <act/cinematographer/cinematographer.hpp>
#include <act/cinematographer/look_ahead.hpp>
#include <act/cinematographer/loop_steps.hpp>
#include <act/planning/subjects.hpp>
#include <act/viewpoint/group_view.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

namespace act::cinematographer {

enum class GroupMode : std::uint8_t {
  group,   ///< film every known subject (the group's view)
  target,  ///< film `target` (the paper's view of one), every other known subject an obstacle
};

constexpr std::string_view to_string(GroupMode m) noexcept { return m == GroupMode::group ? "group" : "target"; }

template <typename Scalar = double>
struct GroupCinematographerParams {
  /// The single loop's parameters, shared by every subject (Eq. 4-6, planning, escape, gimbal).
  CinematographerParams<Scalar> loop{};
  /// The group view; its `viewpoint` is replaced by loop.viewpoint (one source of the limits).
  viewpoint::GroupViewParams<Scalar> view{};
  GroupMode mode = GroupMode::group;
  int target = 0;  ///< GroupMode::target: the index of the filmed subject

  void validate(int max_subjects) const {
    loop.validate();
    viewpoint::GroupViewParams<Scalar> v = view;
    v.viewpoint = loop.viewpoint;
    v.validate();
    if (target < 0 || target >= max_subjects) throw InvalidParameter("target", "must be a subject index in [0, MaxSubjects)");
  }
};

/// The subjects of one frame: subject i's measured skeleton (an empty frame: not seen now).
template <typename Scalar = double, int MaxSubjects = 4>
struct GroupInput {
  std::array<SkeletonFrame<Scalar>, MaxSubjects> measured{};
  int count = 0;  ///< subjects known, [0, MaxSubjects]: indices >= count are ignored
};

template <typename Scalar = double, int MaxSubjects = 4>
struct GroupOutput {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  CinematographerOutput<Scalar> loop;           ///< what the single loop reports (status, segment, gimbal, ...)
  viewpoint::GroupViewpoint<Scalar> group_view; ///< GroupMode::group: the group's view (radius parts, occlusion)
  std::array<bool, MaxSubjects> known{};        ///< subject i had a refined pose this frame
  std::array<Vec3, MaxSubjects> centre{};       ///< its centre at the plan's start (W, m) when known
  int subjects = 0;                             ///< known subjects this frame
  int primary = -1;                             ///< the subject the planner's own certificate used (nearest the drone)
  int failed_subject = -1;                      ///< the subject whose sphere rejected the last segment tried (-1: none)
  bool has_segment() const noexcept { return loop.has_segment(); }
};

template <typename Scalar = double, int MaxSubjects = 4, typename Refiner = refinement::PolynomialRefiner<Scalar>>
class GroupCinematographer {
 public:
  using Params = GroupCinematographerParams<Scalar>;
  using RefinerParams = typename Refiner::Params;
  using Frame = SkeletonFrame<Scalar>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using State = planning::DroneState<Scalar>;
  using Input = GroupInput<Scalar, MaxSubjects>;
  using Output = GroupOutput<Scalar, MaxSubjects>;
  static constexpr int kMaxSubjects = MaxSubjects;
  static_assert(MaxSubjects >= 1 && MaxSubjects <= planning::kMaxSubjects, "the planner keeps apart from at most planning::kMaxSubjects");

  explicit GroupCinematographer(const Params& p = {}, const RefinerParams& refiner = {})
      : p_((p.validate(MaxSubjects), p)),
        refiners_(make_refiners(refiner, std::make_index_sequence<MaxSubjects>{})),
        selector_(p.loop.viewpoint),
        group_selector_(group_view_params(p)),
        planner_(steps::without_fallback(p.loop.planning)),
        fallback_planner_(p.loop.planning),
        guard_(p.loop.escape, p.loop.planning.limits, p.loop.planning.safety_radius,
               p.loop.viewpoint.ground_z + p.loop.viewpoint.min_height, p.loop.planning.certify_depth) {}

  const Params& params() const noexcept { return p_; }
  const Refiner& refiner(int i) const noexcept { return refiners_[static_cast<std::size_t>(i)]; }
  const Frame& refined(int i) const noexcept { return refined_[static_cast<std::size_t>(i)]; }

  /// Switches between filming the group and one target; the view history restarts.
  void set_mode(GroupMode m, int target = 0) noexcept {
    if (target < 0 || target >= MaxSubjects) return;
    p_.mode = m;
    p_.target = target;
    selector_.reset();
    group_selector_.reset();
    guard_.reset();  // the slots follow the filmed subject
  }

  void reset(Scalar gimbal_pitch = 0) noexcept {
    last_now_ = -std::numeric_limits<Scalar>::infinity();
    for (auto& r : refiners_) r.reset();
    selector_.reset();
    group_selector_.reset();
    guard_.reset();
    gimbal_ = gimbal_pitch;
    pan_ = std::numeric_limits<Scalar>::quiet_NaN();
  }

  void update(Scalar t, const Input& in, const State& drone, Output& out) noexcept { update(t, in, t, drone, out); }

  /// One frame (cinematographer.hpp's contract for t_capture, now and drone).
  void update(Scalar t_capture, const Input& in, Scalar now, const State& drone, Output& out) noexcept {
    CinematographerOutput<Scalar>& o = out.loop;
    out.known.fill(false);
    out.subjects = 0;
    out.primary = out.failed_subject = -1;
    const int count = std::min(std::max(in.count, 0), MaxSubjects);
    // The single loop's frame start and checks (loop_steps.hpp).
    if (!steps::begin_frame(t_capture, now, last_now_, drone, gimbal_, pan_, o)) return;
    // 1. Refine every subject (on the capture clock). A refiner refusing the time refuses the frame.
    for (int i = 0; i < count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      status_[k] = refiners_[k].update(t_capture, in.measured[k], refined_[k]);
      if (!status_[k].ok()) {
        o.refine_code = status_[k].code;
        o.status = CinematographerStatus::rejected_time;
        return;
      }
    }
    last_now_ = now;
    decide(t_capture, now, count, drone, out);
    // 5. Look-ahead over every subject still remembered (the single loop's step).
    const Scalar dt = Scalar(1) / p_.loop.camera_rate_hz;
    look_ahead(p_.loop.escape_on_danger, guard_, guard_result_, now, dt, drone, CinematographerStatus::escape,
               p_.loop.gimbal_min_pitch, p_.loop.gimbal_max_pitch, gimbal_, pan_, o);
    // An escape re-aims at slot 0's prediction; filming the group, at the group instead.
    if (o.status == CinematographerStatus::escape && p_.mode == GroupMode::group && out.subjects > 0)
      steps::aim(o.segment.position(dt), aim_centre_, p_.loop, gimbal_, pan_, o);
  }

  const planning::GuardResult<Scalar>& guard_result() const noexcept { return guard_result_; }

 private:
  void decide(Scalar t, Scalar now, int count, const State& drone, Output& out) noexcept {
    CinematographerOutput<Scalar>& o = out.loop;
    const Scalar dt = Scalar(1) / p_.loop.camera_rate_hz;
    const int focus = p_.mode == GroupMode::target ? p_.target : -1;
    // 2. Each subject: prediction, velocity, centre at the plan's start.
    Scalar nearest = std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Frame& refined = refined_[k];
      if (!refiners_[k].predict(now + dt, predicted_[k]) || static_cast<int>(predicted_[k].valid.count()) < p_.loop.min_refined_joints)
        predicted_[k] = refined;
      Vec3 c;
      if (static_cast<int>(predicted_[k].valid.count()) < p_.loop.min_refined_joints || !centroid(refined, c)) continue;
      const Vec3 v = steps::subject_velocity(refiners_[k], t, refined, p_.loop.max_subject_speed, velocity_);
      guard_.observe(slot(i), t, c, v);
      c += v * (now - t);
      out.known[k] = true;
      out.centre[k] = c;
      ++out.subjects;
      subjects_[k].position = c;
      subjects_[k].velocity = v;
      subjects_[k].acceleration.setZero();
      const Scalar d = (drone.position - c).norm();
      if (d < nearest) {
        nearest = d;
        out.primary = i;
      }
    }
    if (focus >= 0 && focus < count) {
      const auto k = static_cast<std::size_t>(focus);
      o.refined_joints = static_cast<int>(refined_[k].valid.count());
      for (refinement::JointRefinement r : status_[k].joints) o.model_joints += refinement::uses_model(r) ? 1 : 0;
    } else {
      for (int i = 0; i < count; ++i)
        if (out.known[static_cast<std::size_t>(i)]) {
          o.refined_joints += static_cast<int>(refined_[static_cast<std::size_t>(i)].valid.count());
          for (refinement::JointRefinement r : status_[static_cast<std::size_t>(i)].joints)
            o.model_joints += refinement::uses_model(r) ? 1 : 0;
        }
    }

    if (focus >= count || (focus >= 0 && !out.known[static_cast<std::size_t>(focus)]) || out.subjects == 0) {
      o.status = CinematographerStatus::no_subject;  // the guards extrapolate the last subjects seen
      return;
    }
    // 3. The viewpoint.
    const CameraPose<Scalar> cam{drone.position, drone.yaw};
    if (focus >= 0) {
      o.viewpoint = selector_.update(predicted_[static_cast<std::size_t>(focus)], now + dt, cam);
    } else {
      viewpoint::GroupPoses<Scalar, MaxSubjects> poses;
      poses.count = count;
      for (int i = 0; i < count; ++i)
        poses.pose[static_cast<std::size_t>(i)] = out.known[static_cast<std::size_t>(i)] ? &predicted_[static_cast<std::size_t>(i)] : nullptr;
      out.group_view = group_selector_.update(poses, now + dt, cam);
      o.viewpoint = out.group_view.view;
    }
    o.view_status = o.viewpoint.status;
    const Vec3 centre_next = o.viewpoint.subject_centre;
    aim_centre_ = centre_next;
    if (o.viewpoint.held && !p_.loop.replan_held_views) {
      o.status = CinematographerStatus::view_skipped;
      steps::aim(Vec3(drone.position + drone.velocity * dt), centre_next, p_.loop, gimbal_, pan_, o);
      return;
    }

    // 4. Re-plan: the planner's certificate for the nearest subject, the others checked after.
    // In target mode with one subject the primary is the target: the single loop exactly.
    const int primary = out.primary;
    planning::ReplanInput<Scalar> in;
    in.start = drone;
    in.target_position = o.viewpoint.position;
    in.target_yaw = steps::target_yaw(p_.loop.heading, o.viewpoint.yaw, drone.position, centre_next);
    in.subject = subjects_[static_cast<std::size_t>(primary)];
    int other_index[MaxSubjects] = {};
    for (int i = 0; i < count; ++i)
      if (i != primary && out.known[static_cast<std::size_t>(i)]) {
        other_index[in.others.size()] = i;
        in.others.push(subjects_[static_cast<std::size_t>(i)]);
      }
    // The single loop's view, retreat and fallback (loop_steps.hpp), each answer noting whose sphere rejected it.
    ReplanSteps st{*this, out, primary, other_index};
    steps::replan_to_view(p_.loop, drone, centre_next, dt, in, plan_, st, gimbal_, pan_, o);
  }

  /// Step 4's policy (loop_steps.hpp, replan_to_view): the paper's planner and retreat; every
  /// answer rejected by a sphere names its subject in out.failed_subject.
  struct ReplanSteps {
    GroupCinematographer& c;
    Output& out;
    int primary;             ///< the planner's `subject`
    const int* other_index;  ///< the subject of each of the planner's `others`

    planning::PlanStatus whose(planning::PlanStatus s) noexcept {
      if (s == planning::PlanStatus::enters_safety_sphere || s == planning::PlanStatus::start_inside_sphere)
        out.failed_subject = c.plan_.violation_subject == 0 ? primary : other_index[std::max(0, c.plan_.violation_subject - 1)];
      return s;
    }
    planning::PlanStatus plan(const planning::ReplanInput<Scalar>& in) noexcept { return whose(c.planner_.update(in, c.plan_)); }
    void on_way(const planning::ReplanInput<Scalar>&, CinematographerOutput<Scalar>&) noexcept {}
    Vec3 retreat_direction(const Vec3& off, const Vec3& centre, planning::PlanStatus,
                           const viewpoint::Viewpoint<Scalar>& view) const noexcept {
      return steps::bearing_direction<Scalar>(off, centre, view.radius, c.p_.loop.viewpoint);
    }
    Vec3 place(const Vec3& target) const noexcept { return target; }
    planning::PlanStatus fallback(const planning::ReplanInput<Scalar>& in, planning::PlanStatus primary_status) noexcept {
      return whose(c.fallback_planner_.update_fallback(in, primary_status, c.plan_));
    }
  };

  /// The guard's slot of subject i: the filmed subject (target mode) in slot 0, whose
  /// prediction an escape re-aims at, the others after it in index order; filming the group,
  /// slot i. Fixed while the mode is (set_mode resets the guard).
  int slot(int i) const noexcept {
    if (p_.mode != GroupMode::target) return i;
    return i == p_.target ? 0 : i < p_.target ? i + 1 : i;
  }

  static viewpoint::GroupViewParams<Scalar> group_view_params(const Params& p) {
    viewpoint::GroupViewParams<Scalar> v = p.view;
    v.viewpoint = p.loop.viewpoint;
    return v;
  }
  template <std::size_t... I>
  static std::array<Refiner, MaxSubjects> make_refiners(const RefinerParams& r, std::index_sequence<I...>) {
    return {{((void)I, Refiner(r))...}};
  }

  Params p_;
  Scalar last_now_ = -std::numeric_limits<Scalar>::infinity();
  std::array<Refiner, MaxSubjects> refiners_;
  std::array<refinement::RefineStatus, MaxSubjects> status_{};
  std::array<Frame, MaxSubjects> refined_{}, predicted_{};
  std::array<planning::SubjectPrediction<Scalar>, MaxSubjects> subjects_{};
  Frame velocity_;
  viewpoint::ViewpointSelector<Scalar> selector_;
  viewpoint::GroupViewSelector<Scalar, MaxSubjects> group_selector_;
  planning::Replanner<Scalar> planner_;
  planning::Replanner<Scalar> fallback_planner_;
  planning::SafetyGuard<Scalar> guard_;
  planning::GuardResult<Scalar> guard_result_;
  planning::ReplanOutput<Scalar> plan_;
  Vec3 aim_centre_ = Vec3::Zero();
  Scalar gimbal_ = 0;
  Scalar pan_ = std::numeric_limits<Scalar>::quiet_NaN();
};

}  // namespace act::cinematographer
