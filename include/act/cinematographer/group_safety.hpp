// act/cinematographer/group_safety.hpp: the safety of several subjects for the group loop.
//
// SEAM (issue 14 item 3 is the `safety` branch's: the 2 m sphere around every subject in the
// Replanner's certificate, SafetyGuard and EscapePlanner, with a fixed-capacity N-subject API
// in act/planning). Until that lands the group loop (group.hpp) builds on today's
// one-subject planning API, in this header only:
//  * certificate: the Replanner certifies its segment against one subject (the one nearest
//    the drone); every other known subject is then checked with the same certified test,
//    planning::check_clearance (Bernstein bound, safety_sphere.hpp) on the same prediction
//    (constant velocity from the plan's start). A segment that fails for any subject is
//    treated as `enters_safety_sphere`;
//  * look-ahead: one SafetyGuard per subject; the plan is checked against each, the subject
//    with the smallest predicted clearance asks its guard's EscapePlanner for an escape, and
//    the escape is taken only when its clearance over *all* subjects beats the plan's by the
//    guard's hysteresis (an escape from one dancer into the other is refused).
// With one subject both reduce exactly to the single-subject loop (look_ahead.hpp).
// noexcept, no allocation.
#pragma once

#include <act/cinematographer/gimbal.hpp>
#include <act/planning/safety_guard.hpp>
#include <act/planning/safety_sphere.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace act::cinematographer {

template <typename Scalar, int MaxSubjects>
class GroupSafety {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Guard = planning::SafetyGuard<Scalar>;

  GroupSafety(const planning::EscapeParams<Scalar>& p, const planning::DynamicLimits<Scalar>& limits, Scalar safety_radius,
              Scalar min_z, int certify_depth)
      : guards_{make_guards(p, limits, safety_radius, min_z, certify_depth, std::make_index_sequence<MaxSubjects>{})},
        radius_(safety_radius),
        depth_(certify_depth) {}

  void reset() noexcept {
    for (auto& g : guards_) g.reset();
  }
  void observe(int i, Scalar t, const Vec3& centre, const Vec3& velocity) noexcept {
    guards_[static_cast<std::size_t>(i)].observe(t, centre, velocity);
  }
  const Guard& guard(int i) const noexcept { return guards_[static_cast<std::size_t>(i)]; }

  /// The certified sphere test of `seg` (starting now) against every subject in `subjects`
  /// but `skip`: true when all keep r_s. `failed` is the first that does not (-1: none).
  template <typename Subjects>
  bool clear_of_others(const planning::MinSnapSegment<Scalar>& seg, const Subjects& subjects, const std::array<bool, MaxSubjects>& known,
                       int count, int skip, int& failed) const noexcept {
    failed = -1;
    for (int i = 0; i < count; ++i) {
      if (i == skip || !known[static_cast<std::size_t>(i)]) continue;
      if (!planning::check_clearance(seg, subjects[static_cast<std::size_t>(i)], radius_, depth_).ok()) {
        failed = i;
        return false;
      }
    }
    return true;
  }

  /// The look-ahead (look_ahead.hpp's contract) over every guarded subject; `guarded` the
  /// number of subjects it checked, `worst` the one with the smallest predicted clearance.
  template <typename Output, typename Status>
  void look_ahead(bool enabled, int count, planning::GuardResult<Scalar>& result, Scalar t, Scalar frame_dt,
                  const planning::DroneState<Scalar>& drone, Status escape, Scalar min_pitch, Scalar max_pitch, Scalar& gimbal,
                  Scalar& pan, Output& out, int& worst) noexcept {
    worst = -1;
    if (enabled) {
      const planning::MinSnapSegment<Scalar>* next = out.has_segment() ? &out.segment : nullptr;
      // The plan against each subject; the worst decides.
      Scalar worst_clear = std::numeric_limits<Scalar>::infinity();
      planning::GuardResult<Scalar>& r = result;
      r = planning::GuardResult<Scalar>{};
      for (int i = 0; i < count; ++i) {
        planning::GuardResult<Scalar>& ri = scratch_;
        guards_[static_cast<std::size_t>(i)].check(t, drone, next, ri);
        if (ri.verdict == planning::GuardVerdict::no_subject) continue;
        plan_clear_[static_cast<std::size_t>(i)] = ri.clearance;
        if (worst < 0 || ri.clearance.minimum < worst_clear) {
          worst = i;
          worst_clear = ri.clearance.minimum;
          r = ri;
        }
      }
      if (worst >= 0 && r.verdict == planning::GuardVerdict::escape && count > 1) {
        // Take the escape only if it is better over every subject, not only the worst one.
        planning::ClearanceForecast<Scalar> esc_all = r.escape.clearance, plan_all = r.clearance;
        const planning::EscapeParams<Scalar>& ep = guards_[static_cast<std::size_t>(worst)].params();
        for (int i = 0; i < count; ++i) {
          if (i == worst) continue;
          planning::SubjectPrediction<Scalar> s;
          if (!guards_[static_cast<std::size_t>(i)].predict(t, s)) continue;
          const auto e = planning::predicted_clearance(r.escape.segment, Scalar(0), s, ep.horizon, ep.samples);
          if (e.minimum < esc_all.minimum) esc_all = e;
          const auto& pc = plan_clear_[static_cast<std::size_t>(i)];
          if (pc.minimum < plan_all.minimum) plan_all = pc;
        }
        if (!esc_all.better_than(plan_all, ep.hysteresis)) r.verdict = planning::GuardVerdict::no_better_escape;
      }
      out.guard = r.verdict;
      out.predicted_clearance = r.clearance.minimum;
      out.escape_status = r.escape_status;
      if (r.verdict == planning::GuardVerdict::escape) {
        out.status = escape;
        out.segment = r.escape.segment;
        out.target = r.escape.target;
        out.retries = 0;
        planning::SubjectPrediction<Scalar> nxt;
        if (aim_ != nullptr) {
          aim_gimbal<Scalar>(out.segment.position(frame_dt), *aim_, min_pitch, max_pitch, gimbal, pan);
        } else if (guards_[static_cast<std::size_t>(worst)].predict(t + frame_dt, nxt)) {
          aim_gimbal<Scalar>(out.segment.position(frame_dt), nxt.position, min_pitch, max_pitch, gimbal, pan);
        }
        out.gimbal_pitch = gimbal;
        if (std::isfinite(pan)) out.gimbal_yaw = pan;
      }
    }
    if (out.has_segment())
      for (auto& g : guards_) g.commit(t, out.segment);
  }

  /// Where an escape re-aims the gimbal (the group centre); nullptr: the worst subject (as look_ahead.hpp).
  void set_aim(const Vec3* centre) noexcept { aim_ = centre; }

 private:
  template <std::size_t... I>
  static std::array<Guard, MaxSubjects> make_guards(const planning::EscapeParams<Scalar>& p, const planning::DynamicLimits<Scalar>& l,
                                                    Scalar r, Scalar z, int d, std::index_sequence<I...>) {
    return {{((void)I, Guard(p, l, r, z, d))...}};
  }

  std::array<Guard, MaxSubjects> guards_;
  std::array<planning::ClearanceForecast<Scalar>, MaxSubjects> plan_clear_{};
  planning::GuardResult<Scalar> scratch_{};
  Scalar radius_;
  int depth_;
  const Vec3* aim_ = nullptr;
};

}  // namespace act::cinematographer
