// act/planning/escape_sequential.hpp: EscapePlanner's sequential search (EscapeSearch::sequential;
// escape.hpp), which certifies every forecast winner before it becomes the best.
//
// Not in the paper (escape.hpp says why the drone needs an escape at all). This is the escape
// search as it was before issue 15 item 2: the candidates (fixed directions x durations, a
// length L and, when that one is infeasible or below the floor heading down, 0.6 L) in a fixed
// order, each ranked on its forecast clearance (forecast.hpp; exact pruning on subsets of the
// samples, so most candidates stop after a few) and, when it would become the best, certified
// there and then: dynamics (feasibility.hpp), the floor, the clearance it claims over its own
// duration (safety_sphere.hpp). It is the reference of the deferred search (escape_search.hpp,
// the default), which makes the same decisions on tables and certifies only the last winner,
// and it decides when the deferred one cannot (no tables, a winner failing its certificate
// EscapeRetries::kMax times). It also builds and certifies the deferred search's last winner
// (build, dynamics, accept). Its own header so that escape.hpp is the planner's public API.
// State: references to EscapePlanner::plan's (the planner's heap workspace, its best so far),
// as detail::DeferredEscapeSearch. noexcept, no allocation.
#pragma once

#include <act/planning/closed_form.hpp>
#include <act/planning/drone_state.hpp>
#include <act/planning/escape_search.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/forecast.hpp>
#include <act/planning/safety_sphere.hpp>
#include <act/planning/subjects.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace act::planning::detail {

/// One candidate of the sequential search: the min-snap segment (same generator, same start
/// state up to jerk, rest end) to start + len u in T, facing the subject's predicted position at
/// its end (or keeping the heading where facing it turns too fast, see dynamics()), with its
/// forecast samples (squared distances).
template <typename S>
struct EscapeCandidate {
  S len = S(0), T = S(0);
  Vec3<S> target = Vec3<S>::Zero();
  MinSnapSegment<S> seg;
  bool down = false;  ///< heading down (the floor may then stop it, not a shorter one)
  std::array<S, ForecastGrid<S>::kMaxSamples + 1> d2;  ///< all samples, once `all` is set
  bool all = false;
  Vec3<S> end = Vec3<S>::Zero();  ///< the segment's end point (detail::end_point)
  S last2 = S(0);
  ClearanceForecast<S> clear;
  int at = 0;  ///< the forecast sample where it comes closest
  int ti = 0;  ///< index of T in kT
};

/// One sequential search (see the file comment): references to EscapePlanner::plan's state.
template <typename S, int N>
struct SequentialEscapeSearch {
  static constexpr int K = ForecastGrid<S>::kMaxSamples + 1;
  static constexpr int k_lose = k_escape_lose, k_pass = k_escape_pass, k_floor_down = k_escape_floor_down;
  using Tau = std::array<std::array<S, K>, kEscapeDurations>;
  using Candidate = EscapeCandidate<S>;
  const DroneState<S>& start;
  const SubjectSet<S, N>& subjects;
  const SubjectPrediction<S>& filmed;  ///< subjects[0], the one a candidate faces
  S wanted, horizon, min_z;
  int samples, depth;
  const DynamicLimits<S>& lim_;
  bool gridded;                 ///< `grid` is set (else the forecast is computed sample by sample)
  const ForecastGrid<S>& grid;  ///< the subjects at the forecast's sample times
  MinSnapFamily<S>& fam;        ///< from the start, re-targeted per candidate
  Tau& tau_of;                  ///< the normalised sample times per duration (t[0] < 0: not yet)
  ForecastGrid<S>& own;         ///< the subjects over a candidate's own duration (own_minimum)
  std::array<S, K>& own_tau;
  std::array<S, K>& own_d2;
  std::array<EscapeCandidate<S>, 3>& candidate;  ///< the workspace's: c0, c1 (scan), verify()'s
  EscapeBest<S>& best;
  bool& any;                    ///< a candidate was accepted
  int& candidates;              ///< EscapeOutput::candidates
  MinSnapSegment<S>& out_segment;      ///< EscapeOutput::segment, set by accept()
  ClearanceForecast<S>& out_clearance; ///< EscapeOutput::clearance
  S& out_certified;                    ///< EscapeOutput::certified_clearance
  Vec3<S>& out_target;                 ///< EscapeOutput::target

  /// Certified z(t) >= min_z over the segment (Bernstein form, as the other checks).
  bool above_floor(const MinSnapSegment<S>& seg) const noexcept { return certify_above(seg, min_z, depth); }

  S sample2(const Candidate& c, int k) noexcept {
    if (!gridded) return clearance_sample2(c.seg, S(0), subjects, horizon, samples, k);
    return c.all ? c.d2[k] : grid_sample2(c.seg, c.end, grid, k);
  }
  // One candidate, in the workspace: build() sets every field a new one would have.
  void build(Candidate& c, S len, S T, int ti, const Vec3<S>& u) noexcept {
    c.len = len;
    c.T = T;
    c.down = u.z() < S(0);
    c.target = start.position + len * u;
    // x, y, z only (the yaw axis is set by dynamics(), facing the subject): the forecast,
    // the floor and the sampled dynamics need no more, and most candidates stop there.
    fam.retarget_position(start, c.target);
    c.seg = fam.at(T);
    ++candidates;
    c.ti = ti;
    c.all = false;
    c.end = end_point(c.seg);
    c.last2 = sample2(c, samples);
    c.clear = ClearanceForecast<S>{};  // (a new candidate's; set by full_pass before it is read)
    c.at = 0;
  }
  // Its certified dynamics, facing the subject's predicted position at its end; a yaw rate
  // too high facing it: the same move keeping the heading (x, y, z and so the forecast
  // unchanged: each axis is solved on its own, only the yaw axis differs).
  bool dynamics(Candidate& c) noexcept {
    const Vec3<S> look = filmed.at(c.T) - c.target;
    const S facing = look.head(2).norm() > S(1e-6) ? std::atan2(look.y(), look.x()) : start.yaw;
    fam.retarget(start, c.target, facing);
    c.seg = fam.at(c.T);
    CheckResult<S> dyn = check_dynamics(c.seg, lim_, depth);
    if (dyn.violation == Violation::yaw_rate) {
      fam.retarget(start, c.target, start.yaw);
      c.seg = fam.at(c.T);
      dyn = check_dynamics(c.seg, lim_, depth);
    }
    return dyn.ok();
  }
  // Whether candidate c would be chosen over the best so far (`wins`) and stays above the
  // floor: k_pass; k_lose; k_floor_down (below the floor while heading down: a shorter one
  // may stay above it). Exact pruning: the minimum over any subset of the forecast's
  // samples bounds the full minimum from above, and the ranking
  // (ClearanceForecast::better_than) only grows with the minimum, so a bound U with the
  // final distance F already decides a loss (rejected(U) implies !wins(full forecast)).
  // Samples in the order most likely to decide: the final one, the one where the best so
  // far comes closest, a quarter of them (quick_loss), then all (each stopping as soon as
  // it decides).
  bool rejected(const Candidate& c, S U) noexcept {  // U >= c's minimum (over a subset of samples)
    if (U >= wanted) return false;  // it may reach `wanted`: L < best.len here, so it wins
    if (best.reaches) return true;
    return U < best.clear.minimum - ClearanceForecast<S>::tie ||
           (std::sqrt(c.last2) <= best.clear.final && U <= best.clear.minimum + ClearanceForecast<S>::tie);
  }
  // Scans samples first, first + step, ... below the last one, lowering the bound U2
  // (squared); true when it decides a loss. `at` gets the first sample of the lowest value.
  bool loses(const Candidate& c, S& U2, int first, int step, int& at) noexcept {
    for (int k = first; k < samples; k += step) {
      const S v = sample2(c, k);
      if (v < U2) {
        U2 = v;
        at = k;
        if (rejected(c, std::sqrt(U2))) return true;
      }
    }
    return false;
  }
  bool wins(S len, const ClearanceForecast<S>& f) noexcept {
    return f.minimum >= wanted ? (!best.reaches || len < best.len) : (!best.reaches && f.better_than(best.clear));
  }
  bool quick_loss(const Candidate& c) noexcept {  // a loss before the floor check is a loss there too
    if (c.down) {
      return !wins(c.len, gridded ? grid_clearance(c.seg, c.end, grid, 4)
                              : predicted_clearance(c.seg, S(0), subjects, horizon, samples, 4));
    }
    S U2 = c.last2;
    int ignore = 0;
    if (best.at >= 0) U2 = std::min(U2, sample2(c, best.at));
    return rejected(c, std::sqrt(U2)) || loses(c, U2, 0, 4, ignore);
  }
  int full_pass(Candidate& c) noexcept {  // after !quick_loss(c)
    if (!above_floor(c.seg)) return c.down ? k_floor_down : k_lose;
    if (gridded) {  // every sample at once (the same numbers as one by one)
      if (tau_of[c.ti][0] < S(0))  // the normalised sample times of this duration, once
        for (int k = 0; k <= grid.samples; ++k) tau_of[c.ti][k] = std::min((S(0) + grid.t[k]) / c.T, S(1));
      grid_all2(c.seg, tau_of[c.ti], grid, c.d2);
      c.all = true;
    }
    // The full forecast, in sample order (its minimum and the first sample reaching it).
    S U2 = std::numeric_limits<S>::infinity();
    int at = samples;
    if (loses(c, U2, 0, 1, at)) return k_lose;
    if (c.last2 < U2) at = samples;
    c.clear.minimum = std::sqrt(std::min(U2, c.last2));
    c.clear.final = std::sqrt(c.last2);
    c.at = at;
    return wins(c.len, c.clear) ? k_pass : k_lose;
  }
  // Certifies the clearance c claims over its own duration (which may outlast the horizon):
  // the sampled minimum over [0, T], never more than asked, with 5 % slack; then c is the best.
  // The sampled minimum over [0, T] is predicted_clearance(seg, 0, subjects, T, samples) on a
  // grid of T (every sample at once: the same numbers).
  S own_minimum(const Candidate& c) noexcept {
    if (!own.set(subjects, c.T, samples)) return predicted_clearance(c.seg, S(0), subjects, c.T, samples).minimum;
    for (int k = 0; k <= own.samples; ++k) own_tau[k] = std::min((S(0) + own.t[k]) / c.T, S(1));
    grid_all2(c.seg, own_tau, own, own_d2);
    const auto& d2 = own_d2;
    S best2 = std::numeric_limits<S>::infinity();
    for (int k = 0; k <= own.samples; ++k) best2 = std::min(best2, d2[k]);
    return std::sqrt(best2);
  }
  bool accept(const Candidate& c) noexcept {
    const S claim = std::min(wanted, own_minimum(c)) * S(0.95);
    if (!check_clearance(c.seg, subjects, claim, depth).ok()) return false;
    any = true;
    best.reaches = c.clear.minimum >= wanted;
    best.clear = c.clear;
    best.len = c.len;
    best.at = c.at;
    out_segment = c.seg;
    out_clearance = c.clear;
    out_certified = claim;
    out_target = c.target;
    return true;
  }
  // The sequential search (EscapeSearch::sequential, the reference): each forecast winner is
  // certified before it becomes the best. `direction(d)` and `length(u, T)`: EscapePlanner::plan's.
  template <typename Direction, typename Length>
  void scan(int n_dir, const Direction& direction, const Length& length) noexcept {
    for (int d = 0; d < n_dir; ++d) {
      const Vec3<S> u = direction(d);
      for (int ti = 0; ti < kEscapeDurations; ++ti) {
        const S T = S(kEscapeT[ti]);
        const S L = length(u, T);
        // Once a candidate reaches `wanted`, only shorter moves can win: L grows with T, so
        // this direction's longer durations cannot (the pruning keeps unsafe frames cheap).
        if (best.reaches && L >= best.len) break;
        // Up to two candidates: length L, then 0.6 L if the first is dynamically infeasible
        // (or, heading down, below the floor) but would otherwise have been chosen. Decided in
        // the order that is cheapest but gives the same choice as trying them in turn: the
        // forecast first (vectorised, a fraction of a certified dynamics check near the
        // limits, where every candidate is built), a first candidate that loses it stops the
        // search there whatever its dynamics; then the dynamics.
        if (!(L > S(1e-3))) continue;
        Candidate& c0 = candidate[0];
        build(c0, L, T, ti, u);
        if (quick_loss(c0)) continue;  // the search stops at c0 here
        const S L1 = L * S(0.6);
        const bool has1 = L1 > S(1e-3);
        int r0 = -1;  // full_pass of c0 (-1: not computed)
        if (dynamics(c0)) {
          r0 = full_pass(c0);
          if (r0 == k_pass) {
            accept(c0);
            continue;
          }
          if (r0 != k_floor_down || !has1) continue;
        }
        if (!has1) continue;
        Candidate& c1 = candidate[1];
        build(c1, L1, T, ti, u);
        if (quick_loss(c1) || !dynamics(c1)) continue;  // c1 could not be chosen, whatever c0's forecast
        if (r0 < 0) r0 = full_pass(c0);
        if (r0 == k_lose) continue;  // c0 lost: the search would have stopped before c1
        if (full_pass(c1) == k_pass) accept(c1);
      }
    }
  }
};

}  // namespace act::planning::detail
