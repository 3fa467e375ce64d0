// act_apps/params.hpp: copying the cinematographer's parameters to another refiner's
// (issue 13: act_sim's copy for --refiner kalman dropped fields, silently).
//
// with_refiner<act::KalmanRefinerParams>(p) returns p with its refinement replaced and every
// other field copied. A compile-time count of the struct's fields makes a field added to
// CinematographerParams a build error here until it is copied too.
#pragma once

#include <act/cinematographer/cinematographer.hpp>

#include <cstddef>
#include <utility>

namespace act::apps {

namespace detail {

/// Converts to (a reference to) anything: counts the initialisers an aggregate takes.
struct AnyField {
  template <typename T>
  operator T&() const noexcept;  // declared only: used in unevaluated contexts
};

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"  // the point is to count them
template <typename T, typename... A>
constexpr auto brace_initialisable(int) -> decltype(T{std::declval<A>()...}, true) {
  return true;
}
template <typename T, typename... A>
constexpr bool brace_initialisable(long) {
  return false;
}
#pragma GCC diagnostic pop

/// The number of fields of an aggregate T (no base classes, no arrays among its fields).
template <typename T, typename... A>
constexpr std::size_t field_count() {
  if constexpr (brace_initialisable<T, A..., AnyField>(0)) return field_count<T, A..., AnyField>();
  else return sizeof...(A);
}

}  // namespace detail

/// `p` with its refiner parameters replaced by `refinement`; every other field copied.
template <typename ToRefinerParams, typename Scalar, typename FromRefinerParams>
cinematographer::CinematographerParams<Scalar, ToRefinerParams> with_refiner(
    const cinematographer::CinematographerParams<Scalar, FromRefinerParams>& p, const ToRefinerParams& refinement = {}) {
  static_assert(detail::field_count<cinematographer::CinematographerParams<Scalar, FromRefinerParams>>() == 13,
                "CinematographerParams has gained or lost a field: copy it in with_refiner too");
  cinematographer::CinematographerParams<Scalar, ToRefinerParams> q;
  q.camera_rate_hz = p.camera_rate_hz;
  q.refinement = refinement;
  q.viewpoint = p.viewpoint;
  q.planning = p.planning;
  q.replan_held_views = p.replan_held_views;
  q.heading = p.heading;
  q.retreat_on_rejection = p.retreat_on_rejection;
  q.escape_on_danger = p.escape_on_danger;
  q.escape = p.escape;
  q.max_subject_speed = p.max_subject_speed;
  q.gimbal_min_pitch = p.gimbal_min_pitch;
  q.gimbal_max_pitch = p.gimbal_max_pitch;
  q.min_refined_joints = p.min_refined_joints;
  return q;
}

}  // namespace act::apps
