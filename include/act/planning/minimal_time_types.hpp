// act/planning/minimal_time_types.hpp: what the minimal-time searches take, answer and decide with.
//
// Beyond the paper (TimingPolicy::minimal_time; minimal_time.hpp says why its stretching policy
// misses feasible durations). MinimalTimeParams / MinimalTimeResult are the interface of both
// searches, the sweep (MinimalTimeSearch, minimal_time.hpp) and the branch and bound
// (detail::BranchAndBoundSearch, minimal_time_branch_and_bound.hpp); detail::SegmentFamilyCheck
// is the family of segments and the univariate certificate (feasibility.hpp, safety_sphere.hpp)
// both derive from, so the certificate that decides an answer is the same one. A header of its
// own so that each search can have one; include minimal_time.hpp to use them.
#pragma once

#include <act/core/error.hpp>
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/safety_sphere.hpp>
#include <act/planning/subjects.hpp>

#include <cmath>

namespace act::planning {

/// What the minimal-time search found.
template <typename S>
struct MinimalTimeResult {
  bool found = false;
  S duration = S(0);       ///< s, the minimal certified-feasible T (when found)
  int intervals = 0;       ///< T-intervals examined
  int unresolved = 0;      ///< leaves narrower than the resolution left undecided
};

/// Parameters of the search (Replanner::search_params builds them from its own).
template <typename S>
struct MinimalTimeParams {
  S min_duration = S(0.04);    ///< s, search from here
  S max_duration = S(30);      ///< s, horizon: report "none" beyond it
  S resolution = S(1e-3);      ///< s, leaf width
  int tau_depth = 12;          ///< tau subdivision inside a box test
  int tau_budget = 2;          ///< tau strips per box test (x 8 + 8 at leaves)
  int certify_depth = 20;      ///< depth of the final univariate certificates
  int max_intervals = 4096;    ///< work cap (a found answer is still certified)

  /// What the searches need to terminate with a meaningful answer; run() answers "none" otherwise.
  bool valid() const noexcept {
    return min_duration > S(0) && std::isfinite(double(max_duration)) && max_duration > min_duration &&
           resolution > S(0) && tau_depth >= 1 && tau_budget >= 1 && certify_depth >= 1 && max_intervals >= 1;
  }
  void validate() const {
    if (!valid())
      throw InvalidParameter("MinimalTimeParams",
                             "needs 0 < min_duration < max_duration (finite), resolution > 0 and depths, budget, "
                             "max_intervals >= 1");
  }
};

namespace detail {

/// One family of segments and what makes one feasible: the dynamic limits and, when subjects
/// are given, their safety spheres (one per subject, each around its own predicted motion;
/// a constraint each). Both searches derive from it (MinimalTimeSearch, minimal_time.hpp;
/// BranchAndBoundSearch, minimal_time_branch_and_bound.hpp), so the certificate that decides an
/// answer is the same one.
template <typename S>
class SegmentFamilyCheck {
 public:
  /// subject == nullptr: dynamics only (no safety sphere).
  SegmentFamilyCheck(const MinSnapFamily<S>& fam, const DynamicLimits<S>& lim, const SubjectPrediction<S>* subject,
                     S radius) noexcept
      : fam_(fam), lim_(lim), radius_(radius) {
    if (subject != nullptr) subjects_.push(*subject);
    has_subject_ = !subjects_.empty();
  }
  /// subjects == nullptr or empty: dynamics only.
  SegmentFamilyCheck(const MinSnapFamily<S>& fam, const DynamicLimits<S>& lim, const SubjectSet<S>* subjects,
                     S radius) noexcept
      : fam_(fam), lim_(lim), radius_(radius) {
    if (subjects != nullptr) subjects_ = *subjects;
    has_subject_ = !subjects_.empty();
  }

  /// Univariate certified check at T (dynamics and, if set, clearance from every subject;
  /// CheckResult::subject names the one whose sphere is entered).
  CheckResult<S> check(S T, int depth) const noexcept {
    const MinSnapSegment<S> seg = fam_.at(T);
    const CheckResult<S> r = check_dynamics(seg, lim_, depth);
    if (!r.ok() || !has_subject_) return r;
    return check_clearance(seg, subjects_, radius_, depth);
  }

  /// Univariate certified check of the segment at T (dynamics and, if set, clearance).
  bool certified(S T, int depth) const noexcept { return check(T, depth).ok(); }

 protected:
  MinSnapFamily<S> fam_;
  DynamicLimits<S> lim_;
  S radius_;
  SubjectSet<S> subjects_{};
  bool has_subject_ = false;
};

}  // namespace detail

}  // namespace act::planning
