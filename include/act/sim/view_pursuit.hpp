// act/sim/view_pursuit.hpp: the ideal causal follower of the best view, a reference for the
// planners next to the ceiling (view_ceiling.hpp).
//
// The ceiling knows the whole clip; a planner on the drone knows only the past. This is what
// following the *current* best view perfectly gives: a point mass that at every frame knows the
// true pose's best-view axis (no perception error, no prediction, no latency, no gate) and steers
// at the speed limit toward the nearer end of that axis at radius `radius` around the true centre:
// desired velocity along the line to the target with the speed min(vmax, sqrt(2 amax L)) (the
// fastest approach that can still stop at a distance L), reached within amax per frame
// (amax = infinity: the velocity is set at once). Horizontal only, with the elevation free and
// the sphere kept horizontally at r_s cos(max_elevation) as in the ceiling (the same
// relaxations). If ACT's planner films about as well as this follower, what is left between it
// and the ceiling is anticipation, not planning: no follower of the current view gets there.
// Evaluation code (act_sim --ceiling): allocates, not for a per-frame path.
#pragma once

#include <act/sim/view_ceiling.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <vector>

namespace act::sim {

struct ViewPursuitParams {
  double max_speed = 1.5;      ///< m/s, horizontal
  double max_acceleration = 2.5;  ///< m/s^2, horizontal; infinity: no limit
  double radius = 3;           ///< m, horizontal distance of the target from the centre (the paper's r0)
  double safety_radius = 2;    ///< m
  double min_elevation = -frames::pi<double>() / 12;  ///< rad
  double max_elevation = frames::pi<double>() / 4;    ///< rad
  double within_deg = 30;

  void validate() const {
    if (!(max_speed > 0) || !std::isfinite(max_speed)) throw InvalidParameter("ViewPursuitParams::max_speed", "must be finite and > 0");
    if (!(max_acceleration > 0)) throw InvalidParameter("ViewPursuitParams::max_acceleration", "must be > 0 (infinity: no limit)");
    if (!(safety_radius >= 0) || !std::isfinite(safety_radius))
      throw InvalidParameter("ViewPursuitParams::safety_radius", "must be finite and >= 0");
    if (!(radius > safety_radius * std::cos(max_elevation)) || !std::isfinite(radius))
      throw InvalidParameter("ViewPursuitParams::radius", "must be finite and outside the sphere");
    if (!(min_elevation < max_elevation) || !(min_elevation > -frames::pi<double>() / 2) ||
        !(max_elevation < frames::pi<double>() / 2))
      throw InvalidParameter("ViewPursuitParams::min_elevation/max_elevation", "must satisfy -pi/2 < min < max < pi/2");
    if (!(within_deg > 0) || !(within_deg < 90)) throw InvalidParameter("ViewPursuitParams::within_deg", "must be in (0, 90)");
  }
};

/// The within-`within_deg` count of the ideal follower on `clip` from `start` (result.path: its
/// horizontal positions per frame). Throws InvalidParameter on bad parameters or frames.
inline ViewCeilingResult view_pursuit(const std::vector<ViewCeilingFrame>& clip, const Eigen::Vector3d& start,
                                      const ViewPursuitParams& p) {
  p.validate();
  ViewCeilingResult R;
  detail::validate_clip(clip, start, "view_pursuit");
  const double thr = p.within_deg * frames::pi<double>() / 180;
  const double min_dh = p.safety_radius * std::cos(p.max_elevation);
  Eigen::Vector2d x = start.head<2>(), v = Eigen::Vector2d::Zero();
  R.path.reserve(clip.size());
  for (std::size_t k = 0; k < clip.size(); ++k) {
    const ViewCeilingFrame& f = clip[k];
    R.path.push_back(x);
    if (f.valid) {
      ++R.frames;
      const Eigen::Vector2d q = x - f.centre.head<2>();
      const double dh = q.norm();
      double el_lo = p.min_elevation;
      if (dh < p.safety_radius) el_lo = std::max(el_lo, std::acos(std::min(1.0, dh / p.safety_radius)));
      if (dh > 0 && el_lo <= p.max_elevation &&
          detail::best_line_angle(std::atan2(q.y(), q.x()), el_lo, p.max_elevation, f.axis) < thr)
        ++R.within;
    }
    if (k + 1 == clip.size()) break;
    const double dt = clip[k + 1].t - f.t;
    // Steer toward the current view; on a frame without one (or with a vertical axis) it coasts.
    if (f.valid && f.axis.head<2>().norm() > 1e-6) {
      Eigen::Vector2d a = f.axis.head<2>().normalized();
      if (a.dot(x - f.centre.head<2>()) < 0) a = -a;
      const Eigen::Vector2d d = f.centre.head<2>() + p.radius * a - x;
      const double L = d.norm();
      const double s = std::min({p.max_speed, std::sqrt(2 * p.max_acceleration * L), L / dt});
      const Eigen::Vector2d vd = L > 0 ? Eigen::Vector2d(d * (s / L)) : Eigen::Vector2d::Zero();
      Eigen::Vector2d dv = vd - v;
      const double m = dv.norm(), lim = p.max_acceleration * dt;
      if (std::isfinite(lim) && m > lim) dv *= lim / m;
      v += dv;
    }
    x += v * dt;
    // The sphere, horizontally at the next frame's centre: pushed out radially (a relaxation).
    const ViewCeilingFrame& g = clip[k + 1];
    if (g.valid) {
      const Eigen::Vector2d q = x - g.centre.head<2>();
      if (q.norm() < min_dh) x = g.centre.head<2>() + (q.norm() > 1e-9 ? Eigen::Vector2d(q.normalized()) : Eigen::Vector2d::UnitX()) * min_dh;
    }
  }
  return R;
}

}  // namespace act::sim
