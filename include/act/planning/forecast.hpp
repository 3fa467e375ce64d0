// act/planning/forecast.hpp: a plan's predicted distance to the subjects over a horizon.
//
// The look-ahead of SafetyGuard (safety_guard.hpp) and the ranking of EscapePlanner's
// candidates (escape.hpp): a plan is a segment flown from its local time t0, then hovering at
// its end; its distance to the nearest subject's predicted centre is sampled over [0, H]
// (ClearanceForecast: the minimum and the distance at the horizon). A choice criterion, not a
// certificate (safety_sphere.hpp certifies). The grid helpers evaluate the same expressions
// for many candidates at once, bit for bit.
#pragma once

#include <act/planning/min_snap_segment.hpp>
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
