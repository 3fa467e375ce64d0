// act/planning/safety_guard.hpp: the look-ahead that keeps a sequence of segments safe.
//
// Both camera loops (ACT and the Active Track baseline) hand over one segment per frame or
// keep flying the one they committed to. SafetyGuard sits after that decision: it knows the
// committed segment, predicts the subject's centre over the next `horizon` seconds (its last
// observed position and velocity, constant velocity; for `subject_memory` seconds after the
// subject was last seen), and when the plan about to be flown comes closer than
// r_s + margin within the horizon it asks EscapePlanner (escape.hpp) for a segment that
// stays further away, and takes it if it gains at least `hysteresis` (in the minimum
// distance, or at an equal minimum in the distance at the end of the horizon). See escape.hpp for why
// the paper's per-segment certificate is not enough.
// Several people (issue 14): up to kMaxSubjects subjects, each in its own slot (the caller's
// identity of that person, e.g. the tracker's; slot 0 is the filmed subject of the
// single-subject calls), each remembered for subject_memory after it was last seen; the
// plan's clearance is the minimum over every subject still remembered, and the escape clears
// them all (EscapePlanner's SubjectSet overload).
// noexcept, no allocation, bounded work (one EscapePlanner::plan per unsafe frame).
// Threads: check() is const but writes its EscapePlanner's workspace (escape.hpp), so one guard
// (and so one Cinematographer / GroupCinematographer) must not be used from two threads at once;
// each camera loop owns its own.
#pragma once

#include <act/planning/escape.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <string_view>

namespace act::planning {

enum class GuardVerdict : unsigned char {
  safe,             ///< the plan keeps >= r_s + margin over the horizon (or no subject to guard)
  escape,           ///< it does not; `escape` is a segment that gains clearance: fly it instead
  no_better_escape, ///< it does not, and no escape gains (EscapeStatus says why): keep the plan
  no_subject,       ///< no subject (in any slot) seen within subject_memory: nothing to guard against
};

constexpr std::string_view to_string(GuardVerdict v) noexcept {
  switch (v) {
    case GuardVerdict::safe: return "safe";
    case GuardVerdict::escape: return "escape";
    case GuardVerdict::no_better_escape: return "no_better_escape";
    case GuardVerdict::no_subject: return "no_subject";
  }
  return "?";
}

template <typename S>
struct GuardResult {
  GuardVerdict verdict = GuardVerdict::no_subject;
  ClearanceForecast<S> clearance;                    ///< of the plan (m), before any escape
  EscapeStatus escape_status = EscapeStatus::invalid_input;  ///< when an escape was searched
  EscapeOutput<S> escape;                            ///< valid when verdict == escape
  int subjects = 0;                                  ///< subjects guarded (seen within subject_memory)
};

template <typename S>
class SafetyGuard {
 public:
  /// `min_z` (m, W): the escapes' floor (EscapePlanner), derived by the owner from its ground and minimum height.
  SafetyGuard(const EscapeParams<S>& p, const DynamicLimits<S>& limits, S safety_radius, S min_z = S(0.3),
              int certify_depth = 20)
      : planner_(p, limits, min_z, certify_depth), radius_(safety_radius) {
    if (!(safety_radius >= S(0)) || !std::isfinite(safety_radius))
      throw InvalidParameter("safety_radius", "must be finite and >= 0");
  }
  /// The old argument order (..., safety_radius, certify_depth): a compile error, not a 20 m floor.
  SafetyGuard(const EscapeParams<S>&, const DynamicLimits<S>&, S, int) = delete;
  const EscapeParams<S>& params() const noexcept { return planner_.params(); }

  void reset() noexcept {
    for (Slot& s : slots_) s.have = false;
    have_committed_ = false;
  }

  /// The subject's centre and velocity measured at t (W, m, m/s): slot 0, the filmed subject.
  void observe(S t, const Vec3<S>& centre, const Vec3<S>& velocity) noexcept { observe(0, t, centre, velocity); }

  /// Subject `slot` (0 <= slot < kMaxSubjects: the caller's identity of that person) measured
  /// at t. False (nothing changes) for a slot out of range or a non-finite input.
  bool observe(int slot, S t, const Vec3<S>& centre, const Vec3<S>& velocity) noexcept {
    if (slot < 0 || slot >= kMaxSubjects) return false;
    if (!std::isfinite(t) || !centre.allFinite() || !velocity.allFinite()) return false;
    Slot& s = slots_[static_cast<std::size_t>(slot)];
    s.t = t;
    s.seen.position = centre;
    s.seen.velocity = velocity;
    s.seen.acceleration.setZero();
    s.have = true;
    return true;
  }

  /// Stops guarding subject `slot` at once (e.g. its identity was retired), instead of
  /// after subject_memory.
  void forget(int slot) noexcept {
    if (slot >= 0 && slot < kMaxSubjects) slots_[static_cast<std::size_t>(slot)].have = false;
  }

  /// The subject of slot 0 predicted from t on (time 0 = t); false if it was not seen within subject_memory.
  bool predict(S t, SubjectPrediction<S>& out) const noexcept { return predict(0, t, out); }

  /// The subject of `slot` predicted from t on; false if out of range or not seen within subject_memory.
  bool predict(int slot, S t, SubjectPrediction<S>& out) const noexcept {
    if (slot < 0 || slot >= kMaxSubjects) return false;
    const Slot& s = slots_[static_cast<std::size_t>(slot)];
    if (!s.have || !(t >= s.t) || t - s.t > params().subject_memory) return false;
    out = s.seen;
    out.position = s.seen.at(t - s.t);
    return true;
  }

  /// Every subject seen within subject_memory, predicted from t on, in slot order; false if none.
  bool predict(S t, SubjectSet<S>& out) const noexcept {
    out.clear();
    SubjectPrediction<S> p;
    for (int i = 0; i < kMaxSubjects; ++i)
      if (predict(i, t, p)) out.push(p);
    return !out.empty();
  }

  /// Checks the plan about to be flown from t: `next` (a new segment starting at t), or the
  /// committed segment when next == nullptr (or the drone's position when none was
  /// committed). Call commit() with whatever is finally handed over.
  GuardVerdict check(S t, const DroneState<S>& drone, const MinSnapSegment<S>* next, GuardResult<S>& r) const noexcept {
    r.verdict = GuardVerdict::no_subject;
    r.clearance = ClearanceForecast<S>{};
    r.escape_status = EscapeStatus::invalid_input;
    SubjectSet<S> subject;  // every subject still remembered
    r.subjects = 0;
    if (!predict(t, subject) || !drone.all_finite()) return r.verdict;
    r.subjects = subject.size();
    const EscapeParams<S>& p = params();
    if (next)
      r.clearance = predicted_clearance(*next, S(0), subject, p.horizon, p.samples);
    else if (have_committed_ && t >= committed_t_)
      r.clearance = predicted_clearance(committed_, t - committed_t_, subject, p.horizon, p.samples);
    else
      r.clearance = predicted_clearance(drone.position, subject, p.horizon, p.samples);
    const S wanted = radius_ + p.margin;
    if (r.clearance.minimum >= wanted) return r.verdict = GuardVerdict::safe;
    r.escape_status = planner_.plan(drone, subject, wanted, r.escape);
    const bool usable = r.escape_status == EscapeStatus::found || r.escape_status == EscapeStatus::best_effort;
    if (usable && r.escape.clearance.better_than(r.clearance, p.hysteresis)) return r.verdict = GuardVerdict::escape;
    return r.verdict = GuardVerdict::no_better_escape;
  }

  /// The segment handed over at t (the one the drone flies from now on).
  void commit(S t, const MinSnapSegment<S>& seg) noexcept {
    committed_ = seg;
    committed_t_ = t;
    have_committed_ = true;
  }

 private:
  EscapePlanner<S> planner_;
  S radius_;
  struct Slot {
    SubjectPrediction<S> seen;  ///< at its time t
    S t = S(0);
    bool have = false;
  };
  std::array<Slot, kMaxSubjects> slots_{};
  MinSnapSegment<S> committed_;
  S committed_t_ = S(0);
  bool have_committed_ = false;
};

}  // namespace act::planning
