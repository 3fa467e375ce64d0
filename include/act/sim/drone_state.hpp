// act/sim/drone_state.hpp: the simulated drone's flown state and its first-order tracking lag.
//
// W frame (ENU, z up), metres, seconds, radians. The planner's segments are polynomials
// in x, y, z and yaw (Sec. IV.B); the simulated autopilot either flies them exactly
// (ideal tracking, the default: the paper's evaluation assumes it) or through a
// first-order lag of time constant tau on position and yaw:
//     p_dot = (p_ref(t) - p) / tau,
// integrated with RK4 at a fixed sub-step. The lag keeps p, v = p_dot and
// a = (v_ref - v) / tau continuous, so the next re-plan can start from the state
// actually flown (which then differs from the reference: that is the point of the option).
#pragma once

#include <act/core/frames.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace act::sim {

/// What the drone is doing at one instant (the start state of every re-plan).
struct DroneState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< m/s^2
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();          ///< m/s^3
  double yaw = 0;       ///< rad, ENU, continuous (not wrapped) along a flight
  double yaw_rate = 0;  ///< rad/s
  double yaw_acceleration = 0;  ///< rad/s^2
};

/// How the autopilot follows the reference.
struct TrackingModel {
  double lag_s = 0;          ///< 0 = ideal tracking; > 0: first-order lag time constant (s)
  double substep_s = 1e-3;   ///< RK4 step of the lag integration (s)
};

/// Advances a lagged state from t to t + dt given the reference as a callable
/// ref(t, DroneState&). Ideal tracking (lag_s == 0) is handled by the caller (exact sample).
template <typename Ref>
void advance_lagged(DroneState& s, double t, double dt, const TrackingModel& m, const Ref& ref) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / m.substep_s - 1e-9)));
  const double h = dt / n, k = 1.0 / m.lag_s;
  DroneState r;
  auto f = [&](double tt, const Eigen::Vector3d& p, double yaw, Eigen::Vector3d& dp, double& dyaw) {
    ref(tt, r);
    dp = k * (r.position - p);
    dyaw = k * (r.yaw - yaw);
  };
  Eigen::Vector3d p = s.position, k1, k2, k3, k4;
  double y = s.yaw, y1, y2, y3, y4;
  for (int i = 0; i < n; ++i) {
    const double ti = t + i * h;
    f(ti, p, y, k1, y1);
    f(ti + h / 2, p + h / 2 * k1, y + h / 2 * y1, k2, y2);
    f(ti + h / 2, p + h / 2 * k2, y + h / 2 * y2, k3, y3);
    f(ti + h, p + h * k3, y + h * y3, k4, y4);
    p += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    y += h / 6 * (y1 + 2 * y2 + 2 * y3 + y4);
  }
  // Derivatives of the lagged state follow in closed form from the reference at t + dt.
  ref(t + dt, r);
  s.position = p;
  s.velocity = k * (r.position - p);
  s.acceleration = k * (r.velocity - s.velocity);
  s.jerk = k * (r.acceleration - s.acceleration);
  s.yaw = y;
  s.yaw_rate = k * (r.yaw - y);
  s.yaw_acceleration = k * (r.yaw_rate - s.yaw_rate);
}

}  // namespace act::sim
