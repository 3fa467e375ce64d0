// act/refinement/polynomial_predictor.hpp: the paper's keypoint predictor (Sec. III.B, Eq. 2-3).
//
// For every joint coordinate s(t), fit a polynomial of order n to the joint's last N
// trustworthy samples by minimising
//
//     sum_i (s(t_i) - s_i)^2  +  w * integral_{t_0}^{t_N} (d^2 s / dt^2)^2 dt        (Eq. 3)
//
// and evaluate it at any time (the next frame, for the voter and the camera planner).
// Units as in the paper: t in seconds, s in metres, so w is in s^3 (default 200).
//
// Numerics (why, not what):
//  * Time is normalised per window, tau = (t - t_c) / h with t_c the window centre and h
//    its half-span, so tau is in [-1, 1] and the monomial normal matrix stays well
//    conditioned whatever the absolute time. Since d2s/dt2 = h^-2 d2s/dtau2 and
//    dt = h dtau, the penalty is h^-3 * w * b' G b with G the exact Gram matrix of the
//    monomials' second derivatives on [-1, 1]: G_jk = j(j-1)k(k-1) * 2/(j+k-3) for j,k >= 2
//    and j+k even, else 0. Scaling w by h^-3 keeps the objective exactly the paper's one
//    in seconds, so the fitted polynomial is the same; only the arithmetic is better.
//  * The normal matrix A = V'V + (w/h^3) G depends only on the window's timestamps, so
//    one Cholesky factorisation serves every coordinate that shares those timestamps
//    (all 13 x 3 in the usual case where every joint was seen in the same frames).
//    Joints with other windows (missed some frames) get their own factorisation.
//  * Evaluation never forms the coefficients: p(t*) = phi(t*)' A^-1 V' S = S kappa with
//    the m-vector kappa = V A^-1 phi(t*), one small solve per window group per query,
//    then a 3 x m times m product per joint.
//
// Start-up and gaps (documented behaviour):
//  * A joint with m samples is fitted with order min(n, m - 1): 1 sample = hold the
//    position constant, 2 = straight line, ... n+1 and more = order n. (With w > 0 the
//    full order would be well-posed from 2 samples on, but its extrapolation is then
//    decided by the penalty alone; reducing the order behaves the same for any w.)
//  * Windows are per joint: a frame where a joint is invalid adds nothing to that joint's
//    window, so its window spans more time (non-uniform timestamps are supported anyway).
//  * A joint whose newest sample is older than max_gap at query time has no model
//    (predict leaves it invalid); its next sample starts a new window (the old motion
//    says nothing about the new one).
//
// Per-frame paths (push, predict) never throw and never allocate: fixed-capacity ring
// buffers (MaxWindow samples per joint, orders up to MaxOrder). Not thread-safe for
// concurrent push; predict is const and may run concurrently with other predicts.
// With Scalar = float pass times relative to a recent epoch (float has ~7 digits).
#pragma once

#include <act/core/error.hpp>
#include <act/core/skeleton.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace act {

/// Parameters of the polynomial predictor. Defaults are the paper's (Sec. III.B).
struct PolynomialPredictorParams {
  int window = 15;                    ///< N: samples per joint window (>= 1, <= the MaxWindow capacity)
  int order = 5;                      ///< n: polynomial order (>= 0, <= MaxOrder, < window)
  double acceleration_weight = 200;   ///< w [s^3]: weight of the integrated squared acceleration (>= 0)
  double max_gap = 0.5;               ///< [s] a joint not seen for longer has no model; its window restarts (> 0)

  /// Throws act::InvalidParameter naming the field when out of range.
  void validate(int max_window, int max_order) const {
    if (window < 1 || window > max_window)
      throw InvalidParameter("window", "must be in [1, " + std::to_string(max_window) + "], got " + std::to_string(window));
    if (order < 0 || order > max_order)
      throw InvalidParameter("order", "must be in [0, " + std::to_string(max_order) + "], got " + std::to_string(order));
    if (order >= window)
      throw InvalidParameter("order", "must be smaller than window (" + std::to_string(window) + "), got " +
                                          std::to_string(order));
    if (!(acceleration_weight >= 0) || !std::isfinite(acceleration_weight))
      throw InvalidParameter("acceleration_weight", "must be finite and >= 0");
    if (!(max_gap > 0)) throw InvalidParameter("max_gap", "must be > 0 (may be +inf)");
  }
};

namespace detail {
/// Exact Gram matrix of the monomials' second derivatives on [-1, 1]:
/// G_jk = integral_{-1}^{1} (tau^j)'' (tau^k)'' dtau.
template <typename Scalar>
Scalar monomial_curvature_gram(int j, int k) noexcept {
  if (j < 2 || k < 2 || ((j + k) % 2) != 0) return Scalar(0);
  return Scalar(j * (j - 1) * k * (k - 1)) * Scalar(2) / Scalar(j + k - 3);
}
}  // namespace detail

/// Eq. 2-3 predictor for the 13 joints. MaxWindow / MaxOrder fix the storage (no
/// allocation per frame); the window N and order n are runtime parameters within them.
template <typename Scalar = double, int MaxWindow = 32, int MaxOrder = 7>
class PolynomialPredictor {
  static_assert(MaxWindow >= 1 && MaxOrder >= 0, "capacities must be positive");

 public:
  using Frame = SkeletonFrame<Scalar>;
  using Params = PolynomialPredictorParams;
  static constexpr int kMaxWindow = MaxWindow;
  static constexpr int kMaxOrder = MaxOrder;

  explicit PolynomialPredictor(const Params& params = {}) : params_(params) {
    params_.validate(MaxWindow, MaxOrder);
    weight_ = Scalar(params_.acceleration_weight);
    max_gap_ = Scalar(params_.max_gap);
    reset();
  }

  const Params& params() const noexcept { return params_; }

  /// Forget all history.
  void reset() noexcept {
    for (auto& w : windows_) w.count = 0, w.head = 0;
    group_count_ = 0;
    group_of_.fill(-1);
    last_time_ = -std::numeric_limits<Scalar>::infinity();
  }

  /// Forget one joint's history (its next sample starts a new window).
  void reset(Joint j) noexcept {
    auto& w = windows_[static_cast<std::size_t>(index(j))];
    w.count = 0;
    w.head = 0;
    rebuild_groups();
  }

  /// Append the valid, finite joints of `frame` at time t (seconds) to their windows and
  /// refit. Returns false and changes nothing when t is not finite or not later than the
  /// previous push. Invalid or non-finite joints add nothing (per-joint windows).
  bool push(Scalar t, const Frame& frame) noexcept {
    if (!std::isfinite(t) || !(t > last_time_)) return false;
    const int N = params_.window;
    for (int j = 0; j < kJointCount; ++j) {
      if (!frame.valid.test(static_cast<std::size_t>(j)) || !frame.positions.col(j).allFinite()) continue;
      JointWindow& w = windows_[static_cast<std::size_t>(j)];
      if (w.count > 0 && t - w.newest(N) > max_gap_) w.count = 0, w.head = 0;  // stale: new segment
      // Each sample is written twice (at head and head + N) so that the chronological
      // window is always one contiguous slice [head + N - count, head + N).
      w.t[static_cast<std::size_t>(w.head)] = t;
      w.t[static_cast<std::size_t>(w.head + N)] = t;
      w.p.col(w.head) = frame.positions.col(j);
      w.p.col(w.head + N) = frame.positions.col(j);
      w.head = (w.head + 1) % N;
      if (w.count < N) ++w.count;
    }
    last_time_ = t;
    rebuild_groups();
    return true;
  }

  /// The model's positions at time t (any time; t > last push time extrapolates). Joints
  /// without a model (no samples, or newest sample older than max_gap before t) are
  /// invalid (NaN). Returns whether any joint is valid; false for non-finite t.
  bool predict(Scalar t, Frame& out) const noexcept { return evaluate(t, 0, out); }

  /// The model's velocities (m/s, first time derivative) at time t, same validity rules.
  bool predict_velocity(Scalar t, Frame& out) const noexcept { return evaluate(t, 1, out); }

  /// Samples currently in a joint's window (0..N).
  int samples(Joint j) const noexcept { return windows_[static_cast<std::size_t>(index(j))].count; }
  /// Order actually fitted for a joint: min(n, samples - 1), -1 without samples.
  int effective_order(Joint j) const noexcept {
    const int g = group_of_[static_cast<std::size_t>(index(j))];
    return g < 0 ? -1 : groups_[static_cast<std::size_t>(g)].order;
  }
  /// Time of a joint's newest sample (-inf without samples).
  Scalar newest_time(Joint j) const noexcept {
    const auto& w = windows_[static_cast<std::size_t>(index(j))];
    return w.count > 0 ? w.newest(params_.window) : -std::numeric_limits<Scalar>::infinity();
  }
  /// Time of the last accepted push (-inf before the first).
  Scalar last_time() const noexcept { return last_time_; }
  /// Number of distinct window timestamp sets, i.e. factorisations (1 in the usual case).
  int factorisations() const noexcept { return group_count_; }

 private:
  static constexpr int kK = MaxOrder + 1;  // coefficients
  using TimeArray = std::array<Scalar, 2 * MaxWindow>;
  using VecM = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, MaxWindow, 1>;

  struct JointWindow {
    TimeArray t{};
    Eigen::Matrix<Scalar, 3, 2 * MaxWindow> p = Eigen::Matrix<Scalar, 3, 2 * MaxWindow>::Zero();
    int head = 0;   // next write position in [0, N)
    int count = 0;  // samples held, <= N
    int start(int N) const noexcept { return head + N - count; }
    Scalar newest(int N) const noexcept { return t[static_cast<std::size_t>(head + N - 1)]; }
  };

  // Joints whose windows hold the same timestamps share one of these.
  struct Group {
    int m = 0;                        // samples
    int order = 0;                    // fitted order, min(n, m - 1)
    int representative = 0;           // a joint of the group (its window gives the timestamps)
    Scalar tc = 0, inv_h = 1;         // tau = (t - tc) * inv_h
    std::array<Scalar, MaxWindow> tau{};
    std::array<std::array<Scalar, kK>, kK> L{};  // Cholesky factor of A (lower)
  };

  bool same_times(int a, int b) const noexcept {
    const JointWindow& wa = windows_[static_cast<std::size_t>(a)];
    const JointWindow& wb = windows_[static_cast<std::size_t>(b)];
    if (wa.count != wb.count) return false;
    const int N = params_.window;
    const int sa = wa.start(N), sb = wb.start(N);
    for (int i = wa.count - 1; i >= 0; --i)  // newest first: differences are usually recent
      if (wa.t[static_cast<std::size_t>(sa + i)] != wb.t[static_cast<std::size_t>(sb + i)]) return false;
    return true;
  }

  void rebuild_groups() noexcept {
    group_count_ = 0;
    for (int j = 0; j < kJointCount; ++j) {
      group_of_[static_cast<std::size_t>(j)] = -1;
      if (windows_[static_cast<std::size_t>(j)].count == 0) continue;
      int g = 0;
      for (; g < group_count_; ++g)
        if (same_times(groups_[static_cast<std::size_t>(g)].representative, j)) break;
      if (g == group_count_) {
        factorise(j, groups_[static_cast<std::size_t>(g)]);
        ++group_count_;
      }
      group_of_[static_cast<std::size_t>(j)] = static_cast<signed char>(g);
    }
  }

  // Normal matrix of Eq. 3 in normalised time, A = sum_i phi(tau_i) phi(tau_i)' + w h^-3 G,
  // and its Cholesky factor. A is positive definite: m >= order + 1 distinct times.
  void factorise(int joint, Group& g) const noexcept {
    const JointWindow& w = windows_[static_cast<std::size_t>(joint)];
    const int N = params_.window;
    const int s = w.start(N);
    g.representative = joint;
    g.m = w.count;
    g.order = std::min(params_.order, g.m - 1);
    const Scalar t0 = w.t[static_cast<std::size_t>(s)], t1 = w.t[static_cast<std::size_t>(s + g.m - 1)];
    const Scalar h = g.m > 1 ? (t1 - t0) / Scalar(2) : Scalar(1);
    g.tc = g.m > 1 ? (t0 + t1) / Scalar(2) : t0;
    g.inv_h = Scalar(1) / h;
    const int K = g.order + 1;
    Scalar A[kK][kK] = {};
    for (int i = 0; i < g.m; ++i) {
      const Scalar tau = (w.t[static_cast<std::size_t>(s + i)] - g.tc) * g.inv_h;
      g.tau[static_cast<std::size_t>(i)] = tau;
      Scalar phi[kK];
      phi[0] = 1;
      for (int k = 1; k < K; ++k) phi[k] = phi[k - 1] * tau;
      for (int a = 0; a < K; ++a)
        for (int b = 0; b <= a; ++b) A[a][b] += phi[a] * phi[b];
    }
    if (g.m > 1 && weight_ > 0) {
      const Scalar wh = weight_ * g.inv_h * g.inv_h * g.inv_h;  // w / h^3: penalty in seconds
      for (int a = 2; a < K; ++a)
        for (int b = 2; b <= a; ++b) A[a][b] += wh * detail::monomial_curvature_gram<Scalar>(a, b);
    }
    for (int a = 0; a < K; ++a) {
      for (int b = 0; b <= a; ++b) {
        Scalar sum = A[a][b];
        for (int c = 0; c < b; ++c) sum -= g.L[static_cast<std::size_t>(a)][static_cast<std::size_t>(c)] *
                                           g.L[static_cast<std::size_t>(b)][static_cast<std::size_t>(c)];
        if (a == b)
          g.L[static_cast<std::size_t>(a)][static_cast<std::size_t>(a)] = std::sqrt(std::max(sum, Scalar(0)));
        else
          g.L[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] =
              sum / g.L[static_cast<std::size_t>(b)][static_cast<std::size_t>(b)];
      }
    }
  }

  // kappa = V A^-1 d^k phi(t)/dt^k: the window weights that give the model (derivative) at t.
  void kernel(const Group& g, Scalar t, int derivative, VecM& kappa) const noexcept {
    const int K = g.order + 1;
    const Scalar tau = (t - g.tc) * g.inv_h;
    Scalar x[kK];
    // phi or its time derivative: d/dt tau^k = k tau^(k-1) / h
    if (derivative == 0) {
      x[0] = 1;
      for (int k = 1; k < K; ++k) x[k] = x[k - 1] * tau;
    } else {
      x[0] = 0;
      Scalar p = 1;
      for (int k = 1; k < K; ++k, p *= tau) x[k] = Scalar(k) * p * g.inv_h;
    }
    for (int a = 0; a < K; ++a) {  // L y = x
      Scalar sum = x[a];
      for (int c = 0; c < a; ++c) sum -= g.L[static_cast<std::size_t>(a)][static_cast<std::size_t>(c)] * x[c];
      x[a] = sum / g.L[static_cast<std::size_t>(a)][static_cast<std::size_t>(a)];
    }
    for (int a = K - 1; a >= 0; --a) {  // L' z = y
      Scalar sum = x[a];
      for (int c = a + 1; c < K; ++c) sum -= g.L[static_cast<std::size_t>(c)][static_cast<std::size_t>(a)] * x[c];
      x[a] = sum / g.L[static_cast<std::size_t>(a)][static_cast<std::size_t>(a)];
    }
    kappa.resize(g.m);
    for (int i = 0; i < g.m; ++i) {  // Horner: kappa_i = sum_k tau_i^k x_k
      const Scalar ti = g.tau[static_cast<std::size_t>(i)];
      Scalar v = x[K - 1];
      for (int k = K - 2; k >= 0; --k) v = v * ti + x[k];
      kappa[i] = v;
    }
  }

  bool evaluate(Scalar t, int derivative, Frame& out) const noexcept {
    out.positions.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    out.valid.reset();
    if (!std::isfinite(t)) return false;
    const int N = params_.window;
    VecM kappa;
    for (int g = 0; g < group_count_; ++g) {
      const Group& grp = groups_[static_cast<std::size_t>(g)];
      bool computed = false;
      for (int j = 0; j < kJointCount; ++j) {
        if (group_of_[static_cast<std::size_t>(j)] != g) continue;
        const JointWindow& w = windows_[static_cast<std::size_t>(j)];
        if (t - w.newest(N) > max_gap_) continue;
        if (!computed) kernel(grp, t, derivative, kappa), computed = true;
        out.positions.col(j).noalias() = w.p.middleCols(w.start(N), grp.m) * kappa;
        out.valid.set(static_cast<std::size_t>(j));
      }
    }
    return out.valid.any();
  }

  Params params_;
  Scalar weight_ = 0, max_gap_ = 0;
  std::array<JointWindow, kJointCount> windows_{};
  std::array<Group, kJointCount> groups_{};
  std::array<signed char, kJointCount> group_of_{};
  int group_count_ = 0;
  Scalar last_time_ = 0;
};

}  // namespace act
