// act/planning/minimal_time_branch_and_bound.hpp: the minimal feasible duration by branch and
// bound over T with bivariate (tensor-Bernstein) certificates.
//
// Beyond the paper (minimal_time.hpp says why). Every coefficient of the segment is a cubic in
// T (closed_form.hpp), so each constraint is a bivariate polynomial G(tau, T). The search
// (detail::BranchAndBoundSearch) was the default before the sweep (MinimalTimeSearch,
// minimal_time.hpp); it stays as the sweep's fallback for the rare family the sweep does not
// settle and as the reference of tests/planning/test_minimal_time.cpp. Over T, leftmost
// interval first:
//   - the left end Ta passes the univariate certified checks -> it is the answer;
//   - else the constraint broken at Ta, at the same tau, is tested as a polynomial in T
//     over [Ta, Tb] (one row of G in Bernstein form): all < 0 proves [Ta, Tb] infeasible;
//   - else a tensor-Bernstein box test of that constraint (tau strips, end rows) may;
//   - else split T, down to the resolution dT; a leaf still open is counted as `unresolved`.
// Its own header: a second, complete search with its own machinery (bivariate products, box
// conversion and classification) that the sweep needs only as its fallback. noexcept, fixed
// size, no allocation.
#pragma once

#include <act/planning/bernstein.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/minimal_time_types.hpp>
#include <act/planning/polynomial.hpp>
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
  {  // fast path on the whole box
    S r0 = B[0][0], rN = B[N][0], mn = B[0][0];
    for (int m = 0; m <= M; ++m) { r0 = std::max(r0, B[0][m]); rN = std::max(rN, B[N][m]); }
    if (r0 < -tol || rN < -tol) return BoxClass::infeasible;
    for (int i = 0; i <= N; ++i)
      for (int m = 0; m <= M; ++m) mn = std::min(mn, B[i][m]);
    if (mn >= -tol) return BoxClass::feasible;
  }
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

/// The reference search (branch and bound over T with bivariate certificates; see the file
/// comment): the previous default, kept as the fallback of MinimalTimeSearch for the rare
/// family its sweep does not settle, and as the reference of the equivalence test.
/// Precomputes the bivariate constraints of one family; fixed size, no allocation.
template <typename S>
class BranchAndBoundSearch : public SegmentFamilyCheck<S> {
  using Base = SegmentFamilyCheck<S>;
  using Base::fam_;
  using Base::lim_;
  using Base::has_subject_;
  using Base::subjects_;
  using Base::radius_;

 public:
  using Base::check;
  using Base::certified;
  /// subject == nullptr: dynamics only (no safety sphere).
  BranchAndBoundSearch(const MinSnapFamily<S>& fam, const DynamicLimits<S>& lim, const SubjectPrediction<S>* subject,
                    S radius) noexcept
      : Base(fam, lim, subject, radius) {
    build();
  }
  /// subjects == nullptr or empty: dynamics only.
  BranchAndBoundSearch(const MinSnapFamily<S>& fam, const DynamicLimits<S>& lim, const SubjectSet<S>* subjects,
                    S radius) noexcept
      : Base(fam, lim, subjects, radius) {
    build();
  }

  MinimalTimeResult<S> run(const MinimalTimeParams<S>& o) const noexcept {
    MinimalTimeResult<S> res;
    if (!o.valid()) return res;
    struct Interval { S a, b; };
    constexpr int kStack = 64;
    std::array<Interval, kStack> stack;
    int top = 0;
    stack[top++] = Interval{o.min_duration, o.max_duration};
    S cached_T = -S(1);  // the left end repeats while descending a left spine
    CheckResult<S> cached{};
    while (top > 0 && res.intervals < o.max_intervals) {
      const Interval iv = stack[--top];
      ++res.intervals;
      // Everything left of iv.a is already proven infeasible (leftmost first), so a
      // feasible iv.a is the answer.
      if (iv.a != cached_T) {
        cached = check(iv.a, o.certify_depth);
        cached_T = iv.a;
      }
      const CheckResult<S> at_a = cached;
      if (at_a.ok()) return found(res, iv.a);
      // Cheap proof for the whole interval: the constraint broken at iv.a, at the same
      // tau, stays broken for every T in [a, b] (a row of the bivariate polynomial).
      if (!at_a.undecided && row_infeasible_at(at_a, iv.a, iv.a, iv.b)) continue;
      // Box test of that constraint (tensor Bernstein, tau strips) where the row could not.
      if (box_infeasible(at_a, iv.a, iv.b, o.tau_depth, o.tau_budget)) continue;
      if (iv.b - iv.a <= o.resolution || top + 2 > kStack) {  // leaf: try harder, then give up
        const CheckResult<S> at_b = check(iv.b, o.certify_depth);
        if (at_b.ok()) return found(res, iv.b);
        if (!at_b.undecided && row_infeasible_at(at_b, iv.b, iv.a, iv.b)) continue;
        if (box_infeasible(at_a, iv.a, iv.b, o.tau_depth, 8 * o.tau_budget + 8)) continue;
        if ((at_b.violation != at_a.violation || at_b.subject != at_a.subject) &&
            box_infeasible(at_b, iv.a, iv.b, o.tau_depth, 8 * o.tau_budget + 8))
          continue;
        ++res.unresolved;
        continue;
      }
      const S mid = S(0.5) * (iv.a + iv.b);
      stack[top++] = Interval{mid, iv.b};
      stack[top++] = Interval{iv.a, mid};
    }
    res.unresolved += top;  // budget exhausted: the pending intervals were never decided
    return res;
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
      for (int s = 0; s < subjects_.size(); ++s) {  // |f - s_i|^2, one constraint per subject
        detail::Bivariate<S, 7, 3> di = d;
        di[0][0] -= subjects_[s].position[a];
        di[1][1] -= subjects_[s].velocity[a];
        di[2][2] -= S(0.5) * subjects_[s].acceleration[a];
        detail::add_product<S, 7, 3, 7, 3>(di, di, S(1), clear_[static_cast<std::size_t>(s)]);
      }
    }
    speed_[0][2] += lim_.max_speed * lim_.max_speed;
    accel_[0][4] += lim_.max_acceleration * lim_.max_acceleration;
    for (auto& c : clear_) c[0][0] -= radius_ * radius_;
    const auto& Ky = fam_.cubics_in_T(axis_yaw);
    for (int m = 0; m <= 3; ++m)
      for (int i = 0; i <= 6; ++i) yaw_[i][m] = S(i + 1) * Ky(i + 1, m);
  }

  /// G(tau_w, T) < -tol for all T in [a, b], for the constraint `w` found broken at T = Tw
  /// (tau_w = w.time / Tw).
  bool row_infeasible_at(const CheckResult<S>& w, S Tw, S a, S b) const noexcept {
    const S tau = std::clamp(w.time / Tw, S(0), S(1));
    const S tol = kRelativeTolerance<S>;
    switch (w.violation) {
      case Violation::speed: {
        const S l = lim_.max_speed * b;
        return row_negative<12, 6>(speed_, tau, a, b, tol * l * l);
      }
      case Violation::acceleration: {
        const S l = lim_.max_acceleration * b * b;
        return row_negative<10, 6>(accel_, tau, a, b, tol * l * l);
      }
      case Violation::yaw_rate:
        for (int sign = -1; sign <= 1; sign += 2) {
          detail::Bivariate<S, 6, 3> g{};
          for (int i = 0; i <= 6; ++i)
            for (int m = 0; m <= 3; ++m) g[i][m] = S(sign) * yaw_[i][m];
          g[0][1] += lim_.max_yaw_rate;
          if (row_negative<6, 3>(g, tau, a, b, tol * lim_.max_yaw_rate * b)) return true;
        }
        return false;
      case Violation::clearance:
        return has_subject_ && row_negative<14, 6>(clear_of(w), tau, a, b, tol * radius_ * radius_);
      case Violation::none: return false;
    }
    return false;
  }

  template <int N, int M>
  static bool row_negative(const detail::Bivariate<S, N, M>& g, S tau, S a, S b, S tol) noexcept {
    std::array<S, M + 1> q{};  // G(tau, T) = sum_m q_m T^m
    for (int m = 0; m <= M; ++m) {
      S v = g[N][m];
      for (int i = N - 1; i >= 0; --i) v = v * tau + g[i][m];
      q[m] = v;
    }
    Polynomial<S, M> u{};  // q(a + (b - a) u)
    const S h = b - a;
    for (int m = M; m >= 0; --m) {
      for (int j = M; j >= 1; --j) u.c[j] = u.c[j] * a + u.c[j - 1] * h;
      u.c[0] = u.c[0] * a + q[m];
    }
    const Bernstein<S, M> bu = to_bernstein<S, M>(u);
    for (int m = 0; m <= M; ++m)
      if (!(bu[m] < -tol)) return false;
    return true;
  }

  /// The clearance constraint of the subject that `w` names.
  const detail::Bivariate<S, 14, 6>& clear_of(const CheckResult<S>& w) const noexcept {
    return clear_[static_cast<std::size_t>(std::clamp(w.subject, 0, kMaxSubjects - 1))];
  }

  /// Proves the constraint broken in `w` violated for every T in [a, b] (at some tau), or answers false.
  bool box_infeasible(const CheckResult<S>& w, S a, S b, int depth, int budget) const noexcept {
    using detail::BoxClass;
    const Violation v = w.violation;
    const S h = b - a;
    const S tol = kRelativeTolerance<S>;
    switch (v) {
      case Violation::speed: {
        const S l = lim_.max_speed * b;
        return detail::classify_box<S, 12, 6>(detail::to_box_bernstein<S, 12, 6>(speed_, a, h), tol * l * l, depth,
                                              budget) == BoxClass::infeasible;
      }
      case Violation::acceleration: {
        const S l = lim_.max_acceleration * b * b;
        return detail::classify_box<S, 10, 6>(detail::to_box_bernstein<S, 10, 6>(accel_, a, h), tol * l * l, depth,
                                              budget) == BoxClass::infeasible;
      }
      case Violation::yaw_rate:
        for (int sign = -1; sign <= 1; sign += 2) {
          detail::Bivariate<S, 6, 3> g{};
          for (int i = 0; i <= 6; ++i)
            for (int m = 0; m <= 3; ++m) g[i][m] = S(sign) * yaw_[i][m];
          g[0][1] += lim_.max_yaw_rate;
          if (detail::classify_box<S, 6, 3>(detail::to_box_bernstein<S, 6, 3>(g, a, h), tol * lim_.max_yaw_rate * b,
                                            depth, budget) == BoxClass::infeasible)
            return true;
        }
        return false;
      case Violation::clearance:
        return has_subject_ && detail::classify_box<S, 14, 6>(detail::to_box_bernstein<S, 14, 6>(clear_of(w), a, h),
                                                              tol * radius_ * radius_, depth,
                                                              budget) == BoxClass::infeasible;
      case Violation::none: return false;
    }
    return false;
  }

  detail::Bivariate<S, 12, 6> speed_{};
  detail::Bivariate<S, 10, 6> accel_{};
  detail::Bivariate<S, 6, 3> yaw_{};
  std::array<detail::Bivariate<S, 14, 6>, kMaxSubjects> clear_{};
};

}  // namespace detail

}  // namespace act::planning
