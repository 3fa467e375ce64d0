// Seeded random re-plan cases shared by the property test, the comparison tool and the
// benchmark: start states anywhere inside the limits (10% exactly at the speed limit, 10%
// exactly at the acceleration limit), targets mostly on a viewing shell around a moving
// subject (what the cinematographer asks for), some tiny, zero or huge moves, a few starts
// inside the safety sphere.
#pragma once

#include <act/planning/replanner.hpp>

#include <cmath>
#include <random>

namespace act::planning::testing {

class RandomCases {
 public:
  explicit RandomCases(unsigned long long seed, DynamicLimits<double> lim = {}, double radius = 2.0)
      : rng_(seed), lim_(lim), radius_(radius) {}

  ReplanInput<double> next() {
    ReplanInput<double> in;
    auto& s = in.start;
    Vec3<double> previous_target = Vec3<double>::Zero();
    const bool flown = u(0, 1) < 0.8;
    if (flown) {
      s = flown_state(previous_target);
    } else {  // arbitrary state inside the limits, independent components
      s.position = Vec3<double>(u(-20, 20), u(-20, 20), u(0.5, 10));
      s.velocity = ball(u(0, 1) < 0.1 ? lim_.max_speed : lim_.max_speed * u(0, 1), true);
      s.acceleration = ball(u(0, 1) < 0.1 ? lim_.max_acceleration : lim_.max_acceleration * u(0, 1), true);
      s.jerk = ball(5 * u(0, 1), true);
      // A state at a limit pushing outward has no feasible segment; make those rare.
      if (s.velocity.norm() >= lim_.max_speed * (1 - 1e-9) && s.velocity.dot(s.acceleration) > 0)
        s.acceleration -= 2 * s.acceleration.dot(s.velocity) / s.velocity.squaredNorm() * s.velocity;
      if (s.acceleration.norm() >= lim_.max_acceleration * (1 - 1e-9) && s.acceleration.dot(s.jerk) > 0)
        s.jerk -= 2 * s.jerk.dot(s.acceleration) / s.acceleration.squaredNorm() * s.acceleration;
      s.yaw = u(-3 * M_PI, 3 * M_PI);
      s.yaw_rate = u(-lim_.max_yaw_rate, lim_.max_yaw_rate);
      s.yaw_acceleration = u(-3, 3);
      s.yaw_jerk = u(-10, 10);
      previous_target = s.position + ball(3 * u(0, 1), false);
    }
    const double inside = u(0, 1);
    const double dist = inside < 0.03 ? radius_ * u(0, 0.99) : radius_ * u(1.05, 4.0);
    in.subject.position = s.position + ball(dist, true);
    in.subject.velocity = ball(2.0 * u(0, 1), false);
    in.subject.acceleration = ball(1.0 * u(0, 1), false);
    const double kind = u(0, 1);
    if (kind < 0.02) {
      in.target_position = s.position;  // zero distance
    } else if (kind < 0.04) {
      in.target_position = s.position + ball(1e-6, true);  // tiny
    } else if (kind < 0.05) {
      in.target_position = s.position + ball(1000, true);  // huge
    } else if (kind < 0.50) {  // the viewpoint drifts: near the target being flown to
      in.target_position = previous_target + ball(1.0 * u(0, 1), false);
    } else if (kind < 0.75) {  // the viewpoint jumps (Fig. 5): anywhere near
      in.target_position = s.position + ball(10 * u(0, 1), false);
    } else {  // a viewpoint on a shell around the subject's predicted position in 1 s
      in.target_position = in.subject.at(1.0) + ball(radius_ * u(1.2, 3.0), true);
    }
    const Vec3<double> look = in.subject.position - in.target_position;
    in.target_yaw = std::atan2(look.y(), look.x());
    return in;
  }

 private:
  /// A state the drone actually flies: a random instant of a feasible rest-to-rest
  /// min-snap segment (paper timing, stretched until certified feasible).
  DroneState<double> flown_state(Vec3<double>& target) {
    DroneState<double> a;
    a.position = Vec3<double>(u(-20, 20), u(-20, 20), u(0.5, 10));
    a.yaw = u(-3 * M_PI, 3 * M_PI);
    const Vec3<double> b = a.position + ball(8 * u(0, 1), false);
    target = b;
    const double yb = u(-M_PI, M_PI);
    const MinSnapFamily<double> fam(a, b, yb);
    double T = std::max({trapezoidal_time((b - a.position).norm(), lim_.max_speed, lim_.max_acceleration),
                         trapezoidal_time(std::abs(act::frames::wrap_angle(yb - a.yaw)), lim_.max_yaw_rate,
                                          lim_.max_yaw_acceleration),
                         0.04});
    while (!check_dynamics(fam.at(T), lim_).ok()) T *= 1.1;
    return fam.at(T).state(T * u(0, 1));
  }

  double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  Vec3<double> ball(double r, bool on_surface) {
    Vec3<double> d;
    do d = Vec3<double>(u(-1, 1), u(-1, 1), u(-1, 1));
    while (d.squaredNorm() > 1 || d.squaredNorm() < 1e-6);
    d.normalize();
    return d * (on_surface ? r : r * std::cbrt(u(0, 1)));
  }

  std::mt19937_64 rng_;
  DynamicLimits<double> lim_;
  double radius_;
};

/// Independent dense check of a segment: sampled, plain monomial evaluation. Returns the
/// violated constraint (none if every sample is within limits * (1 + rel)).
inline Violation dense_check(const MinSnapSegment<double>& seg, const DynamicLimits<double>& lim,
                             const SubjectPrediction<double>& subject, double radius, int samples = 400,
                             double rel = 1e-9) {
  const double T = seg.duration();
  for (int i = 0; i <= samples; ++i) {
    const double t = T * i / samples;
    if (seg.velocity(t).norm() > lim.max_speed * (1 + rel)) return Violation::speed;
    if (seg.acceleration(t).norm() > lim.max_acceleration * (1 + rel)) return Violation::acceleration;
    if (std::abs(seg.yaw_rate(t)) > lim.max_yaw_rate * (1 + rel)) return Violation::yaw_rate;
    if ((seg.position(t) - subject.at(t)).norm() < radius * (1 - rel)) return Violation::clearance;
  }
  return Violation::none;
}

}  // namespace act::planning::testing
