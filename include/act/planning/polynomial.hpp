// act/planning/polynomial.hpp: a fixed-degree polynomial in the monomial basis.
//
// Eq. 7 of the paper writes one trajectory axis as f(t) = sum_j p_j t^j. act stores every
// segment in *normalised* time tau = t / T in [0, 1] (see min_snap_segment.hpp): the
// coefficients then all carry the unit of position, which keeps the min-snap solves and
// the Bernstein bounds well conditioned for T from milliseconds to minutes.
#pragma once

#include <array>
#include <cstddef>

namespace act::planning {

/// p(x) = sum_{j=0}^{Degree} c[j] x^j. Fixed size, no allocation, trivially copyable.
template <typename S, int Degree>
struct Polynomial {
  static_assert(Degree >= 0, "Polynomial degree must be non-negative");
  static constexpr int degree = Degree;
  std::array<S, Degree + 1> c{};  ///< monomial coefficients, ascending powers

  /// Value at x (Horner).
  constexpr S operator()(S x) const noexcept {
    S v = c[Degree];
    for (int j = Degree - 1; j >= 0; --j) v = v * x + c[j];
    return v;
  }

  /// The order-th derivative at x, without forming the derivative polynomial.
  constexpr S derivative(S x, int order) const noexcept {
    if (order > Degree) return S(0);
    S v = S(0);
    for (int j = Degree; j >= order; --j) {
      S falling = S(1);  // j! / (j - order)!
      for (int m = 0; m < order; ++m) falling *= S(j - m);
      v = v * x + falling * c[j];
    }
    return v;
  }

  /// The derivative polynomial (degree Degree-1; a constant's derivative is the zero constant).
  constexpr Polynomial<S, (Degree > 0 ? Degree - 1 : 0)> derivative() const noexcept {
    Polynomial<S, (Degree > 0 ? Degree - 1 : 0)> d{};
    for (int j = 1; j <= Degree; ++j) d.c[j - 1] = S(j) * c[j];
    return d;
  }
};

}  // namespace act::planning
