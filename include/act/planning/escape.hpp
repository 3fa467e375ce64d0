// act/planning/escape.hpp: getting out of the way of a subject that comes at the drone.
//
// Not in the paper. Sec. IV.B certifies each segment against the safety sphere r_s for the
// segment's own duration and otherwise "does not move the camera". A sequence of such
// segments is not safe: every segment ends hovering (rest end condition), and a subject
// faster than the drone's vmax (a runner at 3-5 m/s against 1.5 m/s) reaches the hover
// point, or the drone itself, before the next certified segment exists. From inside the
// sphere the planner has nothing to offer at all (start_inside_sphere).
//
// The answer here is a look-ahead over a horizon H (longer than the time the drone needs to
// gain a couple of metres, ~1 s at 2.5 m/s^2):
//   predicted_clearance()  the minimum distance between a plan (a segment flown from its
//                          local time t0, then hovering at its end) and the subject's predicted
//                          centre over [0, H]; a plan is "safe over the horizon" when it is
//                          >= r_s + margin;
//   EscapePlanner          when it is not: among fixed candidate directions around the drone
//                          (away from the subject, sideways to it, and climbing; a climb over a
//                          runner is often the only way out, Sec. VI's runs), candidate
//                          durations and the largest lengths the limits allow from rest
//                          (the degree-7 rest-to-rest segment peaks at 2.1875 L/T in speed and
//                          7.513 L/T^2 in acceleration), the min-snap segment (same generator,
//                          same start state up to jerk, rest end) with the largest predicted
//                          clearance; its dynamics are certified (feasibility.hpp) and its
//                          clearance over its own duration is certified against what it
//                          predicts (never more than r_s), so the number it reports is proven.
// The candidates are a fixed table: no allocation, noexcept, a bounded number of checks
// (at most directions x durations x 2 certified dynamics checks). The forecast and its ranking
// are in forecast.hpp. EscapeSearch::deferred (the default; escape_search.hpp) ranks first, on
// tables of the candidates' responses (forecast.hpp, detail::RestStart: every candidate is
// linear in its displacement), deciding every comparison as the exact sums would, and certifies
// the winner last (see escape_search.hpp and docs/planning.md); EscapeSearch::sequential
// (here) certifies every winner in turn (the search before issue 15, the reference).
// The per-call scratch (forecast grids, the tables of one start state, candidates: 50-90 KB)
// is the planner's workspace, allocated once on the heap by the constructor, not the stack of
// the calling thread (a flight stack's thread may have a small one); see EscapePlanner.
// Several people (subjects.hpp, issue 14): every function also takes a SubjectSet; a plan's
// distance is then the minimum over the subjects (each with its own predicted motion), the
// escape maximises that minimum, leaves "away" from the nearest subject and keeps facing the
// first one (the filmed subject). With one subject the numbers are those of the single
// subject overloads, bit for bit (these call the set versions with a one-subject set).
#pragma once

#include <act/core/error.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/escape_search.hpp>
#include <act/planning/forecast.hpp>
#include <act/planning/safety_sphere.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string_view>

namespace act::planning {

/// How EscapePlanner checks its candidates (same candidates, same ranking).
enum class EscapeSearch : unsigned char {
  /// Each forecast winner is certified (dynamics, clearance) before it becomes the best: the
  /// search as it was (the reference of the comparison).
  sequential,
  /// Forecast winners become the best at once (ranked on tables, with the exact decisions);
  /// only the last one is certified; if it fails, the search runs again knowing it (up to 3
  /// times), then the sequential search decides. The same answer whenever every forecast winner
  /// would have passed; otherwise one at least as good by the ranking. With more than
  /// ForecastGrid::kMaxSamples forecast samples or an unbounded speed or acceleration limit
  /// (no tables, no witnesses), the sequential search runs instead.
  deferred,
};

constexpr std::string_view to_string(EscapeSearch s) noexcept {
  return s == EscapeSearch::sequential ? "sequential" : "deferred";
}

template <typename S>
struct EscapeParams {
  S horizon = S(2);     ///< s, look-ahead H of the predicted clearance
  S margin = S(0.5);    ///< m, a plan is safe over the horizon when its clearance is >= r_s + margin
  S max_climb = S(3);   ///< m, highest an escape may end above its start
  /// Fraction of the rest-to-rest length limit used by a candidate (the start state is in
  /// general not at rest; a candidate that fails the certified check is retried at 0.6x).
  S length_fraction = S(1.0);
  int samples = 40;     ///< of the horizon, for predicted_clearance
  /// s: SafetyGuard keeps guarding a lost subject this long, extrapolating its last motion
  /// (a refiner that has lost the subject, a tracker that has dropped it).
  S subject_memory = S(1);
  S hysteresis = S(0.02);  ///< m: SafetyGuard escapes only when that gains at least this much clearance
  EscapeSearch search = EscapeSearch::deferred;

  void validate() const {
    if (!(horizon > S(0)) || !std::isfinite(horizon)) throw InvalidParameter("escape.horizon", "must be finite and > 0");
    if (!(margin >= S(0)) || !std::isfinite(margin)) throw InvalidParameter("escape.margin", "must be finite and >= 0");
    if (!(max_climb >= S(0)) || !std::isfinite(max_climb))
      throw InvalidParameter("escape.max_climb", "must be finite and >= 0");
    if (!(length_fraction > S(0) && length_fraction <= S(1)))
      throw InvalidParameter("escape.length_fraction", "must be in (0, 1]");
    if (samples < 2 || samples > 1000) throw InvalidParameter("escape.samples", "must be in [2, 1000]");
    if (!(subject_memory >= S(0)) || !std::isfinite(subject_memory))
      throw InvalidParameter("escape.subject_memory", "must be finite and >= 0");
    if (!(hysteresis >= S(0)) || !std::isfinite(hysteresis))
      throw InvalidParameter("escape.hysteresis", "must be finite and >= 0");
  }
};

enum class EscapeStatus : unsigned char {
  found,          ///< a certified segment with clearance >= the threshold asked for
  best_effort,    ///< none reaches the threshold; the segment with the largest clearance
  none_feasible,  ///< no candidate passed the certified dynamics check
  invalid_input,  ///< NaN/inf in the input
};

constexpr std::string_view to_string(EscapeStatus s) noexcept {
  switch (s) {
    case EscapeStatus::found: return "found";
    case EscapeStatus::best_effort: return "best_effort";
    case EscapeStatus::none_feasible: return "none_feasible";
    case EscapeStatus::invalid_input: return "invalid_input";
  }
  return "?";
}

template <typename S>
struct EscapeOutput {
  EscapeStatus status = EscapeStatus::invalid_input;
  MinSnapSegment<S> segment;            ///< valid unless none_feasible / invalid_input
  ClearanceForecast<S> clearance;       ///< of `segment` over the horizon
  S certified_clearance = S(0);         ///< proven lower bound over the segment's duration, m
  Vec3<S> target = Vec3<S>::Zero();     ///< end point of `segment`
  int candidates = 0;                   ///< segments evaluated
  int fallbacks = 0;                    ///< deferred search: 1 when the sequential search had to decide
  int retries = 0;                      ///< deferred search: runs again after a last winner failed its certificate
};

namespace detail {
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

/// EscapePlanner::plan's per-call scratch (both searches), kept off the caller's stack.
template <typename S>
struct EscapeWorkspace {
  static constexpr int K = ForecastGrid<S>::kMaxSamples + 1;
  ForecastGrid<S> grid;  ///< the subjects at the forecast's sample times
  ForecastGrid<S> own;   ///< the same over a candidate's own duration (its claimed clearance)
  std::array<S, K> own_tau, own_d2, verify_d2;
  std::array<std::array<S, K>, kEscapeDurations> tau_of;  ///< normalised sample times per duration
  std::array<EscapeCandidate<S>, 3> candidate;              ///< c0, c1 of the sequential search; verify()'s
  EscapeTables<S> tables;                                   ///< the deferred search's (escape_search.hpp)
};

/// Owns one EscapeWorkspace on the heap (allocated on construction, value-initialised). A copy
/// gets a new workspace of its own (scratch: there is nothing to copy); assignment keeps it.
template <typename S>
class EscapeWorkspaceBox {
 public:
  EscapeWorkspaceBox() : w_(std::make_unique<EscapeWorkspace<S>>()) {}
  EscapeWorkspaceBox(const EscapeWorkspaceBox&) : EscapeWorkspaceBox() {}
  EscapeWorkspaceBox& operator=(const EscapeWorkspaceBox&) noexcept { return *this; }
  ~EscapeWorkspaceBox() = default;
  /// The workspace, writable through a const planner (the box is its mutable scratch).
  EscapeWorkspace<S>& operator*() const noexcept { return *w_; }

 private:
  std::unique_ptr<EscapeWorkspace<S>> w_;
};
}  // namespace detail

/// Chooses the escape segment (see the file comment). Its parameters and the constructor's
/// tables (forecast.hpp, detail::RestResponses) do not change after construction; plan() is
/// const but uses the planner's workspace (the per-call scratch, ~70 KB, allocated on the heap
/// once by the constructor; a copy allocates its own) instead of the caller's stack. So one
/// planner object must not be used from two threads at once: give each thread its own copy.
/// plan() itself never allocates and never throws.
template <typename S>
class EscapePlanner {
 public:
  static constexpr int kAzimuths = 8;   ///< relative to "away from the subject": 0, +-45, +-90, +-135, 180 deg
  static constexpr int kElevations = 4; ///< 0, 30, 55, 75 deg, plus straight up
  static constexpr int kDurations = detail::kEscapeDurations;  ///< s, below
  static constexpr const double (&kT)[kDurations] = detail::kEscapeT;  ///< 0.6, 0.9, 1.3, 1.6, 2.0, 2.5, 3.0

  /// `min_z` (m, W): the lowest point an escape may reach, the floor of whoever owns the
  /// planner (the cinematographer's viewpoint.ground_z + viewpoint.min_height).
  explicit EscapePlanner(const EscapeParams<S>& p = {}, const DynamicLimits<S>& limits = {}, S min_z = S(0.3),
                         int certify_depth = 20)
      : p_(p), lim_(limits), min_z_(min_z), depth_(certify_depth) {
    p_.validate();
    if (!(limits.max_speed > S(0)) || !(limits.max_acceleration > S(0)))
      throw InvalidParameter("limits", "max_speed and max_acceleration must be > 0");
    if (!std::isfinite(min_z)) throw InvalidParameter("min_z", "must be finite");
    // The deferred search's tables (forecast.hpp, detail::RestResponses): per duration, the
    // responses to the displacement and to the start's velocity, acceleration and jerk
    // (closed_form.hpp's cubics with one unit input each) at the forecast's sample times.
    tables_ = p_.samples <= detail::ForecastGrid<S>::kMaxSamples;
    if (tables_) {
      std::array<S, detail::RestResponses<S>::K> t{};
      for (int k = 0; k <= p_.samples; ++k) t[k] = p_.horizon * S(k) / S(p_.samples);
      for (int ti = 0; ti < kDurations; ++ti) resp_[ti].set(S(kT[ti]), t, p_.samples);
    }
  }
  /// The old argument order (params, limits, certify_depth): a compile error, not a 20 m floor.
  EscapePlanner(const EscapeParams<S>&, const DynamicLimits<S>&, int) = delete;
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

    // The per-call scratch, in the planner's workspace (not on the stack; see the class comment).
    detail::EscapeWorkspace<S>& ws = *ws_;
    bool any = false;
    detail::EscapeBest<S> best;  // the best candidate so far (both searches rank against it)
    bool& best_reaches = best.reaches;
    ClearanceForecast<S>& best_clear = best.clear;
    S& best_len = best.len;
    int& best_at = best.at;  // the forecast sample where the best candidate so far comes closest
    // One family from the start, re-targeted per candidate (the same coefficients as a new
    // family, bit for bit; MinSnapFamily::retarget).
    MinSnapFamily<S> fam(start, start.position, start.yaw, EndCondition::rest);
    // The subject at the forecast's sample times, once (the forecast of every candidate).
    detail::ForecastGrid<S>& grid = ws.grid;
    const bool gridded = grid.set(subjects, p_.horizon, p_.samples);
    auto& tau_of = ws.tau_of;
    for (auto& t : tau_of) t[0] = S(-1);  // not computed yet
    const int n_dir = kAzimuths * kElevations + 1;

    // One candidate (detail::EscapeCandidate, in the workspace: build() sets every field a
    // new one would have).
    using Candidate = detail::EscapeCandidate<S>;
    auto sample2 = [&](const Candidate& c, int k) {
      if (!gridded) return detail::clearance_sample2(c.seg, S(0), subjects, p_.horizon, p_.samples, k);
      return c.all ? c.d2[k] : detail::grid_sample2(c.seg, c.end, grid, k);
    };
    auto build = [&](Candidate& c, S len, S T, int ti, const Vec3<S>& u) {
      c.len = len;
      c.T = T;
      c.down = u.z() < S(0);
      c.target = start.position + len * u;
      // x, y, z only (the yaw axis is set by dynamics(), facing the subject): the forecast,
      // the floor and the sampled dynamics need no more, and most candidates stop there.
      fam.retarget_position(start, c.target);
      c.seg = fam.at(T);
      ++out.candidates;
      c.ti = ti;
      c.all = false;
      c.end = detail::end_point(c.seg);
      c.last2 = sample2(c, p_.samples);
      c.clear = ClearanceForecast<S>{};  // (a new candidate's; set by full_pass before it is read)
      c.at = 0;
    };
    // Its certified dynamics, facing the subject's predicted position at its end; a yaw rate
    // too high facing it: the same move keeping the heading (x, y, z and so the forecast
    // unchanged: each axis is solved on its own, only the yaw axis differs).
    auto dynamics = [&](Candidate& c) {
      const Vec3<S> look = filmed.at(c.T) - c.target;
      const S facing = look.head(2).norm() > S(1e-6) ? std::atan2(look.y(), look.x()) : start.yaw;
      fam.retarget(start, c.target, facing);
      c.seg = fam.at(c.T);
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
    auto wins = [&](S len, const ClearanceForecast<S>& f) {
      return f.minimum >= wanted ? (!best_reaches || len < best_len) : (!best_reaches && f.better_than(best_clear));
    };
    auto quick_loss = [&](const Candidate& c) {  // a loss before the floor check is a loss there too
      if (c.down) {
        return !wins(c.len, gridded ? detail::grid_clearance(c.seg, c.end, grid, 4)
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
      return wins(c.len, c.clear) ? k_pass : k_lose;
    };
    // Certifies the clearance c claims over its own duration (which may outlast the horizon):
    // the sampled minimum over [0, T], never more than asked, with 5 % slack; then c is the best.
    // The sampled minimum over [0, T] is predicted_clearance(seg, 0, subjects, T, samples) on a
    // grid of T (every sample at once: the same numbers).
    detail::ForecastGrid<S>& own = ws.own;
    auto& own_tau = ws.own_tau;
    auto& own_d2 = ws.own_d2;
    auto own_minimum = [&](const Candidate& c) {
      if (!own.set(subjects, c.T, p_.samples)) return predicted_clearance(c.seg, S(0), subjects, c.T, p_.samples).minimum;
      for (int k = 0; k <= own.samples; ++k) own_tau[k] = std::min((S(0) + own.t[k]) / c.T, S(1));
      detail::grid_all2(c.seg, own_tau, own, own_d2);
      const auto& d2 = own_d2;
      S best2 = std::numeric_limits<S>::infinity();
      for (int k = 0; k <= own.samples; ++k) best2 = std::min(best2, d2[k]);
      return std::sqrt(best2);
    };
    auto accept = [&](const Candidate& c) {
      const S claim = std::min(wanted, own_minimum(c)) * S(0.95);
      if (!check_clearance(c.seg, subjects, claim, depth_).ok()) return false;
      any = true;
      best_reaches = c.clear.minimum >= wanted;
      best_clear = c.clear;
      best_len = c.len;
      best_at = c.at;
      out.segment = c.seg;
      out.clearance = c.clear;
      out.certified_clearance = claim;
      out.target = c.target;
      return true;
    };
    // The directions' sines and cosines, once per process (the same values as computed here).
    struct Trig {
      std::array<S, kAzimuths> caz, saz;
      std::array<S, kElevations> cel, sel;
    };
    static const Trig trig = [&] {
      Trig r{};
      for (int i = 0; i < kAzimuths; ++i) {
        const S az = S(kAz[i]) * deg;
        r.caz[i] = std::cos(az);
        r.saz[i] = std::sin(az);
      }
      for (int i = 0; i < kElevations; ++i) {
        const S el = S(kEl[i]) * deg;
        r.cel[i] = std::cos(el);
        r.sel[i] = std::sin(el);
      }
      return r;
    }();
    auto direction = [&](int d) {
      if (d >= kAzimuths * kElevations) return Vec3<S>(Vec3<S>::UnitZ());
      const int ia = d / kElevations, ie = d % kElevations;
      return Vec3<S>(trig.cel[ie] * (trig.caz[ia] * away + trig.saz[ia] * side) + trig.sel[ie] * Vec3<S>::UnitZ());
    };
    // Rest-to-rest length at the limits, plus what the current velocity along u carries.
    auto length = [&](const Vec3<S>& u, S T) {
      S L = p_.length_fraction * std::min(lim_.max_acceleration * T * T / S(7.513), lim_.max_speed * T / S(2.1875)) +
            std::max(S(0), start.velocity.dot(u)) * T * S(0.5);
      if (u.z() > S(0)) L = std::min(L, p_.max_climb / u.z());
      if (u.z() < S(0)) L = std::min(L, std::max(S(0), (start.position.z() - min_z_) / -u.z()));
      return L;
    };
    // The sequential search (EscapeSearch::sequential, the reference): each forecast winner is
    // certified before it becomes the best.
    auto scan = [&] {
      for (int d = 0; d < n_dir; ++d) {
        const Vec3<S> u = direction(d);
        for (int ti = 0; ti < kDurations; ++ti) {
          const S T = S(kT[ti]);
          const S L = length(u, T);
          // Once a candidate reaches `wanted`, only shorter moves can win: L grows with T, so
          // this direction's longer durations cannot (the pruning keeps unsafe frames cheap).
          if (best_reaches && L >= best_len) break;
          // Up to two candidates: length L, then 0.6 L if the first is dynamically infeasible
          // (or, heading down, below the floor) but would otherwise have been chosen. Decided in
          // the order that is cheapest but gives the same choice as trying them in turn: the
          // forecast first (vectorised, a fraction of a certified dynamics check near the
          // limits, where every candidate is built), a first candidate that loses it stops the
          // search there whatever its dynamics; then the dynamics.
          if (!(L > S(1e-3))) continue;
          Candidate& c0 = ws.candidate[0];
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
          Candidate& c1 = ws.candidate[1];
          build(c1, L1, T, ti, u);
          if (quick_loss(c1) || !dynamics(c1)) continue;  // c1 could not be chosen, whatever c0's forecast
          if (r0 < 0) r0 = full_pass(c0);
          if (r0 == k_lose) continue;  // c0 lost: the search would have stopped before c1
          if (full_pass(c1) == k_pass) accept(c1);
        }
      }
    };
    // EscapeSearch::deferred (escape_search.hpp): the same candidates in the same order and the
    // same decisions, computed on the tables of detail::RestStart, with the certificates deferred
    // to the last winner (certified here, verify()).
    const bool limited = std::isfinite(lim_.max_speed) && std::isfinite(lim_.max_acceleration);
    using Lin = detail::TabulatedCandidate<S>;
    detail::DeferredEscapeSearch<S, N> deferred{start,     subjects, wanted, p_.horizon, min_z_, p_.samples,
                                                depth_,    lim_,     resp_,  grid,       fam,    ws.tables,
                                                tau_of,    best,     out.candidates};
    detail::EscapeRetries retries;
    // The last winner, certified on its exact segment (then it is the answer): 1; 0 its
    // dynamics fail, 2 its claimed clearance, -1 the floor (the tables' decision was wrong).
    auto verify = [&](Lin& top) {
      Candidate& c = ws.candidate[2];
      build(c, top.len, top.T, top.ti, top.u);
      if (!above_floor(c.seg)) return -1;
      if (!top.exact) {
        std::array<S, detail::ForecastGrid<S>::kMaxSamples + 1>& d2 = ws.verify_d2;
        if (tau_of[top.ti][0] < S(0))
          for (int k = 0; k <= grid.samples; ++k) tau_of[top.ti][k] = std::min((S(0) + grid.t[k]) / top.T, S(1));
        detail::grid_all2(c.seg, tau_of[top.ti], grid, d2);
        S m2 = std::numeric_limits<S>::infinity();
        for (int k = 0; k <= p_.samples; ++k) m2 = std::min(m2, d2[k]);
        top.clear = {std::sqrt(m2), std::sqrt(d2[p_.samples])};
      }
      c.clear = top.clear;
      c.at = top.at;
      if (!dynamics(c)) return 0;
      return accept(c) ? 1 : 2;
    };
    auto reset_best = [&] {
      any = false;
      best = detail::EscapeBest<S>{};
    };
    if (p_.search == EscapeSearch::deferred && gridded && tables_ && limited) {
      // A last winner that fails its certificate is marked as the sequential search would
      // find it (dynamics: the 0.6 L one may follow; claimed clearance: the slot ends) and the
      // deferred search runs again, up to EscapeRetries::kMax times; then the sequential search
      // decides.
      deferred.set_tables();
      for (;;) {
        Lin top;
        if (deferred.run(n_dir, direction, length, retries, top) == 0)
          return out.status = EscapeStatus::none_feasible;  // as the sequential search
        const int v = verify(top);
        if (v == 1) return out.status = best_reaches ? EscapeStatus::found : EscapeStatus::best_effort;
        reset_best();
        ++out.retries;
        if (v < 0 || retries.n == detail::EscapeRetries::kMax) break;
        retries.mark(top.slot, top.second, v == 2);
      }
      ++out.fallbacks;
    }
    scan();
    if (!any) return out.status = EscapeStatus::none_feasible;
    return out.status = best_reaches ? EscapeStatus::found : EscapeStatus::best_effort;
  }

 private:
  static constexpr int k_lose = detail::k_escape_lose, k_pass = detail::k_escape_pass,
                       k_floor_down = detail::k_escape_floor_down;
  static int duration_index(S T) noexcept {
    for (int i = 0; i < kDurations; ++i)
      if (S(kT[i]) == T) return i;
    return 0;
  }

  /// Certified z(t) >= min_z over the segment (Bernstein form, as the other checks).
  bool above_floor(const MinSnapSegment<S>& seg) const noexcept {
    return detail::escape_above_floor(seg, min_z_, depth_);
  }

  EscapeParams<S> p_;
  DynamicLimits<S> lim_;
  S min_z_ = S(0.3);
  int depth_ = 20;
  bool tables_ = false;  ///< resp_ is set (samples <= ForecastGrid::kMaxSamples)
  std::array<detail::RestResponses<S>, kDurations> resp_;
  /// The per-call scratch of plan() (see the class comment): on the heap, allocated here once;
  /// plan() is const but writes it.
  detail::EscapeWorkspaceBox<S> ws_;
};

}  // namespace act::planning
