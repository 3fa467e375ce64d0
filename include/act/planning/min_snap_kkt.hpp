// act/planning/min_snap_kkt.hpp: the paper's general form of the min-snap problem (Eq. 8-11).
//
//   minimise p^T Q p  subject to  A p = d,
// with p every polynomial coefficient of every segment in all four axes x, y, z, yaw
// (the coupled form of Sec. IV.B), Q the Hessian of Eq. 8 for a configurable derivative
// order k (k = 4: snap), and A p = d the waypoint (Eq. 9) and continuity (Eq. 10)
// constraints. It is solved through its KKT system
//   [ 2Q  A^T ] [p]   [0]
//   [ A    0  ] [l] = [d]
// with Eigen's full-pivoting LU. Each segment i is written in its own normalised time
// tau = t / T_i, which scales the k-th derivative by T_i^-k and the cost by T_i^(1-2k);
// the segment weights are divided by their largest value so the system stays well
// conditioned for any T. This is the reference and the multi-segment solver (the
// detour in act/optimisation uses two segments); it allocates, so it belongs to set-up
// or slow paths. The per-frame single segment uses closed_form.hpp, which it must match.
#pragma once

#include <act/core/error.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/drone_state.hpp>
#include <act/planning/min_snap_segment.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace act::planning {

/// One multi-segment problem. Waypoint i (x, y, z, unwrapped yaw) ends segment i; the last
/// one is the target. Continuity (Eq. 10) holds for derivatives 1..continuity_order at
/// interior waypoints (default k: "all the k-th derivatives"; the optimum is C^(2k-2) anyway).
template <typename S>
struct KKTProblem {
  DroneState<S> start;
  std::vector<Eigen::Matrix<S, 4, 1>> waypoints;
  std::vector<S> durations;  ///< T_i > 0, one per segment (= waypoints.size())
  EndCondition end = EndCondition::rest;
  int k = 4;                  ///< derivative whose squared integral is minimised (Eq. 8)
  int degree = -1;            ///< polynomial degree; -1 -> 2k - 1
  int continuity_order = -1;  ///< -1 -> k
};

/// Coefficients in normalised time: row 4 i + a holds segment i, axis a (ascending powers).
template <typename S>
struct KKTSolution {
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> coefficients;
  std::vector<S> durations;
  S cost = S(0);  ///< Eq. 8 in physical time, all axes and segments
  bool ok = false;

  /// Segment i as a MinSnapSegment (requires degree <= 7).
  MinSnapSegment<S> segment(int i) const {
    std::array<Polynomial<S, 7>, 4> axes{};
    for (int a = 0; a < 4; ++a)
      for (int j = 0; j < coefficients.cols() && j < 8; ++j) axes[a].c[j] = coefficients(4 * i + a, j);
    return MinSnapSegment<S>(axes, durations[i]);
  }
};

namespace detail {
inline double falling_factorial(int j, int d) {
  double f = 1;
  for (int m = 0; m < d; ++m) f *= double(j - m);
  return j >= d ? f : 0.0;
}
}  // namespace detail

/// Solves the problem; throws act::InvalidParameter on malformed input (set-up path).
template <typename S>
KKTSolution<S> solve_min_snap_kkt(const KKTProblem<S>& pb) {
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const int n = static_cast<int>(pb.waypoints.size());
  if (n < 1) throw InvalidParameter("waypoints", "needs at least one waypoint");
  if (static_cast<int>(pb.durations.size()) != n) throw InvalidParameter("durations", "one duration per segment");
  for (S T : pb.durations)
    if (!(T > S(0)) || !std::isfinite(T)) throw InvalidParameter("durations", "must be finite and > 0");
  if (pb.k < 1 || pb.k > 8) throw InvalidParameter("k", "must be in [1, 8]");
  const int k = pb.k;
  const int N = pb.degree < 0 ? 2 * k - 1 : pb.degree;
  if (N < k) throw InvalidParameter("degree", "must be >= k");
  const int cont = pb.continuity_order < 0 ? k : pb.continuity_order;
  if (cont < 0 || cont > N) throw InvalidParameter("continuity_order", "must be in [0, degree]");
  const int nc = N + 1;
  const int nvar = 4 * n * nc;
  const int fixed = std::min(k - 1, 3);  // start derivatives the state provides (up to jerk)

  // Q: block diagonal, segment weights T_i^(1-2k) normalised by their maximum.
  std::vector<S> w(n);
  for (int i = 0; i < n; ++i) w[i] = std::pow(pb.durations[i], S(1 - 2 * k));
  const S wmax = *std::max_element(w.begin(), w.end());
  Mat Q = Mat::Zero(nvar, nvar);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 4; ++a) {
      const int o = (4 * i + a) * nc;
      for (int r = k; r <= N; ++r)
        for (int c = k; c <= N; ++c)
          Q(o + r, o + c) = S(w[i] / wmax * detail::falling_factorial(r, k) * detail::falling_factorial(c, k) /
                              double(r + c - 2 * k + 1));
    }

  // A p = d, row by row.
  std::vector<Eigen::Matrix<S, 1, Eigen::Dynamic>> rows;
  std::vector<S> rhs;
  auto row_at = [&](int seg, int a, int d, S tau, S scale) {  // scale * f^(d)_tau(tau)
    Eigen::Matrix<S, 1, Eigen::Dynamic> r = Eigen::Matrix<S, 1, Eigen::Dynamic>::Zero(nvar);
    const int o = (4 * seg + a) * nc;
    for (int j = d; j <= N; ++j) r(o + j) = scale * S(detail::falling_factorial(j, d)) * std::pow(tau, S(j - d));
    return r;
  };
  const auto& s0 = pb.start;
  const S start_vals[4][4] = {{s0.position.x(), s0.velocity.x(), s0.acceleration.x(), s0.jerk.x()},
                              {s0.position.y(), s0.velocity.y(), s0.acceleration.y(), s0.jerk.y()},
                              {s0.position.z(), s0.velocity.z(), s0.acceleration.z(), s0.jerk.z()},
                              {s0.yaw, s0.yaw_rate, s0.yaw_acceleration, s0.yaw_jerk}};
  for (int a = 0; a < 4; ++a)
    for (int d = 0; d <= fixed; ++d) {  // start state (normalised: f^(d)_tau(0) = x^(d) T^d)
      rows.push_back(row_at(0, a, d, S(0), S(1)));
      rhs.push_back(start_vals[a][d] * std::pow(pb.durations[0], S(d)));
    }
  for (int i = 0; i + 1 < n; ++i)
    for (int a = 0; a < 4; ++a) {
      rows.push_back(row_at(i, a, 0, S(1), S(1)));  // Eq. 9 at the end of segment i
      rhs.push_back(pb.waypoints[i][a]);
      rows.push_back(row_at(i + 1, a, 0, S(0), S(1)));  // and at the start of segment i+1
      rhs.push_back(pb.waypoints[i][a]);
      for (int d = 1; d <= cont; ++d) {  // Eq. 10 in physical time
        rows.push_back(row_at(i, a, d, S(1), S(1) / std::pow(pb.durations[i], S(d))) -
                       row_at(i + 1, a, d, S(0), S(1) / std::pow(pb.durations[i + 1], S(d))));
        rhs.push_back(S(0));
      }
    }
  for (int a = 0; a < 4; ++a) {
    if (pb.end != EndCondition::brake) {
      rows.push_back(row_at(n - 1, a, 0, S(1), S(1)));
      rhs.push_back(pb.waypoints[n - 1][a]);
    }
    if (pb.end != EndCondition::natural)
      for (int d = 1; d <= fixed; ++d) {
        rows.push_back(row_at(n - 1, a, d, S(1), S(1)));
        rhs.push_back(S(0));
      }
  }
  const int m = static_cast<int>(rows.size());
  Mat KKT = Mat::Zero(nvar + m, nvar + m);
  Vec b = Vec::Zero(nvar + m);
  KKT.topLeftCorner(nvar, nvar) = S(2) * Q;
  for (int r = 0; r < m; ++r) {
    KKT.block(nvar + r, 0, 1, nvar) = rows[r];
    KKT.block(0, nvar + r, nvar, 1) = rows[r].transpose();
    b(nvar + r) = rhs[r];
  }
  Eigen::FullPivLU<Mat> lu(KKT);
  KKTSolution<S> sol;
  sol.durations = pb.durations;
  sol.coefficients = Mat::Zero(4 * n, nc);
  if (!lu.isInvertible()) return sol;
  const Vec x = lu.solve(b);
  for (int r = 0; r < 4 * n; ++r) sol.coefficients.row(r) = x.segment(r * nc, nc).transpose();
  S J = S(0);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 4; ++a) {
      const int o = (4 * i + a) * nc;
      J += x.segment(o, nc).dot(Q.block(o, o, nc, nc) * x.segment(o, nc)) * wmax;
    }
  sol.cost = J;
  sol.ok = true;
  return sol;
}

}  // namespace act::planning
