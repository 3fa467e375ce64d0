// act/planning/minimal_time.hpp: the exact minimal feasible duration of a min-snap segment.
//
// Beyond the paper. Its policy tries T0, 1.2 T0, ..., 1.2^5 T0 and gives up. With a moving
// start the set of feasible T is not an interval (a short T can be infeasible, a longer one
// feasible, a longer one again infeasible because the start velocity and acceleration are
// carried for longer), so stretching can miss feasible times or step over the smallest one.
//
// Method. Every coefficient of the segment is a cubic in T (closed_form.hpp), so each
// constraint of feasibility.hpp / safety_sphere.hpp is a *bivariate* polynomial G(tau, T)
// (degree <= 14 in tau, <= 6 in T). On a box tau in [0,1] x T in [Ta, Tb] its tensor
// Bernstein coefficients bound it, and an end row of a tau-strip is G at one fixed tau as a
// polynomial in T. Branch and bound over T, leftmost interval first:
//   - every constraint proven >= 0 on the box      -> all of [Ta, Tb] feasible: answer Ta;
//   - some constraint < 0 for all T at one tau     -> [Ta, Tb] infeasible, discard;
//   - otherwise split T (and tau inside the test), down to the resolution dT, where Ta and
//     Tb are tried with the univariate certified checks.
// The answer is always re-certified with the univariate checks at that exact T, and every
// discarded interval carries a proof of infeasibility, so: the T returned is feasible, and
// no feasible T lies below it except inside unresolved leaves narrower than dT (counted in
// MinimalTimeResult::unresolved). "none in [Tmin, Tmax]" is reported as such.
#pragma once

#include <act/planning/bernstein.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/safety_sphere.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace act::planning {

namespace detail {

/// Coefficients of tau^i T^m, i <= N, m <= M.
template <typename S, int N, int M>
using Bivariate = std::array<std::array<S, M + 1>, N + 1>;

template <typename S, int N1, int M1, int N2, int M2>
void add_product(const Bivariate<S, N1, M1>& a, const Bivariate<S, N2, M2>& b, S sign,
                 Bivariate<S, N1 + N2, M1 + M2>& out) noexcept {
  for (int i = 0; i <= N1; ++i)
    for (int m = 0; m <= M1; ++m) {
      const S am = sign * a[i][m];
      if (am == S(0)) continue;
      for (int j = 0; j <= N2; ++j)
        for (int n = 0; n <= M2; ++n) out[i + j][m + n] += am * b[j][n];
    }
}

/// Bivariate monomial -> tensor Bernstein on tau in [0,1] x T in [Ta, Ta + h].
template <typename S, int N, int M>
Bivariate<S, N, M> to_box_bernstein(const Bivariate<S, N, M>& g, S Ta, S h) noexcept {
  Bivariate<S, N, M> out;
  for (int i = 0; i <= N; ++i) {
    // Taylor shift + scale: q(Ta + h u) by Horner in polynomial arithmetic.
    Polynomial<S, M> q{};
    for (int m = M; m >= 0; --m) {
      for (int j = M; j >= 1; --j) q.c[j] = q.c[j] * Ta + q.c[j - 1] * h;
      q.c[0] = q.c[0] * Ta + g[i][m];
    }
    const Bernstein<S, M> bu = to_bernstein<S, M>(q);
    for (int m = 0; m <= M; ++m) out[i][m] = bu[m];
  }
  for (int m = 0; m <= M; ++m) {
    Polynomial<S, N> p{};
    for (int i = 0; i <= N; ++i) p.c[i] = out[i][m];
    const Bernstein<S, N> bt = to_bernstein<S, N>(p);
    for (int i = 0; i <= N; ++i) out[i][m] = bt[i];
  }
  return out;
}

enum class BoxClass : unsigned char { feasible, infeasible, mixed };

/// Classifies G >= -tol on the box (tensor Bernstein B) by subdividing tau only, visiting
/// at most `budget` strips (a strip that stays mixed because G changes sign along T is
/// resolved by splitting T instead, so an exhausted budget just answers `mixed`).
template <typename S, int N, int M>
BoxClass classify_box(const Bivariate<S, N, M>& B, S tol, int depth, int budget) noexcept {
  constexpr int kMaxDepth = 16;
  depth = std::min(depth, kMaxDepth);
  struct Strip {
    Bivariate<S, N, M> b;
    int depth;
  };
  std::array<Strip, kMaxDepth + 2> stack;
  int top = 0;
  stack[top++] = Strip{B, 0};
  bool mixed = false;
  while (top > 0) {
    if (budget-- <= 0) return BoxClass::mixed;
    const Strip s = stack[--top];
    S row0_max = -std::numeric_limits<S>::infinity(), rowN_max = row0_max, mn = std::numeric_limits<S>::infinity();
    for (int m = 0; m <= M; ++m) {
      row0_max = std::max(row0_max, s.b[0][m]);
      rowN_max = std::max(rowN_max, s.b[N][m]);
    }
    if (row0_max < -tol || rowN_max < -tol) return BoxClass::infeasible;  // one tau, all T
    for (int i = 0; i <= N; ++i)
      for (int m = 0; m <= M; ++m) mn = std::min(mn, s.b[i][m]);
    if (mn >= -tol) continue;
    if (s.depth >= depth) { mixed = true; continue; }
    Strip l{{}, s.depth + 1}, r{{}, s.depth + 1};
    for (int m = 0; m <= M; ++m) {  // de Casteljau along tau, column by column
      Bernstein<S, N> col, cl, cr;
      for (int i = 0; i <= N; ++i) col[i] = s.b[i][m];
      bernstein_split<S, N>(col, cl, cr);
      for (int i = 0; i <= N; ++i) { l.b[i][m] = cl[i]; r.b[i][m] = cr[i]; }
    }
    stack[top++] = r;
    stack[top++] = l;
  }
  return mixed ? BoxClass::mixed : BoxClass::feasible;
}

}  // namespace detail

/// What the minimal-time search found.
template <typename S>
struct MinimalTimeResult {
  bool found = false;
  S duration = S(0);       ///< s, the minimal certified-feasible T (when found)
  int intervals = 0;       ///< T-intervals examined
  int unresolved = 0;      ///< leaves narrower than the resolution left undecided
};

/// Options of the search.
template <typename S>
struct MinimalTimeOptions {
  S min_duration = S(0.04);    ///< s, search from here
  S max_duration = S(30);      ///< s, horizon: report "none" beyond it
  S resolution = S(1e-3);      ///< s, leaf width
  int tau_depth = 12;          ///< tau subdivision inside a box test
  int tau_budget = 32;         ///< tau strips per box test and constraint
  int certify_depth = 20;      ///< depth of the final univariate certificates
  int max_intervals = 4096;    ///< work cap (a found answer is still certified)
};

/// Precomputed bivariate constraints of one family; fixed size, no allocation.
template <typename S>
class MinimalTimeSearch {
 public:
  /// subject == nullptr: dynamics only (no safety sphere).
  MinimalTimeSearch(const MinSnapFamily<S>& fam, const DynamicLimits<S>& lim, const SubjectPrediction<S>* subject,
                    S radius) noexcept
      : fam_(fam), lim_(lim), has_subject_(subject != nullptr), radius_(radius) {
    if (has_subject_) subject_ = *subject;
    build();
  }

  MinimalTimeResult<S> run(const MinimalTimeOptions<S>& o) const noexcept {
    MinimalTimeResult<S> res;
    struct Interval { S a, b; };
    constexpr int kStack = 64;
    std::array<Interval, kStack> stack;
    int top = 0;
    stack[top++] = Interval{o.min_duration, o.max_duration};
    while (top > 0 && res.intervals < o.max_intervals) {
      const Interval iv = stack[--top];
      ++res.intervals;
      const detail::BoxClass c = classify(iv.a, iv.b, o.tau_depth, o.tau_budget);
      if (c == detail::BoxClass::infeasible) continue;
      if (c == detail::BoxClass::feasible && certified(iv.a, o.certify_depth)) return found(res, iv.a);
      if (iv.b - iv.a <= o.resolution || top + 2 > kStack) {
        if (certified(iv.a, o.certify_depth)) return found(res, iv.a);
        if (certified(iv.b, o.certify_depth)) return found(res, iv.b);
        ++res.unresolved;
        continue;
      }
      const S mid = S(0.5) * (iv.a + iv.b);
      stack[top++] = Interval{mid, iv.b};
      stack[top++] = Interval{iv.a, mid};
    }
    return res;
  }

  /// Univariate certified check of the segment at T (dynamics and, if set, clearance).
  bool certified(S T, int depth) const noexcept {
    const MinSnapSegment<S> seg = fam_.at(T);
    if (!check_dynamics(seg, lim_, depth).ok()) return false;
    return !has_subject_ || check_clearance(seg, subject_, radius_, depth).ok();
  }

 private:
  static MinimalTimeResult<S> found(MinimalTimeResult<S> r, S T) noexcept {
    r.found = true;
    r.duration = T;
    return r;
  }

  void build() noexcept {
    speed_ = {};
    accel_ = {};
    yaw_ = {};
    clear_ = {};
    for (int a = 0; a < 3; ++a) {
      const auto& K = fam_.cubics_in_T(a);
      detail::Bivariate<S, 6, 3> v{};
      detail::Bivariate<S, 5, 3> acc{};
      detail::Bivariate<S, 7, 3> d{};
      for (int m = 0; m <= 3; ++m) {
        for (int i = 0; i <= 6; ++i) v[i][m] = S(i + 1) * K(i + 1, m);
        for (int i = 0; i <= 5; ++i) acc[i][m] = S((i + 2) * (i + 1)) * K(i + 2, m);
        for (int i = 0; i <= 7; ++i) d[i][m] = K(i, m);
      }
      detail::add_product<S, 6, 3, 6, 3>(v, v, S(-1), speed_);
      detail::add_product<S, 5, 3, 5, 3>(acc, acc, S(-1), accel_);
      if (has_subject_) {
        d[0][0] -= subject_.position[a];
        d[1][1] -= subject_.velocity[a];
        d[2][2] -= S(0.5) * subject_.acceleration[a];
        detail::add_product<S, 7, 3, 7, 3>(d, d, S(1), clear_);
      }
    }
    speed_[0][2] += lim_.max_speed * lim_.max_speed;
    accel_[0][4] += lim_.max_acceleration * lim_.max_acceleration;
    clear_[0][0] -= radius_ * radius_;
    const auto& Ky = fam_.cubics_in_T(axis_yaw);
    for (int m = 0; m <= 3; ++m)
      for (int i = 0; i <= 6; ++i) yaw_[i][m] = S(i + 1) * Ky(i + 1, m);
  }

  detail::BoxClass classify(S a, S b, int depth, int budget) const noexcept {
    using detail::BoxClass;
    const S h = b - a;
    bool mixed = false;
    auto fold = [&](BoxClass c) {
      if (c == BoxClass::mixed) mixed = true;
      return c == BoxClass::infeasible;
    };
    const S tol = kRelativeTolerance<S>;
    if (std::isfinite(lim_.max_speed)) {
      const S l = lim_.max_speed * b;
      if (fold(detail::classify_box<S, 12, 6>(detail::to_box_bernstein<S, 12, 6>(speed_, a, h), tol * l * l, depth, budget)))
        return BoxClass::infeasible;
    }
    if (std::isfinite(lim_.max_acceleration)) {
      const S l = lim_.max_acceleration * b * b;
      if (fold(detail::classify_box<S, 10, 6>(detail::to_box_bernstein<S, 10, 6>(accel_, a, h), tol * l * l, depth, budget)))
        return BoxClass::infeasible;
    }
    if (std::isfinite(lim_.max_yaw_rate)) {
      for (int sign = -1; sign <= 1; sign += 2) {
        detail::Bivariate<S, 6, 3> g{};
        for (int i = 0; i <= 6; ++i)
          for (int m = 0; m <= 3; ++m) g[i][m] = S(sign) * yaw_[i][m];
        g[0][1] += lim_.max_yaw_rate;
        if (fold(detail::classify_box<S, 6, 3>(detail::to_box_bernstein<S, 6, 3>(g, a, h), tol * lim_.max_yaw_rate * b,
                                               depth, budget)))
          return BoxClass::infeasible;
      }
    }
    if (has_subject_) {
      if (fold(detail::classify_box<S, 14, 6>(detail::to_box_bernstein<S, 14, 6>(clear_, a, h),
                                              tol * radius_ * radius_, depth, budget)))
        return BoxClass::infeasible;
    }
    return mixed ? BoxClass::mixed : BoxClass::feasible;
  }

  MinSnapFamily<S> fam_;
  DynamicLimits<S> lim_;
  bool has_subject_;
  SubjectPrediction<S> subject_{};
  S radius_;
  detail::Bivariate<S, 12, 6> speed_{};
  detail::Bivariate<S, 10, 6> accel_{};
  detail::Bivariate<S, 6, 3> yaw_{};
  detail::Bivariate<S, 14, 6> clear_{};
};

}  // namespace act::planning
