// act/planning/escape_search.hpp: EscapePlanner's deferred search (EscapeSearch::deferred, the
// default; escape.hpp) on tabulated rest-end responses, with exact re-checks near ties.
//
// Not in the paper; issue 15 item 2 (the escape's worst case on a runner under 50 us p99 with
// answers as good). The sequential search (escape_sequential.hpp) certifies every forecast winner in turn
// (a certified dynamics check at the limits, a tangency with deep subdivision, then the
// certified clearance): inside the sphere ~120 of ~235 candidates in turn beat the best so far
// and each paid for it. This search ranks first and certifies last, on tables:
//   - every candidate is a rest-end segment from the same start, linear in its displacement
//     (forecast.hpp, detail::RestResponses / detail::RestStart): a forecast sample is three
//     multiply-adds per subject, a dynamics witness sample six, no segment is built for a
//     candidate that is only ranked;
//   - the tables equal the exact Horner sums up to rounding, not bit for bit, so every forecast
//     comparison (the ranking, "reaches the clearance wanted", the pruning bounds, the stride-4
//     forecast of a downward candidate) is decided on the tables only when it holds by more than
//     a margin (RestStart::error), else on the exact sums of both candidates: the decisions are
//     those of the sequential search;
//   - the floor: certified on the tables' Bernstein coefficients when they clear it by more than
//     that margin, else above_floor() of the exact segment;
//   - a forecast winner becomes the best at once unless a sampled witness on the tables
//     (sampled_violation's, then dense_violation's samples, the yaw rate facing the subject and
//     keeping the heading) shows its dynamics fail;
//   - the last winner is certified by the caller (escape.hpp: its exact segment's dynamics, the
//     floor, the clearance it claims); a failure is recorded (EscapeRetries) and the search runs
//     again, up to EscapeRetries::kMax times, then the sequential search decides.
// The same answer as the sequential search whenever every forecast winner would have passed its
// certificates (up to a witness decided within rounding of its limit). Measurements and the
// comparison with the sequential search: docs/planning.md ("The escape search").
//
// Per-call scratch (the tables of one start state, ~50 KB with four subjects) lives in the
// planner's workspace (EscapeTables below, held by EscapeWorkspace in escape.hpp), not on the
// stack: a flight stack's thread may have a small one. noexcept, no allocation.
#pragma once

#include <act/planning/bernstein.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/forecast.hpp>
#include <act/planning/safety_sphere.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

namespace act::planning::detail {

/// The escape's candidate durations (EscapePlanner::kT), s.
inline constexpr int kEscapeDurations = 7;
inline constexpr double kEscapeT[kEscapeDurations] = {0.6, 0.9, 1.3, 1.6, 2.0, 2.5, 3.0};

/// full_pass outcomes (both searches): a loss, a pass, below the floor while heading down (a
/// shorter one may stay above it).
enum : int { k_escape_lose = 0, k_escape_pass = 1, k_escape_floor_down = 2 };

/// The best candidate so far, the state every ranking decision compares with (both searches).
template <typename S>
struct EscapeBest {
  bool reaches = false;  ///< its forecast minimum reaches `wanted`
  ClearanceForecast<S> clear{-std::numeric_limits<S>::infinity(), -std::numeric_limits<S>::infinity()};
  S len = S(0);
  int at = -1;  ///< the forecast sample where it comes closest
};

/// A candidate on the tables (the deferred search's; the sequential one builds segments).
template <typename S>
struct TabulatedCandidate {
  S len, T;
  int ti, slot, second;  // slot: direction x kEscapeDurations + ti; second: the 0.6 L one
  Vec3<S> u, d;
  bool down;
  S last2;      // the final sample (tables)
  bool full;    // `clear` computed (tables, or exact)
  bool exact;   // `clear` is the exact forecast
  int at;       // the sample where it comes closest
  ClearanceForecast<S> clear;
};

/// Candidates whose certificate failed as a last winner: (slot, first or second, dynamics or
/// clearance), so a search run again treats them as the sequential search does.
struct EscapeRetries {
  static constexpr int kMax = 3;
  std::array<int, kMax> failed{};
  int n = 0;
  /// -1 none, 0 its dynamics failed, 1 its claimed clearance.
  int failure(int slot, int second) const noexcept {
    for (int i = 0; i < n; ++i)
      if (failed[i] / 2 == slot * 2 + second) return failed[i] % 2;
    return -1;
  }
  void mark(int slot, int second, bool clearance) noexcept { failed[n++] = (slot * 2 + second) * 2 + clearance; }
};

/// The tables of one start state (set per search; the planner's workspace holds them).
template <typename S>
struct EscapeTables {
  static constexpr int kW = RestResponses<S>::kWitness;
  std::array<RestStart<S, kMaxSubjects>, kEscapeDurations> rest;
  std::array<Bernstein<S, 7>, kEscapeDurations> zb;  ///< zero displacement z - min_z, Bernstein
  /// The yaw rate (d/dtau) of the heading-keeping segment at the witness times, and whether a
  /// sample of it is above the limit (then a candidate passes its dynamics only facing the
  /// subject, see SequentialEscapeSearch::dynamics(), escape_sequential.hpp).
  std::array<std::array<S, kW>, kEscapeDurations> yaw0;
  std::array<bool, kEscapeDurations> keep_fails;
  S eps = S(0);  ///< RestStart::error of this start: the margin of every decision on the tables
  std::array<S, ForecastGrid<S>::kMaxSamples + 1> d2;  ///< one candidate's forecast samples
};

/// One deferred search (see the file comment): references to EscapePlanner::plan's state.
template <typename S, int N>
struct DeferredEscapeSearch {
  using Tau = std::array<std::array<S, ForecastGrid<S>::kMaxSamples + 1>, kEscapeDurations>;
  const DroneState<S>& start;
  const SubjectSet<S, N>& subjects;
  S wanted, horizon, min_z;
  int samples, depth;
  const DynamicLimits<S>& lim_;
  const std::array<RestResponses<S>, kEscapeDurations>& resp_;  ///< the planner's, per duration
  const ForecastGrid<S>& grid;  ///< the subjects at the forecast's sample times
  MinSnapFamily<S>& fam;        ///< from the start, at zero displacement before set_tables()
  EscapeTables<S>& tab;
  Tau& tau_of;                  ///< the normalised sample times per duration (t[0] < 0: not yet)
  EscapeBest<S>& best;
  int& candidates;              ///< EscapeOutput::candidates

  /// The tables of this start (once per plan() call, before the first run()).
  void set_tables() noexcept {
    constexpr int kW = EscapeTables<S>::kW;
    auto& T = tab;
    const bool yaw_limited = std::isfinite(lim_.max_yaw_rate);
    for (int ti = 0; ti < kEscapeDurations; ++ti) {
      const auto& R = resp_[ti];
      for (int m = 0; m < kW; ++m)
        T.yaw0[ti][m] = start.yaw_rate * R.g11[m] + start.yaw_acceleration * R.g21[m] + start.yaw_jerk * R.g31[m];
      T.keep_fails[ti] = yaw_limited && over_yaw(ti, S(0));
      T.rest[ti].set(resp_[ti], start, grid);
      T.zb[ti] = to_bernstein<S, 7>(fam.at(S(kEscapeT[ti])).axis(axis_z));  // fam still at zero displacement
      for (auto& b : T.zb[ti]) b -= min_z;
    }
    const S Tm = S(kEscapeT[kEscapeDurations - 1]);  // the longest candidate: L grows with T
    T.eps = RestStart<S, kMaxSubjects>::error(
        start, subjects, horizon,
        std::min(lim_.max_acceleration * Tm * Tm / S(7.513), lim_.max_speed * Tm / S(2.1875)) +
            start.velocity.norm() * Tm * S(0.5),
        Tm);
  }

  /// A witness sample of |yaw'| above wmax T (the certificate's slack) for duration ti, the
  /// yaw turned by dyaw.
  bool over_yaw(int ti, S dyaw) const noexcept {
    constexpr int kW = EscapeTables<S>::kW;
    const S l = lim_.max_yaw_rate * S(kEscapeT[ti]) * (S(1) + kRelativeTolerance<S>);
    bool over = false;
    for (int m = 0; m < kW; ++m) over = over || std::abs(tab.yaw0[ti][m] + dyaw * resp_[ti].h1[m]) > l;
    return over;
  }

  /// The search: the candidates in the sequential search's order (`direction(dir)` for dir in
  /// [0, n_dir), `length(u, T)`), the failures of earlier runs in `retries`. Returns the number
  /// of forecast winners; `top` the last one (the caller certifies it).
  template <typename Direction, typename Length>
  int run(int n_dir, const Direction& direction, const Length& length, const EscapeRetries& retries,
          TabulatedCandidate<S>& top) noexcept {
    using Lin = TabulatedCandidate<S>;
    const auto& rest = tab.rest;
    const auto& zb = tab.zb;
    const S eps = tab.eps;
    const SubjectPrediction<S>& filmed = subjects[0];
    bool& best_reaches = best.reaches;
    ClearanceForecast<S>& best_clear = best.clear;
    S& best_len = best.len;
    int& best_at = best.at;
    const int n_failed = retries.n;
    auto failure = [&](int slot, int second) { return retries.failure(slot, second); };
    auto wins = [&](S len, const ClearanceForecast<S>& f) {  // EscapePlanner's wins()
      return f.minimum >= wanted ? (!best_reaches || len < best_len) : (!best_reaches && f.better_than(best_clear));
    };
    auto above_floor = [&](const MinSnapSegment<S>& seg) { return certify_above(seg, min_z, depth); };
    const S tie = ClearanceForecast<S>::tie;
    bool best_exact = true;  // best_clear is exact (or the initial -inf)
    int won = 0;
    // Three-valued comparisons of values known to within ea and eb: 1 surely, 0 surely not,
    // -1 too close to call.
    auto gt = [](S a, S ea, S b, S eb) { return a - ea > b + eb ? 1 : (a + ea < b - eb ? 0 : -1); };
    auto and3 = [](int x, int y) { return x == 0 || y == 0 ? 0 : (x == 1 && y == 1 ? 1 : -1); };
    auto or3 = [](int x, int y) { return x == 1 || y == 1 ? 1 : (x == 0 && y == 0 ? 0 : -1); };
    auto eb = [&] { return best_exact ? S(0) : eps; };
    auto wins3 = [&](S len, const ClearanceForecast<S>& f, S ef) {  // wins() on values within ef
      const int reach = gt(f.minimum, ef, wanted, S(0));
      const int shorter = !best_reaches || len < best_len;
      const int better = best_reaches ? 0
                                      : or3(gt(f.minimum, ef, best_clear.minimum + tie, eb()),
                                            and3(gt(f.minimum, ef, best_clear.minimum - tie, eb()),
                                                 gt(f.final, ef, best_clear.final, eb())));
      if (reach >= 0) return reach ? shorter : better;
      return shorter == better ? better : -1;
    };
    auto make = [&](Lin& c, S len, int ti, const Vec3<S>& u) {
      c.len = len;
      c.T = S(kEscapeT[ti]);
      c.ti = ti;
      c.u = u;
      c.d = (start.position + len * u) - start.position;
      c.down = u.z() < S(0);
      c.last2 = rest[ti].sample2(resp_[ti], c.d, samples);
      c.full = c.exact = false;
      c.at = samples;
      ++candidates;
    };
    auto exact_segment = [&](const Lin& c) {
      fam.retarget_position(start, start.position + c.len * c.u);
      return fam.at(c.T);
    };
    auto exactify = [&](Lin& c) {  // the forecast of full_pass (the same numbers)
      if (c.exact) return;
      const MinSnapSegment<S> seg = exact_segment(c);
      if (tau_of[c.ti][0] < S(0))
        for (int k = 0; k <= grid.samples; ++k) tau_of[c.ti][k] = std::min((S(0) + grid.t[k]) / c.T, S(1));
      auto& d2 = tab.d2;
      grid_all2(seg, tau_of[c.ti], grid, d2);
      S m2 = std::numeric_limits<S>::infinity();
      for (int k = 0; k <= samples; ++k) m2 = std::min(m2, d2[k]);
      c.clear.minimum = std::sqrt(m2);
      c.clear.final = std::sqrt(d2[samples]);
      c.full = c.exact = true;
    };
    auto exact_best = [&] {
      if (best_exact) return;
      exactify(top);
      best_clear = top.clear;
      best_exact = true;
    };
    auto tables_full = [&](Lin& c) {
      if (c.full) return;
      auto& d2 = tab.d2;
      rest[c.ti].all2(resp_[c.ti], c.d, d2);
      S m2 = d2[0];
      int at = 0;
      for (int k = 1; k <= samples; ++k)
        if (d2[k] < m2) m2 = d2[k], at = k;
      c.clear.minimum = std::sqrt(m2);
      c.clear.final = std::sqrt(c.last2);
      c.at = at;
      c.full = true;
    };
    auto wins_full = [&](Lin& c) {
      tables_full(c);
      const int w = wins3(c.len, c.clear, c.exact ? S(0) : eps);
      if (w >= 0) return w == 1;
      exactify(c);
      exact_best();
      return wins(c.len, c.clear);
    };
    auto wins4 = [&](Lin& c) {  // wins() on the stride-4 forecast (quick_loss of a downward candidate)
      S m2 = std::numeric_limits<S>::infinity(), last2 = m2;
      for (int k = 0;; k = std::min(k + 4, samples)) {
        last2 = k == samples ? c.last2 : rest[c.ti].sample2(resp_[c.ti], c.d, k);
        m2 = std::min(m2, last2);
        if (k == samples) break;
      }
      const ClearanceForecast<S> f{std::sqrt(m2), std::sqrt(last2)};
      const int w = wins3(c.len, f, eps);
      if (w >= 0) return w == 1;
      const MinSnapSegment<S> seg = exact_segment(c);
      exact_best();
      return wins(c.len, grid_clearance(seg, end_point(seg), grid, 4));
    };
    const S d0 = std::sqrt(rest[0].sample2(resp_[0], Vec3<S>::Zero(), 0));  // sample 0: the same for all
    auto pruned = [&](const Lin& c) {  // quick_loss of an upward or level candidate: surely !wins
      S U2 = std::min(c.last2, d0 * d0);
      if (best_at >= 0 && best_at < samples) U2 = std::min(U2, rest[c.ti].sample2(resp_[c.ti], c.d, best_at));
      const S U = std::sqrt(U2);
      if (gt(wanted, S(0), U, eps) != 1) return false;  // U may reach `wanted`
      if (best_reaches) return true;
      return gt(best_clear.minimum - tie, eb(), U, eps) == 1 ||
             (gt(best_clear.final, eb(), std::sqrt(c.last2), eps) == 1 && gt(best_clear.minimum + tie, eb(), U, eps) == 1);
    };
    auto floor_ok = [&](const Lin& c) {  // above_floor() of c's segment
      const auto& b = zb[c.ti];
      bool sure = true;
      for (int i = 0; i <= 7; ++i) sure = sure && (i < 4 ? b[i] : b[i] + c.d.z()) > S(-1e-9) + eps;
      return sure || above_floor(exact_segment(c));
    };
    // A witness that dynamics() fails: speed or acceleration (sampled_violation's samples, or
    // dense_violation's); with `dense`, also the yaw rate both facing the subject and keeping the
    // heading (the facing yaw as dynamics() computes it). `dense` is a compile-time constant
    // (std::false_type / std::true_type): a copy of each, with the witness loops' counts known
    // (a run-time flag made this search ~15 % slower; the search inside plan() had them so).
    auto fails = [&](const Lin& c, auto dense_c) {
      constexpr bool dense = decltype(dense_c)::value;
      if (rest[c.ti].witness(resp_[c.ti], c.d, lim_, dense)) return true;
      if (!dense || !tab.keep_fails[c.ti]) return false;
      const Vec3<S> look = filmed.at(c.T) - (start.position + c.len * c.u);
      const S facing = look.head(2).norm() > S(1e-6) ? std::atan2(look.y(), look.x()) : start.yaw;
      return over_yaw(c.ti, (start.yaw + frames::wrap_angle(facing - start.yaw)) - start.yaw);
    };
    auto pass = [&](Lin& c) -> int {  // full_pass
      if (!floor_ok(c)) return c.down ? k_escape_floor_down : k_escape_lose;
      return wins_full(c) ? k_escape_pass : k_escape_lose;
    };
    auto push = [&](Lin& c) {
      int reach = gt(c.clear.minimum, c.exact ? S(0) : eps, wanted, S(0));
      if (reach < 0) {
        exactify(c);
        reach = c.clear.minimum >= wanted;
      }
      top = c;
      best_exact = c.exact;
      best = EscapeBest<S>{reach == 1, c.clear, c.len, c.at};
      ++won;
    };
    for (int dir = 0; dir < n_dir; ++dir) {
      const Vec3<S> u = direction(dir);
      for (int ti = 0; ti < kEscapeDurations; ++ti) {
        const S L = length(u, S(kEscapeT[ti]));
        if (best_reaches && L >= best_len) break;
        if (!(L > S(1e-3))) continue;
        const int slot = dir * kEscapeDurations + ti, f0 = n_failed > 0 ? failure(slot, 0) : -1;
        Lin c0;
        make(c0, L, ti, u);
        c0.slot = slot;
        c0.second = 0;
        if (c0.down ? !wins4(c0) : pruned(c0)) continue;  // quick_loss
        const S L1 = L * S(0.6);
        const bool has1 = L1 > S(1e-3);
        int r0 = -1;
        if (f0 != 0 && !fails(c0, std::false_type{})) {  // (a failed dynamics certificate: as a witness)
          r0 = pass(c0);
          if (r0 == k_escape_lose) continue;
          if (r0 == k_escape_pass && !fails(c0, std::true_type{})) {
            if (f0 < 0) push(c0);  // (its claimed clearance failed: the sequential search stops here)
            continue;
          }
        }
        if (!has1) continue;  // infeasible, or k_escape_floor_down: a shorter one may do
        Lin c1;
        make(c1, L1, ti, u);
        c1.slot = slot;
        c1.second = 1;
        if ((c1.down ? !wins4(c1) : pruned(c1)) || fails(c1, std::false_type{}) || fails(c1, std::true_type{})) continue;
        if (r0 < 0) r0 = pass(c0);
        if (r0 == k_escape_lose) continue;  // c0 lost: the search would have stopped before c1
        if (pass(c1) == k_escape_pass && (n_failed == 0 || failure(slot, 1) < 0)) push(c1);
      }
    }
    return won;
  }
};

}  // namespace act::planning::detail
