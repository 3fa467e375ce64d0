// act/planning/min_snap_segment.hpp: one polynomial segment in x, y, z and yaw (Eq. 7).
//
// The four axes share one duration T (Sec. IV.B). Each axis is a degree-7 polynomial in
// normalised time tau = t / T in [0, 1] (degree 2k-1 is the minimiser of the integral of the
// squared k-th derivative, k = 4 here); the coefficients are in metres (radians for yaw),
// so the physical derivatives are f^(d)(t) = T^-d d^d f / dtau^d. Yaw is stored unwrapped:
// it is continuous through +-pi and yaw() may leave (-pi, pi]; use yaw_wrapped() to display.
// Yaw may have its own duration T_yaw <= T (act's YawTiming::own, replanner.hpp): its
// polynomial is then in tau_yaw = t / T_yaw and it holds its end value (at rest) after T_yaw.
#pragma once

#include <act/core/frames.hpp>
#include <act/planning/drone_state.hpp>
#include <act/planning/polynomial.hpp>

#include <algorithm>
#include <array>

namespace act::planning {

/// Index of an axis in a MinSnapSegment.
enum Axis : int { axis_x = 0, axis_y = 1, axis_z = 2, axis_yaw = 3 };

template <typename S>
class MinSnapSegment {
 public:
  static constexpr int degree = 7;
  using AxisPolynomial = Polynomial<S, degree>;

  MinSnapSegment() = default;
  MinSnapSegment(const std::array<AxisPolynomial, 4>& axes, S duration) noexcept
      : axes_(axes), duration_(duration), yaw_duration_(duration) {}
  /// With a yaw duration of its own (0 < yaw_duration <= duration; the yaw must end at rest).
  MinSnapSegment(const std::array<AxisPolynomial, 4>& axes, S duration, S yaw_duration) noexcept
      : axes_(axes), duration_(duration), yaw_duration_(yaw_duration) {}

  /// Segment duration T in seconds.
  S duration() const noexcept { return duration_; }
  /// Duration of the yaw motion (== duration() unless the yaw has its own timing), s.
  S yaw_duration() const noexcept { return yaw_duration_; }
  /// Duration of axis a (x, y, z: duration(); yaw: yaw_duration()).
  S axis_duration(int a) const noexcept { return a == axis_yaw ? yaw_duration_ : duration_; }
  /// Axis polynomial in normalised time tau = t / axis_duration(a).
  const AxisPolynomial& axis(int a) const noexcept { return axes_[a]; }
  AxisPolynomial& axis(int a) noexcept { return axes_[a]; }

  /// The order-th time derivative of axis a at time t (t is clamped to [0, axis_duration(a)]).
  S derivative(int a, S t, int order) const noexcept {
    const S Ta = axis_duration(a);
    const S tau = Ta > S(0) ? std::clamp(t / Ta, S(0), S(1)) : S(0);
    S scale = S(1);
    for (int i = 0; i < order; ++i) scale /= Ta;
    return axes_[a].derivative(tau, order) * scale;
  }

  Vec3<S> position(S t) const noexcept { return vec(t, 0); }
  Vec3<S> velocity(S t) const noexcept { return vec(t, 1); }
  Vec3<S> acceleration(S t) const noexcept { return vec(t, 2); }
  Vec3<S> jerk(S t) const noexcept { return vec(t, 3); }
  Vec3<S> snap(S t) const noexcept { return vec(t, 4); }
  /// Unwrapped yaw (continuous along the segment), rad.
  S yaw(S t) const noexcept { return derivative(axis_yaw, t, 0); }
  S yaw_wrapped(S t) const noexcept { return frames::wrap_angle(yaw(t)); }
  S yaw_rate(S t) const noexcept { return derivative(axis_yaw, t, 1); }

  /// Full state at t, e.g. the start state of the next re-plan one frame later.
  DroneState<S> state(S t) const noexcept {
    DroneState<S> s;
    s.position = position(t);
    s.velocity = velocity(t);
    s.acceleration = acceleration(t);
    s.jerk = jerk(t);
    s.yaw = yaw(t);
    s.yaw_rate = derivative(axis_yaw, t, 1);
    s.yaw_acceleration = derivative(axis_yaw, t, 2);
    s.yaw_jerk = derivative(axis_yaw, t, 3);
    return s;
  }

  /// Eq. 8 with k = 4: J = sum over x, y, z, yaw of int_0^T (d^4 f / dt^4)^2 dt, exactly
  /// (J = T^-7 sum_a c_a^T Q c_a with Q_ij = i!/(i-4)! j!/(j-4)! / (i+j-7), i, j >= 4).
  S cost() const noexcept {
    S J = S(0);
    for (int a = 0; a < 4; ++a) J += axis_cost(a);
    return J;
  }
  /// One axis' share of cost().
  S axis_cost(int a) const noexcept {
    constexpr S f[8] = {0, 0, 0, 0, 24, 120, 360, 840};  // j! / (j-4)!
    S J = S(0);
    for (int i = 4; i <= degree; ++i)
      for (int j = 4; j <= degree; ++j) J += f[i] * f[j] / S(i + j - 7) * axes_[a].c[i] * axes_[a].c[j];
    S T7 = S(1);
    for (int i = 0; i < 7; ++i) T7 *= axis_duration(a);
    return J / T7;
  }

 private:
  Vec3<S> vec(S t, int order) const noexcept {
    return {derivative(axis_x, t, order), derivative(axis_y, t, order), derivative(axis_z, t, order)};
  }

  std::array<AxisPolynomial, 4> axes_{};
  S duration_ = S(0);
  S yaw_duration_ = S(0);
};

}  // namespace act::planning
