// bench/planning/escape_reference.hpp: the escape search before the issue 15 speed work
// (act/planning/escape.hpp at commit b8364b9, the class body copied verbatim and renamed), so
// the benchmark times the old and the new search in the same run and compares their answers on
// every recorded search. Not part of the library.
#pragma once

#include <act/planning/escape.hpp>

namespace act::planning {

/// The escape search as of commit b8364b9 (before the issue 15 speed work), kept verbatim as the
/// benchmark's baseline and the reference its answers are compared with.
template <typename S>
class ReferenceEscapePlanner {
 public:
  static constexpr int kAzimuths = 8;   ///< relative to "away from the subject": 0, +-45, +-90, +-135, 180 deg
  static constexpr int kElevations = 4; ///< 0, 30, 55, 75 deg, plus straight up
  static constexpr int kDurations = 7;  ///< s, below
  static constexpr double kT[kDurations] = {0.6, 0.9, 1.3, 1.6, 2.0, 2.5, 3.0};

  /// `min_z` (m, W): the lowest point an escape may reach, the floor of whoever owns the
  /// planner (the cinematographer's viewpoint.ground_z + viewpoint.min_height).
  explicit ReferenceEscapePlanner(const EscapeParams<S>& p = {}, const DynamicLimits<S>& limits = {}, S min_z = S(0.3),
                         int certify_depth = 20)
      : p_(p), lim_(limits), min_z_(min_z), depth_(certify_depth) {
    p_.validate();
    if (!(limits.max_speed > S(0)) || !(limits.max_acceleration > S(0)))
      throw InvalidParameter("limits", "max_speed and max_acceleration must be > 0");
    if (!std::isfinite(min_z)) throw InvalidParameter("min_z", "must be finite");
  }
  /// The old argument order (params, limits, certify_depth): a compile error, not a 20 m floor.
  const EscapeParams<S>& params() const noexcept { return p_; }
  S min_z() const noexcept { return min_z_; }

  /// The escape from `start` given the subject prediction (time 0 = now). `wanted`: the
  /// clearance that counts as enough (r_s + margin, typically); among candidates reaching it
  /// the shortest (least disruptive) one is taken, otherwise the best forecast
  /// (ClearanceForecast::better_than).
  EscapeStatus plan(const DroneState<S>& start, const SubjectPrediction<S>& subject, S wanted,
                    EscapeOutput<S>& out) const noexcept {
    return plan(start, SubjectSet<S, 1>(subject), wanted, out);
  }

  /// The escape from every subject of `subjects` (see the file comment): the clearance of a
  /// candidate is its distance to the nearest subject; element 0 is the one it keeps facing.
  /// An empty set: invalid_input.
  template <int N>
  EscapeStatus plan(const DroneState<S>& start, const SubjectSet<S, N>& subjects, S wanted,
                    EscapeOutput<S>& out) const noexcept {
    static_assert(N <= kMaxSubjects, "at most kMaxSubjects subjects");
    out = EscapeOutput<S>{};
    if (!start.all_finite() || subjects.empty() || !subjects.all_finite() || !std::isfinite(wanted))
      return out.status = EscapeStatus::invalid_input;
    // Away from the nearest subject in the horizontal plane; if it is right above or
    // below, away from where it is going, else east.
    int nearest = 0;
    for (int i = 1; i < subjects.size(); ++i)
      if ((start.position - subjects[i].position).squaredNorm() <
          (start.position - subjects[nearest].position).squaredNorm())
        nearest = i;
    const SubjectPrediction<S>& near = subjects[nearest];
    const SubjectPrediction<S>& filmed = subjects[0];
    Vec3<S> away = start.position - near.position;
    away.z() = S(0);
    if (away.norm() < S(1e-6)) away = Vec3<S>(-near.velocity.x(), -near.velocity.y(), S(0));
    if (away.norm() < S(1e-6)) away = Vec3<S>::UnitX();
    away.normalize();
    const Vec3<S> side(-away.y(), away.x(), S(0));
    static constexpr double kAz[kAzimuths] = {0, 45, -45, 90, -90, 135, -135, 180};
    static constexpr double kEl[kElevations] = {0, 30, 55, 75};
    const S deg = frames::pi<S>() / S(180);

    bool any = false, best_reaches = false;
    ClearanceForecast<S> best_clear{-std::numeric_limits<S>::infinity(), -std::numeric_limits<S>::infinity()};
    S best_len = S(0);
    int best_at = -1;  // the forecast sample where the best candidate so far comes closest
    // One family from the start, re-targeted per candidate (the same coefficients as a new
    // family, bit for bit; MinSnapFamily::retarget).
    MinSnapFamily<S> fam(start, start.position, start.yaw, EndCondition::rest);
    // The subject at the forecast's sample times, once (the forecast of every candidate).
    detail::ForecastGrid<S> grid;
    const bool gridded = grid.set(subjects, p_.horizon, p_.samples);
    std::array<std::array<S, detail::ForecastGrid<S>::kMaxSamples + 1>, kDurations> tau_of;
    for (auto& t : tau_of) t[0] = S(-1);  // not computed yet
    const int n_dir = kAzimuths * kElevations + 1;

    // One candidate: the min-snap segment (same generator, same start state up to jerk, rest
    // end) to start + len u in T, facing the subject's predicted position at its end (or
    // keeping the heading where facing it turns too fast, see dynamics()), with its forecast
    // samples (squared distances).
    struct Candidate {
      S len = S(0), T = S(0);
      Vec3<S> target = Vec3<S>::Zero();
      MinSnapSegment<S> seg;
      bool down = false;  ///< heading down (the floor may then stop it, not a shorter one)
      std::array<S, detail::ForecastGrid<S>::kMaxSamples + 1> d2;  ///< all samples, once `all` is set
      bool all = false;
      Vec3<S> end = Vec3<S>::Zero();  ///< the segment's end point (detail::end_point)
      S last2 = S(0);
      ClearanceForecast<S> clear;
      int at = 0;  ///< the forecast sample where it comes closest
      int ti = 0;  ///< index of T in kT
    };
    auto sample2 = [&](const Candidate& c, int k) {
      if (!gridded) return detail::clearance_sample2(c.seg, S(0), subjects, p_.horizon, p_.samples, k);
      return c.all ? c.d2[k] : detail::grid_sample2(c.seg, c.end, grid, k);
    };
    auto build = [&](Candidate& c, S len, S T, int ti, const Vec3<S>& u) {
      c.len = len;
      c.T = T;
      c.down = u.z() < S(0);
      c.target = start.position + len * u;
      const Vec3<S> look = filmed.at(T) - c.target;
      const S facing = look.head(2).norm() > S(1e-6) ? std::atan2(look.y(), look.x()) : start.yaw;
      fam.retarget(start, c.target, facing);
      c.seg = fam.at(T);
      ++out.candidates;
      c.ti = ti;
      c.all = false;
      c.end = detail::end_point(c.seg);
      c.last2 = sample2(c, p_.samples);
    };
    // Its certified dynamics; a yaw rate too high facing the subject: the same move keeping
    // the heading (x, y, z and so the forecast unchanged: only the yaw axis differs).
    auto dynamics = [&](Candidate& c) {
      CheckResult<S> dyn = check_dynamics(c.seg, lim_, depth_);
      if (dyn.violation == Violation::yaw_rate) {
        fam.retarget(start, c.target, start.yaw);
        c.seg = fam.at(c.T);
        dyn = check_dynamics(c.seg, lim_, depth_);
      }
      return dyn.ok();
    };
    // Whether candidate c would be chosen over the best so far (`wins`) and stays above the
    // floor: k_pass; k_lose; k_floor_down (below the floor while heading down: a shorter one
    // may stay above it). Exact pruning: the minimum over any subset of the forecast's
    // samples bounds the full minimum from above, and the ranking
    // (ClearanceForecast::better_than) only grows with the minimum, so a bound U with the
    // final distance F already decides a loss (rejected(U) implies !wins(full forecast)).
    // Samples in the order most likely to decide: the final one, the one where the best so
    // far comes closest, a quarter of them (quick_loss), then all (each stopping as soon as
    // it decides).
    auto rejected = [&](const Candidate& c, S U) {  // U >= c's minimum (over a subset of samples)
      if (U >= wanted) return false;  // it may reach `wanted`: L < best_len here, so it wins
      if (best_reaches) return true;
      return U < best_clear.minimum - ClearanceForecast<S>::tie ||
             (std::sqrt(c.last2) <= best_clear.final && U <= best_clear.minimum + ClearanceForecast<S>::tie);
    };
    // Scans samples first, first + step, ... below the last one, lowering the bound U2
    // (squared); true when it decides a loss. `at` gets the first sample of the lowest value.
    auto loses = [&](const Candidate& c, S& U2, int first, int step, int& at) {
      for (int k = first; k < p_.samples; k += step) {
        const S v = sample2(c, k);
        if (v < U2) {
          U2 = v;
          at = k;
          if (rejected(c, std::sqrt(U2))) return true;
        }
      }
      return false;
    };
    auto wins = [&](const Candidate& c, const ClearanceForecast<S>& f) {
      return f.minimum >= wanted ? (!best_reaches || c.len < best_len) : (!best_reaches && f.better_than(best_clear));
    };
    auto quick_loss = [&](const Candidate& c) {  // a loss before the floor check is a loss there too
      if (c.down) {
        return !wins(c, gridded ? detail::grid_clearance(c.seg, c.end, grid, 4)
                                : predicted_clearance(c.seg, S(0), subjects, p_.horizon, p_.samples, 4));
      }
      S U2 = c.last2;
      int ignore = 0;
      if (best_at >= 0) U2 = std::min(U2, sample2(c, best_at));
      return rejected(c, std::sqrt(U2)) || loses(c, U2, 0, 4, ignore);
    };
    auto full_pass = [&](Candidate& c) -> int {  // after !quick_loss(c)
      if (!above_floor(c.seg)) return c.down ? k_floor_down : k_lose;
      if (gridded) {  // every sample at once (the same numbers as one by one)
        if (tau_of[c.ti][0] < S(0))  // the normalised sample times of this duration, once
          for (int k = 0; k <= grid.samples; ++k) tau_of[c.ti][k] = std::min((S(0) + grid.t[k]) / c.T, S(1));
        detail::grid_all2(c.seg, tau_of[c.ti], grid, c.d2);
        c.all = true;
      }
      // The full forecast, in sample order (its minimum and the first sample reaching it).
      S U2 = std::numeric_limits<S>::infinity();
      int at = p_.samples;
      if (loses(c, U2, 0, 1, at)) return k_lose;
      if (c.last2 < U2) at = p_.samples;
      c.clear.minimum = std::sqrt(std::min(U2, c.last2));
      c.clear.final = std::sqrt(c.last2);
      c.at = at;
      return wins(c, c.clear) ? k_pass : k_lose;
    };
    // Certifies the clearance c claims over its own duration (which may outlast the horizon):
    // the sampled minimum over [0, T], never more than asked, with 5 % slack; then c is the best.
    auto accept = [&](const Candidate& c) {
      const S claim = std::min(wanted, predicted_clearance(c.seg, S(0), subjects, c.T, p_.samples).minimum) * S(0.95);
      if (!check_clearance(c.seg, subjects, claim, depth_).ok()) return;
      any = true;
      best_reaches = c.clear.minimum >= wanted;
      best_clear = c.clear;
      best_len = c.len;
      best_at = c.at;
      out.segment = c.seg;
      out.clearance = c.clear;
      out.certified_clearance = claim;
      out.target = c.target;
    };
    for (int d = 0; d < n_dir; ++d) {
      Vec3<S> u = Vec3<S>::UnitZ();
      if (d < kAzimuths * kElevations) {
        const S az = S(kAz[d / kElevations]) * deg, el = S(kEl[d % kElevations]) * deg;
        u = std::cos(el) * (std::cos(az) * away + std::sin(az) * side) + std::sin(el) * Vec3<S>::UnitZ();
      }
      for (int ti = 0; ti < kDurations; ++ti) {
        const S T = S(kT[ti]);
        // Rest-to-rest length at the limits, plus what the current velocity along u carries.
        S L = p_.length_fraction * std::min(lim_.max_acceleration * T * T / S(7.513), lim_.max_speed * T / S(2.1875)) +
              std::max(S(0), start.velocity.dot(u)) * T * S(0.5);
        if (u.z() > S(0)) L = std::min(L, p_.max_climb / u.z());
        if (u.z() < S(0)) L = std::min(L, std::max(S(0), (start.position.z() - min_z_) / -u.z()));
        // Once a candidate reaches `wanted`, only shorter moves can win: L grows with T, so
        // this direction's longer durations cannot (the pruning keeps unsafe frames cheap).
        if (best_reaches && L >= best_len) break;
        // Up to two candidates: length L, then 0.6 L if the first is dynamically infeasible
        // (or, heading down, below the floor) but would otherwise have been chosen. Decided in
        // the order that is cheapest but gives the same choice as trying them in turn: the
        // dynamics first (a first candidate that fails them can matter only through a second
        // one that passes them), the forecast of the first only when the second needs it.
        if (!(L > S(1e-3))) continue;
        Candidate c0;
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
        Candidate c1;
        build(c1, L1, T, ti, u);
        if (quick_loss(c1) || !dynamics(c1)) continue;  // c1 could not be chosen, whatever c0's forecast
        if (r0 < 0) r0 = full_pass(c0);
        if (r0 == k_lose) continue;  // c0 lost: the search would have stopped before c1
        if (full_pass(c1) == k_pass) accept(c1);
      }
    }
    if (!any) return out.status = EscapeStatus::none_feasible;
    return out.status = best_reaches ? EscapeStatus::found : EscapeStatus::best_effort;
  }

 private:
  enum : int { k_lose = 0, k_pass = 1, k_floor_down = 2 };
  static int duration_index(S T) noexcept {
    for (int i = 0; i < kDurations; ++i)
      if (S(kT[i]) == T) return i;
    return 0;
  }

  /// Certified z(t) >= min_z over the segment (Bernstein form, as the other checks).
  bool above_floor(const MinSnapSegment<S>& seg) const noexcept {
    Bernstein<S, 7> z = to_bernstein<S, 7>(seg.axis(axis_z));
    for (int i = 0; i <= 7; ++i) z[i] -= min_z_;
    S tau = S(0);
    return certify_nonnegative<S, 7>(z, S(1e-9), tau, depth_) == SignCertificate::nonnegative;
  }

  EscapeParams<S> p_;
  DynamicLimits<S> lim_;
  S min_z_ = S(0.3);
  int depth_ = 20;
};

}  // namespace act::planning
