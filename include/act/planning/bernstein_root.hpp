// act/planning/bernstein_root.hpp: a polynomial proven negative from a point up to (nearly) its
// first root above it.
//
// Beyond the paper: the "jump" of the minimal-time sweep (minimal_time.hpp). A constraint row
// p(T) = G(tau, T) + tol(T) broken at T is proven broken on [T, r), so the sweep moves to r;
// detail::first_root_above finds r by Bernstein hull clipping (the convex-hull property of
// bernstein.hpp on a window). Its own header: a fact about one polynomial, not about segments
// or the search. noexcept, fixed size, no allocation.
#pragma once

#include <act/planning/bernstein.hpp>
#include <act/planning/polynomial.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace act::planning {

namespace detail {

/// p(a + w u) in Bernstein form on u in [0, 1] (Taylor shift and scale by Horner, then the
/// monomial -> Bernstein matrix).
template <typename S, int M>
Bernstein<S, M> bernstein_on(const Polynomial<S, M>& p, S a, S w) noexcept {
  Polynomial<S, M> u{};
  for (int m = M; m >= 0; --m) {
    for (int j = M; j >= 1; --j) u.c[j] = u.c[j] * a + u.c[j - 1] * w;
    u.c[0] = u.c[0] * a + p.c[m];
  }
  return to_bernstein<S, M>(u);
}

/// For p with p(a) < 0: a point r in (a, b] with p < 0 *proven* on [a, r) (on [a, b] when
/// `whole`), as close to the first root of p above a as the proofs get. Each step converts p
/// on a window [a, a + w] to Bernstein form: all coefficients < 0 proves the window; else the
/// line from (0, b_0) through the steepest control point lies above the control polygon, so
/// above p (convex hull), and proves p < 0 up to where it crosses zero (Bezier clipping from
/// the left). The next window is twice the Newton step, so near a simple root the proven
/// point converges quadratically. Returns a (no progress) when p(a) < 0 cannot be shown.
template <typename S, int M>
S first_root_above(const Polynomial<S, M>& p, S a, S b, bool& whole) noexcept {
  whole = false;
  // Window: twice the Newton step, at most [a, 2a] (a > 0: T is a duration), so the
  // Bernstein bounds stay local.
  auto window = [](S v, S d, S at, S fallback) {
    const S newton = d > S(0) ? -v / d : std::numeric_limits<S>::infinity();
    return std::min(newton < fallback ? S(2) * newton : fallback, at);
  };
  S w = window(p(a), p.derivative(a, 1), a, a);
  for (int it = 0; it < 48; ++it) {
    w = std::min(w, b - a);
    if (!(w > S(0))) return a;
    const Bernstein<S, M> B = bernstein_on<S, M>(p, a, w);
    if (!(B[0] < S(0))) return a;
    bool all_negative = true;
    S slope = -std::numeric_limits<S>::infinity();  // max_i (b_i - b_0) / i
    for (int i = 1; i <= M; ++i) {
      all_negative = all_negative && B[i] < S(0);
      slope = std::max(slope, (B[i] - B[0]) / S(i));
    }
    if (all_negative) {
      if (a + w >= b) {
        whole = true;
        return b;
      }
      a += w;
      w *= S(2);
      continue;
    }
    if (!(slope > S(0)) || !std::isfinite(slope)) return a;  // NaN: prove nothing more
    const S u1 = std::min(-B[0] / (slope * S(M)), S(1));  // line b_0 + M slope u reaches 0
    const S step = u1 * w * (S(1) - S(1e-12));
    if (!(step > S(0))) return a;
    a += step;
    if (step <= S(1e-9) * a) return a;  // converged (to 1e-9 relative)
    const S v = p(a);
    if (!(v < S(0))) return a;
    w = window(v, p.derivative(a, 1), a, w - step);
  }
  return a;
}

}  // namespace detail

}  // namespace act::planning
