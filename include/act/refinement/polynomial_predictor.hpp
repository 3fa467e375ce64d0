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
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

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
    for (int a = 0; a < kK; ++a)
      for (int b = 0; b < kK; ++b)
        gram_[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = detail::monomial_curvature_gram<Scalar>(a, b);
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
      w.p.row(w.head) = frame.positions.col(j).transpose();
      w.p.row(w.head + N) = frame.positions.col(j).transpose();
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

  struct JointWindow {
    TimeArray t{};
    // one column per axis (structure of arrays), so each coordinate's window is a
    // contiguous segment and the per-coordinate dot product vectorises
    Eigen::Matrix<Scalar, 2 * MaxWindow, 3> p = Eigen::Matrix<Scalar, 2 * MaxWindow, 3>::Zero();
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
    Scalar Ainv[kK][kK] = {};         // inverse of the normal matrix A
  };

  bool same_times(int a, int b) const noexcept {
    const JointWindow& wa = windows_[static_cast<std::size_t>(a)];
    const JointWindow& wb = windows_[static_cast<std::size_t>(b)];
    if (wa.count != wb.count) return false;
    const int N = params_.window;
    const int sa = wa.start(N), sb = wb.start(N);
    // bitwise: the same pushes store the same bits (no NaN is ever stored)
    return std::memcmp(&wa.t[static_cast<std::size_t>(sa)], &wb.t[static_cast<std::size_t>(sb)],
                       sizeof(Scalar) * static_cast<std::size_t>(wa.count)) == 0;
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
    for (int i = 0; i < g.m; ++i)
      g.tau[static_cast<std::size_t>(i)] = (w.t[static_cast<std::size_t>(s + i)] - g.tc) * g.inv_h;
    dispatch(g.order + 1, [&](auto k) { factor_fixed<decltype(k)::value>(g); });
  }

  // Calls f(std::integral_constant<int, K>) for the runtime K in [1, kK]: the small dense
  // loops below are then unrolled at compile time for every order.
  template <typename F>
  static void dispatch(int K, F&& f) noexcept {
    dispatch_impl(K, f, std::make_integer_sequence<int, kK>{});
  }
  template <typename F, int... I>
  static void dispatch_impl(int K, F& f, std::integer_sequence<int, I...>) noexcept {
    (void)((K == I + 1 ? (f(std::integral_constant<int, I + 1>{}), true) : false) || ...);
  }

  template <int K>
  void factor_fixed(Group& g) const noexcept {
    // A_ab = sum_i tau_i^(a+b) (Hankel): accumulate the 2K-1 power sums, not K^2 products.
    Scalar power_sum[2 * K - 1] = {};
    for (int i = 0; i < g.m; ++i) {
      const Scalar tau = g.tau[static_cast<std::size_t>(i)];
      Scalar p = 1;
      for (int k = 0; k < 2 * K - 1; ++k, p *= tau) power_sum[k] += p;
    }
    Scalar A[K][K];
    for (int a = 0; a < K; ++a)
      for (int b = 0; b <= a; ++b) A[a][b] = power_sum[a + b];
    if (g.m > 1 && weight_ > 0) {
      const Scalar wh = weight_ * g.inv_h * g.inv_h * g.inv_h;  // w / h^3: penalty in seconds
      for (int a = 2; a < K; ++a)
        for (int b = 2; b <= a; ++b) A[a][b] += wh * gram_[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
    }
    // Cholesky A = L L', then A^-1 = L^-T L^-1 kept explicitly: the per-query solve becomes
    // one dependency-free K x K product (A is small and well conditioned in normalised time).
    Scalar L[K][K] = {}, Li[K][K] = {};
    for (int a = 0; a < K; ++a)
      for (int b = 0; b <= a; ++b) {
        Scalar sum = A[a][b];
        for (int c = 0; c < b; ++c) sum -= L[a][c] * L[b][c];
        L[a][b] = (a == b) ? std::sqrt(std::max(sum, std::numeric_limits<Scalar>::min())) : sum / L[b][b];
      }
    for (int a = 0; a < K; ++a) {
      Li[a][a] = Scalar(1) / L[a][a];
      for (int b = 0; b < a; ++b) {
        Scalar sum = 0;
        for (int c = b; c < a; ++c) sum += L[a][c] * Li[c][b];
        Li[a][b] = -sum * Li[a][a];
      }
    }
    for (int a = 0; a < K; ++a)
      for (int b = 0; b <= a; ++b) {
        Scalar sum = 0;
        for (int c = a; c < K; ++c) sum += Li[c][a] * Li[c][b];
        g.Ainv[a][b] = g.Ainv[b][a] = sum;
      }
  }

  // kappa = V A^-1 d^k phi(t)/dt^k: the window weights that give the model (derivative) at t.
  void kernel(const Group& g, Scalar t, int derivative, Scalar* kappa) const noexcept {
    dispatch(g.order + 1, [&](auto k) { kernel_fixed<decltype(k)::value>(g, t, derivative, kappa); });
  }
  template <int K>
  static void kernel_fixed(const Group& g, Scalar t, int derivative, Scalar* kappa) noexcept {
    const Scalar tau = (t - g.tc) * g.inv_h;
    Scalar x[K];
    // phi or its time derivative: d/dt tau^k = k tau^(k-1) / h
    if (derivative == 0) {
      x[0] = 1;
      for (int k = 1; k < K; ++k) x[k] = x[k - 1] * tau;
    } else {
      x[0] = 0;
      Scalar p = 1;
      for (int k = 1; k < K; ++k, p *= tau) x[k] = Scalar(k) * p * g.inv_h;
    }
    Scalar y[K];
    for (int a = 0; a < K; ++a) {
      Scalar sum = 0;
      for (int c = 0; c < K; ++c) sum += g.Ainv[a][c] * x[c];
      y[a] = sum;
    }
    for (int i = 0; i < g.m; ++i) {  // Horner: kappa_i = sum_k tau_i^k y_k
      const Scalar ti = g.tau[static_cast<std::size_t>(i)];
      Scalar v = y[K - 1];
      for (int k = K - 2; k >= 0; --k) v = v * ti + y[k];
      kappa[i] = v;
    }
  }

  bool evaluate(Scalar t, int derivative, Frame& out) const noexcept {
    out.positions.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    out.valid.reset();
    if (!std::isfinite(t)) return false;
    const int N = params_.window;
    alignas(16) Scalar kappa[MaxWindow];
    for (int g = 0; g < group_count_; ++g) {
      const Group& grp = groups_[static_cast<std::size_t>(g)];
      bool computed = false;
      for (int j = 0; j < kJointCount; ++j) {
        if (group_of_[static_cast<std::size_t>(j)] != g) continue;
        const JointWindow& w = windows_[static_cast<std::size_t>(j)];
        if (t - w.newest(N) > max_gap_) continue;
        if (!computed) kernel(grp, t, derivative, kappa), computed = true;
        const Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> k(kappa, grp.m);
        const int st = w.start(N);
        for (int a = 0; a < 3; ++a) out.positions(a, j) = w.p.col(a).segment(st, grp.m).dot(k);
        out.valid.set(static_cast<std::size_t>(j));
      }
    }
    return out.valid.any();
  }

  Params params_;
  Scalar weight_ = 0, max_gap_ = 0;
  std::array<std::array<Scalar, kK>, kK> gram_{};
  std::array<JointWindow, kJointCount> windows_{};
  std::array<Group, kJointCount> groups_{};
  std::array<signed char, kJointCount> group_of_{};
  int group_count_ = 0;
  Scalar last_time_ = 0;
};

}  // namespace act
