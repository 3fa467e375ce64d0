// act/cinematographer/planning_mode.hpp: act's camera-planning mode beyond the paper
// ("reachable": plan to a view the drone can actually reach), next to the paper's.
//
// The paper (Sec. IV) re-plans every frame to the best view of the pose predicted one frame
// ahead, with the Eq. 6 gate and the side of the view axis decided frame by frame, and gives
// up on a segment that stays infeasible after five 1.2x stretches; act then retreats to the
// current bearing. On the CMU clips most segments are stretched and many are rejected
// (`infeasible_after_retries`, mostly on speed: the C^3 start carries the acceleration of the
// last segment), and a retreat anchors the drone at a bearing it wanted to leave. The
// reachable mode changes what the loop aims at and how far each segment goes, never what is
// certified: every segment goes through the same certified limits and safety sphere, and the
// look-ahead escape runs after it. Its ideas, each a switch of ReachableParams (measured one
// by one over five start bearings, docs/results.md "Planning modes"; default = on):
//   arrival    (on)  aim at the subject centre extrapolated at the model's velocity over the
//                    segment's estimated duration T0 beyond the one frame the view already
//                    predicts, at most `arrival_horizon` = 0.3 s (the constant-velocity
//                    prediction is not trusted further).
//   hysteresis (on)  the Eq. 6 gate with hysteresis: a hold starts when epsilon < the paper's
//                    threshold and ends only when epsilon > `gate_release` = 2.5.
//   elevation  (on)  a retreat keeps the current azimuth but turns its elevation toward the
//                    view's, by at most `elevation_step` = 12 deg per retreat (backing away from
//                    a walker otherwise climbs with every retreat; all the way, it descends jerkily).
//   step       (on)  a view out of reach (its segment failed on the limits, not the sphere): a
//                    segment to the direction turned from the current one toward the view by
//                    at most `step_angle` = 30 deg, instead of the retreat to the current bearing.
//   carrot     (on)  once the segment to the view is certified, fly instead the one to the
//                    point max(`carrot_distance` = 2 m, braking distance) along the way, if it
//                    is certified too: a rest-to-rest segment to a far view is stretched to
//                    seconds (its speed peaks at 2.19 L / T) and, re-planned every frame, gets
//                    the drone going slowly.
//   near rule        within r_s + escape.margin + `near_margin` (1 m) of the subject, step and
//                    carrot give way to the paper's retreat and segment.
//   sign       (off) the side of +-e3 by the time to reach it (the candidate nearer where the
//                    drone would stop braking), with a hysteresis for the last side.
//   minimal_time (off) after failed stretches, the smallest certified T >= T0
//                    (planning::MinimalTimeSearch).
//   commit     (off) keep the committed view unless a far new one was the better one over
//                    the recent frames (window_tau).
//   window     (off) aim at the principal axis of the recent best-view axes.
// The sphere is kept by the certificates and the look-ahead guard as in the paper mode, not by
// this file: several of the combinations measured came within 1.6-1.9 m on single starts
// (docs/results.md lists them); the default kept >= 2.01 m on every one of its 125 flights (25 clips x 5 starts).
// Per frame: noexcept, no allocation (fixed-size state: a 64-sample ring of view axes).
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/minimal_time.hpp>
#include <act/planning/replanner.hpp>
#include <act/viewpoint/viewpoint_selector.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <array>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace act::cinematographer {

/// Which camera planning the loop runs.
enum class PlanningMode : std::uint8_t {
  paper,      ///< the paper's Sec. IV (one-frame prediction, per-frame gate and side, 1.2x stretches)
  reachable,  ///< act's: the view the drone can reach (ReachableParams)
};

constexpr std::string_view to_string(PlanningMode m) noexcept { return m == PlanningMode::paper ? "paper" : "reachable"; }

/// How the segment handed over was timed (CinematographerOutput::timing).
enum class SegmentTiming : std::uint8_t {
  paper_stretch,  ///< T0, then 1.2x stretches (Sec. IV.B)
  minimal_time,   ///< the stretches failed; the smallest certified T >= T0 (reachable mode)
};

constexpr std::string_view to_string(SegmentTiming t) noexcept {
  return t == SegmentTiming::paper_stretch ? "paper_stretch" : "minimal_time";
}

/// The reachable mode's switches and constants (each idea can be turned off on its own).
template <typename Scalar = double>
struct ReachableParams {
  // Defaults: only what measured a gain on both sets (docs/results.md, "Planning modes").
  bool arrival = true;               ///< aim at the centre predicted at the segment's arrival
  Scalar arrival_horizon = Scalar(0.3);  ///< s, longest extrapolation of the centre (> 0)
  bool sign = false;                 ///< side of the view axis by the time to reach it
  Scalar sign_hysteresis = Scalar(0.5);  ///< m: the other side must be this much nearer to switch (>= 0)
  bool hysteresis = true;            ///< Eq. 6 gate with hysteresis
  Scalar gate_release = Scalar(2.5);          ///< epsilon above which a hold ends (>= viewpoint.epsilon_threshold)
  bool minimal_time = false;         ///< minimal certified T >= T0 when the stretches fail
  bool minimal_time_below_t0 = false;  ///< let that search start below T0 (at |dp| / vmax)
  bool elevation = true;             ///< a retreat turns its elevation toward the view's
  Scalar elevation_step = Scalar(0.2094395102393195);  ///< rad (12 deg), largest change of that elevation per retreat (> 0; >= pi: all the way)
  bool carrot = true;                ///< plan to a point at most carrot_distance (or the braking distance) along the way
  Scalar carrot_distance = 2;        ///< m (> 0)
  bool step = true;                  ///< a view out of reach (stretches failed): a step toward it, not a retreat
  Scalar step_angle = Scalar(0.5);   ///< rad, largest turn around the subject of that step (> 0)
  bool commit = false;               ///< keep the committed view unless a new one has been the better one recently
  Scalar commit_follow = Scalar(0.35);   ///< rad: a view within this of the committed one is followed at once
  Scalar commit_margin = Scalar(0.1);    ///< share of the recent frames by which the new view must win (>= 0)
  /// m over r_s + escape.margin: nearer the subject than this the mode's step and carrot give
  /// way to the paper's retreat and segment (backing away first). 0 disables the rule.
  Scalar near_margin = 1;
  bool window = false;               ///< aim at the consensus axis of the recent best views
  Scalar window_tau = 1;             ///< s, time constant of the window's exponential weights (> 0)

  void validate() const {
    if (!(arrival_horizon > 0) || !std::isfinite(arrival_horizon))
      throw InvalidParameter("reachable.arrival_horizon", "must be finite and > 0");
    if (!(sign_hysteresis >= 0) || !std::isfinite(sign_hysteresis))
      throw InvalidParameter("reachable.sign_hysteresis", "must be finite and >= 0");
    if (!(carrot_distance > 0) || !std::isfinite(carrot_distance))
      throw InvalidParameter("reachable.carrot_distance", "must be finite and > 0");
    if (!(step_angle > 0) || !(step_angle <= Scalar(3.2))) throw InvalidParameter("reachable.step_angle", "must be in (0, pi]");
    if (!(commit_follow > 0) || !(commit_follow < Scalar(1.58)))
      throw InvalidParameter("reachable.commit_follow", "must be in (0, pi/2)");
    if (!(commit_margin >= 0) || !(commit_margin < 1)) throw InvalidParameter("reachable.commit_margin", "must be in [0, 1)");
    if (!(elevation_step > 0) || !std::isfinite(elevation_step))
      throw InvalidParameter("reachable.elevation_step", "must be finite and > 0");
    if (!(near_margin >= 0) || !std::isfinite(near_margin)) throw InvalidParameter("reachable.near_margin", "must be finite and >= 0");
    if (!(window_tau > 0) || !std::isfinite(window_tau)) throw InvalidParameter("reachable.window_tau", "must be finite and > 0");
    if (!(gate_release >= 1) || !std::isfinite(gate_release))
      throw InvalidParameter("reachable.gate_release", "must be finite and >= 1");
  }
};

/// The reachable mode's per-frame state and rules; owned by the Cinematographer.
template <typename Scalar = double>
class ReachableView {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  static constexpr int kWindow = 64;  ///< best views remembered (2.6 s at 25 Hz)

  void reset() noexcept {
    count_ = 0;
    head_ = 0;
    have_commit_ = false;
    holding_ = false;
    have_last_ = false;
    last_dir_ = Vec3::UnitX();
  }

  /// The selector's view (its gate disabled when `hysteresis` is on) made the target: the
  /// hysteresis gate, then the side of the axis by the time to reach it. Rewrites direction,
  /// position, yaw, gimbal pitch, the limit flags, `held` and `status` of `vp`.
  void shape(Scalar t, viewpoint::Viewpoint<Scalar>& vp, const planning::DroneState<Scalar>& drone,
             const viewpoint::ViewpointParams<Scalar>& vpp, const ReachableParams<Scalar>& rp,
             Scalar max_acceleration) noexcept {
    const bool fresh = vp.status == viewpoint::ViewpointStatus::ok || vp.status == viewpoint::ViewpointStatus::clamped_pitch ||
                       vp.status == viewpoint::ViewpointStatus::clamped_height;
    if (!fresh && vp.status != viewpoint::ViewpointStatus::gated_ambiguous) {  // degenerate / invalid: the selector held
      remember(vp);
      return;
    }
    const Vec3 c = vp.subject_centre;
    const Vec3 off = drone.position - c;
    const Scalar fb_az = off.head(2).norm() > Scalar(1e-9) ? std::atan2(off.y(), off.x()) : std::atan2(last_dir_.y(), last_dir_.x());
    Vec3 dir = vp.best_view;  // e3, signed toward the current camera by the selector
    if (rp.window && vp.epsilon >= vpp.epsilon_threshold) push(t, dir);
    if (rp.commit && fresh) push(t, dir);
    if (rp.commit && have_commit_ && fresh) {
      if (dir.dot(commit_) < 0) dir = -dir;  // the side of the committed view
      if (dir.dot(commit_) < std::cos(rp.commit_follow)) {
        const Scalar c30 = std::cos(frames::pi<Scalar>() / 6);
        if (!(share(t, dir, c30, rp.window_tau) > share(t, commit_, c30, rp.window_tau) + rp.commit_margin)) dir = commit_;
      }
    }
    if (rp.window && count_ > 0) {
      const Vec3 a = consensus(t, rp.window_tau);
      dir = a.dot(dir) >= 0 ? a : Vec3(-a);
    }
    bool held = vp.status == viewpoint::ViewpointStatus::gated_ambiguous;  // the selector's own gate (hysteresis off)
    if (rp.hysteresis) {
      const Scalar threshold = holding_ ? rp.gate_release : vpp.epsilon_threshold;
      held = vp.epsilon < threshold;
      holding_ = held;
    }
    if (rp.commit && !held) {
      commit_ = dir;
      have_commit_ = true;
    }
    if (held) {
      dir = have_last_ ? last_dir_ : vp.direction;
    } else if (rp.sign) {
      // Where the drone would stop braking at the acceleration limit: its momentum counts.
      const Scalar s = drone.velocity.norm();
      const Vec3 stop = drone.position + drone.velocity * (s / (2 * max_acceleration));
      bool pc = false, hc = false;
      const Vec3 dp = viewpoint::detail::limit_direction<Scalar>(dir, c, vp.radius, fb_az, vpp, pc, hc);
      const Vec3 dm = viewpoint::detail::limit_direction<Scalar>(Vec3(-dir), c, vp.radius, fb_az, vpp, pc, hc);
      Scalar cost_p = (c + vp.radius * dp - stop).norm(), cost_m = (c + vp.radius * dm - stop).norm();
      if (have_last_) (dp.dot(last_dir_) >= dm.dot(last_dir_) ? cost_p : cost_m) -= rp.sign_hysteresis;
      if (cost_m < cost_p) dir = -dir;
    }
    bool pc = false, hc = false;
    vp.direction = viewpoint::detail::limit_direction<Scalar>(dir, c, vp.radius, fb_az, vpp, pc, hc);
    vp.pitch_clamped = pc;
    vp.height_clamped = hc;
    vp.position = c + vp.radius * vp.direction;
    frames::yaw_pitch_from_direction<Scalar>(-vp.direction, vp.yaw, vp.gimbal_pitch);
    vp.held = held;
    vp.status = held ? viewpoint::ViewpointStatus::gated_ambiguous
                : hc ? viewpoint::ViewpointStatus::clamped_height
                : pc ? viewpoint::ViewpointStatus::clamped_pitch
                     : viewpoint::ViewpointStatus::ok;
    remember(vp);
  }

  /// The lead of the arrival prediction: the centre's displacement at velocity `v` over the
  /// segment's estimated duration T0 beyond the one frame the view already predicts.
  static Vec3 lead(const Vec3& v, Scalar T0, Scalar frame, const ReachableParams<Scalar>& rp) noexcept {
    if (!rp.arrival) return Vec3::Zero();
    const Scalar h = std::clamp(T0 - frame, Scalar(0), rp.arrival_horizon);
    return v * h;
  }

  /// The carrot: the point at most max(carrot_distance, braking distance) from the drone on
  /// the line to `target` (the target itself when nearer). A rest-to-rest segment to a far
  /// target is stretched to seconds (its speed peaks at 2.19 L / T) and, re-planned every
  /// frame, ramps the drone up slowly; a segment to a nearer point gets going at once, and the
  /// point moves on with the drone, so it cruises until the braking distance reaches the target.
  static Vec3 carrot(const Vec3& target, const planning::DroneState<Scalar>& drone, Scalar max_acceleration,
                     const ReachableParams<Scalar>& rp) noexcept {
    if (!rp.carrot) return target;
    const Vec3 d = target - drone.position;
    const Scalar L = d.norm();
    const Scalar s = drone.velocity.norm();
    const Scalar reach = std::max(rp.carrot_distance, s * s / max_acceleration);
    return L > reach ? Vec3(drone.position + d * (reach / L)) : target;
  }

  /// The retreat's direction: the current azimuth from the centre, at the view's elevation
  /// (`elevation`) or the current one (the paper's retreat), within the limits.
  static Vec3 retreat_direction(const Vec3& off, const Vec3& view_dir, const Vec3& centre, Scalar radius,
                                const viewpoint::ViewpointParams<Scalar>& vpp, const ReachableParams<Scalar>& rp,
                                bool out_of_reach) noexcept {
    const Scalar az = std::atan2(off.y(), off.x());
    Vec3 d = off.normalized();
    if (rp.step && out_of_reach) {
      // Turn from the current direction toward the view by at most step_angle (on the great circle).
      const Scalar ang = std::acos(std::clamp(d.dot(view_dir), Scalar(-1), Scalar(1)));
      if (ang > Scalar(1e-6)) {
        const Scalar f = std::min(Scalar(1), rp.step_angle / ang);
        const Vec3 perp = view_dir - d * d.dot(view_dir);
        if (perp.norm() > Scalar(1e-9)) d = std::cos(f * ang) * d + std::sin(f * ang) * perp.normalized();
      }
      bool pc = false, hc = false;
      return viewpoint::detail::limit_direction<Scalar>(d, centre, radius, az, vpp, pc, hc);
    }
    if (rp.elevation) {
      const Scalar el_now = std::atan2(d.z(), d.head(2).norm());
      const Scalar el = el_now + std::clamp(std::atan2(view_dir.z(), view_dir.head(2).norm()) - el_now, -rp.elevation_step,
                                            rp.elevation_step);
      d = frames::direction_from_yaw_pitch(az, el);
    }
    bool pc = false, hc = false;
    return viewpoint::detail::limit_direction<Scalar>(d, centre, radius, az, vpp, pc, hc);
  }

  /// The paper's policy, then (minimal_time) the smallest certified-feasible-and-safe
  /// T >= T0 when the stretches fail. `timing` says which gave the segment.
  static planning::PlanStatus plan(const planning::Replanner<Scalar>& planner, const planning::ReplanInput<Scalar>& in,
                                   const ReachableParams<Scalar>& rp, planning::ReplanOutput<Scalar>& out,
                                   SegmentTiming& timing) noexcept {
    timing = SegmentTiming::paper_stretch;
    const planning::PlanStatus s = planner.update(in, out);
    if (!rp.minimal_time || s != planning::PlanStatus::infeasible_after_retries) return s;
    const auto& pp = planner.params();
    const planning::MinSnapFamily<Scalar> fam(in.start, in.target_position, in.target_yaw, planning::EndCondition::rest);
    planning::MinimalTimeParams<Scalar> o = planner.search_params(in, out.initial_duration, true);
    if (!rp.minimal_time_below_t0) o.min_duration = std::max(o.min_duration, out.initial_duration);
    if (!(o.max_duration > o.min_duration)) return s;
    const planning::MinimalTimeSearch<Scalar> search(fam, pp.limits, &in.subject, pp.safety_radius);
    const planning::MinimalTimeResult<Scalar> r = search.run(o);
    out.checks += r.intervals;
    if (!r.found) return s;
    out.segment = fam.at(r.duration);
    timing = SegmentTiming::minimal_time;
    return planning::PlanStatus::ok;
  }

 private:
  void push(Scalar t, const Vec3& axis) noexcept {
    times_[static_cast<std::size_t>(head_)] = t;
    axes_[static_cast<std::size_t>(head_)] = axis;
    head_ = (head_ + 1) % kWindow;
    count_ = std::min(count_ + 1, kWindow);
  }

  /// The weighted share (w_i = exp(-(t - t_i) / tau)) of the remembered best-view axes
  /// within acos(cos_max) of the unsigned axis `a`: how often `a` was a good view lately.
  Scalar share(Scalar t, const Vec3& a, Scalar cos_max, Scalar tau) const noexcept {
    Scalar in = 0, all = 0;
    for (int i = 0; i < count_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Scalar w = std::exp(-(t - times_[k]) / tau);
      all += w;
      if (std::abs(axes_[k].dot(a)) >= cos_max) in += w;
    }
    return all > 0 ? in / all : Scalar(0);
  }

  /// The principal axis of sum w_i a_i a_i^T over the window, w_i = exp(-(t - t_i) / tau):
  /// the sign-free mean of the recent best-view axes (the majority one when they alternate).
  Vec3 consensus(Scalar t, Scalar tau) const noexcept {
    Eigen::Matrix<Scalar, 3, 3> M = Eigen::Matrix<Scalar, 3, 3>::Zero();
    for (int i = 0; i < count_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Scalar w = std::exp(-(t - times_[k]) / tau);
      M.noalias() += w * axes_[k] * axes_[k].transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 3, 3>> es;
    es.computeDirect(M);
    Vec3 a = es.eigenvectors().col(2);
    return a.allFinite() && a.norm() > Scalar(0.5) ? Vec3(a.normalized()) : last_dir_;
  }

  void remember(const viewpoint::Viewpoint<Scalar>& vp) noexcept {
    last_dir_ = vp.direction;
    have_last_ = true;
  }

  std::array<Scalar, kWindow> times_{};
  std::array<Vec3, kWindow> axes_{};
  int count_ = 0, head_ = 0;
  bool holding_ = false;
  bool have_last_ = false;
  bool have_commit_ = false;
  Vec3 commit_ = Vec3::UnitX();  ///< the committed view axis (signed, before the limits)
  Vec3 last_dir_ = Vec3::UnitX();
};

}  // namespace act::cinematographer
