// act/vehicle/multicopter.hpp: the simulated multicopter of act_vehicle_sim: a point mass
// with a thrust vector, flown by a cascaded controller in the structure of PX4's
// mc_pos_control (PositionControl.cpp). World frame NED (z down, origin on the ground at
// home), body FRD, as PX4. Not PX4's code: the same loop shapes and default gains.
//
//   position P      v_sp = v_ff + K_p (p_sp - p)                 (|v_sp,xy| <= v_xy,max,
//                                                                   -v_up <= v_sp,z <= v_down)
//   velocity PID    a_sp = a_ff + K_v (v_sp - v) + K_i int(v_sp - v) - K_d dv/dt
//                   (|a_sp,xy| <= a_xy,max, -a_up <= a_sp,z <= a_down; integrator with
//                    conditional anti-windup and a clamp)
//   acc -> thrust   f_sp = a_sp - g e_z  (specific thrust, NED; vertical first: |f_z| in
//                   [T_min, T_max], then |f_xy| <= |f_z| tan(tilt_max) and |f| <= T_max)
//   attitude lag    df/dt = (f_sp - f) / tau      (motor + attitude response, tau = 50 ms)
//   yaw             r_cmd = clamp(K_yaw wrap(psi_sp - psi), +-r_max) (or the yaw-rate
//                   setpoint), dr/dt = (r_cmd - r) / tau
//   dynamics        dv/dt = f + g e_z - c1 (v - w) - c2 |v - w| (v - w)      (w = wind)
//   ground          z <= 0 (NED z >= 0 is below ground): contact stops the descent and,
//                   while thrust is below weight, horizontal motion; landed after
//                   landed_time_s of contact with sub-weight thrust (PX4 LNDMC_TRIG_TIME).
//
// Setpoints carry per-axis NaN for "not set", like PX4's trajectory_setpoint: an axis with
// a position is position-controlled (its velocity/acceleration are feed-forward), one with
// only a velocity is velocity-controlled, one with only an acceleration is open-loop
// acceleration, one with nothing holds zero velocity. The attitude (roll, pitch, yaw; ZYX
// Euler of FRD in NED) is the thrust direction plus yaw, as PX4's bodyzToAttitude.
// Integration is semi-implicit Euler at physics_rate_hz (500 Hz). step() is noexcept and
// allocates nothing. Derivation and measured responses: docs/vehicle_sim.md.
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>
#include <act/vehicle/wind.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

namespace act::vehicle {

/// Every field: unit, and the PX4 parameter it stands for (its default unless noted).
template <typename Scalar = double>
struct MulticopterParams {
  Scalar physics_rate_hz = 500;   ///< Hz, fixed integration (and controller) rate
  Scalar gravity = Scalar(9.80665);  ///< m/s^2
  Scalar hover_thrust = Scalar(0.5);  ///< fraction of max thrust at hover (MPC_THR_HOVER): T_max = g / hover_thrust
  Scalar min_thrust = Scalar(0.12);   ///< fraction of max thrust in flight (MPC_THR_MIN)
  Scalar tilt_max_deg = 35;       ///< deg, thrust tilt limit (MPC_TILTMAX_AIR; PX4 default 45)
  Scalar acc_hor_max = 5;         ///< m/s^2 (MPC_ACC_HOR_MAX)
  Scalar acc_up_max = 4;          ///< m/s^2 (MPC_ACC_UP_MAX)
  Scalar acc_down_max = 3;        ///< m/s^2 (MPC_ACC_DOWN_MAX)
  Scalar vel_hor_max = 12;        ///< m/s (MPC_XY_VEL_MAX)
  Scalar vel_up_max = 3;          ///< m/s (MPC_Z_VEL_MAX_UP)
  Scalar vel_down_max = Scalar(1.5);  ///< m/s (MPC_Z_VEL_MAX_DN)
  Scalar pos_p_xy = Scalar(0.95); ///< 1/s (MPC_XY_P)
  Scalar pos_p_z = 1;             ///< 1/s (MPC_Z_P)
  Scalar vel_p_xy = Scalar(1.8);  ///< 1/s (MPC_XY_VEL_P_ACC)
  Scalar vel_i_xy = Scalar(0.4);  ///< 1/s^2 (MPC_XY_VEL_I_ACC)
  Scalar vel_d_xy = Scalar(0.2);  ///< - (MPC_XY_VEL_D_ACC)
  Scalar vel_p_z = 4;             ///< 1/s (MPC_Z_VEL_P_ACC)
  Scalar vel_i_z = 2;             ///< 1/s^2 (MPC_Z_VEL_I_ACC)
  Scalar vel_d_z = 0;             ///< - (MPC_Z_VEL_D_ACC)
  Scalar vel_i_max_xy = 2;        ///< m/s^2, clamp of the horizontal integrator (act's)
  Scalar vel_i_max_z = 4;         ///< m/s^2, clamp of the vertical integrator (act's)
  Scalar vel_dot_cutoff_hz = 5;   ///< Hz, low-pass of dv/dt for the D term (act's)
  Scalar attitude_lag_s = Scalar(0.05);  ///< s, first-order lag of thrust vector and yaw rate (act's)
  Scalar yaw_p = Scalar(2.8);     ///< 1/s (MC_YAW_P)
  Scalar yaw_rate_max_deg = 200;  ///< deg/s (MC_YAWRATE_MAX)
  Scalar drag_linear = Scalar(0.1);      ///< 1/s, rotor drag (act's)
  Scalar drag_quadratic = Scalar(0.01);  ///< 1/m, body drag (act's)
  Scalar landed_time_s = 1;       ///< s of ground contact before landed (LNDMC_TRIG_TIME)

  void validate() const {
    auto pos = [](const char* f, Scalar v) {
      if (!(v > 0) || !std::isfinite(v)) throw InvalidParameter(f, "must be finite and > 0");
    };
    auto nonneg = [](const char* f, Scalar v) {
      if (!(v >= 0) || !std::isfinite(v)) throw InvalidParameter(f, "must be finite and >= 0");
    };
    pos("physics_rate_hz", physics_rate_hz);
    if (physics_rate_hz < 50 || physics_rate_hz > 10000) throw InvalidParameter("physics_rate_hz", "must be in [50, 10000] Hz");
    pos("gravity", gravity);
    if (!(hover_thrust > 0 && hover_thrust < 1)) throw InvalidParameter("hover_thrust", "must be in (0, 1)");
    if (!(min_thrust >= 0 && min_thrust < hover_thrust)) throw InvalidParameter("min_thrust", "must be in [0, hover_thrust)");
    if (!(tilt_max_deg > 0 && tilt_max_deg < 89)) throw InvalidParameter("tilt_max_deg", "must be in (0, 89) deg");
    pos("acc_hor_max", acc_hor_max);
    pos("acc_up_max", acc_up_max);
    pos("acc_down_max", acc_down_max);
    if (acc_down_max >= gravity) throw InvalidParameter("acc_down_max", "must be below gravity");
    pos("vel_hor_max", vel_hor_max);
    pos("vel_up_max", vel_up_max);
    pos("vel_down_max", vel_down_max);
    pos("pos_p_xy", pos_p_xy);
    pos("pos_p_z", pos_p_z);
    pos("vel_p_xy", vel_p_xy);
    nonneg("vel_i_xy", vel_i_xy);
    nonneg("vel_d_xy", vel_d_xy);
    pos("vel_p_z", vel_p_z);
    nonneg("vel_i_z", vel_i_z);
    nonneg("vel_d_z", vel_d_z);
    nonneg("vel_i_max_xy", vel_i_max_xy);
    nonneg("vel_i_max_z", vel_i_max_z);
    pos("vel_dot_cutoff_hz", vel_dot_cutoff_hz);
    pos("attitude_lag_s", attitude_lag_s);
    if (attitude_lag_s < 1 / physics_rate_hz) throw InvalidParameter("attitude_lag_s", "must be at least one physics step");
    pos("yaw_p", yaw_p);
    pos("yaw_rate_max_deg", yaw_rate_max_deg);
    nonneg("drag_linear", drag_linear);
    nonneg("drag_quadratic", drag_quadratic);
    nonneg("landed_time_s", landed_time_s);
  }
};

/// A setpoint in NED (m, m/s, m/s^2, rad, rad/s); NaN = not set, per axis.
template <typename Scalar = double>
struct Setpoint {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  static constexpr Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  Vec3 position{nan, nan, nan};
  Vec3 velocity{nan, nan, nan};
  Vec3 acceleration{nan, nan, nan};
  Scalar yaw = nan;       ///< NED heading, rad
  Scalar yaw_rate = nan;  ///< rad/s, used when yaw is NaN (feed-forward otherwise)

  static Setpoint hold(const Vec3& p_ned, Scalar yaw_ned) noexcept {
    Setpoint s;
    s.position = p_ned;
    s.velocity.setZero();
    s.yaw = yaw_ned;
    return s;
  }
};

/// The true state (NED world, FRD body).
template <typename Scalar = double>
struct MulticopterState {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  Vec3 position = Vec3::Zero();      ///< m, NED
  Vec3 velocity = Vec3::Zero();      ///< m/s, NED
  Vec3 acceleration = Vec3::Zero();  ///< m/s^2, NED (kinematic, over the last step)
  Vec3 thrust_accel = Vec3::Zero();  ///< m/s^2, NED: the lagged specific thrust f
  Scalar roll = 0, pitch = 0, yaw = 0;  ///< rad, ZYX Euler of FRD in NED
  Vec3 body_rates = Vec3::Zero();    ///< rad/s, FRD (p, q, r)
  Scalar yaw_rate = 0;               ///< rad/s, d(yaw)/dt
  Scalar thrust = 0;                 ///< normalised collective thrust, |f| / T_max
  Vec3 wind = Vec3::Zero();          ///< m/s, NED
  bool ground_contact = true;
  bool landed = true;
  Eigen::Quaternion<Scalar> attitude() const noexcept {
    using AA = Eigen::AngleAxis<Scalar>;
    return Eigen::Quaternion<Scalar>(AA(yaw, Vec3::UnitZ()) * AA(pitch, Vec3::UnitY()) * AA(roll, Vec3::UnitX()));
  }
  /// Tilt: the angle between body z (down) and NED z, rad.
  Scalar tilt() const noexcept { return std::acos(std::clamp(std::cos(roll) * std::cos(pitch), Scalar(-1), Scalar(1))); }
};

enum class StepStatus {
  ok,              ///< setpoint followed within every limit
  limited,         ///< a velocity, acceleration, tilt or thrust limit was active
  motors_off,      ///< disarmed: no thrust
};
constexpr std::string_view to_string(StepStatus s) noexcept {
  switch (s) {
    case StepStatus::ok: return "ok";
    case StepStatus::limited: return "limited";
    case StepStatus::motors_off: return "motors_off";
  }
  return "?";
}

template <typename Scalar = double>
class Multicopter {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Params = MulticopterParams<Scalar>;
  using State = MulticopterState<Scalar>;

  explicit Multicopter(const Params& p = {}, const WindParams<Scalar>& w = {}) : p_(p), wind_(w) {
    p_.validate();
    dt_ = Scalar(1) / p_.physics_rate_hz;
    t_max_ = p_.gravity / p_.hover_thrust;
    tan_tilt_ = std::tan(p_.tilt_max_deg * frames::pi<Scalar>() / 180);
    lag_alpha_ = Scalar(1) - std::exp(-dt_ / p_.attitude_lag_s);
    vdot_alpha_ = Scalar(1) - std::exp(-dt_ * 2 * frames::pi<Scalar>() * p_.vel_dot_cutoff_hz);
    reset_on_ground(Vec3::Zero(), 0);
  }

  const Params& params() const { return p_; }
  const State& state() const noexcept { return s_; }
  Scalar dt() const noexcept { return dt_; }
  /// Max specific thrust T_max = g / hover_thrust (m/s^2).
  Scalar max_thrust_accel() const noexcept { return t_max_; }
  Wind<Scalar>& wind() noexcept { return wind_; }

  /// Landed and at rest at p (NED; z is clamped to the ground), heading yaw (NED, rad).
  void reset_on_ground(const Vec3& p_ned, Scalar yaw) noexcept {
    s_ = State{};
    s_.position = p_ned;
    s_.position.z() = std::min(p_ned.z(), Scalar(0));
    s_.yaw = frames::wrap_angle(yaw);
    s_.ground_contact = s_.position.z() >= 0;
    s_.landed = s_.ground_contact;
    contact_time_ = s_.landed ? p_.landed_time_s : 0;
    reset_controller();
    wind_.reset();
    s_.wind = wind_.current();
  }

  /// Hovering (thrust = weight) at p (NED, z < 0 above ground), heading yaw.
  void reset_hovering(const Vec3& p_ned, Scalar yaw) noexcept {
    reset_on_ground(p_ned, yaw);
    s_.position = p_ned;
    s_.ground_contact = s_.landed = p_ned.z() >= 0;
    contact_time_ = 0;
    s_.thrust_accel = Vec3(0, 0, -p_.gravity);
    s_.thrust = p_.hover_thrust;
  }

  /// Clears the velocity integrator and the D-term filter (PX4 resets them on the ground).
  void reset_controller() noexcept {
    integ_.setZero();
    vdot_.setZero();
  }

  /// One physics step of dt(): controller (when motors_on), lag, dynamics, ground.
  StepStatus step(const Setpoint<Scalar>& sp, bool motors_on) noexcept {
    bool limited = false;
    Vec3 f_sp = Vec3::Zero();
    if (motors_on) {
      f_sp = control(sp, limited);
    } else {
      reset_controller();
    }
    // Thrust vector lag (a convex blend: it stays inside the tilt cone).
    s_.thrust_accel += lag_alpha_ * (f_sp - s_.thrust_accel);
    s_.thrust = s_.thrust_accel.norm() / t_max_;

    // Yaw.
    Scalar r_cmd = 0;
    const Scalar r_max = p_.yaw_rate_max_deg * frames::pi<Scalar>() / 180;
    if (motors_on) {
      if (std::isfinite(sp.yaw)) {
        const Scalar ff = std::isfinite(sp.yaw_rate) ? sp.yaw_rate : Scalar(0);
        r_cmd = p_.yaw_p * frames::wrap_angle(sp.yaw - s_.yaw) + ff;
      } else if (std::isfinite(sp.yaw_rate)) {
        r_cmd = sp.yaw_rate;
      }
      r_cmd = std::clamp(r_cmd, -r_max, r_max);
    }
    const bool resting = s_.ground_contact && thrust_below_weight();
    if (resting) r_cmd = 0;
    s_.yaw_rate += lag_alpha_ * (r_cmd - s_.yaw_rate);
    const Scalar yaw_prev = s_.yaw, roll_prev = s_.roll, pitch_prev = s_.pitch;
    s_.yaw = frames::wrap_angle(s_.yaw + s_.yaw_rate * dt_);

    // Translational dynamics.
    s_.wind = wind_.step(dt_);
    const Vec3 v_air = s_.velocity - s_.wind;
    const Vec3 drag = -p_.drag_linear * v_air - p_.drag_quadratic * v_air.norm() * v_air;
    const Vec3 a = s_.thrust_accel + Vec3(0, 0, p_.gravity) + drag;
    const Vec3 v_old = s_.velocity;
    s_.velocity += a * dt_;
    s_.position += s_.velocity * dt_;

    // Ground contact (NED z >= 0 is at or below the ground).
    s_.ground_contact = false;
    if (s_.position.z() >= 0) {
      s_.position.z() = 0;
      if (s_.velocity.z() > 0) s_.velocity.z() = 0;
      s_.ground_contact = true;
      if (a.z() >= 0) {  // pressed onto the ground: the legs hold it
        s_.velocity.x() = s_.velocity.y() = 0;
      }
    }
    s_.acceleration = (s_.velocity - v_old) / dt_;
    if (s_.ground_contact && thrust_below_weight()) {
      contact_time_ += dt_;
    } else {
      contact_time_ = 0;
    }
    s_.landed = s_.ground_contact && contact_time_ >= p_.landed_time_s;

    // Attitude from the thrust direction and yaw.
    if (s_.ground_contact && thrust_below_weight()) {
      s_.roll = s_.pitch = 0;  // resting on its legs
    } else {
      attitude_from_thrust(s_.thrust_accel, s_.yaw, s_.roll, s_.pitch);
    }
    const Scalar droll = (s_.roll - roll_prev) / dt_, dpitch = (s_.pitch - pitch_prev) / dt_;
    const Scalar dyaw = frames::wrap_angle(s_.yaw - yaw_prev) / dt_;
    const Scalar sr = std::sin(s_.roll), cr = std::cos(s_.roll), sp_ = std::sin(s_.pitch), cp = std::cos(s_.pitch);
    s_.body_rates = Vec3(droll - dyaw * sp_, dpitch * cr + dyaw * sr * cp, -dpitch * sr + dyaw * cr * cp);

    if (!motors_on) return StepStatus::motors_off;
    return limited ? StepStatus::limited : StepStatus::ok;
  }

  /// Roll and pitch (rad, ZYX) of the attitude whose body z (down) is -f/|f| at NED yaw.
  static void attitude_from_thrust(const Vec3& f, Scalar yaw, Scalar& roll, Scalar& pitch) noexcept {
    const Scalar n = f.norm();
    if (!(n > Scalar(1e-6))) {
      roll = pitch = 0;
      return;
    }
    const Vec3 bz = -f / n;
    const Vec3 c(std::cos(yaw), std::sin(yaw), 0);  // desired heading in the horizontal plane
    Vec3 by = bz.cross(c);
    if (by.norm() < Scalar(1e-9)) by = Vec3(-std::sin(yaw), std::cos(yaw), 0);
    by.normalize();
    const Vec3 bx = by.cross(bz);
    // R = [bx by bz]; ZYX: pitch = asin(-R20), roll = atan2(R21, R22).
    pitch = std::asin(std::clamp(-bx.z(), Scalar(-1), Scalar(1)));
    roll = std::atan2(by.z(), bz.z());
  }

 private:
  bool thrust_below_weight() const noexcept { return -s_.thrust_accel.z() < p_.gravity; }

  // The cascade up to the (unlagged) specific thrust setpoint f_sp (NED, m/s^2).
  Vec3 control(const Setpoint<Scalar>& sp, bool& limited) noexcept {
    const Vec3 kp(p_.pos_p_xy, p_.pos_p_xy, p_.pos_p_z);
    const Vec3 kv(p_.vel_p_xy, p_.vel_p_xy, p_.vel_p_z);
    const Vec3 ki(p_.vel_i_xy, p_.vel_i_xy, p_.vel_i_z);
    const Vec3 kd(p_.vel_d_xy, p_.vel_d_xy, p_.vel_d_z);

    // Position P (+ velocity feed-forward) -> velocity setpoint; NaN = velocity not controlled.
    Vec3 v_sp;
    bool vel_controlled[3];
    for (int i = 0; i < 3; ++i) {
      const bool has_p = std::isfinite(sp.position[i]);
      const bool has_v = std::isfinite(sp.velocity[i]);
      const bool has_a = std::isfinite(sp.acceleration[i]);
      if (has_p) {
        v_sp[i] = kp[i] * (sp.position[i] - s_.position[i]) + (has_v ? sp.velocity[i] : Scalar(0));
      } else if (has_v) {
        v_sp[i] = sp.velocity[i];
      } else {
        v_sp[i] = 0;  // acceleration only: unused; nothing: hold zero velocity
      }
      vel_controlled[i] = has_p || has_v || !has_a;
    }
    const Scalar vxy = std::hypot(v_sp.x(), v_sp.y());
    if (vxy > p_.vel_hor_max) {
      v_sp.x() *= p_.vel_hor_max / vxy;
      v_sp.y() *= p_.vel_hor_max / vxy;
      limited = true;
    }
    if (v_sp.z() < -p_.vel_up_max || v_sp.z() > p_.vel_down_max) {
      v_sp.z() = std::clamp(v_sp.z(), -p_.vel_up_max, p_.vel_down_max);
      limited = true;
    }

    // Velocity PID (+ acceleration feed-forward) -> acceleration setpoint.
    vdot_ += vdot_alpha_ * (s_.acceleration - vdot_);
    Vec3 a_sp;
    Vec3 err = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const Scalar ff = std::isfinite(sp.acceleration[i]) ? sp.acceleration[i] : Scalar(0);
      if (vel_controlled[i]) {
        err[i] = v_sp[i] - s_.velocity[i];
        a_sp[i] = ff + kv[i] * err[i] + integ_[i] - kd[i] * vdot_[i];
      } else {
        a_sp[i] = ff;
      }
    }
    const Scalar axy = std::hypot(a_sp.x(), a_sp.y());
    bool xy_sat = false, z_sat = false;
    if (axy > p_.acc_hor_max) {
      a_sp.x() *= p_.acc_hor_max / axy;
      a_sp.y() *= p_.acc_hor_max / axy;
      xy_sat = true;
    }
    if (a_sp.z() < -p_.acc_up_max || a_sp.z() > p_.acc_down_max) {
      a_sp.z() = std::clamp(a_sp.z(), -p_.acc_up_max, p_.acc_down_max);
      z_sat = true;
    }

    // Acceleration -> specific thrust, vertical first, then tilt and total thrust.
    Vec3 f(a_sp.x(), a_sp.y(), a_sp.z() - p_.gravity);
    const Scalar fz_min = p_.min_thrust * t_max_;  // |f_z| bounds (upward thrust)
    if (-f.z() < fz_min || -f.z() > t_max_) {
      f.z() = -std::clamp(-f.z(), fz_min, t_max_);
      z_sat = true;
    }
    const Scalar fxy = std::hypot(f.x(), f.y());
    const Scalar fxy_max = std::min(-f.z() * tan_tilt_, std::sqrt(std::max(Scalar(0), t_max_ * t_max_ - f.z() * f.z())));
    if (fxy > fxy_max) {
      f.x() *= fxy_max / fxy;
      f.y() *= fxy_max / fxy;
      xy_sat = true;
    }
    limited = limited || xy_sat || z_sat;

    // Integrator with conditional anti-windup; frozen while pressed on the ground.
    const bool on_ground = s_.ground_contact && thrust_below_weight();
    for (int i = 0; i < 3; ++i) {
      if (!vel_controlled[i]) continue;
      const bool sat = i < 2 ? xy_sat : z_sat;
      if (sat || on_ground) continue;
      const Scalar lim = i < 2 ? p_.vel_i_max_xy : p_.vel_i_max_z;
      integ_[i] = std::clamp(integ_[i] + ki[i] * err[i] * dt_, -lim, lim);
    }
    return f;
  }

  Params p_;
  Wind<Scalar> wind_;
  State s_;
  Scalar dt_ = 0, t_max_ = 0, tan_tilt_ = 0, lag_alpha_ = 0, vdot_alpha_ = 0;
  Scalar contact_time_ = 0;
  Vec3 integ_ = Vec3::Zero();
  Vec3 vdot_ = Vec3::Zero();
};

}  // namespace act::vehicle
