// tests/vehicle/test_multicopter.cpp: the simulated multicopter's physics and cascaded
// controller (act/vehicle/multicopter.hpp): step responses settle within the times in
// docs/vehicle_sim.md, the tilt never exceeds its limit, a smooth rest-to-rest (septic,
// min-snap-like) reference is tracked within the documented error, the vehicle lands,
// stays above the ground and detects landing, wind is rejected, step() allocates nothing.
#include <act/vehicle/multicopter.hpp>

#include "alloc_counter.hpp"
#include "check.hpp"

#include <cmath>

using namespace act::vehicle;
using V = Eigen::Vector3d;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

// Septic rest-to-rest blend s -> [0, 1] (zero velocity, acceleration and jerk at both ends:
// the shape of a min-snap segment between two rests) and its derivatives in s.
double p7(double s) { return s * s * s * s * (35 - 84 * s + 70 * s * s - 20 * s * s * s); }
double d7(double s) { return s * s * s * (140 - 420 * s + 420 * s * s - 140 * s * s * s); }
double a7(double s) { return s * s * (420 - 1680 * s + 2100 * s * s - 840 * s * s * s); }

// Time after which |x(t) - target| stays within tol, for a scalar of the state.
template <typename F>
double settle_time(Multicopter<>& mc, const Setpoint<>& sp, double duration, double tol, F&& err) {
  double settle = 0;
  const int n = int(duration / mc.dt());
  for (int k = 0; k < n; ++k) {
    mc.step(sp, true);
    if (std::abs(err(mc.state())) > tol) settle = (k + 1) * mc.dt();
  }
  return settle;
}

void step_responses() {
  Multicopter<> mc;
  // 1 m horizontal step: within 5 cm after 4.5 s (measured 4.1 s), overshoot < 15 %.
  mc.reset_hovering(V(0, 0, -5), 0);
  double overshoot = 0;
  const double t_xy = settle_time(mc, Setpoint<>::hold(V(1, 0, -5), 0), 10, 0.05, [&](const auto& s) {
    overshoot = std::max(overshoot, s.position.x() - 1);
    return s.position.x() - 1;
  });
  ACT_CHECK(t_xy > 1 && t_xy < 4.5);
  ACT_CHECK(overshoot < 0.15);
  ACT_CHECK_NEAR(mc.state().position.y(), 0, 1e-9);
  // 1 m climb: within 5 cm after 2.6 s (measured 2.3 s), no overshoot beyond 2 cm.
  mc.reset_hovering(V(0, 0, -5), 0);
  double over_z = 0;
  const double t_z = settle_time(mc, Setpoint<>::hold(V(0, 0, -6), 0), 10, 0.05, [&](const auto& s) {
    over_z = std::max(over_z, -6 - s.position.z());
    return s.position.z() + 6;
  });
  ACT_CHECK(t_z > 0.5 && t_z < 2.6);
  ACT_CHECK(over_z < 0.02);
  // 90 deg yaw step: within 5 % after 1.1 s (measured 0.98 s), rate within MC_YAWRATE_MAX.
  mc.reset_hovering(V(0, 0, -5), 0);
  double max_rate = 0;
  const double t_yaw = settle_time(mc, Setpoint<>::hold(V(0, 0, -5), 90 * kDeg), 5, 4.5 * kDeg, [&](const auto& s) {
    max_rate = std::max(max_rate, std::abs(s.yaw_rate));
    return s.yaw - 90 * kDeg;
  });
  ACT_CHECK(t_yaw > 0.2 && t_yaw < 1.1);
  ACT_CHECK(max_rate <= 200 * kDeg + 1e-9);
  // Hover holds to the millimetre without wind.
  mc.reset_hovering(V(2, -3, -4), 0.3);
  double drift = 0;
  for (int k = 0; k < 5000; ++k) {
    mc.step(Setpoint<>::hold(V(2, -3, -4), 0.3), true);
    drift = std::max(drift, (mc.state().position - V(2, -3, -4)).norm());
  }
  ACT_CHECK(drift < 1e-3);
  ACT_CHECK_NEAR(mc.state().thrust, 0.5, 1e-3);
}

void limits() {
  // A far step with a generous acceleration limit: the tilt limit (35 deg) binds, never exceeded;
  // the velocity stays within MPC_XY_VEL_MAX plus the overshoot of the velocity loop.
  MulticopterParams<> p;
  p.acc_hor_max = 20;
  Multicopter<> mc(p);
  mc.reset_hovering(V(0, 0, -10), 0);
  double max_tilt = 0, max_v = 0, max_acc_z_up = 0;
  for (int k = 0; k < 15000; ++k) {
    mc.step(Setpoint<>::hold(V(60, 40, -10), 0), true);
    max_tilt = std::max(max_tilt, mc.state().tilt());
    max_v = std::max(max_v, std::hypot(mc.state().velocity.x(), mc.state().velocity.y()));
    max_acc_z_up = std::max(max_acc_z_up, -mc.state().acceleration.z());
  }
  ACT_CHECK(max_tilt <= 35 * kDeg + 1e-9);
  ACT_CHECK(max_tilt > 34 * kDeg);  // the limit was reached
  ACT_CHECK(max_v < 12.5);
  // Default limits: the horizontal acceleration limit (5 m/s^2, 27 deg) binds first.
  Multicopter<> d;
  d.reset_hovering(V(0, 0, -10), 0);
  double tilt_d = 0;
  for (int k = 0; k < 5000; ++k) {
    d.step(Setpoint<>::hold(V(30, 0, -10), 0), true);
    tilt_d = std::max(tilt_d, d.state().tilt());
  }
  ACT_CHECK(tilt_d <= std::atan(5 / 9.80665) + 1e-6);
  // Climb rate and climb acceleration limits (3 m/s, 4 m/s^2 commanded).
  d.reset_hovering(V(0, 0, -2), 0);
  double max_up = 0;
  for (int k = 0; k < 5000; ++k) {
    d.step(Setpoint<>::hold(V(0, 0, -40), 0), true);
    max_up = std::max(max_up, -d.state().velocity.z());
  }
  ACT_CHECK(max_up < 3.1 && max_up > 2.9);
}

void tracking() {
  // 5.1 m rest-to-rest in 4 s (peak 2.8 m/s, 2.1 m/s^2) with a yaw turn: with the
  // reference's velocity and acceleration as feed-forward the error stays below 0.3 m
  // (measured max 0.22 m, rms 0.11 m, the lag of PX4's D term on dv/dt and the 50 ms
  // attitude lag); position only lags by metres.
  const V start(0, 0, -3), d(4, 3, -1);
  const double T = 4;
  for (int ff = 0; ff < 2; ++ff) {
    Multicopter<> mc;
    mc.reset_hovering(start, 0);
    double max_e = 0, se = 0;
    int n = 0;
    for (int k = 0; k < int((T + 3) * 500); ++k) {
      const double t = k * mc.dt(), s = std::min(t / T, 1.0);
      Setpoint<> r;
      r.position = start + d * p7(s);
      if (ff) {
        r.velocity = t < T ? V(d * d7(s) / T) : V::Zero();
        r.acceleration = t < T ? V(d * a7(s) / (T * T)) : V::Zero();
      }
      r.yaw = 0.8 * p7(s);
      mc.step(r, true);
      const double sn = std::min((k + 1) * mc.dt() / T, 1.0);
      const double e = (mc.state().position - (start + d * p7(sn))).norm();
      max_e = std::max(max_e, e);
      se += e * e;
      ++n;
    }
    if (ff) {
      ACT_CHECK(max_e < 0.3);
      ACT_CHECK(std::sqrt(se / n) < 0.15);
    } else {
      ACT_CHECK(max_e > 1.0);
    }
  }
}

void landing_and_ground() {
  Multicopter<> mc;
  mc.reset_hovering(V(1, 1, -3), 0);
  Setpoint<> land;
  land.position = V(1, 1, Setpoint<>::nan);
  land.velocity = V(0, 0, 0.7);  // MPC_LAND_SPEED
  land.yaw = 0;
  double t_landed = -1, max_z = -10;
  for (int k = 0; k < 5000; ++k) {
    mc.step(land, true);
    max_z = std::max(max_z, mc.state().position.z());
    if (mc.state().landed && t_landed < 0) t_landed = (k + 1) * mc.dt();
    if (t_landed < 0 && k * mc.dt() < 3.5) ACT_CHECK(!mc.state().landed);
  }
  // 3 m at 0.7 m/s is 4.3 s, plus LNDMC_TRIG_TIME (1 s): landed at 5.4 s.
  ACT_CHECK(t_landed > 5.0 && t_landed < 6.0);
  ACT_CHECK(max_z <= 0.0);
  ACT_CHECK(mc.state().ground_contact);
  ACT_CHECK_NEAR(mc.state().roll, 0, 1e-12);
  // Disarmed in the air: it falls and stops on the ground, never below it.
  mc.reset_hovering(V(0, 0, -2), 0);
  for (int k = 0; k < 2000; ++k) {
    mc.step(Setpoint<>{}, false);
    ACT_CHECK(mc.state().position.z() <= 0.0);
  }
  ACT_CHECK(mc.state().landed);
  ACT_CHECK_NEAR(mc.state().velocity.norm(), 0, 1e-12);
  // Take-off from the ground to 2.5 m: in the air, within 5 cm after 6 s.
  mc.reset_on_ground(V(0, 0, 0), 0);
  ACT_CHECK(mc.state().landed);
  const double t_to = settle_time(mc, Setpoint<>::hold(V(0, 0, -2.5), 0), 10, 0.05,
                                  [](const auto& s) { return s.position.z() + 2.5; });
  ACT_CHECK(t_to < 6);
  ACT_CHECK(!mc.state().landed && !mc.state().ground_contact);
}

void wind() {
  // 5 m/s mean wind from the south plus 1 m/s gusts: the integrator holds the position
  // within 0.35 m (measured 0.22 m) once settled, leaning into the wind.
  WindParams<> w;
  w.mean_ned = V(5, 0, 0);
  w.gust_std = 1;
  w.seed = 7;
  Multicopter<> mc({}, w);
  mc.reset_hovering(V(0, 0, -5), 0);
  double max_e = 0, mean_pitch = 0;
  for (int k = 0; k < 30000; ++k) {
    mc.step(Setpoint<>::hold(V(0, 0, -5), 0), true);
    if (k > 15000) {
      max_e = std::max(max_e, (mc.state().position - V(0, 0, -5)).norm());
      mean_pitch += mc.state().pitch / 15000;
    }
  }
  ACT_CHECK(max_e < 0.35);
  ACT_CHECK(mean_pitch > 1 * kDeg);  // nose up against wind blowing north (x+): pitch > 0 leans south
  // Same seed, same gusts.
  Wind<> a(w), b(w);
  for (int k = 0; k < 1000; ++k) ACT_CHECK((a.step(0.002) - b.step(0.002)).norm() == 0);
  // Stationary gust standard deviation close to gust_std.
  Wind<> c(w);
  double s2 = 0;
  const int n = 500000;
  for (int k = 0; k < n; ++k) s2 += std::pow(c.step(0.01).y(), 2) / n;
  ACT_CHECK_NEAR(std::sqrt(s2), 1.0, 0.1);
}

void no_allocation_and_validation() {
  Multicopter<> mc;
  mc.reset_hovering(V(0, 0, -5), 0);
  const long before = act::test::allocations();
  for (int k = 0; k < 1000; ++k) mc.step(Setpoint<>::hold(V(1, 2, -3), 1), true);
  const long after = act::test::allocations();  // read before ACT_CHECK builds its message string
  ACT_CHECK(after == before);
  MulticopterParams<> p;
  p.tilt_max_deg = 95;
  ACT_CHECK_THROWS(Multicopter<>(p), act::InvalidParameter, "tilt_max_deg");
  p = {};
  p.attitude_lag_s = 0;
  ACT_CHECK_THROWS(Multicopter<>(p), act::InvalidParameter, "attitude_lag_s");
  WindParams<> w;
  w.gust_tau = -1;
  ACT_CHECK_THROWS(Wind<>(w), act::InvalidParameter, "gust_tau");
  // float compiles and hovers.
  Multicopter<float> f;
  f.reset_hovering(Eigen::Vector3f(0, 0, -2), 0);
  for (int k = 0; k < 500; ++k) f.step(Setpoint<float>::hold(Eigen::Vector3f(0, 0, -2), 0), true);
  ACT_CHECK_NEAR(f.state().position.z(), -2, 1e-3);
  ACT_CHECK(to_string(StepStatus::limited) == "limited");
}

}  // namespace

int main() {
  step_responses();
  limits();
  tracking();
  landing_and_ground();
  wind();
  no_allocation_and_validation();
  return act::test::finish();
}
