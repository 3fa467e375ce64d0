// act/planning/subjects.hpp: the people the planner keeps its distance from (issue 14).
//
// The paper films one person and keeps r_s = 2 m from it (Sec. IV.B). Filming a couple (the
// CMU salsa pair) or anyone near other people, every known person is an obstacle with its
// own predicted motion: the planner's certificate (safety_sphere.hpp), the look-ahead guard
// (safety_guard.hpp) and the escape (escape.hpp) take the minimum clearance over a
// fixed-capacity set of subjects. Compile-time capacity kMaxSubjects, no allocation.
// Convention: element 0 of a set handed to the planner is the filmed subject (the one an
// escape keeps facing); the rest are only obstacles.
#pragma once

#include <act/planning/drone_state.hpp>

#include <array>

namespace act::planning {

/// Most subjects the planning code keeps apart from (the filmed one included).
inline constexpr int kMaxSubjects = 4;

/// Predicted centre of the subject (e.g. the skeleton centroid) over the coming segment.
template <typename S>
struct SubjectPrediction {
  Vec3<S> position = Vec3<S>::Zero();      ///< m, W, at the segment start
  Vec3<S> velocity = Vec3<S>::Zero();      ///< m/s
  Vec3<S> acceleration = Vec3<S>::Zero();  ///< m/s^2
  Vec3<S> at(S t) const noexcept { return position + velocity * t + acceleration * (S(0.5) * t * t); }
  bool all_finite() const noexcept { return position.allFinite() && velocity.allFinite() && acceleration.allFinite(); }
};

/// A fixed-capacity list of subject predictions (at most N), all with the same time origin.
template <typename S, int N = kMaxSubjects>
class SubjectSet {
  static_assert(N >= 1, "a subject set holds at least one subject");

 public:
  static constexpr int capacity = N;
  SubjectSet() = default;
  /// One subject (the single-subject planner's set).
  explicit SubjectSet(const SubjectPrediction<S>& s) noexcept { push(s); }

  int size() const noexcept { return n_; }
  bool empty() const noexcept { return n_ == 0; }
  void clear() noexcept { n_ = 0; }
  /// Appends `s`; false (and nothing changes) when the set is full.
  bool push(const SubjectPrediction<S>& s) noexcept {
    if (n_ >= N) return false;
    s_[static_cast<std::size_t>(n_++)] = s;
    return true;
  }
  const SubjectPrediction<S>& operator[](int i) const noexcept { return s_[static_cast<std::size_t>(i)]; }
  SubjectPrediction<S>& operator[](int i) noexcept { return s_[static_cast<std::size_t>(i)]; }
  const SubjectPrediction<S>* begin() const noexcept { return s_.data(); }
  const SubjectPrediction<S>* end() const noexcept { return s_.data() + n_; }
  bool all_finite() const noexcept {
    for (int i = 0; i < n_; ++i)
      if (!s_[static_cast<std::size_t>(i)].all_finite()) return false;
    return true;
  }

 private:
  std::array<SubjectPrediction<S>, N> s_{};
  int n_ = 0;
};

/// The filmed subject first, then `others` (as many as fit in kMaxSubjects).
template <typename S, int N>
SubjectSet<S> gather_subjects(const SubjectPrediction<S>& subject, const SubjectSet<S, N>& others) noexcept {
  SubjectSet<S> all(subject);
  for (const SubjectPrediction<S>& o : others) all.push(o);
  return all;
}

}  // namespace act::planning
