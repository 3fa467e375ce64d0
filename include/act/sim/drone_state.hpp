// act/sim/drone_state.hpp: the simulated drone's flown state and its tracking model.
//
// W frame (ENU, z up), metres, seconds, radians. The planner's segments are polynomials
// in x, y, z and yaw (Sec. IV.B); the simulated autopilot either flies them exactly
// (ideal tracking, the default: the paper's evaluation assumes it) or with a first-order
// lag of time constant tau on the acceleration it achieves, around a feedback tracker:
//     a_cmd = a_ref + kv (v_ref - v) + kp (p_ref - p),   a' = (a_cmd - a) / tau,
//     v' = a, p' = v,   kv = 1 / (2 tau), kp = 1 / (16 tau^2)
// (stable: kv > tau kp; the same for yaw). p, v and a are integrated states (RK4 at a
// fixed sub-step), so they stay continuous when the reference is replaced by a re-plan
// that starts from them: every re-plan starts from the state actually flown, which then
// differs from the reference it was tracking (that is the point of the option). The jerk and
// the yaw jerk of the flown state are the derivatives of the integrated accelerations (the
// lag law at the end of the step), so a re-plan from it is fixed up to jerk in x, y, z and
// yaw alike, as the planner's k = 4 segment requires (Sec. IV.B).
//
// The flown state is the planner's own start state type (act::planning::DroneState<double>):
// one type, so nothing a segment carries (the yaw jerk) can be dropped between the flight and
// the next re-plan.
#pragma once

#include <act/core/frames.hpp>
#include <act/planning/drone_state.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace act::sim {

/// What the drone is doing at one instant (the start state of every re-plan): position and
/// yaw with their first three derivatives, W frame.
using DroneState = planning::DroneState<double>;

/// How the autopilot follows the reference.
struct TrackingModel {
  double lag_s = 0;          ///< 0 = ideal tracking; > 0: time constant (s) of the acceleration lag
  double substep_s = 1e-3;   ///< RK4 step of the lag integration (s)
};

/// Advances a lagged state from t to t + dt given the reference as a callable
/// ref(t, DroneState&). Ideal tracking (lag_s == 0) is handled by the caller (exact sample).
template <typename Ref>
void advance_lagged(DroneState& s, double t, double dt, const TrackingModel& m, const Ref& ref) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / m.substep_s - 1e-9)));
  const double h = dt / n, tau = m.lag_s, kv = 1 / (2 * tau), kp = 1 / (16 * tau * tau);
  using V9 = Eigen::Matrix<double, 9, 1>;  // p, v, a
  using V3y = Eigen::Vector3d;               // yaw, yaw rate, yaw acceleration
  DroneState r;
  auto f = [&](double tt, const V9& x, const V3y& y, V9& dx, V3y& dy) {
    ref(tt, r);
    const Eigen::Vector3d p = x.segment<3>(0), v = x.segment<3>(3), a = x.segment<3>(6);
    const Eigen::Vector3d a_cmd = r.acceleration + kv * (r.velocity - v) + kp * (r.position - p);
    dx.segment<3>(0) = v;
    dx.segment<3>(3) = a;
    dx.segment<3>(6) = (a_cmd - a) / tau;
    const double y_cmd = r.yaw_acceleration + kv * (r.yaw_rate - y(1)) + kp * (r.yaw - y(0));
    dy = V3y(y(1), y(2), (y_cmd - y(2)) / tau);
  };
  V9 x;
  x << s.position, s.velocity, s.acceleration;
  V3y y(s.yaw, s.yaw_rate, s.yaw_acceleration);
  V9 k1, k2, k3, k4;
  V3y y1, y2, y3, y4;
  for (int i = 0; i < n; ++i) {
    const double ti = t + i * h;
    f(ti, x, y, k1, y1);
    f(ti + h / 2, x + h / 2 * k1, y + h / 2 * y1, k2, y2);
    f(ti + h / 2, x + h / 2 * k2, y + h / 2 * y2, k3, y3);
    f(ti + h, x + h * k3, y + h * y3, k4, y4);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    y += h / 6 * (y1 + 2 * y2 + 2 * y3 + y4);
  }
  V9 dx;
  V3y dy;
  f(t + dt, x, y, dx, dy);
  s.position = x.segment<3>(0);
  s.velocity = x.segment<3>(3);
  s.acceleration = x.segment<3>(6);
  s.jerk = dx.segment<3>(6);
  s.yaw = y(0);
  s.yaw_rate = y(1);
  s.yaw_acceleration = y(2);
  s.yaw_jerk = dy(2);
}

}  // namespace act::sim
