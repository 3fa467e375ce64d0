// act/planning/replanner.hpp: the per-frame re-plan of Sec. IV.B, with certified checks.
//
// Every frame: from the current state (fixed up to jerk) to the next viewpoint, one
// min-snap segment (closed_form.hpp) whose speed, acceleration and yaw rate are certified
// within the limits (feasibility.hpp) and which certifiably stays r_s from the subject's
// predicted motion (safety_sphere.hpp), and from every other known person's (ReplanInput::others,
// subjects.hpp: each its own r_s sphere around its own predicted motion). Ruckig-like interface: parameters validated once
// (throws act::InvalidParameter), then update(input, output) -> PlanStatus, noexcept,
// no allocation.
//
// Timing policies:
//   paper_stretch  T0 from the trapezoidal profile (trapezoidal_time.hpp), then T *= 1.2
//                  while speed or acceleration (or yaw rate) is exceeded, at most five
//                  stretches; then the safety sphere; failing either, the paper "does not
//                  move the camera".
//   minimal_time   the smallest certified-feasible-and-safe T in [min_duration,
//                  max_duration] (minimal_time.hpp), or no_feasible_time.
// "Do not move" is not a state a flying drone can take: with velocity v0 != 0 it keeps
// flying the segment it committed to earlier (this is what has_segment == false means
// for the caller). With the default rest end condition that segment ends hovering at a
// point that was certified when it was planned, so the paper's answer is physically real;
// the fallbacks below replace it with a fresh segment certified against the *current*
// subject prediction:
//   natural_end    re-solve with free end derivatives (the paper's literal Eq. 9-11);
//   brake          the min-snap stop with free end position (EndCondition::brake) at its
//                  minimal certified T: the drone stops within limits, outside the sphere;
//   natural_then_brake  both, in that order.
#pragma once

#include <act/core/error.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/minimal_time.hpp>
#include <act/planning/safety_sphere.hpp>
#include <act/planning/trapezoidal_time.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace act::planning {

enum class TimingPolicy : unsigned char { paper_stretch, minimal_time };
enum class Fallback : unsigned char { none, natural_end, brake, natural_then_brake };
/// shared: yaw moves over the segment's T with x, y, z (the paper's one segment in x, y, z,
/// yaw). own: yaw takes its own trapezoidal time T_yaw (stretched with T, never longer) and
/// then holds, so the heading is not dragged out by a long position segment: a camera fixed
/// to the body (the stereo rig) keeps facing the subject. Paper policy, rest end only.
enum class YawTiming : unsigned char { shared, own };

/// Result of Replanner::update. The ok_* values carry a new segment; the others do not.
enum class PlanStatus : unsigned char {
  ok,                        ///< feasible and safe at the first duration tried (or the minimal one)
  ok_after_stretch,          ///< paper policy: feasible after `retries` 1.2x stretches
  ok_fallback_natural_end,   ///< primary failed; free-end segment to the target instead
  ok_fallback_brake,         ///< primary failed; braking segment (target not reached)
  infeasible_after_retries,  ///< paper policy: limits still exceeded after max_stretches
  enters_safety_sphere,      ///< the feasible segment comes within r_s of the predicted subject
  below_floor,               ///< the feasible, safe segment dips under ReplanParams::min_z (act's; off by default)
  no_feasible_time,          ///< minimal_time: no certified-feasible, safe T in the horizon
  start_exceeds_limits,      ///< the current velocity/acceleration/yaw rate is above a limit
  start_inside_sphere,       ///< the drone is already within r_s of the subject (or of one of the others)
  invalid_input,             ///< a NaN/inf in the input
};

constexpr std::string_view to_string(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::ok: return "ok";
    case PlanStatus::ok_after_stretch: return "ok_after_stretch";
    case PlanStatus::ok_fallback_natural_end: return "ok_fallback_natural_end";
    case PlanStatus::ok_fallback_brake: return "ok_fallback_brake";
    case PlanStatus::infeasible_after_retries: return "infeasible_after_retries";
    case PlanStatus::enters_safety_sphere: return "enters_safety_sphere";
    case PlanStatus::below_floor: return "below_floor";
    case PlanStatus::no_feasible_time: return "no_feasible_time";
    case PlanStatus::start_exceeds_limits: return "start_exceeds_limits";
    case PlanStatus::start_inside_sphere: return "start_inside_sphere";
    case PlanStatus::invalid_input: return "invalid_input";
  }
  return "?";
}
constexpr std::string_view to_string(YawTiming y) noexcept { return y == YawTiming::shared ? "shared" : "own"; }
constexpr std::string_view to_string(TimingPolicy p) noexcept {
  return p == TimingPolicy::paper_stretch ? "paper_stretch" : "minimal_time";
}
constexpr std::string_view to_string(Fallback f) noexcept {
  switch (f) {
    case Fallback::none: return "none";
    case Fallback::natural_end: return "natural_end";
    case Fallback::brake: return "brake";
    case Fallback::natural_then_brake: return "natural_then_brake";
  }
  return "?";
}
/// True when the status carries a new segment.
inline bool has_segment(PlanStatus s) noexcept {
  return s == PlanStatus::ok || s == PlanStatus::ok_after_stretch || s == PlanStatus::ok_fallback_natural_end ||
         s == PlanStatus::ok_fallback_brake;
}

template <typename S>
struct ReplanParams {
  DynamicLimits<S> limits{};          ///< paper: 1.5 m/s, 2.5 m/s^2 (+ yaw, act's addition)
  S safety_radius = S(2);             ///< r_s, m
  EndCondition end = EndCondition::rest;
  TimingPolicy timing = TimingPolicy::paper_stretch;
  YawTiming yaw_timing = YawTiming::shared;  ///< shared = the paper
  Fallback fallback = Fallback::none;  ///< none = the paper
  S stretch_factor = S(1.2);
  int max_stretches = 5;
  S min_duration = S(0.04);   ///< s, shortest segment (one frame at 25 Hz)
  S max_duration = S(10);     ///< s, horizon of the minimal-time search (at least horizon_factor T0)
  S horizon_factor = S(4);    ///< > 1.2^5 = 2.49: the horizon covers every T the paper policy tries
  S time_resolution = S(1e-3);///< s, of the minimal-time search
  int certify_depth = 20;     ///< Bernstein subdivision depth of the certificates
  /// m, W: the lowest z a segment may reach, certified like the limits (act's addition; -inf,
  /// the default: no floor, the paper). A segment from a moving start overshoots its target:
  /// re-planned every frame toward viewpoints at the minimum height, act_onboard's drone dipped
  /// 0.2-0.3 m under it, into its own geofence (the session refused those segments) and under
  /// the escapes' floor. From a start below min_z the floor is the start's height (the segment
  /// may not go lower than where it is).
  S min_z = -std::numeric_limits<S>::infinity();

  /// Throws act::InvalidParameter naming the first bad field.
  void validate() const {
    auto positive = [](S v) { return v > S(0); };  // +inf allowed (bound disabled), NaN rejected
    if (!positive(limits.max_speed)) throw InvalidParameter("limits.max_speed", "must be > 0");
    if (!positive(limits.max_acceleration)) throw InvalidParameter("limits.max_acceleration", "must be > 0");
    if (!positive(limits.max_yaw_rate)) throw InvalidParameter("limits.max_yaw_rate", "must be > 0");
    if (!positive(limits.max_yaw_acceleration)) throw InvalidParameter("limits.max_yaw_acceleration", "must be > 0");
    if (!(safety_radius >= S(0)) || !std::isfinite(safety_radius))
      throw InvalidParameter("safety_radius", "must be finite and >= 0");
    if (end == EndCondition::brake) throw InvalidParameter("end", "brake is a fallback, not an end condition");
    if (yaw_timing == YawTiming::own && (timing != TimingPolicy::paper_stretch || end != EndCondition::rest))
      throw InvalidParameter("yaw_timing", "own yaw timing needs the paper_stretch policy and the rest end condition");
    if (!(stretch_factor > S(1)) || !std::isfinite(stretch_factor))
      throw InvalidParameter("stretch_factor", "must be finite and > 1");
    if (max_stretches < 0 || max_stretches > 100) throw InvalidParameter("max_stretches", "must be in [0, 100]");
    if (!(min_duration > S(0)) || !std::isfinite(min_duration))
      throw InvalidParameter("min_duration", "must be finite and > 0");
    if (!(max_duration > min_duration) || !std::isfinite(max_duration))
      throw InvalidParameter("max_duration", "must be finite and > min_duration");
    if (!(horizon_factor >= S(1)) || !std::isfinite(horizon_factor))
      throw InvalidParameter("horizon_factor", "must be finite and >= 1");
    if (!(time_resolution > S(0))) throw InvalidParameter("time_resolution", "must be > 0");
    if (certify_depth < 1 || certify_depth > 30) throw InvalidParameter("certify_depth", "must be in [1, 30]");
    if (std::isnan(min_z) || min_z == std::numeric_limits<S>::infinity())
      throw InvalidParameter("min_z", "must be finite or -inf (no floor)");
  }
};

template <typename S>
struct ReplanInput {
  DroneState<S> start;                   ///< state of the trajectory being flown, now
  Vec3<S> target_position = Vec3<S>::Zero();  ///< next viewpoint, m, W
  S target_yaw = S(0);                   ///< rad, ENU; reached along the shortest angle
  SubjectPrediction<S> subject;          ///< predicted subject centre over the segment
  /// Other people to keep r_s from (each its own predicted motion, same time origin), e.g.
  /// the filmed dancer's partner. Empty (the default): the paper's single subject, the same
  /// computation as before they existed.
  SubjectSet<S, kMaxSubjects - 1> others;
  /// The filmed subject first, then the others: what the certificates check against.
  SubjectSet<S> subjects() const noexcept { return gather_subjects(subject, others); }
};

template <typename S>
struct ReplanOutput {
  PlanStatus status = PlanStatus::invalid_input;
  PlanStatus primary_status = PlanStatus::invalid_input;  ///< what the timing policy alone answered
  MinSnapSegment<S> segment;             ///< valid when has_segment(status)
  EndCondition end = EndCondition::rest; ///< end condition of `segment`
  int retries = 0;                       ///< paper policy: stretches applied
  int checks = 0;                        ///< certified segment checks (or search intervals) used
  Violation violation = Violation::none; ///< the limit that made the primary policy fail
  bool undecided = false;                ///< that violation was "could not prove", not a witness
  S violation_time = S(0);               ///< s into the rejected segment
  int violation_subject = 0;             ///< clearance: whose sphere (0 the filmed subject, 1 + i others[i])
  S initial_duration = S(0);             ///< T0 from the trapezoidal profile
  int unresolved = 0;                    ///< minimal_time: undecided leaves (a feasible T < the answer may hide there)
};

template <typename S>
class Replanner {
 public:
  explicit Replanner(const ReplanParams<S>& p = {}) : p_(p) { p_.validate(); }
  const ReplanParams<S>& params() const noexcept { return p_; }

  /// T0 of Sec. IV.B: trapezoidal profile over the straight-line length (and over the
  /// shortest yaw angle), never below min_duration.
  /// The yaw's share of T0: trapezoidal time of the shortest yaw angle, >= min_duration.
  S yaw_duration(const ReplanInput<S>& in) const noexcept {
    const S dyaw = std::abs(frames::wrap_angle(in.target_yaw - in.start.yaw));
    return std::max(trapezoidal_time(dyaw, p_.limits.max_yaw_rate, p_.limits.max_yaw_acceleration), p_.min_duration);
  }

  S initial_duration(const ReplanInput<S>& in) const noexcept {
    const S d = (in.target_position - in.start.position).norm();
    const S dyaw = std::abs(frames::wrap_angle(in.target_yaw - in.start.yaw));
    const S T = std::max(trapezoidal_time(d, p_.limits.max_speed, p_.limits.max_acceleration),
                         trapezoidal_time(dyaw, p_.limits.max_yaw_rate, p_.limits.max_yaw_acceleration));
    return std::max(T, p_.min_duration);
  }

  PlanStatus update(const ReplanInput<S>& in, ReplanOutput<S>& out) const noexcept {
    if (!start_checks(in, out)) return out.status;
    const PlanStatus primary = plan_to_target(in, p_.end, out);
    out.primary_status = primary;
    if (has_segment(primary) || p_.fallback == Fallback::none) return out.status = primary;
    return fallbacks(in, primary, out);
  }

  /// Only the fallbacks of this planner's `fallback` setting, for a caller that already ran
  /// the primary policy (e.g. a Replanner with Fallback::none on the same input) and got
  /// `primary` (not a segment): returns ok_fallback_* with the segment, or `primary`.
  /// Saves re-running the primary policy (which may be a minimal-time search).
  PlanStatus update_fallback(const ReplanInput<S>& in, PlanStatus primary, ReplanOutput<S>& out) const noexcept {
    if (!start_checks(in, out)) return out.status;
    out.primary_status = primary;
    if (has_segment(primary) || p_.fallback == Fallback::none) return out.status = primary;
    return fallbacks(in, primary, out);
  }

 private:
  /// Input, start-limit and start-in-sphere checks; false (with out.status set) if one fails.
  bool start_checks(const ReplanInput<S>& in, ReplanOutput<S>& out) const noexcept {
    out = ReplanOutput<S>{};
    if (!in.start.all_finite() || !in.target_position.allFinite() || !std::isfinite(in.target_yaw) ||
        !in.subject.all_finite() || !in.others.all_finite()) {
      finish(out, PlanStatus::invalid_input);
      return false;
    }
    const Violation sv = start_violation(in.start, p_.limits);
    if (sv != Violation::none) {
      out.violation = sv;
      finish(out, PlanStatus::start_exceeds_limits);
      return false;
    }
    const S inside2 = p_.safety_radius * p_.safety_radius * (S(1) - kRelativeTolerance<S>);
    int inside = (in.start.position - in.subject.position).squaredNorm() < inside2 ? 0 : -1;
    for (int i = 0; i < in.others.size() && inside < 0; ++i)
      if ((in.start.position - in.others[i].position).squaredNorm() < inside2) inside = 1 + i;
    if (inside >= 0) {
      out.violation = Violation::clearance;
      out.violation_subject = inside;
      finish(out, PlanStatus::start_inside_sphere);
      return false;
    }
    out.initial_duration = initial_duration(in);
    return true;
  }

  PlanStatus fallbacks(const ReplanInput<S>& in, PlanStatus primary, ReplanOutput<S>& out) const noexcept {
    if (p_.fallback == Fallback::natural_end || p_.fallback == Fallback::natural_then_brake) {
      ReplanOutput<S> alt;
      alt.initial_duration = out.initial_duration;
      if (p_.end != EndCondition::natural && has_segment(plan_to_target(in, EndCondition::natural, alt))) {
        out.segment = alt.segment;
        out.end = EndCondition::natural;
        out.checks += alt.checks;
        return out.status = PlanStatus::ok_fallback_natural_end;
      }
      out.checks += alt.checks;
    }
    if (p_.fallback == Fallback::brake || p_.fallback == Fallback::natural_then_brake) {
      const MinSnapFamily<S> fam(in.start, in.start.position, in.start.yaw, EndCondition::brake);
      const MinimalTimeResult<S> r = search(fam, in, out.initial_duration, false);
      out.checks += r.intervals;
      if (r.found) {
        const MinSnapSegment<S> seg = fam.at(r.duration);
        if (above_floor(in, seg)) {
          out.segment = seg;
          out.end = EndCondition::brake;
          return out.status = PlanStatus::ok_fallback_brake;
        }
      }
    }
    return out.status = primary;
  }

  static PlanStatus finish(ReplanOutput<S>& out, PlanStatus s) noexcept {
    out.primary_status = s;
    return out.status = s;
  }

  /// Searches [T_lo, T_hi]: no trajectory at all can cover the distance (or the yaw angle)
  /// faster than at the limit, so T_lo = max(min_duration, |dp| / vmax, |dyaw| / max_yaw_rate)
  /// loses nothing; T_hi = max(max_duration, horizon_factor T0).
  MinimalTimeResult<S> search(const MinSnapFamily<S>& fam, const ReplanInput<S>& in, S T0, bool to_target) const noexcept {
    const SubjectSet<S> all = in.subjects();
    const MinimalTimeSearch<S> s(fam, p_.limits, &all, p_.safety_radius);
    return s.run(search_params(in, T0, to_target));
  }

 public:
  /// The range and resolution of the minimal-time search for `in` (T0: initial_duration(in);
  /// to_target false: the brake fallback, whose lower bound is min_duration only).
  MinimalTimeParams<S> search_params(const ReplanInput<S>& in, S T0, bool to_target) const noexcept {
    MinimalTimeParams<S> o;
    o.min_duration = p_.min_duration;
    if (to_target) {
      const S d = (in.target_position - in.start.position).norm();
      const S dyaw = std::abs(frames::wrap_angle(in.target_yaw - in.start.yaw));
      o.min_duration = std::max({p_.min_duration, d / p_.limits.max_speed, dyaw / p_.limits.max_yaw_rate});
    }
    o.max_duration = std::max(p_.max_duration, p_.horizon_factor * T0);
    if (!(o.max_duration > o.min_duration)) o.max_duration = o.min_duration * S(2);
    o.resolution = p_.time_resolution;
    o.certify_depth = p_.certify_depth;
    return o;
  }

 private:

  PlanStatus plan_to_target(const ReplanInput<S>& in, EndCondition end, ReplanOutput<S>& out) const noexcept {
    const MinSnapFamily<S> fam(in.start, in.target_position, in.target_yaw, end);
    out.end = end;
    if (p_.timing == TimingPolicy::minimal_time) {
      const MinimalTimeResult<S> r = search(fam, in, out.initial_duration, true);
      out.checks += r.intervals;
      out.unresolved += r.unresolved;
      if (r.found) {
        const MinSnapSegment<S> seg = fam.at(r.duration);
        if (!above_floor(in, seg)) return PlanStatus::below_floor;  // nothing handed over (as the paper path)
        out.segment = seg;
        return PlanStatus::ok;
      }
      // Name the reason: what the segment at T0 breaks (dynamics first, then clearance).
      const MinSnapSegment<S> seg0 = fam.at(out.initial_duration);
      CheckResult<S> c = check_dynamics(seg0, p_.limits, p_.certify_depth);
      if (c.ok()) c = check_clearance(seg0, in.subjects(), p_.safety_radius, p_.certify_depth);
      if (c.ok()) c.violation = Violation::clearance;  // feasible at T0 only within tolerance: unresolved search
      record(out, c);
      return PlanStatus::no_feasible_time;
    }
    S T = out.initial_duration;
    // Own yaw timing: the yaw's trapezoidal time, stretched with T (T0 covers it, so T_yaw <= T).
    const bool own_yaw = p_.yaw_timing == YawTiming::own && end == EndCondition::rest;
    S T_yaw = own_yaw ? std::min(T, yaw_duration(in)) : T;
    for (int i = 0;; ++i) {
      const MinSnapSegment<S> seg = fam.at(T, T_yaw);
      ++out.checks;
      const CheckResult<S> c = check_dynamics(seg, p_.limits, p_.certify_depth);
      if (c.ok()) {
        ++out.checks;
        const CheckResult<S> s = check_clearance(seg, in.subjects(), p_.safety_radius, p_.certify_depth);
        if (!s.ok()) {
          record(out, s);
          return PlanStatus::enters_safety_sphere;
        }
        if (!above_floor(in, seg)) return PlanStatus::below_floor;  // a longer T dips further
        out.segment = seg;
        out.retries = i;
        return i == 0 ? PlanStatus::ok : PlanStatus::ok_after_stretch;
      }
      if (i >= p_.max_stretches) {
        record(out, c);
        out.retries = i;
        return PlanStatus::infeasible_after_retries;
      }
      T *= p_.stretch_factor;
      T_yaw = own_yaw ? std::min(T, T_yaw * p_.stretch_factor) : T;
    }
  }

  /// z(t) >= min(min_z, start z) over the segment, certified (Bernstein form); true without a floor.
  bool above_floor(const ReplanInput<S>& in, const MinSnapSegment<S>& seg) const noexcept {
    if (!(p_.min_z > -std::numeric_limits<S>::infinity())) return true;
    return certify_above(seg, std::min(p_.min_z, in.start.position.z()), p_.certify_depth);
  }

  static void record(ReplanOutput<S>& out, const CheckResult<S>& c) noexcept {
    out.violation = c.violation;
    out.undecided = c.undecided;
    out.violation_time = c.time;
    out.violation_subject = c.subject;
  }

  ReplanParams<S> p_;
};

}  // namespace act::planning
