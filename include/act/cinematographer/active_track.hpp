// act/cinematographer/active_track.hpp: the baseline the paper compares with (Sec. VI).
//
// "Active Track" is the follow mode of DJI's Mavic: "the camera can autonomously keep the
// distance to follow the target and adjust the camera to place subject on the center of
// the camera screen". DJI publishes no algorithm, so this is our approximation, stated
// plainly: it knows only the subject's centre (a tracker's box gives no pose), and
//   * keeps the horizontal distance and the height above the subject centre that the drone
//     had at reset() (the same initial relative pose as ACT's run: Sec. VI.C "we initialize
//     the same position of camera and subject"),
//   * on the bearing it currently has from the subject (a leash: it trails a walking
//     subject, backs away from one who approaches, never circles on its own),
//   * yaws to face the subject and pitches the gimbal to centre it;
//   * with the same limits, safety sphere and segment generator as ACT (act::planning::
//     Replanner, re-planned every frame from the flown state), so any difference in the
//     footage comes from where each system decides to go, not from how it flies.
//   * with the same look-ahead safety as ACT (planning/safety_guard.hpp, `escape_on_danger`):
//     a follower 4 m in front of a runner is run over otherwise, whatever its leash says.
// Missing subject (no valid joint): the drone keeps flying its segment (which ends at rest),
// guarded for escape.subject_memory seconds against the subject's last motion.
// update() is noexcept and allocation-free; before reset() it answers not_reset.
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/core/skeleton.hpp>
#include <act/planning/replanner.hpp>
#include <act/planning/safety_guard.hpp>
#include <act/cinematographer/gimbal.hpp>
#include <act/cinematographer/look_ahead.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

namespace act::cinematographer {

template <typename Scalar = double>
struct ActiveTrackParams {
  planning::ReplanParams<Scalar> planning{};  ///< the same limits and generator as ACT
  Scalar camera_rate_hz = 25;                     ///< frame rate; the lead time of the target
  Scalar velocity_smoothing_s = Scalar(0.3);      ///< time constant of the subject velocity estimate (s)
  Scalar max_subject_speed = 12;                  ///< m/s clamp of that estimate
  Scalar min_height = Scalar(0.3);                ///< m above ground_z, the same floor as ACT's viewpoints
  Scalar ground_z = 0;                            ///< m, ground height in W (as ViewpointParams::ground_z)
  bool escape_on_danger = true;                   ///< the same look-ahead safety as ACT
  planning::EscapeParams<Scalar> escape{};    ///< its parameters (the escapes' floor: ground_z + min_height)
  Scalar gimbal_min_pitch = frames::pi<Scalar>() / Scalar(-2);
  Scalar gimbal_max_pitch = frames::pi<Scalar>() / Scalar(6);

  void validate() const {
    planning.validate();
    // The same rules as CinematographerParams (and ViewpointParams for the floor).
    validate_loop_params(camera_rate_hz, max_subject_speed, gimbal_min_pitch, gimbal_max_pitch);
    if (!(velocity_smoothing_s >= 0) || !std::isfinite(velocity_smoothing_s))
      throw InvalidParameter("velocity_smoothing_s", "must be finite and >= 0");
    if (!std::isfinite(min_height)) throw InvalidParameter("min_height", "must be finite");
    if (!std::isfinite(ground_z)) throw InvalidParameter("ground_z", "must be finite");
    escape.validate();
  }
};

enum class ActiveTrackStatus : std::uint8_t {
  following,      ///< segment re-planned to the follow point
  escape,         ///< the plan would come within r_s + margin over the horizon: escape segment instead
  plan_rejected,  ///< no segment (see plan_status): keep flying the current one
  no_subject,     ///< no valid joint: keep flying, gimbal held
  invalid_input,  ///< non-finite time or drone state
  not_reset,      ///< update() before reset(): no offset to keep yet
};

constexpr std::string_view to_string(ActiveTrackStatus s) noexcept {
  switch (s) {
    case ActiveTrackStatus::following: return "following";
    case ActiveTrackStatus::escape: return "escape";
    case ActiveTrackStatus::plan_rejected: return "plan_rejected";
    case ActiveTrackStatus::no_subject: return "no_subject";
    case ActiveTrackStatus::invalid_input: return "invalid_input";
    case ActiveTrackStatus::not_reset: return "not_reset";
  }
  return "unknown";
}

template <typename Scalar = double>
struct ActiveTrackOutput {
  ActiveTrackStatus status = ActiveTrackStatus::no_subject;
  planning::PlanStatus plan_status = planning::PlanStatus::invalid_input;
  planning::MinSnapSegment<Scalar> segment;  ///< valid when has_segment()
  Eigen::Matrix<Scalar, 3, 1> target = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Scalar target_yaw = 0;
  Scalar gimbal_pitch = 0;
  Scalar gimbal_yaw = 0;  ///< pan centring the subject (3-axis gimbal), rad ENU
  int retries = 0;
  planning::GuardVerdict guard = planning::GuardVerdict::no_subject;  ///< the look-ahead's verdict
  Scalar predicted_clearance = std::numeric_limits<Scalar>::infinity();  ///< m, of the plan before any escape
  planning::EscapeStatus escape_status = planning::EscapeStatus::invalid_input;  ///< when an escape was searched
  Scalar escape_limit_scale = 1;  ///< the escape's limits over the filming ones (Cinematographer's Output)
  bool has_segment() const noexcept {
    return status == ActiveTrackStatus::following || status == ActiveTrackStatus::escape;
  }
};

template <typename Scalar = double>
class ActiveTrack {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using State = planning::DroneState<Scalar>;

  explicit ActiveTrack(const ActiveTrackParams<Scalar>& p = {})
      : p_((p.validate(), p)),
        planner_(p.planning),
        guard_(p.escape, p.planning.limits, p.planning.safety_radius, p.ground_z + p.min_height, p.planning.certify_depth) {}

  const ActiveTrackParams<Scalar>& params() const noexcept { return p_; }

  /// Records the offset to keep: horizontal distance and height of `drone` relative to the
  /// centre of `subject`. Throws act::InvalidParameter when the subject has no valid joint
  /// or the drone is straight above it (no bearing).
  void reset(const State& drone, const SkeletonFrame<Scalar>& subject, Scalar gimbal_pitch) {
    Vec3 c;
    if (!centroid(subject, c)) throw InvalidParameter("ActiveTrack::reset", "the subject has no valid joint");
    const Vec3 d = drone.position - c;
    distance_ = std::hypot(d.x(), d.y());
    height_ = d.z();
    if (!(distance_ > Scalar(1e-3))) throw InvalidParameter("ActiveTrack::reset", "drone straight above the subject");
    bearing_ = std::atan2(d.y(), d.x());
    last_centre_ = c;
    velocity_.setZero();
    have_last_ = true;
    last_t_ = -std::numeric_limits<Scalar>::infinity();
    gimbal_ = gimbal_pitch;
    pan_ = drone.yaw;
    guard_.reset();
    reset_ = true;
  }

  Scalar distance() const noexcept { return distance_; }
  Scalar height() const noexcept { return height_; }

  void update(Scalar t, const SkeletonFrame<Scalar>& measured, const State& drone,
              ActiveTrackOutput<Scalar>& out) noexcept {
    out.status = ActiveTrackStatus::no_subject;
    out.retries = 0;
    out.gimbal_pitch = gimbal_;
    out.gimbal_yaw = std::isfinite(pan_) ? pan_ : drone.yaw;
    out.guard = planning::GuardVerdict::no_subject;
    out.predicted_clearance = std::numeric_limits<Scalar>::infinity();
    out.escape_status = planning::EscapeStatus::invalid_input;
    out.escape_limit_scale = 1;
    if (!reset_) {
      out.status = ActiveTrackStatus::not_reset;
      return;
    }
    if (!std::isfinite(t) || !drone.all_finite()) {
      out.status = ActiveTrackStatus::invalid_input;
      return;
    }
    follow(t, measured, drone, out);
    look_ahead(p_.escape_on_danger, guard_, guard_result_, t, Scalar(1) / p_.camera_rate_hz, drone,
               ActiveTrackStatus::escape, p_.gimbal_min_pitch, p_.gimbal_max_pitch, gimbal_, pan_, out);
  }

 private:
  void follow(Scalar t, const SkeletonFrame<Scalar>& measured, const State& drone, ActiveTrackOutput<Scalar>& out) noexcept {
    Vec3 c;
    bool ok = false;
    {  // centroid of the finite valid joints (a tracker would reject a garbage box)
      Vec3 sum = Vec3::Zero();
      int n = 0;
      for (int j = 0; j < kJointCount; ++j)
        if (measured.valid.test(static_cast<std::size_t>(j)) && measured.positions.col(j).allFinite()) {
          sum += measured.positions.col(j);
          ++n;
        }
      if (n > 0) {
        c = sum / Scalar(n);
        ok = true;
      }
    }
    if (!ok) return;
    // Subject velocity: smoothed finite difference of the centre (for the lead and the sphere).
    if (have_last_ && t > last_t_ && std::isfinite(last_t_)) {
      const Scalar dt = t - last_t_;
      const Vec3 raw = (c - last_centre_) / dt;
      const Scalar a = p_.velocity_smoothing_s > 0 ? Scalar(1) - std::exp(-dt / p_.velocity_smoothing_s) : Scalar(1);
      if (raw.allFinite()) velocity_ += a * (raw - velocity_);
      const Scalar s = velocity_.norm();
      if (s > p_.max_subject_speed) velocity_ *= p_.max_subject_speed / s;
    }
    last_centre_ = c;
    last_t_ = t;
    have_last_ = true;
    guard_.observe(t, c, velocity_);

    // Follow point: the kept distance on the current bearing, the kept height, a frame ahead.
    const Scalar lead = Scalar(1) / p_.camera_rate_hz;
    const Vec3 cn = c + velocity_ * lead;
    const Vec3 d = drone.position - cn;
    const Scalar h = std::hypot(d.x(), d.y());
    if (h > Scalar(1e-3)) bearing_ = std::atan2(d.y(), d.x());
    out.target = cn + Vec3(distance_ * std::cos(bearing_), distance_ * std::sin(bearing_), height_);
    out.target.z() = std::max(out.target.z(), p_.ground_z + p_.min_height);
    out.target_yaw = std::atan2(cn.y() - out.target.y(), cn.x() - out.target.x());

    planning::ReplanInput<Scalar> in;
    in.start = drone;
    in.target_position = out.target;
    in.target_yaw = out.target_yaw;
    in.subject.position = c;
    in.subject.velocity = velocity_;
    in.subject.acceleration.setZero();
    out.plan_status = planner_.update(in, plan_);
    out.retries = plan_.retries;
    Vec3 cam_next = drone.position + drone.velocity * lead;
    if (planning::has_segment(out.plan_status)) {
      out.segment = plan_.segment;
      out.status = ActiveTrackStatus::following;
      cam_next = out.segment.position(lead);
    } else {
      out.status = ActiveTrackStatus::plan_rejected;
    }
    aim_gimbal<Scalar>(cam_next, cn, p_.gimbal_min_pitch, p_.gimbal_max_pitch, gimbal_, pan_);
    out.gimbal_pitch = gimbal_;
    out.gimbal_yaw = pan_;
  }

  ActiveTrackParams<Scalar> p_;
  planning::Replanner<Scalar> planner_;
  planning::ReplanOutput<Scalar> plan_;
  planning::SafetyGuard<Scalar> guard_;
  planning::GuardResult<Scalar> guard_result_;
  bool reset_ = false;
  Scalar distance_ = 0, height_ = 0, bearing_ = 0, gimbal_ = 0, pan_ = 0;
  Vec3 last_centre_ = Vec3::Zero(), velocity_ = Vec3::Zero();
  Scalar last_t_ = 0;
  bool have_last_ = false;
};

}  // namespace act::cinematographer
