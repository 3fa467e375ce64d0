// act/planning/bernstein.hpp: Bernstein-basis bounds that *certify* the sign of a polynomial.
//
// On [0, 1] a polynomial of degree n is sum_i b_i B_i^n(x), B_i^n = C(n,i) x^i (1-x)^(n-i).
// The b_i bound the polynomial (convex-hull property: min b_i <= p(x) <= max b_i), the end
// coefficients are the end values (b_0 = p(0), b_n = p(1)), and de Casteljau subdivision at
// 1/2 gives the coefficients on each half, which converge to the function quadratically.
// certify_nonnegative() uses the three facts to decide p >= 0 on [0, 1] for certain:
//   - every b_i >= -tol on a piece          -> p >= -tol on that piece (proof),
//   - an end coefficient < -tol on a piece  -> p < -tol at that point (witness),
//   - otherwise split, up to max_depth      -> still open: report `undecided`, which every
//                                              caller treats as infeasible (conservative).
// The only permissive slack is `tol` (callers pass 1e-10 of the squared limit, far above
// the rounding of these O(n^2) sums and far below any controller's resolution).
#pragma once

#include <act/planning/polynomial.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace act::planning {

namespace detail {

/// C(n, k) as a floating value; exact for the degrees used here (n <= 30).
template <typename S>
constexpr S binomial(int n, int k) noexcept {
  if (k < 0 || k > n) return S(0);
  if (k > n - k) k = n - k;
  S r = S(1);
  for (int i = 1; i <= k; ++i) r = r * S(n - k + i) / S(i);
  return r;
}

template <typename S, int N>
constexpr std::array<S, N + 1> binomial_row() noexcept {
  std::array<S, N + 1> r{};
  for (int k = 0; k <= N; ++k) r[k] = binomial<S>(N, k);
  return r;
}
/// C(N, k), k = 0..N, computed at compile time.
template <typename S, int N>
inline constexpr std::array<S, N + 1> kBinomialRow = binomial_row<S, N>();

template <typename S, int N>
constexpr std::array<std::array<S, N + 1>, N + 1> to_bernstein_matrix() noexcept {
  std::array<std::array<S, N + 1>, N + 1> m{};
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= i; ++j) m[i][j] = binomial<S>(i, j) / binomial<S>(N, j);
  return m;
}
/// Monomial -> Bernstein matrix on [0, 1] (lower triangular), computed at compile time.
template <typename S, int N>
inline constexpr std::array<std::array<S, N + 1>, N + 1> kToBernstein = to_bernstein_matrix<S, N>();

}  // namespace detail

/// Bernstein coefficients on [0, 1] of a polynomial of degree N.
template <typename S, int N>
using Bernstein = std::array<S, N + 1>;

/// Monomial -> Bernstein on [0, 1]: b_i = sum_{j<=i} C(i,j)/C(N,j) a_j.
template <typename S, int N>
constexpr Bernstein<S, N> to_bernstein(const Polynomial<S, N>& p) noexcept {
  Bernstein<S, N> b{};
  const auto& m = detail::kToBernstein<S, N>;
  for (int i = 0; i <= N; ++i) {
    S s = S(0);
    for (int j = 0; j <= i; ++j) s += m[i][j] * p.c[j];
    b[i] = s;
  }
  return b;
}

/// Derivative in Bernstein form: d_i = N (b_{i+1} - b_i).
template <typename S, int N>
constexpr Bernstein<S, (N > 0 ? N - 1 : 0)> bernstein_derivative(const Bernstein<S, N>& b) noexcept {
  Bernstein<S, (N > 0 ? N - 1 : 0)> d{};
  for (int i = 0; i < N; ++i) d[i] = S(N) * (b[i + 1] - b[i]);
  return d;
}

/// Product in Bernstein form: c_k = sum_{i+j=k} C(M,i) C(N,j) / C(M+N,k) a_i b_j.
template <typename S, int M, int N>
constexpr Bernstein<S, M + N> bernstein_product(const Bernstein<S, M>& a, const Bernstein<S, N>& b) noexcept {
  const auto& cm = detail::kBinomialRow<S, M>;
  const auto& cn = detail::kBinomialRow<S, N>;
  const auto& cmn = detail::kBinomialRow<S, M + N>;
  Bernstein<S, N> bw{};
  for (int j = 0; j <= N; ++j) bw[j] = cn[j] * b[j];
  Bernstein<S, M + N> c{};
  for (int i = 0; i <= M; ++i) {
    const S ai = a[i] * cm[i];
    for (int j = 0; j <= N; ++j) c[i + j] += ai * bw[j];
  }
  for (int k = 0; k <= M + N; ++k) c[k] /= cmn[k];
  return c;
}

/// Square in Bernstein form (the product with itself, using its symmetry).
template <typename S, int N>
constexpr Bernstein<S, 2 * N> bernstein_square(const Bernstein<S, N>& a) noexcept {
  const auto& cn = detail::kBinomialRow<S, N>;
  const auto& c2n = detail::kBinomialRow<S, 2 * N>;
  Bernstein<S, N> w{};
  for (int i = 0; i <= N; ++i) w[i] = cn[i] * a[i];
  Bernstein<S, 2 * N> c{};
  for (int i = 0; i <= N; ++i) {
    c[2 * i] += w[i] * w[i];
    const S wi2 = S(2) * w[i];
    for (int j = i + 1; j <= N; ++j) c[i + j] += wi2 * w[j];
  }
  for (int k = 0; k <= 2 * N; ++k) c[k] /= c2n[k];
  return c;
}

/// Value at x in [0, 1] (de Casteljau; stable).
template <typename S, int N>
constexpr S bernstein_value(Bernstein<S, N> b, S x) noexcept {
  for (int r = 1; r <= N; ++r)
    for (int i = 0; i <= N - r; ++i) b[i] = (S(1) - x) * b[i] + x * b[i + 1];
  return b[0];
}

/// Splits at 1/2: `left` and `right` hold the coefficients on [0, 1/2] and [1/2, 1].
template <typename S, int N>
constexpr void bernstein_split(const Bernstein<S, N>& b, Bernstein<S, N>& left, Bernstein<S, N>& right) noexcept {
  Bernstein<S, N> w = b;
  left[0] = w[0];
  right[N] = w[N];
  for (int r = 1; r <= N; ++r) {
    for (int i = 0; i <= N - r; ++i) w[i] = S(0.5) * (w[i] + w[i + 1]);
    left[r] = w[0];
    right[N - r] = w[N - r];
  }
}

/// Outcome of a certified sign test.
enum class SignCertificate : unsigned char {
  nonnegative,  ///< proven p >= -tol on all of [0, 1]
  negative,     ///< a point x with p(x) < -tol was found (witness)
  undecided,    ///< subdivision depth exhausted; callers treat this as a violation
};

/// Decides p >= -tol on [0, 1] for p given by Bernstein coefficients. On `negative`,
/// `witness` is a point where p < -tol. Iterative, fixed-size stack, no allocation.
template <typename S, int N>
SignCertificate certify_nonnegative(const Bernstein<S, N>& b, S tol, S& witness, int max_depth = 20) noexcept {
  constexpr int kMaxDepth = 30;
  max_depth = std::clamp(max_depth, 0, kMaxDepth);
  // A non-finite coefficient (NaN input, or overflow from huge inputs) proves nothing:
  // every comparison below must fail closed, so refuse it up front.
  if (!(tol >= S(0)) || !std::isfinite(tol)) { witness = S(0.5); return SignCertificate::undecided; }
  for (int i = 0; i <= N; ++i)
    if (!std::isfinite(b[i])) { witness = S(0.5); return SignCertificate::undecided; }
  {  // fast path: decided by the coefficients on [0, 1] themselves
    if (b[0] < -tol) { witness = S(0); return SignCertificate::negative; }
    if (b[N] < -tol) { witness = S(1); return SignCertificate::negative; }
    bool all = true;
    for (int i = 1; i < N; ++i) all = all && b[i] >= -tol;
    if (all) return SignCertificate::nonnegative;
  }
  struct Piece {
    Bernstein<S, N> b;
    S lo, width;
    int depth;
  };
  std::array<Piece, kMaxDepth + 2> stack;  // depth-first: at most one pending right half per level
  int top = 0;
  stack[top++] = Piece{b, S(0), S(1), 0};
  bool open = false;
  while (top > 0) {
    const Piece p = stack[--top];
    if (p.b[0] < -tol) { witness = p.lo; return SignCertificate::negative; }
    if (p.b[N] < -tol) { witness = p.lo + p.width; return SignCertificate::negative; }
    bool proven = true;  // written so that a NaN (overflow in the split) is never "proven"
    for (int i = 0; i <= N; ++i) proven = proven && p.b[i] >= -tol;
    if (proven) continue;  // proven on this piece
    if (p.depth >= max_depth) { open = true; witness = p.lo + S(0.5) * p.width; continue; }
    Piece l{{}, p.lo, S(0.5) * p.width, p.depth + 1};
    Piece r{{}, p.lo + S(0.5) * p.width, S(0.5) * p.width, p.depth + 1};
    bernstein_split<S, N>(p.b, l.b, r.b);
    stack[top++] = r;
    stack[top++] = l;
  }
  return open ? SignCertificate::undecided : SignCertificate::nonnegative;
}

}  // namespace act::planning
