// act/planning/closed_form.hpp: the single min-snap segment of every frame, in closed form.
//
// Start: the state of the trajectory being flown, fixed up to jerk (C^3 continuity across
// re-plans). End: the next viewpoint's position and yaw (Eq. 9). Minimising Eq. 8 (k = 4)
// over degree-7 polynomials leaves 4 unknown coefficients per axis (c4..c7 in normalised
// time); the end condition supplies 4 linear equations whose inverse is a constant rational
// 4x4 matrix, written out below. Because c1 = v0 T, c2 = a0 T^2 / 2, c3 = j0 T^3 / 6, every
// coefficient is a cubic polynomial in T: MinSnapFamily stores those cubics once per frame
// so each time-stretch (or the exact minimal-time search) costs a few multiply-adds.
//
// End conditions:
//   rest    f(T) = target, f'(T) = f''(T) = f'''(T) = 0: arrive hovering (the DEFAULT).
//   natural f(T) = target, end derivatives free -> natural boundary conditions
//           f''''(T) = f^(5)(T) = f^(6)(T) = 0. This is what Eq. 9-11 give when the waypoint
//           at T is the only end constraint (the paper's literal form).
//   brake   end position free, f'(T) = f''(T) = f'''(T) = 0 -> natural condition f^(7) = 0:
//           the min-snap stop, used by the fallback when no segment to the target is safe.
// Why `rest` is the default: re-planning every frame flies only the first 1/25 s of each
// segment, but when the next re-plan fails (the paper then "does not move", i.e. keeps
// flying the committed segment) the committed segment must itself end in a state the
// drone can hold. A rest-ended segment ends hovering at a certified point; a natural-ended
// one ends at speed with nothing after it. And `natural` is not even faster: it has the
// lower snap cost, but it spends it on arriving fast (from rest over d in T its end speed
// is 7/2 d/T, above the rest-ended peak of 35/16 d/T), so it needs a
// longer T for the same limits (docs/planning.md measures both).
#pragma once

#include <act/core/frames.hpp>
#include <act/planning/drone_state.hpp>
#include <act/planning/min_snap_segment.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string_view>

namespace act::planning {

/// Boundary condition at the end of a segment (see the header comment).
enum class EndCondition : unsigned char { rest, natural, brake };

constexpr std::string_view to_string(EndCondition e) noexcept {
  switch (e) {
    case EndCondition::rest: return "rest";
    case EndCondition::natural: return "natural";
    case EndCondition::brake: return "brake";
  }
  return "?";
}

/// All min-snap segments from one start to one target, as a function of the duration T:
/// coefficient j of axis a is sum_m K_a(j, m) T^m (m = 0..3). Fixed size, no allocation.
template <typename S>
class MinSnapFamily {
 public:
  using CubicsInT = Eigen::Matrix<S, 8, 4>;

  MinSnapFamily() = default;
  /// Yaw goes from start.yaw to the target yaw along the shortest angle (|delta| <= pi).
  MinSnapFamily(const DroneState<S>& start, const Vec3<S>& target_position, S target_yaw,
                EndCondition end = EndCondition::rest) noexcept {
    reset(start, target_position, target_yaw, end);
  }

  void reset(const DroneState<S>& start, const Vec3<S>& target_position, S target_yaw,
             EndCondition end = EndCondition::rest) noexcept {
    end_ = end;
    for (int a = 0; a < 3; ++a)
      K_[a] = cubics(start.position[a], start.velocity[a], start.acceleration[a], start.jerk[a], target_position[a], end);
    end_yaw_ = start.yaw + frames::wrap_angle(target_yaw - start.yaw);
    K_[3] = cubics(start.yaw, start.yaw_rate, start.yaw_acceleration, start.yaw_jerk, end_yaw_, end);
  }

  /// The segment of duration T (T > 0).
  MinSnapSegment<S> at(S T) const noexcept { return at(T, T); }
  /// The segment of duration T whose yaw takes T_yaw (0 < T_yaw <= T) and then holds: the
  /// yaw axis is the same family's minimiser over its own duration. Only meaningful with the
  /// rest end condition (a yaw that holds after T_yaw must arrive at rest).
  MinSnapSegment<S> at(S T, S T_yaw) const noexcept {
    std::array<Polynomial<S, 7>, 4> axes;
    for (int a = 0; a < 4; ++a) {
      const S Ta = a == axis_yaw ? T_yaw : T;
      const Eigen::Matrix<S, 4, 1> powers(S(1), Ta, Ta * Ta, Ta * Ta * Ta);
      const Eigen::Matrix<S, 8, 1> c = K_[a] * powers;
      for (int j = 0; j < 8; ++j) axes[a].c[j] = c[j];
    }
    return MinSnapSegment<S>(axes, T, T_yaw);
  }

  /// The family from the same start to another target: the same as constructing it anew
  /// (bit for bit), cheaper. The target enters K only through column 0 of rows 4..7 (the
  /// first end equation's right-hand side pf - p0 times the first column of the constant
  /// inverse), so only those are recomputed (the other three terms of that product are exact
  /// zeros). Falls back to the full construction for the brake end or another start.
  void retarget(const DroneState<S>& start, const Vec3<S>& target_position, S target_yaw) noexcept {
    if (end_ == EndCondition::brake) {
      reset(start, target_position, target_yaw, end_);
      return;
    }
    const S end_yaw = start.yaw + frames::wrap_angle(target_yaw - start.yaw);
    const Eigen::Matrix<S, 4, 1> m0 = first_inverse_column(end_);
    for (int a = 0; a < 4; ++a) {
      const S p0 = a == axis_yaw ? start.yaw : start.position[a];
      const S d = (a == axis_yaw ? end_yaw : target_position[a]) - p0;
      if (K_[a](0, 0) != p0 || !std::isfinite(d)) {
        reset(start, target_position, target_yaw, end_);
        return;
      }
      // d == 0: the product's sum of signed zeros, +0 (every row of the inverse has a
      // positive entry).
      for (int i = 0; i < 4; ++i) K_[a](4 + i, 0) = d == S(0) ? S(0) : m0[i] * d;
    }
    end_yaw_ = end_yaw;
  }

  /// retarget() of x, y, z only (the same coefficients, bit for bit); the yaw axis keeps its
  /// last target. For a caller that uses the positions alone until it sets the yaw.
  void retarget_position(const DroneState<S>& start, const Vec3<S>& target_position) noexcept {
    if (end_ == EndCondition::brake) {
      reset(start, target_position, start.yaw, end_);
      return;
    }
    const Eigen::Matrix<S, 4, 1> m0 = first_inverse_column(end_);
    for (int a = 0; a < 3; ++a) {
      const S p0 = start.position[a];
      const S d = target_position[a] - p0;
      if (K_[a](0, 0) != p0 || !std::isfinite(d)) {
        reset(start, target_position, start.yaw, end_);
        return;
      }
      for (int i = 0; i < 4; ++i) K_[a](4 + i, 0) = d == S(0) ? S(0) : m0[i] * d;
    }
  }

  const CubicsInT& cubics_in_T(int axis) const noexcept { return K_[axis]; }
  EndCondition end_condition() const noexcept { return end_; }
  /// The unwrapped end yaw (start.yaw + shortest-angle difference).
  S end_yaw() const noexcept { return end_yaw_; }

  /// First column of the end equations' constant inverse (rest, natural).
  static Eigen::Matrix<S, 4, 1> first_inverse_column(EndCondition end) noexcept {
    if (end == EndCondition::natural) return {S(7) / 4, -S(21) / 20, S(7) / 20, -S(1) / 20};
    return {S(35), S(-84), S(70), S(-20)};
  }

  /// K for one axis from its start value and derivatives and its end value.
  static CubicsInT cubics(S p0, S v0, S a0, S j0, S pf, EndCondition end) noexcept {
    CubicsInT K = CubicsInT::Zero();
    K(0, 0) = p0;
    K(1, 1) = v0;
    K(2, 2) = a0 / S(2);
    K(3, 3) = j0 / S(6);
    // r: right-hand sides of the end equations, one column per power of T.
    Eigen::Matrix<S, 4, 4> r = Eigen::Matrix<S, 4, 4>::Zero();
    Eigen::Matrix<S, 4, 4> Minv = Eigen::Matrix<S, 4, 4>::Zero();  // every case sets it; GCC -O3 cannot see that
    switch (end) {
      case EndCondition::rest:  // rows: f, f', f'', f''' at tau = 1
        r.row(0) << pf - p0, -v0, -a0 / S(2), -j0 / S(6);
        r.row(1) << 0, -v0, -a0, -j0 / S(2);
        r.row(2) << 0, 0, -a0, -j0;
        r.row(3) << 0, 0, 0, -j0;
        Minv << 35, -15, S(5) / 2, -S(1) / 6,  //
            -84, 39, -7, S(1) / 2,             //
            70, -34, S(13) / 2, -S(1) / 2,     //
            -20, 10, -2, S(1) / 6;
        break;
      case EndCondition::natural:  // rows: f, f'''', f^(5), f^(6) at tau = 1
        r.row(0) << pf - p0, -v0, -a0 / S(2), -j0 / S(6);
        Minv << S(7) / 4, -S(1) / 32, S(1) / 60, -S(1) / 288,    //
            -S(21) / 20, S(7) / 160, -S(2) / 75, S(1) / 160,      //
            S(7) / 20, -S(7) / 480, S(7) / 600, -S(1) / 288,      //
            -S(1) / 20, S(1) / 480, -S(1) / 600, S(1) / 1440;
        break;
      case EndCondition::brake:  // rows: f', f'', f''', f^(7) at tau = 1
        r.row(0) << 0, -v0, -a0, -j0 / S(2);
        r.row(1) << 0, 0, -a0, -j0;
        r.row(2) << 0, 0, 0, -j0;
        Minv << S(5) / 2, -1, S(1) / 8, -S(1) / 2880,  //
            -3, S(7) / 5, -S(1) / 5, S(1) / 1200,      //
            1, -S(1) / 2, S(1) / 12, -S(1) / 1440,     //
            0, 0, 0, S(1) / 5040;
        break;
    }
    K.template bottomRows<4>() = Minv * r;
    return K;
  }

 private:
  std::array<CubicsInT, 4> K_{};
  EndCondition end_ = EndCondition::rest;
  S end_yaw_ = S(0);
};

/// The min-snap segment of duration T from `start` to (target_position, target_yaw).
template <typename S>
MinSnapSegment<S> solve_min_snap(const DroneState<S>& start, const Vec3<S>& target_position, S target_yaw, S T,
                                 EndCondition end = EndCondition::rest) noexcept {
  return MinSnapFamily<S>(start, target_position, target_yaw, end).at(T);
}

}  // namespace act::planning
