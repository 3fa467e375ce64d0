// act/planning/forecast.hpp: a plan's predicted distance to the subjects over a horizon.
//
// The look-ahead of SafetyGuard (safety_guard.hpp) and the ranking of EscapePlanner's
// candidates (escape.hpp): a plan is a segment flown from its local time t0, then hovering at
// its end; its distance to the nearest subject's predicted centre is sampled over [0, H]
// (ClearanceForecast: the minimum and the distance at the horizon). A choice criterion, not a
// certificate (safety_sphere.hpp certifies). The grid helpers evaluate the same expressions
// for many candidates at once, bit for bit.
#pragma once

#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/min_snap_segment.hpp>
#include <act/planning/polynomial.hpp>
#include <act/planning/subjects.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace act::planning {

/// What a plan's distance to the predicted subject does over the horizon.
template <typename S>
struct ClearanceForecast {
  S minimum = std::numeric_limits<S>::infinity();  ///< m, smallest distance over [0, horizon]
  S final = std::numeric_limits<S>::infinity();    ///< m, distance at the horizon
  /// Ranking of two plans: the larger minimum; at an equal minimum (e.g. both set by the
  /// distance now, inside the sphere) the one further away at the end of the horizon.
  static constexpr S tie = S(1e-3);  ///< m: minima closer than this are equal
  bool better_than(const ClearanceForecast& o, S by = S(0)) const noexcept {
    if (minimum > o.minimum + std::max(by, tie)) return true;
    return minimum >= o.minimum - tie && final > o.final + by;
  }
};

namespace detail {
/// The squared distance of predicted_clearance's sample k (of `samples` over the horizon):
/// one normalised time, the three axes' Horner sums. The one expression every sample of the
/// forecast uses, so a subset of samples bounds the full minimum exactly.
template <typename S, int N>
S clearance_sample2(const MinSnapSegment<S>& seg, S t0, const SubjectSet<S, N>& subjects, S horizon, int samples,
                    int k) noexcept {
  const S T = seg.duration();
  const auto& cx = seg.axis(axis_x).c;
  const auto& cy = seg.axis(axis_y).c;
  const auto& cz = seg.axis(axis_z).c;
  const S t = horizon * S(k) / S(samples);
  const S tau = T > S(0) ? std::min((t0 + t) / T, S(1)) : S(0);
  S x = cx[7], y = cy[7], z = cz[7];
  for (int j = 6; j >= 0; --j) {
    x = x * tau + cx[j];
    y = y * tau + cy[j];
    z = z * tau + cz[j];
  }
  S best = std::numeric_limits<S>::infinity();
  for (int i = 0; i < subjects.size(); ++i) {
    const Vec3<S> s = subjects[i].at(t);
    const S d2 = (x - s.x()) * (x - s.x()) + (y - s.y()) * (y - s.y()) + (z - s.z()) * (z - s.z());
    best = i == 0 ? d2 : std::min(best, d2);
  }
  return best;
}

/// The sample times of a forecast over [0, horizon] and each subject's predicted centre at
/// each (the same expressions as clearance_sample2), computed once for many candidates.
template <typename S>
struct ForecastGrid {
  static constexpr int kMaxSamples = 64;
  int samples = 0;
  int subjects = 0;
  std::array<S, kMaxSamples + 1> t{};
  std::array<std::array<Vec3<S>, kMaxSamples + 1>, kMaxSubjects> subject{};  ///< [subject][sample]
  template <int N>
  bool set(const SubjectSet<S, N>& s, S horizon, int n) noexcept {
    static_assert(N <= kMaxSubjects, "at most kMaxSubjects subjects");
    if (n < 1 || n > kMaxSamples) return false;
    samples = n;
    subjects = s.size();
    for (int k = 0; k <= n; ++k) t[k] = horizon * S(k) / S(n);
    for (int i = 0; i < subjects; ++i)
      for (int k = 0; k <= n; ++k) subject[static_cast<std::size_t>(i)][k] = s[i].at(t[k]);
    return true;
  }
  /// The smallest squared distance from (x, y, z) to the subjects at sample k.
  S min2(S x, S y, S z, int k) const noexcept {
    S best = std::numeric_limits<S>::infinity();
    for (int i = 0; i < subjects; ++i) {
      const Vec3<S>& s = subject[static_cast<std::size_t>(i)][k];
      const S d2 = (x - s.x()) * (x - s.x()) + (y - s.y()) * (y - s.y()) + (z - s.z()) * (z - s.z());
      best = i == 0 ? d2 : std::min(best, d2);
    }
    return best;
  }
};

/// clearance_sample2 with t0 = 0 on a grid, for a segment whose end point (its position at
/// tau = 1, by the same Horner sums) is `end`: samples after the segment's end reuse it.
template <typename S>
S grid_sample2(const MinSnapSegment<S>& seg, const Vec3<S>& end, const ForecastGrid<S>& g, int k) noexcept {
  const S T = seg.duration();
  const S tau = T > S(0) ? std::min((S(0) + g.t[k]) / T, S(1)) : S(0);
  S x, y, z;
  if (tau == S(1)) {
    x = end.x();
    y = end.y();
    z = end.z();
  } else {
    const auto& cx = seg.axis(axis_x).c;
    const auto& cy = seg.axis(axis_y).c;
    const auto& cz = seg.axis(axis_z).c;
    x = cx[7], y = cy[7], z = cz[7];
    for (int j = 6; j >= 0; --j) {
      x = x * tau + cx[j];
      y = y * tau + cy[j];
      z = z * tau + cz[j];
    }
  }
  return g.min2(x, y, z, k);
}

/// The segment's position at tau = 1 by the Horner sums of clearance_sample2.
template <typename S>
Vec3<S> end_point(const MinSnapSegment<S>& seg) noexcept {
  const auto& cx = seg.axis(axis_x).c;
  const auto& cy = seg.axis(axis_y).c;
  const auto& cz = seg.axis(axis_z).c;
  const S tau = S(1);
  S x = cx[7], y = cy[7], z = cz[7];
  for (int j = 6; j >= 0; --j) {
    x = x * tau + cx[j];
    y = y * tau + cy[j];
    z = z * tau + cz[j];
  }
  return {x, y, z};
}

/// predicted_clearance(seg, 0, subject, horizon, samples, stride, argmin) on a grid: the same
/// numbers, bit for bit.
template <typename S>
ClearanceForecast<S> grid_clearance(const MinSnapSegment<S>& seg, const Vec3<S>& end, const ForecastGrid<S>& g,
                                    int stride, int* argmin = nullptr) noexcept {
  S best2 = std::numeric_limits<S>::infinity(), last2 = best2;
  for (int k = 0;; k = std::min(k + std::max(stride, 1), g.samples)) {
    last2 = grid_sample2(seg, end, g, k);
    if (last2 < best2 && argmin != nullptr) *argmin = k;
    best2 = std::min(best2, last2);
    if (k == g.samples) break;
  }
  ClearanceForecast<S> f;
  f.minimum = std::sqrt(best2);
  f.final = std::sqrt(last2);
  return f;
}

/// Every sample of grid_sample2 at once, into d2[0..samples] (Horner across the samples,
/// which vectorises; the same operations per sample, so the same numbers). `tau[k]` must be
/// the normalised times min((0 + t_k) / T, 1) of the segment's duration T.
template <typename S>
void grid_all2(const MinSnapSegment<S>& seg, const std::array<S, ForecastGrid<S>::kMaxSamples + 1>& tau,
               const ForecastGrid<S>& g, std::array<S, ForecastGrid<S>::kMaxSamples + 1>& d2) noexcept {
  constexpr int N = ForecastGrid<S>::kMaxSamples + 1;
  const int n = g.samples + 1;
  std::array<S, N> x, y, z;
  const auto& cx = seg.axis(axis_x).c;
  const auto& cy = seg.axis(axis_y).c;
  const auto& cz = seg.axis(axis_z).c;
  for (int k = 0; k < n; ++k) {
    x[k] = cx[7];
    y[k] = cy[7];
    z[k] = cz[7];
  }
  for (int j = 6; j >= 0; --j)
    for (int k = 0; k < n; ++k) {
      x[k] = x[k] * tau[k] + cx[j];
      y[k] = y[k] * tau[k] + cy[j];
      z[k] = z[k] * tau[k] + cz[j];
    }
  for (int k = 0; k < n; ++k) {
    const Vec3<S>& s = g.subject[0][k];
    d2[k] = (x[k] - s.x()) * (x[k] - s.x()) + (y[k] - s.y()) * (y[k] - s.y()) + (z[k] - s.z()) * (z[k] - s.z());
  }
  for (int i = 1; i < g.subjects; ++i)
    for (int k = 0; k < n; ++k) {
      const Vec3<S>& s = g.subject[static_cast<std::size_t>(i)][k];
      d2[k] = std::min(d2[k], (x[k] - s.x()) * (x[k] - s.x()) + (y[k] - s.y()) * (y[k] - s.y()) +
                                  (z[k] - s.z()) * (z[k] - s.z()));
    }
}

/// The rest-end segments from one start state, linear in their displacement (escape.hpp's
/// candidates). closed_form.hpp's cubics take the target only through pf - p0, so per axis
///   x(tau) = p0 + d h(tau) + v0 g1(tau) + a0 g2(tau) + j0 g3(tau),   d = pf - p0,
/// with h = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 and g1..3 the responses (over the
/// duration T, its powers included) to the start's velocity, acceleration and jerk.
/// RestResponses tabulates h, g1..3 once per duration at the forecast's sample times and their
/// first two derivatives in tau at the dynamics witness times (sampled_violation's 6, then
/// dense_violation's 17); RestStart adds one start state and the subjects' predicted centres;
/// a candidate's forecast sample is then three multiply-adds per subject, its witnesses six.
/// The same values as the segment's Horner sums up to rounding, not bit for bit: a caller that
/// must decide as the exact sums would compares with a margin (RestStart::error) and falls
/// back to them inside it.
template <typename S>
struct RestResponses {
  static constexpr int K = ForecastGrid<S>::kMaxSamples + 1;
  static constexpr int kSampled = 6, kDense = 16, kWitness = kSampled + kDense + 1;
  S T;
  std::array<S, K> tau, h, g1, g2, g3;  ///< at the forecast's sample times min(t_k / T, 1)
  /// d/dtau (1) and d2/dtau2 (2) at the witness times.
  std::array<S, kWitness> wtau, h1, g11, g21, g31, h2, g12, g22, g32;
  /// d/dtau and d2/dtau2 of h, g1, g2, g3 (monomial, ascending), for any other time.
  std::array<Polynomial<S, 6>, 4> d1;
  std::array<Polynomial<S, 5>, 4> d2;

  /// The tables of the duration T for the forecast's sample times `grid_t` (ForecastGrid::t,
  /// n + 1 of them): h, g1, g2, g3 from closed_form.hpp's cubics with one unit input each.
  void set(S duration, const std::array<S, K>& grid_t, int n) noexcept {
    T = duration;
    const Eigen::Matrix<S, 4, 1> powers(S(1), T, T * T, T * T * T);
    std::array<Polynomial<S, 7>, 4> resp;
    for (int q = 0; q < 4; ++q) {
      const Eigen::Matrix<S, 8, 1> c =
          MinSnapFamily<S>::cubics(S(0), S(q == 1), S(q == 2), S(q == 3), S(q == 0), EndCondition::rest) * powers;
      for (int j = 0; j < 8; ++j) resp[q].c[j] = c[j];
    }
    for (int q = 0; q < 4; ++q) {
      for (int j = 1; j <= 7; ++j) d1[q].c[j - 1] = S(j) * resp[q].c[j];
      for (int j = 2; j <= 7; ++j) d2[q].c[j - 2] = S(j * (j - 1)) * resp[q].c[j];
    }
    for (int k = 0; k <= n; ++k) {
      tau[k] = std::min((S(0) + grid_t[k]) / T, S(1));
      h[k] = resp[0](tau[k]);
      g1[k] = resp[1](tau[k]);
      g2[k] = resp[2](tau[k]);
      g3[k] = resp[3](tau[k]);
    }
    for (int m = 0; m < kWitness; ++m) {
      const S t = m < kSampled ? (S(m) + S(0.5)) / S(kSampled) : S(m - kSampled) / S(kDense);
      wtau[m] = t;
      h1[m] = d1[0](t), g11[m] = d1[1](t), g21[m] = d1[2](t), g31[m] = d1[3](t);
      h2[m] = d2[0](t), g12[m] = d2[1](t), g22[m] = d2[2](t), g32[m] = d2[3](t);
    }
  }
};

/// One start state on RestResponses' tables (see there), against the subjects of a grid.
template <typename S, int N>
struct RestStart {
  static constexpr int K = RestResponses<S>::K, kWitness = RestResponses<S>::kWitness;
  int samples, subjects;
  std::array<std::array<std::array<S, K>, 3>, N> r;  ///< [subject][axis][k]: zero displacement minus the subject
  std::array<std::array<S, kWitness>, 3> v, a;        ///< [axis][m]: zero displacement, d/dtau and d2/dtau2
  std::array<Vec3<S>, 3> start;                        ///< v0, a0, j0 (vertex refinement)

  /// A bound on the difference between these tables and the exact Horner sums (the distance of
  /// a forecast sample, a Bernstein coefficient of the segment's z) for displacements up to
  /// `max_len` and durations up to `max_T`: the segment's coefficients are at most ~300x its
  /// inputs (closed_form.hpp's inverse), their sums round to ~1e-15 of that; this is 1e-11 of
  /// it (test_planning_escape measures the gap: ~1e-6 of this margin).
  template <int M>
  static S error(const DroneState<S>& s, const SubjectSet<S, M>& subjects, S horizon, S max_len, S max_T) noexcept {
    const S scale = s.position.cwiseAbs().maxCoeff() +
                    S(300) * (max_len + (s.velocity.cwiseAbs().maxCoeff() +
                                         (s.acceleration.cwiseAbs().maxCoeff() + s.jerk.cwiseAbs().maxCoeff() * max_T) *
                                             max_T) *
                                            max_T);
    S sub = S(0);
    for (int i = 0; i < subjects.size(); ++i)
      sub = std::max(sub, subjects[i].position.cwiseAbs().maxCoeff() +
                              (subjects[i].velocity.cwiseAbs().maxCoeff() +
                               subjects[i].acceleration.cwiseAbs().maxCoeff() * horizon) *
                                  horizon);
    return S(1e-11) * (S(1) + scale + sub);
  }

  void set(const RestResponses<S>& R, const DroneState<S>& s, const ForecastGrid<S>& g) noexcept {
    samples = g.samples;
    subjects = std::min(g.subjects, N);
    start = {s.velocity, s.acceleration, s.jerk};
    for (int ax = 0; ax < 3; ++ax) {
      const S p0 = s.position[ax], v0 = s.velocity[ax], a0 = s.acceleration[ax], j0 = s.jerk[ax];
      for (int i = 0; i < subjects; ++i) {
        auto& ri = r[static_cast<std::size_t>(i)][ax];
        const auto& si = g.subject[static_cast<std::size_t>(i)];
        for (int k = 0; k <= samples; ++k) ri[k] = p0 + v0 * R.g1[k] + a0 * R.g2[k] + j0 * R.g3[k] - si[k][ax];
      }
      for (int m = 0; m < kWitness; ++m) {
        v[ax][m] = v0 * R.g11[m] + a0 * R.g21[m] + j0 * R.g31[m];
        a[ax][m] = v0 * R.g12[m] + a0 * R.g22[m] + j0 * R.g32[m];
      }
    }
  }
  /// Squared distance to the nearest subject at sample k of the segment with displacement d.
  S sample2(const RestResponses<S>& R, const Vec3<S>& d, int k) const noexcept {
    S best = std::numeric_limits<S>::infinity();
    for (int i = 0; i < subjects; ++i) {
      const auto& ri = r[static_cast<std::size_t>(i)];
      const S x = ri[0][k] + R.h[k] * d.x(), y = ri[1][k] + R.h[k] * d.y(), z = ri[2][k] + R.h[k] * d.z();
      best = std::min(best, x * x + y * y + z * z);
    }
    return best;
  }
  /// Every sample at once (vectorises), into d2[0..samples].
  void all2(const RestResponses<S>& R, const Vec3<S>& d, std::array<S, K>& d2) const noexcept {
    const int n = samples + 1;
    for (int i = 0; i < subjects; ++i) {
      const auto& ri = r[static_cast<std::size_t>(i)];
      for (int k = 0; k < n; ++k) {
        const S x = ri[0][k] + R.h[k] * d.x(), y = ri[1][k] + R.h[k] * d.y(), z = ri[2][k] + R.h[k] * d.z();
        const S v = x * x + y * y + z * z;
        d2[k] = i == 0 ? v : std::min(d2[k], v);
      }
    }
  }
  /// sampled_violation (`dense` false) or dense_violation (true) of the segment with
  /// displacement d: the same samples and the same refinement, on these tables.
  bool witness(const RestResponses<S>& R, const Vec3<S>& d, const DynamicLimits<S>& lim, bool dense) const noexcept {
    const S T = R.T;
    const S v2 = lim.max_speed * lim.max_speed * T * T * (S(1) + kRelativeTolerance<S>);
    const S a2 = lim.max_acceleration * lim.max_acceleration * T * T * T * T * (S(1) + kRelativeTolerance<S>);
    constexpr int n = RestResponses<S>::kDense + 1, m0 = RestResponses<S>::kSampled;
    const int first = dense ? m0 : 0, count = dense ? n : m0;
    std::array<S, n> sv, sa;
    for (int m = 0; m < count; ++m) {
      const int w = first + m;
      S s1 = S(0), s2 = S(0);
      for (int ax = 0; ax < 3; ++ax) {
        const S x = v[ax][w] + R.h1[w] * d[ax], y = a[ax][w] + R.h2[w] * d[ax];
        s1 += x * x;
        s2 += y * y;
      }
      sv[m] = s1;
      sa[m] = s2;
    }
    int iv = 0, ia = 0;
    bool over = false;
    for (int m = 0; m < count; ++m) {
      over = over || sv[m] > v2 || sa[m] > a2;
      if (sv[m] > sv[iv]) iv = m;
      if (sa[m] > sa[ia]) ia = m;
    }
    if (over || !dense) return over;
    auto at = [&](S t) {  // |d/dtau|^2 > v2 or |d2/dtau2|^2 > a2 at t
      const S r1[4] = {R.d1[0](t), R.d1[1](t), R.d1[2](t), R.d1[3](t)};
      const S r2[4] = {R.d2[0](t), R.d2[1](t), R.d2[2](t), R.d2[3](t)};
      S s1 = S(0), s2 = S(0);
      for (int ax = 0; ax < 3; ++ax) {
        const S x = d[ax] * r1[0] + start[0][ax] * r1[1] + start[1][ax] * r1[2] + start[2][ax] * r1[3];
        const S y = d[ax] * r2[0] + start[0][ax] * r2[1] + start[1][ax] * r2[2] + start[2][ax] * r2[3];
        s1 += x * x;
        s2 += y * y;
      }
      return s1 > v2 || s2 > a2;
    };
    auto vertex = [&](const std::array<S, n>& g, int i) {  // as dense_violation's
      const S ti = S(i) / S(n - 1);
      if (i <= 0 || i >= n - 1) return ti;
      const S den = g[i - 1] - S(2) * g[i] + g[i + 1];
      if (!(den < S(0))) return ti;
      return std::clamp((S(i) - S(0.5) * (g[i + 1] - g[i - 1]) / den) / S(n - 1), S(0), S(1));
    };
    return at(vertex(sv, iv)) || at(vertex(sa, ia));
  }
};
}  // namespace detail


/// The forecast of the plan `seg` flown from its local time t0 (holding its end point after
/// its duration), time 0 being "now" for the subject prediction. Sampled every
/// horizon / samples: a choice criterion, not a certificate (the escape's clearance over
/// its own duration is certified separately). `stride` > 1 takes every stride-th of those
/// samples (and the last): a subset, so its minimum bounds the full one from above, with the
/// same final distance (exact pruning for a search). The hot loop of an unsafe frame: one
/// normalised time per sample, the three axes' Horner sums, squared distances.
/// Against several subjects: the distance to the nearest of them at each sample (an empty set:
/// infinite clearance).
template <typename S, int N>
ClearanceForecast<S> predicted_clearance(const MinSnapSegment<S>& seg, S t0, const SubjectSet<S, N>& subjects,
                                         S horizon, int samples = 40, int stride = 1, int* argmin = nullptr) noexcept {
  S best2 = std::numeric_limits<S>::infinity(), last2 = best2;
  for (int k = 0;; k = std::min(k + std::max(stride, 1), samples)) {
    last2 = detail::clearance_sample2(seg, t0, subjects, horizon, samples, k);
    if (last2 < best2 && argmin != nullptr) *argmin = k;
    best2 = std::min(best2, last2);
    if (k == samples) break;
  }
  ClearanceForecast<S> f;
  f.minimum = std::sqrt(best2);
  f.final = std::sqrt(last2);
  return f;
}

/// One subject (the paper's case).
template <typename S>
ClearanceForecast<S> predicted_clearance(const MinSnapSegment<S>& seg, S t0, const SubjectPrediction<S>& subject,
                                         S horizon, int samples = 40, int stride = 1, int* argmin = nullptr) noexcept {
  return predicted_clearance(seg, t0, SubjectSet<S, 1>(subject), horizon, samples, stride, argmin);
}

/// Same for a drone that holds `position` (no segment to fly), against several subjects.
template <typename S, int N>
ClearanceForecast<S> predicted_clearance(const Vec3<S>& position, const SubjectSet<S, N>& subjects, S horizon,
                                         int samples = 40) noexcept {
  ClearanceForecast<S> f;
  for (int k = 0; k <= samples; ++k) {
    S d = std::numeric_limits<S>::infinity();
    for (int i = 0; i < subjects.size(); ++i) {
      const S di = (position - subjects[i].at(horizon * S(k) / S(samples))).norm();
      d = i == 0 ? di : std::min(d, di);
    }
    f.final = d;
    f.minimum = std::min(f.minimum, f.final);
  }
  return f;
}

/// One subject.
template <typename S>
ClearanceForecast<S> predicted_clearance(const Vec3<S>& position, const SubjectPrediction<S>& subject, S horizon,
                                         int samples = 40) noexcept {
  return predicted_clearance(position, SubjectSet<S, 1>(subject), horizon, samples);
}

}  // namespace act::planning
