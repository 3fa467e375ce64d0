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
// (escape_sequential.hpp) certifies every winner in turn (the search before issue 15, the
// reference, and the decider when the deferred one gives up). This header is the planner's
// public API (EscapeSearch, EscapeParams, EscapeStatus, EscapeOutput, EscapePlanner) and the
// set-up both searches share (candidate directions and lengths, the workspace).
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
#include <act/planning/escape_sequential.hpp>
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
  /// m: when no candidate stays above the floor min_z (a start below it, or one heading under it
  /// faster than a rest-end segment can stop: a low handover, a re-planned segment that dipped,
  /// a tracking excursion), the search runs again with the floor min_z - this. An absolute floor
  /// refused every candidate exactly when a subject came at the drone (CI: act_onboard --cameras
  /// sim at 1.90 m of a walker, 0.67 m in one run); a drone 0.2 m lower beats one in the
  /// subject's way. The owner's min_z minus this is still a floor it can live with (act_onboard:
  /// 0.8 - 0.2 m, above its 0.5 m geofence floor). 0: the floor is absolute.
  S floor_slack = S(0.2);
  /// The escape's speed and acceleration limits are the planner's (DynamicLimits) times these
  /// (>= 1): getting out of a subject's way may use more of the vehicle than filming does. A
  /// brisk walker (1.7 m/s) coming at the drone is faster than the paper's 1.5 m/s, and no
  /// escape within it keeps r_s (act_onboard --cameras sim: 1.73 m in one of eight runs); the
  /// re-planner then refuses to plan from the faster state (start_exceeds_limits) until the
  /// escape has brought the drone to rest. 1: the filming limits (the default: act_sim's
  /// figures, act_onboard unless --escape-limit-scale; docs/onboard.md says what 1.5 did).
  S limit_scale = S(1);
  /// The last stage of the search, when this is > limit_scale: if the escape within
  /// limit_scale leaves the forecast inside the sphere itself (its minimum < emergency_radius,
  /// by default wanted - margin: r_s for the guard) or none passes, the search runs once more
  /// with the limits times this, and that answer is taken when it is better
  /// (ClearanceForecast::better_than). The vehicle's limits are higher
  /// than the filming ones; a subject about to break the sphere is the one case where using
  /// them beats keeping the camera smooth, and only then: scaling every escape (limit_scale)
  /// lost the subject from body-fixed cameras (docs/onboard.md). EscapeOutput::limit_scale
  /// says which limits the answer kept. 1 (the default): no such stage (act_sim's figures);
  /// act_onboard --escape-emergency-scale.
  S emergency_limit_scale = S(1);
  /// m: the emergency stage runs when the answer's forecast comes closer than this; 0 (the
  /// default): wanted - margin (the guard's r_s). A planner whose r_s carries an allowance for
  /// the vehicle's tracking error (act_onboard: 2 m + 0.3 m) sets the sphere itself here (2 m):
  /// the faster limits only when even the reference would break it.
  S emergency_radius = S(0);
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
    if (!(floor_slack >= S(0)) || !std::isfinite(floor_slack))
      throw InvalidParameter("escape.floor_slack", "must be finite and >= 0");
    if (!(limit_scale >= S(1)) || !std::isfinite(limit_scale))
      throw InvalidParameter("escape.limit_scale", "must be finite and >= 1");
    if (!(emergency_limit_scale >= S(1)) || !std::isfinite(emergency_limit_scale))
      throw InvalidParameter("escape.emergency_limit_scale", "must be finite and >= 1");
    if (!(emergency_radius >= S(0)) || !std::isfinite(emergency_radius))
      throw InvalidParameter("escape.emergency_radius", "must be finite and >= 0");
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
  /// m, W: the floor the candidates were held to: min_z, or min_z - floor_slack when none
  /// passed above min_z (EscapeParams::floor_slack).
  S floor = S(0);
  /// The answer's limits over the planner's DynamicLimits: EscapeParams::limit_scale, or
  /// emergency_limit_scale when the emergency stage gave it.
  S limit_scale = S(1);
};

namespace detail {
/// EscapePlanner::plan's per-call scratch (both searches), kept off the caller's stack.
template <typename S>
struct EscapeWorkspace {
  static constexpr int K = ForecastGrid<S>::kMaxSamples + 1;
  ForecastGrid<S> grid;  ///< the subjects at the forecast's sample times
  ForecastGrid<S> own;   ///< the same over a candidate's own duration (its claimed clearance)
  std::array<S, K> own_tau, own_d2, verify_d2;
  std::array<std::array<S, K>, kEscapeDurations> tau_of;  ///< normalised sample times per duration
  std::array<EscapeCandidate<S>, 3> candidate;              ///< c0, c1 of the sequential search; verify()'s
  EscapeOutput<S> emergency;                                ///< the emergency stage's answer (EscapeParams)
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
  /// planner (the cinematographer's viewpoint.ground_z + viewpoint.min_height); less
  /// EscapeParams::floor_slack when no escape stays above it.
  explicit EscapePlanner(const EscapeParams<S>& p = {}, const DynamicLimits<S>& limits = {}, S min_z = S(0.3),
                         int certify_depth = 20)
      : p_(p), lim_(limits), min_z_(min_z), depth_(certify_depth) {
    p_.validate();
    emergency_lim_ = lim_;
    lim_.max_speed *= p_.limit_scale;  // the escape's own limits (EscapeParams::limit_scale)
    lim_.max_acceleration *= p_.limit_scale;
    emergency_lim_.max_speed *= p_.emergency_limit_scale;  // used only when > limit_scale (plan)
    emergency_lim_.max_acceleration *= p_.emergency_limit_scale;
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
  /// The floor: min_z first. When no candidate passes there (none_feasible) the search runs
  /// once more with the floor min_z - floor_slack (EscapeParams says why); out.floor is the
  /// floor of the answer. Then, when emergency_limit_scale > limit_scale and the answer leaves
  /// the forecast under emergency_radius (0: wanted - margin), or there is none, the same two
  /// floors at the emergency limits; out.limit_scale says which limits the answer kept,
  /// out.candidates counts every search.
  template <int N>
  EscapeStatus plan(const DroneState<S>& start, const SubjectSet<S, N>& subjects, S wanted,
                    EscapeOutput<S>& out) const noexcept {
    static_assert(N <= kMaxSubjects, "at most kMaxSubjects subjects");
    const EscapeStatus st = floors(start, subjects, wanted, lim_, p_.limit_scale, out);
    if (!(p_.emergency_limit_scale > p_.limit_scale) || st == EscapeStatus::invalid_input) return st;
    const S emergency = p_.emergency_radius > S(0) ? p_.emergency_radius : wanted - p_.margin;
    if (st != EscapeStatus::none_feasible && out.clearance.minimum >= emergency) return st;
    EscapeOutput<S>& e = (*ws_).emergency;
    floors(start, subjects, wanted, emergency_lim_, p_.emergency_limit_scale, e);
    e.candidates += out.candidates;
    const bool usable = e.status == EscapeStatus::found || e.status == EscapeStatus::best_effort;
    if (usable && (st == EscapeStatus::none_feasible || e.clearance.better_than(out.clearance))) {
      out = e;
    } else {
      out.candidates = e.candidates;
    }
    return out.status;
  }

 private:
  /// The search at the limits `lim` (`scale` times the planner's): min_z, then min_z - floor_slack.
  template <int N>
  EscapeStatus floors(const DroneState<S>& start, const SubjectSet<S, N>& subjects, S wanted,
                      const DynamicLimits<S>& lim, S scale, EscapeOutput<S>& out) const noexcept {
    const EscapeStatus st = search(start, subjects, wanted, min_z_, lim, out);
    out.limit_scale = scale;
    if (st != EscapeStatus::none_feasible || !(p_.floor_slack > S(0))) return st;
    const int first = out.candidates;
    search(start, subjects, wanted, min_z_ - p_.floor_slack, lim, out);
    out.limit_scale = scale;
    out.candidates += first;
    return out.status;
  }

  /// One search with the floor `floor` (m, W) at the limits `lim`: every candidate returned
  /// stays above the floor and within the limits.
  template <int N>
  EscapeStatus search(const DroneState<S>& start, const SubjectSet<S, N>& subjects, S wanted, S floor,
                      const DynamicLimits<S>& lim, EscapeOutput<S>& out) const noexcept {
    out = EscapeOutput<S>{};
    out.floor = floor;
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
    // One family from the start, re-targeted per candidate (the same coefficients as a new
    // family, bit for bit; MinSnapFamily::retarget).
    MinSnapFamily<S> fam(start, start.position, start.yaw, EndCondition::rest);
    // The subject at the forecast's sample times, once (the forecast of every candidate).
    detail::ForecastGrid<S>& grid = ws.grid;
    const bool gridded = grid.set(subjects, p_.horizon, p_.samples);
    auto& tau_of = ws.tau_of;
    for (auto& t : tau_of) t[0] = S(-1);  // not computed yet
    const int n_dir = kAzimuths * kElevations + 1;

    // The sequential search (escape_sequential.hpp): its candidates are built, ranked and
    // certified in the workspace; it also certifies the deferred search's last winner (verify).
    detail::SequentialEscapeSearch<S, N> seq{start,        subjects,    filmed,        wanted,
                                             p_.horizon,   floor,       p_.samples,    depth_,
                                             lim,          gridded,     grid,          fam,
                                             tau_of,       ws.own,      ws.own_tau,    ws.own_d2,
                                             ws.candidate, best,        any,           out.candidates,
                                             out.segment,  out.clearance, out.certified_clearance,
                                             out.target};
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
      S L = p_.length_fraction * std::min(lim.max_acceleration * T * T / S(7.513), lim.max_speed * T / S(2.1875)) +
            std::max(S(0), start.velocity.dot(u)) * T * S(0.5);
      if (u.z() > S(0)) L = std::min(L, p_.max_climb / u.z());
      if (u.z() < S(0)) L = std::min(L, std::max(S(0), (start.position.z() - floor) / -u.z()));
      return L;
    };
    // EscapeSearch::deferred (escape_search.hpp): the same candidates in the same order and the
    // same decisions, computed on the tables of detail::RestStart, with the certificates deferred
    // to the last winner (certified here, verify()).
    const bool limited = std::isfinite(lim.max_speed) && std::isfinite(lim.max_acceleration);
    using Lin = detail::TabulatedCandidate<S>;
    detail::DeferredEscapeSearch<S, N> deferred{start,     subjects, wanted, p_.horizon, floor,  p_.samples,
                                                depth_,    lim,      resp_,  grid,       fam,    ws.tables,
                                                tau_of,    best,     out.candidates};
    detail::EscapeRetries retries;
    // The last winner, certified on its exact segment (then it is the answer): 1; 0 its
    // dynamics fail, 2 its claimed clearance, -1 the floor (the tables' decision was wrong).
    auto verify = [&](Lin& top) {
      detail::EscapeCandidate<S>& c = ws.candidate[2];
      seq.build(c, top.len, top.T, top.ti, top.u);
      if (!seq.above_floor(c.seg)) return -1;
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
      if (!seq.dynamics(c)) return 0;
      return seq.accept(c) ? 1 : 2;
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
        if (v == 1) return out.status = best.reaches ? EscapeStatus::found : EscapeStatus::best_effort;
        reset_best();
        ++out.retries;
        if (v < 0 || retries.n == detail::EscapeRetries::kMax) break;
        retries.mark(top.slot, top.second, v == 2);
      }
      ++out.fallbacks;
    }
    seq.scan(n_dir, direction, length);
    if (!any) return out.status = EscapeStatus::none_feasible;
    return out.status = best.reaches ? EscapeStatus::found : EscapeStatus::best_effort;
  }

  EscapeParams<S> p_;
  DynamicLimits<S> lim_;            ///< the escape's: the planner's times limit_scale
  DynamicLimits<S> emergency_lim_;  ///< the emergency stage's: times emergency_limit_scale
  S min_z_ = S(0.3);
  int depth_ = 20;
  bool tables_ = false;  ///< resp_ is set (samples <= ForecastGrid::kMaxSamples)
  std::array<detail::RestResponses<S>, kDurations> resp_;
  /// The per-call scratch of plan() (see the class comment): on the heap, allocated here once;
  /// plan() is const but writes it.
  detail::EscapeWorkspaceBox<S> ws_;
};

}  // namespace act::planning
