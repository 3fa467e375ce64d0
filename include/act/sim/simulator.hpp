// act/sim/simulator.hpp: the MoCap flight simulator (issue 6, the paper's Sec. VI.B set-up).
//
// One clip, one camera system. At every camera frame t_k = k / rate:
//   1. the drone's state at t_k is the state actually flown (the segment of the last
//      re-plan sampled exactly, or the first-order lag model of drone_state.hpp);
//   2. the perception model turns the true pose into the measured one;
//   3. the system decides (its re-plan starts from the flown state of step 1);
//   4. a new segment replaces the old one at t_k; the simulator measures how far its
//      start is from the flown state, up to jerk and yaw jerk (continuity, must be ~0: the
//      planner fixes the start);
//   5. the drone flies until t_{k+1}, sampled `substeps` times, and every sample is
//      checked against the limits and the subject's clearance (the subject between two
//      frames is the linear interpolation of the clip).
// Every system compared starts from the same initial relative pose (InitialPose), and
// the same perception sequence (the model is reset before each run).
//
// A System provides
//   void reset(const DroneState& start, double gimbal_pitch);
//   SystemCommand<Plan> step(double t, const SkeletonFrame<double>& measured, const DroneState& now);
//   limits()  (with max_speed, m/s, and max_acceleration, m/s^2: the limits its plans keep,
//              against which the path samples are counted as violations)
// and PlanTraits<Plan> says how to sample its segment type. Set-up only: the simulator
// allocates its records up front; it is not a per-frame library path.
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>
#include <act/sim/clip_replay.hpp>
#include <act/sim/drone_state.hpp>
#include <act/sim/metrics.hpp>
#include <act/sim/perception_model.hpp>
#include <act/sim/records.hpp>
#include <act/sim/status_code.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace act::sim {

/// How to sample a segment type: specialise with
///   static double duration(const Plan&);
///   static void sample(const Plan&, double tau, DroneState&);  // tau in [0, inf): the
///     segment's own behaviour past its end (e.g. hold) is the plan's business.
template <typename Plan>
struct PlanTraits;

/// What a system hands the simulator at one frame.
template <typename Plan>
struct SystemCommand {
  const Plan* plan = nullptr;  ///< new segment starting now; nullptr: keep flying the current one
  double gimbal_pitch = 0;     ///< rad, up positive, held until the next frame
  double gimbal_yaw = kNaN;    ///< rad, ENU pan of a 3-axis gimbal (used with SimParams::gimbal_pan)
  StatusCode status{};         ///< what the system decided and why (status_code(enum[, reason]))
  int retries = 0;
  Eigen::Vector3d target = Eigen::Vector3d::Constant(kNaN);
};

/// A second subject filmed in the same take (issue 14): its clip, in the same world frame and
/// at the same rate as the subject's, and its own perception model. A system with
///   SystemCommand<Plan> step_pair(double t, const SkeletonFrame<double>& subject,
///                                 const SkeletonFrame<double>& partner, const DroneState&);
/// is handed both measurements; any other system sees the subject only (the partner is then
/// unknown to it, but measured all the same).
struct Partner {
  const ClipReplay* clip = nullptr;
  PerceptionModel* perception = nullptr;
};

/// What a system that tracks identities itself says after a step_pair (judged by the simulator
/// against the truth): the ids its tracker gave this frame to the subject's and the partner's
/// detections (-1: none), and whether its filmed person (target mode) is the subject.
struct IdentityRecord {
  int subject_id = -1, partner_id = -1;
  bool target_is_subject = false;
};

namespace detail {
template <typename System, typename = void>
struct has_step_pair : std::false_type {};
template <typename System>
struct has_step_pair<System, std::void_t<decltype(std::declval<System&>().step_pair(
                                 0.0, std::declval<const SkeletonFrame<double>&>(), std::declval<const SkeletonFrame<double>&>(),
                                 std::declval<const DroneState&>()))>> : std::true_type {};
/// A system that tells the two people apart itself reports, after each step_pair, an
/// IdentityRecord (the tracker's ids of the truth's subject and partner, and its filmed person).
template <typename System, typename = void>
struct has_identity : std::false_type {};
template <typename System>
struct has_identity<System, std::void_t<decltype(std::declval<const System&>().identity())>> : std::true_type {};
}  // namespace detail

/// Where the drone starts, relative to the subject's first pose: `distance_m` in front of
/// the subject (the horizontal facing from the shoulders and the up axis), `height_m`
/// above the subject's centre, yawed and pitched at the centre. Same for every system.
struct InitialPose {
  double distance_m = 4.0;
  double height_m = 1.5;
  double bearing_deg = 0;  ///< rotation of the start point about the subject, CCW from its front
  void validate() const {
    if (!(distance_m > 0) || !std::isfinite(distance_m)) throw InvalidParameter("InitialPose::distance_m", "must be > 0");
    if (!std::isfinite(height_m)) throw InvalidParameter("InitialPose::height_m", "must be finite");
    if (!std::isfinite(bearing_deg)) throw InvalidParameter("InitialPose::bearing_deg", "must be finite");
  }
};

struct SimParams {
  InitialPose initial;
  TrackingModel tracking;
  /// The filming camera (the in-frame check; act_sim's footage uses the same model): the
  /// paper's Zenmuse X3, 94 degrees, 1280 x 720.
  PinholeCamera<double> camera;
  double in_frame_margin = 0;  ///< fraction of the half-width kept free at each border for "in frame", [0, 1)
  int substeps = 10;  ///< path samples per frame interval (limit and clearance checks, CSV)
  /// false (default): the camera looks along the drone's body yaw, the gimbal only pitches;
  /// true: a 3-axis gimbal also pans to the systems' gimbal_yaw command (held between frames).
  bool gimbal_pan = false;
  /// With a tracking lag: true = the system re-plans from the reference it was tracking (the
  /// usual practice: the commanded trajectory stays smooth) instead of the flown state.
  /// Re-planning from a lagging flown state every frame compounds the lag: from rest, each
  /// new segment starts where the drone barely began to accelerate (docs/sim.md).
  bool replan_from_reference = false;
  /// Relative slack of the violation count (float round-off); the limits are the system's own
  /// (System::limits(): its planner's max_speed and max_acceleration).
  double limit_tolerance = 1e-6;
  /// The best-view axis of the true pose, for the Fig. 11 metric; false = undefined at this frame.
  bool (*best_view_axis)(const SkeletonFrame<double>&, Eigen::Vector3d& axis) = nullptr;
  /// The spread of the true pose in the image of a camera (position, yaw, pitch); optional.
  double (*projected_spread)(const SkeletonFrame<double>&, const Eigen::Vector3d&, double, double) = nullptr;
  /// How many valid joints of the true pose the stereo rig sees from the drone at
  /// (position, body yaw); optional (ClipSummary::perception's out-of-view counts).
  int (*stereo_joints_in_view)(const SkeletonFrame<double>&, const Eigen::Vector3d&, double) = nullptr;
  /// With a partner: the group's best view of the two true poses (a unit direction from
  /// `centre`, the group's centre, toward the camera); false = undefined. Optional.
  bool (*group_best_view)(const SkeletonFrame<double>&, const SkeletonFrame<double>&, Eigen::Vector3d& centre,
                          Eigen::Vector3d& direction) = nullptr;
  /// With a partner: the mutual occlusion of the two true poses from a camera position (0..1). Optional.
  double (*mutual_occlusion)(const SkeletonFrame<double>&, const SkeletonFrame<double>&, const Eigen::Vector3d&) = nullptr;
  double pair_radius_m = 2;  ///< with a partner: frames closer than this to either subject are counted (the 2 m sphere)
  void validate() const {
    initial.validate();
    camera.validate();
    if (!(in_frame_margin >= 0 && in_frame_margin < 1)) throw InvalidParameter("SimParams::in_frame_margin", "must be in [0, 1)");
    if (substeps < 1 || substeps > 1000) throw InvalidParameter("SimParams::substeps", "must be in [1, 1000]");
    if (!(limit_tolerance >= 0) || !(limit_tolerance < 1)) throw InvalidParameter("SimParams::limit_tolerance", "must be in [0, 1)");
    if (tracking.lag_s < 0 || !(tracking.substep_s > 0)) throw InvalidParameter("SimParams::tracking", "lag_s >= 0, substep_s > 0");
  }
};

/// The subject's horizontal facing from the shoulders ((left - right) x up); +x when undefined.
inline Eigen::Vector3d subject_facing(const SkeletonFrame<double>& f) noexcept {
  if (f.is_valid(Joint::left_shoulder) && f.is_valid(Joint::right_shoulder)) {
    Eigen::Vector3d d = (f.position(Joint::left_shoulder) - f.position(Joint::right_shoulder)).cross(Eigen::Vector3d::UnitZ());
    d.z() = 0;
    if (d.norm() > 1e-6) return d.normalized();
  }
  return Eigen::Vector3d::UnitX();
}

/// The start state of InitialPose for a clip's first frame (at rest), and the gimbal pitch
/// that centres the subject.
inline DroneState initial_state(const SkeletonFrame<double>& first, const InitialPose& ip, double& gimbal_pitch) {
  Eigen::Vector3d c;
  if (!centroid(first, c)) throw InvalidParameter("clip", "the first frame has no valid joint");
  const Eigen::Vector3d fwd = subject_facing(first);
  const double b = ip.bearing_deg * frames::pi<double>() / 180.0;
  const Eigen::Vector3d dir = Eigen::AngleAxisd(b, Eigen::Vector3d::UnitZ()) * fwd;
  DroneState s;
  s.position = c + ip.distance_m * dir + Eigen::Vector3d(0, 0, ip.height_m);
  double yaw = 0;
  frames::yaw_pitch_from_direction<double>(c - s.position, yaw, gimbal_pitch);
  s.yaw = yaw;
  return s;
}

/// Runs `system` over `clip`. `name` and `system_name` label the summary.
template <typename Plan, typename System>
ClipResult simulate(const ClipReplay& clip, System& system, PerceptionModel& perception, const SimParams& p,
                    const std::string& name, const std::string& system_name, const Partner& partner = {}) {
  p.validate();
  const bool pair = partner.clip != nullptr;
  if (pair && (partner.perception == nullptr || partner.clip->size() < clip.size()))
    throw InvalidParameter("Partner", "needs a perception model and at least as many frames as the subject's clip");
  using Traits = PlanTraits<Plan>;
  const auto wall0 = std::chrono::steady_clock::now();
  ClipResult R;
  R.frames.reserve(clip.size());
  R.path.reserve(clip.size() * static_cast<std::size_t>(p.substeps) + 1);
  ClipSummary& S = R.summary;
  S.clip = name;
  S.system = system_name;

  perception.reset();
  double gimbal = 0;
  DroneState state = initial_state(clip.frame(0), p.initial, gimbal);
  double pan = state.yaw;
  system.reset(state, gimbal);

  // The segment being flown and when it started; before the first re-plan the drone hovers.
  Plan plan{};
  bool have_plan = false;
  double plan_t0 = 0;
  const DroneState hover = state;
  auto reference = [&](double t, DroneState& out) {
    if (have_plan) Traits::sample(plan, t - plan_t0, out);
    else out = hover;
  };

  SkeletonFrame<double> measured, truth_at, partner_measured, partner_at;
  if (pair) partner.perception->reset();
  int first_id[2] = {-1, -1};  // System::identity(): the first tracker id of the subject, the partner
  ClipSummary::Pair& SP = S.pair;
  SP.present = pair;
  long n_both = 0, n_occ = 0, n_occluded = 0;
  double sum_occ = 0, sum_gangle = 0;
  std::vector<double> angles;
  angles.reserve(clip.size());
  std::vector<double> joint_err, frame_err;  // |measured - true| per joint, per-frame mean
  joint_err.reserve(clip.size() * kJointCount);
  frame_err.reserve(clip.size());
  PerceptionSummary& PS = S.perception;
  if (p.stereo_joints_in_view != nullptr) PS.frames_out_of_stereo_view = PS.frames_partly_out_of_stereo_view = 0;
  double sum_spread = 0, sum_jerk2 = 0, sum_centring = 0;
  long n_centring = 0;
  long n_spread = 0, n_in_frame = 0, n_jerk = 0;
  const double vlim = system.limits().max_speed * (1 + p.limit_tolerance),
               alim = system.limits().max_acceleration * (1 + p.limit_tolerance);

  auto check_sample = [&](double t, const DroneState& s) {
    PathSample ps;
    ps.t = t;
    ps.position = s.position;
    ps.velocity = s.velocity;
    ps.acceleration = s.acceleration;
    ps.yaw = s.yaw;
    clip.pose_at(t, truth_at);
    Eigen::Vector3d c;
    if (centroid(truth_at, c)) {
      ps.distance_m = (s.position - c).norm();
      S.min_distance_m = std::isnan(S.min_distance_m) ? ps.distance_m : std::min(S.min_distance_m, ps.distance_m);
      for (int j = 0; j < kJointCount; ++j)
        if (truth_at.valid.test(static_cast<std::size_t>(j))) {
          const double d = (s.position - truth_at.positions.col(j)).norm();
          S.min_nearest_joint_m = std::isnan(S.min_nearest_joint_m) ? d : std::min(S.min_nearest_joint_m, d);
        }
    }
    if (pair) {
      partner.clip->pose_at(t, partner_at);
      Eigen::Vector3d cp;
      if (centroid(partner_at, cp)) {
        ps.partner_distance_m = (s.position - cp).norm();
        SP.min_partner_distance_m =
            std::isnan(SP.min_partner_distance_m) ? ps.partner_distance_m : std::min(SP.min_partner_distance_m, ps.partner_distance_m);
        for (int j = 0; j < kJointCount; ++j)
          if (partner_at.valid.test(static_cast<std::size_t>(j))) {
            const double d = (s.position - partner_at.positions.col(j)).norm();
            SP.min_partner_nearest_joint_m = std::isnan(SP.min_partner_nearest_joint_m) ? d : std::min(SP.min_partner_nearest_joint_m, d);
          }
      }
    }
    const double v = s.velocity.norm(), a = s.acceleration.norm(), j = s.jerk.norm();
    S.max_speed = std::max(S.max_speed, v);
    S.max_acceleration = std::max(S.max_acceleration, a);
    S.max_jerk = std::max(S.max_jerk, j);
    sum_jerk2 += j * j;
    ++n_jerk;
    if (v > vlim) ++S.speed_violations;
    if (a > alim) ++S.acceleration_violations;
    if (!R.path.empty()) S.path_length_m += (s.position - R.path.back().position).norm();
    R.path.push_back(ps);
  };

  check_sample(0.0, state);
  for (std::size_t k = 0; k < clip.size(); ++k) {
    const double t = clip.time(k);
    const SkeletonFrame<double>& truth = clip.frame(k);
    // 1-2. The camera captured frame k from the flown state with the gimbal of the last command.
    FrameRecord fr;
    fr.t = t;
    fr.position = state.position;
    fr.velocity = state.velocity;
    fr.acceleration = state.acceleration;
    fr.jerk = state.jerk;
    fr.yaw = state.yaw;
    fr.gimbal_pitch = gimbal;
    fr.camera_yaw = p.gimbal_pan ? pan : state.yaw;
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), true_axis = Eigen::Vector3d::Constant(kNaN);
    if (centroid(truth, c)) {
      fr.subject_centre = c;
      {
        const Eigen::Vector3d to = c - state.position;
        const Eigen::Vector3d optical = CameraPose<double>{state.position, fr.camera_yaw, gimbal}.rotation().col(2);
        if (to.norm() > 0) {
          fr.centring_deg = std::acos(std::clamp(optical.dot(to) / to.norm(), -1.0, 1.0)) * 180.0 / frames::pi<double>();
          sum_centring += fr.centring_deg;
          ++n_centring;
        }
      }
      fr.distance_m = (state.position - c).norm();
      double dmin = kNaN;
      for (int j = 0; j < kJointCount; ++j)
        if (truth.valid.test(static_cast<std::size_t>(j))) {
          const double d = (state.position - truth.positions.col(j)).norm();
          dmin = std::isnan(dmin) ? d : std::min(dmin, d);
        }
      fr.nearest_joint_m = dmin;
      Eigen::Vector3d axis;
      if (p.best_view_axis != nullptr && p.best_view_axis(truth, axis)) {
        fr.angle_to_best_view_deg = angle_to_axis_deg(state.position, c, axis);
        true_axis = axis;
        S.angles.add(fr.angle_to_best_view_deg);
        if (std::isfinite(fr.angle_to_best_view_deg)) angles.push_back(fr.angle_to_best_view_deg);
      }
      if (p.projected_spread != nullptr) {
        fr.projected_spread = p.projected_spread(truth, state.position, fr.camera_yaw, gimbal);
        if (std::isfinite(fr.projected_spread)) {
          sum_spread += fr.projected_spread;
          ++n_spread;
        }
      }
    }
    fr.in_frame = in_frame(truth, CameraPose<double>{state.position, fr.camera_yaw, gimbal}, p.camera, p.in_frame_margin);
    n_in_frame += fr.in_frame ? 1 : 0;
    if (pair) {
      const SkeletonFrame<double>& other = partner.clip->frame(k);
      FrameRecord::Pair& P = fr.pair;
      Eigen::Vector3d cp;
      if (centroid(other, cp)) {
        P.partner_centre = cp;
        P.partner_distance_m = (state.position - cp).norm();
        double dmin = kNaN;
        for (int j = 0; j < kJointCount; ++j)
          if (other.valid.test(static_cast<std::size_t>(j))) {
            const double d = (state.position - other.positions.col(j)).norm();
            dmin = std::isnan(dmin) ? d : std::min(dmin, d);
          }
        P.partner_nearest_joint_m = dmin;
        if (P.partner_distance_m < p.pair_radius_m) ++SP.frames_partner_within_radius;
      }
      if (fr.distance_m < p.pair_radius_m) ++SP.frames_lead_within_radius;
      P.partner_in_frame = in_frame(other, CameraPose<double>{state.position, fr.camera_yaw, gimbal}, p.camera, p.in_frame_margin);
      P.both_in_frame = fr.in_frame && P.partner_in_frame;
      n_both += P.both_in_frame ? 1 : 0;
      if (p.mutual_occlusion != nullptr) {
        P.occlusion = p.mutual_occlusion(truth, other, state.position);
        if (std::isfinite(P.occlusion)) {
          sum_occ += P.occlusion;
          ++n_occ;
          n_occluded += P.occlusion > 0 ? 1 : 0;
        }
      }
      Eigen::Vector3d gc, gd;
      if (p.group_best_view != nullptr && p.group_best_view(truth, other, gc, gd)) {
        P.angle_to_group_view_deg = angle_to_axis_deg(state.position, gc, gd);
        SP.group_angles.add(P.angle_to_group_view_deg);
        if (std::isfinite(P.angle_to_group_view_deg)) sum_gangle += P.angle_to_group_view_deg;
      }
      partner.perception->measure(t, other, state.position, state.yaw, partner_measured);
    }
    perception.measure(t, truth, state.position, state.yaw, measured);
    fr.measured_joints = static_cast<int>(measured.valid.count());
    {
      double sum = 0;
      int n = 0;
      for (int j = 0; j < kJointCount; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        if (!measured.valid.test(ju) || !truth.valid.test(ju)) continue;
        const double e = (measured.positions.col(j) - truth.positions.col(j)).norm();
        if (!std::isfinite(e)) continue;
        joint_err.push_back(e);
        sum += e;
        ++n;
      }
      if (n > 0) frame_err.push_back(sum / n);
      if (fr.measured_joints == 0) ++PS.frames_without_measurement;
      if (p.stereo_joints_in_view != nullptr) {
        const int seen = p.stereo_joints_in_view(truth, state.position, state.yaw);
        if (seen == 0) ++PS.frames_out_of_stereo_view;
        else if (seen < static_cast<int>(truth.valid.count())) ++PS.frames_partly_out_of_stereo_view;
      }
    }

    // 3-4. The decision, from the flown state.
    DroneState start = state;
    if (p.replan_from_reference && p.tracking.lag_s > 0) reference(t, start);
    SystemCommand<Plan> cmd;
    if constexpr (detail::has_step_pair<System>::value) {
      if (pair) {
        cmd = system.step_pair(t, measured, partner_measured, start);
        if constexpr (detail::has_identity<System>::value) {
          const IdentityRecord id = system.identity();
          FrameRecord::Pair& P = fr.pair;
          P.subject_track_id = id.subject_id;
          P.partner_track_id = id.partner_id;
          // A switch: a person's id differs from the first id that person got.
          if (first_id[0] < 0) first_id[0] = id.subject_id;
          if (first_id[1] < 0) first_id[1] = id.partner_id;
          P.identity_switch = (id.subject_id >= 0 && id.subject_id != first_id[0]) ||
                              (id.partner_id >= 0 && id.partner_id != first_id[1]) ||
                              (first_id[0] >= 0 && first_id[0] == first_id[1]);
          SP.tracked = true;
          SP.identity_switches += P.identity_switch ? 1 : 0;
          SP.target_is_subject = id.target_is_subject;
        }
      } else {
        cmd = system.step(t, measured, start);
      }
    } else {
      cmd = system.step(t, measured, start);
    }
    fr.status = cmd.status;
    fr.retries = cmd.retries;
    fr.target = cmd.target;
    if (cmd.target.allFinite() && true_axis.allFinite()) fr.target_angle_deg = angle_to_axis_deg(cmd.target, c, true_axis);
    gimbal = cmd.gimbal_pitch;
    if (std::isfinite(cmd.gimbal_yaw)) pan = cmd.gimbal_yaw;
    if (cmd.plan != nullptr) {
      plan = *cmd.plan;
      have_plan = true;
      plan_t0 = t;
      fr.replanned = true;
      ++S.replans;
      DroneState s0;
      Traits::sample(plan, 0.0, s0);
      S.max_continuity_error_position = std::max(S.max_continuity_error_position, (s0.position - start.position).norm());
      S.max_continuity_error_velocity = std::max(S.max_continuity_error_velocity, (s0.velocity - start.velocity).norm());
      S.max_continuity_error_acceleration =
          std::max(S.max_continuity_error_acceleration, (s0.acceleration - start.acceleration).norm());
      S.max_continuity_error_jerk = std::max(S.max_continuity_error_jerk, (s0.jerk - start.jerk).norm());
      S.max_continuity_error_yaw = std::max(S.max_continuity_error_yaw, std::abs(s0.yaw - start.yaw));
      S.max_continuity_error_yaw_rate = std::max(S.max_continuity_error_yaw_rate, std::abs(s0.yaw_rate - start.yaw_rate));
      S.max_continuity_error_yaw_acceleration =
          std::max(S.max_continuity_error_yaw_acceleration, std::abs(s0.yaw_acceleration - start.yaw_acceleration));
      S.max_continuity_error_yaw_jerk = std::max(S.max_continuity_error_yaw_jerk, std::abs(s0.yaw_jerk - start.yaw_jerk));
    }
    R.frames.push_back(fr);

    // 5. Fly to the next frame (or one nominal interval past the last one).
    const double t_next = k + 1 < clip.size() ? clip.time(k + 1) : t + 1.0 / clip.rate_hz();
    const double h = (t_next - t) / p.substeps;
    for (int i = 1; i <= p.substeps; ++i) {
      const double ti = t + i * h;
      if (p.tracking.lag_s > 0) advance_lagged(state, ti - h, h, p.tracking, reference);
      else reference(ti, state);
      check_sample(ti, state);
    }
  }

  S.frames = static_cast<long>(R.frames.size());
  // Frames per status text: the distinct codes first (a handful), then each named once.
  std::vector<std::pair<StatusCode, long>> codes;
  for (const FrameRecord& f : R.frames) {
    auto it = std::find_if(codes.begin(), codes.end(), [&](const auto& c) { return c.first == f.status; });
    if (it == codes.end()) codes.emplace_back(f.status, 1);
    else ++it->second;
  }
  for (const auto& [code, n] : codes) S.status_counts[to_string(code)] += n;
  S.duration_s = clip.duration();
  if (!angles.empty()) {
    double sum = 0;
    for (double a : angles) sum += a;
    S.mean_angle_deg = sum / double(angles.size());
    std::nth_element(angles.begin(), angles.begin() + static_cast<long>(angles.size() / 2), angles.end());
    S.median_angle_deg = angles[angles.size() / 2];
  }
  S.fraction_in_frame = S.frames > 0 ? double(n_in_frame) / double(S.frames) : kNaN;
  if (pair) {
    SP.fraction_both_in_frame = S.frames > 0 ? double(n_both) / double(S.frames) : kNaN;
    SP.mean_occlusion = n_occ > 0 ? sum_occ / double(n_occ) : kNaN;
    SP.fraction_occluded = n_occ > 0 ? double(n_occluded) / double(n_occ) : kNaN;
    SP.mean_group_angle_deg = SP.group_angles.total > 0 ? sum_gangle / double(SP.group_angles.total) : kNaN;
  }
  S.mean_projected_spread = n_spread > 0 ? sum_spread / double(n_spread) : kNaN;
  S.mean_centring_deg = n_centring > 0 ? sum_centring / double(n_centring) : kNaN;
  S.rms_jerk = n_jerk > 0 ? std::sqrt(sum_jerk2 / double(n_jerk)) : 0;
  auto quantile = [](std::vector<double>& v, double q) {
    const auto i = static_cast<std::size_t>(std::min(double(v.size() - 1), std::floor(q * double(v.size()))));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(i), v.end());
    return v[i];
  };
  auto histogram = [](const std::vector<double>& v, std::vector<long>& h) {
    h.assign(PerceptionSummary::kErrorBins, 0);
    for (double e : v) ++h[static_cast<std::size_t>(std::min<double>(PerceptionSummary::kErrorBins - 1, std::floor(100 * e)))];
  };
  histogram(joint_err, PS.error_histogram_cm);
  histogram(frame_err, PS.frame_error_histogram_cm);
  PS.joints_measured = static_cast<long>(joint_err.size());
  if (!joint_err.empty()) {
    double sum = 0;
    for (double e : joint_err) sum += e;
    PS.error_mean_m = sum / double(joint_err.size());
    PS.error_median_m = quantile(joint_err, 0.5);
    PS.error_p95_m = quantile(joint_err, 0.95);
  }
  if (!frame_err.empty()) {
    PS.frame_error_median_m = quantile(frame_err, 0.5);
    PS.frame_error_p95_m = quantile(frame_err, 0.95);
  }
  perception.report(PS.counts);
  S.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return R;
}

}  // namespace act::sim
