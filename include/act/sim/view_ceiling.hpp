// act/sim/view_ceiling.hpp: how much of a clip any camera could film within 30 degrees of
// the best view (the Fig. 11 metric) at the paper's speed limit: a ceiling for the planners.
//
// The within-30 fraction of a planner is bounded by the subject, not only by the planner: a
// dancer whose best-view axis swings 90 degrees in half a second at 3 m cannot be followed at
// vmax = 1.5 m/s. To know what is left to gain, this computes, by dynamic programming over a
// horizontal grid of camera positions, the best a camera path does on a known clip. The camera
// knows the whole clip in advance (non-causal), starts where the systems start, and its
// horizontal speed is at most vmax (no acceleration limit). Two models:
//   bound     its height is free (any elevation seen from the centre, at once) and nothing else
//             constrains it but a horizontal distance <= max_distance from the centre: a
//             relaxation of any drone that keeps |v| <= vmax and stays within max_distance (12 m;
//             act_sim --ceiling prints the largest horizontal distance its systems flew, 6.6 m on
//             the shared sets). The grid also over-counts on purpose (below), so the result is an
//             upper bound of the within-30 count of every such camera path, causal or not: of
//             ACT's and Active Track's flights in particular.
//   estimate  the camera keeps the paper's pitch interval (elevation min_elevation..max_elevation
//             seen from the centre) and the r_s sphere (horizontally >= r_s cos e_max, and at a
//             horizontal distance d < r_s an elevation >= acos(d / r_s)); the best node path is
//             re-scored exactly, frame by frame, interpolated in time: a real camera path
//             (speed-limited, vertically free), so its count is <= that model's optimum. It is the
//             "what could a camera within the paper's framing limits do" number; the bound is the
//             proof that nothing does better than it.
//
// Grid and proof of the bound. Nodes are the cells' centres, one layer every `step_frames`
// frames (layer time t_s = the time of frame s step); h = cell sqrt(2) / 2. Any admissible path
// p(t) snapped to the nearest node at each layer time gives a node sequence with
// |n_{s+1} - n_s| <= vmax Delta_max + 2h (Delta_max the longest time between two layers: the
// move allowed) and, for a frame at t_f counted at layer s (the frames are split into
// consecutive windows around the layer frames), |p(t_f) - n_s| <= rho_f = h + vmax |t_f - t_s|.
// Seen from the centre, a horizontal offset rho at horizontal distance d turns the azimuth by at
// most asin(rho / d) (everything when rho >= d), and with the elevation free the angle to the
// axis moves by no more than the azimuth does. So a frame within 30 deg on the path is within
// 30 deg + asin(rho_f / d) at the node, the node is within max_distance + rho_f, and the node
// sequence scores at least what the path scores: the DP's optimum over node sequences is >=
// every admissible path's count. The grid (the centres' box grown by max_distance) holds
// every snapped point of an admissible path.
// Evaluation code (act_sim --ceiling): allocates, not for a per-frame path.
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace act::sim {

/// Which side of the ceiling is computed (see the header comment).
enum class ViewCeilingMode : std::uint8_t {
  bound,     ///< relaxed grid: >= every admissible path (an upper bound)
  estimate,  ///< exact node scores, best node path re-scored exactly (a lower bound of the relaxed problem)
};

constexpr std::string_view to_string(ViewCeilingMode m) noexcept { return m == ViewCeilingMode::bound ? "bound" : "estimate"; }

struct ViewCeilingParams {
  double max_speed = 1.5;          ///< m/s, horizontal (the paper's vmax)
  double safety_radius = 2;        ///< m, around the subject centre (the paper's r_s)
  double min_elevation = -frames::pi<double>() / 12;  ///< rad, camera above the centre (-max look pitch: -15 deg)
  double max_elevation = frames::pi<double>() / 4;    ///< rad (-min look pitch: 45 deg)
  double max_distance = 12;        ///< m, largest horizontal distance to the centre (both models)
  double cell = 0.1;               ///< m, grid spacing
  int step_frames = 5;             ///< frames per DP layer (Delta = step_frames x frame interval)
  double within_deg = 30;          ///< the metric's threshold
  ViewCeilingMode mode = ViewCeilingMode::bound;

  void validate() const {
    auto pos = [](double v) { return v > 0 && std::isfinite(v); };
    if (!pos(max_speed)) throw InvalidParameter("ViewCeilingParams::max_speed", "must be finite and > 0");
    if (!(safety_radius >= 0) || !std::isfinite(safety_radius))
      throw InvalidParameter("ViewCeilingParams::safety_radius", "must be finite and >= 0");
    if (!(min_elevation < max_elevation) || !(min_elevation > -frames::pi<double>() / 2) ||
        !(max_elevation < frames::pi<double>() / 2))
      throw InvalidParameter("ViewCeilingParams::min_elevation/max_elevation", "must satisfy -pi/2 < min < max < pi/2");
    if (!pos(max_distance) || !(max_distance > safety_radius))
      throw InvalidParameter("ViewCeilingParams::max_distance", "must be finite and > safety_radius");
    if (!pos(cell) || !(cell >= 0.01)) throw InvalidParameter("ViewCeilingParams::cell", "must be finite and >= 0.01 m");
    if (step_frames < 1 || step_frames > 250) throw InvalidParameter("ViewCeilingParams::step_frames", "must be in [1, 250]");
    if (!(within_deg > 0) || !(within_deg < 90)) throw InvalidParameter("ViewCeilingParams::within_deg", "must be in (0, 90)");
  }
};

/// One frame of the clip: the true pose's centre and best-view axis (unsigned), W frame.
struct ViewCeilingFrame {
  double t = 0;  ///< s, increasing
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  bool valid = false;  ///< false: no best view (not counted, as in the simulator's metric)
};

struct ViewCeilingResult {
  long frames = 0;  ///< frames with a best view
  long within = 0;  ///< of those, within within_deg on the best path
  long cells = 0;   ///< grid size (nodes per layer)
  /// The best path's horizontal positions, one per frame (estimate mode; empty for bound).
  std::vector<Eigen::Vector2d> path;
  double fraction() const noexcept { return frames > 0 ? double(within) / double(frames) : 0.0; }
};

namespace detail {

/// rad: the estimate's lowest elevation at horizontal distance dh (m) from the centre: the pitch
/// interval's, raised inside the sphere to acos(dh / r_s) (the header comment's model).
inline double estimate_min_elevation(double dh, const ViewCeilingParams& p) noexcept {
  return dh < p.safety_radius ? std::max(p.min_elevation, std::acos(std::min(1.0, dh / p.safety_radius)))
                              : p.min_elevation;
}

/// Smallest angle (rad) between the line along `axis` and a direction at azimuth `az` with
/// any elevation in [el_lo, el_hi]: in the vertical half-plane of az the nearest direction to
/// the signed axis is at its own elevation there, clamped to the interval (the angle is
/// unimodal in the elevation); either sign of the axis.
inline double best_line_angle(double az, double el_lo, double el_hi, const Eigen::Vector3d& axis_in) noexcept {
  const Eigen::Vector3d axis = axis_in.normalized();
  const double ca = std::cos(az), sa = std::sin(az);
  double best = frames::pi<double>();
  for (int sign = -1; sign <= 1; sign += 2) {
    const Eigen::Vector3d e = double(sign) * axis;
    const double eu = e.x() * ca + e.y() * sa;
    const double el = std::clamp(std::atan2(e.z(), eu), el_lo, el_hi);
    const Eigen::Vector3d d(std::cos(el) * ca, std::cos(el) * sa, std::sin(el));
    best = std::min(best, std::acos(std::clamp(d.dot(e), -1.0, 1.0)));
  }
  return best;
}

/// Throws InvalidParameter naming `who` and the frame for out-of-order times or a valid frame
/// without a finite centre and axis, or for a non-finite start.
inline void validate_clip(const std::vector<ViewCeilingFrame>& clip, const Eigen::Vector3d& start, const char* who) {
  if (!start.allFinite()) throw InvalidParameter(std::string(who) + " start", "must be finite");
  for (std::size_t k = 0; k < clip.size(); ++k) {
    if (!std::isfinite(clip[k].t) || (k > 0 && !(clip[k].t > clip[k - 1].t)))
      throw InvalidParameter(std::string(who) + " frame " + std::to_string(k), "times must be finite and increasing");
    if (clip[k].valid && (!clip[k].centre.allFinite() || !clip[k].axis.allFinite() || !(clip[k].axis.norm() > 0)))
      throw InvalidParameter(std::string(who) + " frame " + std::to_string(k), "a valid frame needs a finite centre and a non-zero axis");
  }
}

}  // namespace detail

/// The ceiling of the within-`within_deg` fraction on `clip` from `start` (see header comment).
/// Throws InvalidParameter on bad parameters, frames out of order or non-finite data.
inline ViewCeilingResult view_ceiling(const std::vector<ViewCeilingFrame>& clip, const Eigen::Vector3d& start,
                                      const ViewCeilingParams& p) {
  p.validate();
  ViewCeilingResult R;
  if (clip.empty()) return R;
  detail::validate_clip(clip, start, "view_ceiling");
  const bool bound = p.mode == ViewCeilingMode::bound;
  const double pi = frames::pi<double>();
  const double thr = p.within_deg * pi / 180;
  const double h = bound ? p.cell * std::sqrt(0.5) : 0.0;

  // Grid: the centres' bounding box grown by max_distance, and the start.
  Eigen::Vector2d lo = start.head<2>(), hi = start.head<2>();
  for (const auto& f : clip) {
    lo = lo.cwiseMin(f.centre.head<2>() - Eigen::Vector2d::Constant(p.max_distance));
    hi = hi.cwiseMax(f.centre.head<2>() + Eigen::Vector2d::Constant(p.max_distance));
  }
  const double gx = std::ceil((hi.x() - lo.x()) / p.cell) + 1, gy = std::ceil((hi.y() - lo.y()) / p.cell) + 1;
  if (!(gx * gy <= 2.0e7)) throw InvalidParameter("ViewCeilingParams::cell", "grid too large for this clip (over 2e7 cells)");
  const int nx = int(gx), ny = int(gy);
  const int n = nx * ny;
  R.cells = n;
  auto node = [&](int i) { return Eigen::Vector2d(lo.x() + (i % nx) * p.cell, lo.y() + (i / nx) * p.cell); };

  // Layers: frames [s*step - step/2, s*step - step/2 + step) count at layer s (time of frame
  // s*step); the first layer from frame 0, the last to the clip's end.
  const int K = int(clip.size());
  const int step = p.step_frames;
  const int layers = (K - 1) / step + 1;
  auto layer_frames = [&](int s, int& a, int& b) {
    a = std::max(0, s * step - step / 2);
    b = std::min(K, s * step - step / 2 + step);
    if (s == 0) a = 0;
    if (s == layers - 1) b = K;
  };
  // The models (header comment): the bound's elevation is free and nothing keeps it off the
  // centre (its own branch below); the estimate keeps the pitch interval and the sphere
  // (detail::estimate_min_elevation .. max_elevation).
  const double min_dh = bound ? 0.0 : p.safety_radius * std::cos(p.max_elevation);

  // Moves between layers: offsets within vmax Delta (+ 2h for the bound).
  // (frames need not be evenly spaced: the bound allows the longest time between two layers,
  // the estimate's path the shortest, so that it keeps the speed limit everywhere)
  double dt_step = 0;
  for (int s = 1; s < layers; ++s) {
    const double g = clip[std::size_t(std::min(K - 1, s * step))].t - clip[std::size_t((s - 1) * step)].t;
    dt_step = s == 1 ? g : bound ? std::max(dt_step, g) : std::min(dt_step, g);
  }
  const double move = p.max_speed * dt_step + 2 * h;
  const int rc = int(std::floor(move / p.cell + 1e-9));
  std::vector<std::pair<int, int>> off_xy;
  for (int dy = -rc; dy <= rc; ++dy)
    for (int dx = -rc; dx <= rc; ++dx)
      if (std::hypot(dx, dy) * p.cell <= move + 1e-12) off_xy.emplace_back(dx, dy);
  if (!bound && double(n) * double(layers) * 4.0 > 4.0e9)
    throw InvalidParameter("ViewCeilingParams::cell / step_frames", "the estimate's path table would exceed 4 GB for this clip");

  constexpr int kNone = std::numeric_limits<int>::min() / 2;
  std::vector<int> F(std::size_t(n), kNone), G(std::size_t(n), kNone), score(std::size_t(n), 0);
  std::vector<unsigned char> allowed(std::size_t(n), 0);
  // Predecessor offset index per layer and node (estimate mode: the path).
  std::vector<std::uint32_t> pred;
  if (!bound) pred.assign(std::size_t(n) * std::size_t(layers), 0);

  auto fill_layer = [&](int s) {
    int a = 0, b = 0;
    layer_frames(s, a, b);
    const int ks = std::min(K - 1, s * step);
    const double ts = clip[std::size_t(ks)].t;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d q = node(i);
      // Allowed: what an admissible path allows near the layer time. The bound: within
      // max_distance + rho_f of every frame of the window (a necessary condition, so a
      // relaxation); the estimate: its model at the layer's own frame.
      bool ok = true;
      for (int k = bound ? a : ks; k < (bound ? b : ks + 1) && ok; ++k) {
        if (!clip[std::size_t(k)].valid) continue;
        const double slack = bound ? h + p.max_speed * std::abs(clip[std::size_t(k)].t - ts) : 0.0;
        const double dh = (q - clip[std::size_t(k)].centre.head<2>()).norm();
        if (dh + slack < min_dh || dh - slack > p.max_distance) ok = false;
      }
      allowed[std::size_t(i)] = ok ? 1 : 0;
      int sc = 0;
      if (ok)
        for (int k = a; k < b; ++k) {
          const ViewCeilingFrame& f = clip[std::size_t(k)];
          if (!f.valid) continue;
          const Eigen::Vector2d d = q - f.centre.head<2>();
          const double dh = d.norm();
          const double rho = bound ? h + p.max_speed * std::abs(f.t - ts) : 0.0;
          const double tol = rho <= 0 ? 0.0 : (rho >= dh ? pi : std::asin(rho / dh));
          if (bound) {
            // The sphere: a camera within rho of the node is at most dh + rho out, so (distance
            // >= r_s) its elevation is at least e0 = acos((dh + rho) / r_s) up or down: on two
            // caps around the vertical, at least max(0, e0 - |elevation of the axis|) from it.
            const double e0 = std::acos(std::min(1.0, (dh + rho) / std::max(p.safety_radius, 1e-12)));
            const double el_axis = std::asin(std::min(1.0, std::abs(f.axis.normalized().z())));
            if (!(e0 - el_axis < thr)) continue;
            if (tol >= pi) {
              ++sc;
              continue;
            }
            const double az = std::atan2(d.y(), d.x());
            const double ang = std::min(detail::best_line_angle(az, e0, pi / 2, f.axis), detail::best_line_angle(az, -pi / 2, -e0, f.axis));
            if (ang < thr + tol) ++sc;
            continue;
          }
          const double el_lo = detail::estimate_min_elevation(dh, p);
          if (el_lo > p.max_elevation) continue;  // the estimate's sphere: no elevation is allowed there
          const double ang =
              dh > 0 ? detail::best_line_angle(std::atan2(d.y(), d.x()), el_lo, p.max_elevation, f.axis) : 0.0;
          if (ang < thr + tol) ++sc;
        }
      score[std::size_t(i)] = sc;
    }
  };

  // Layer 0: the start's node (the nearest one).
  const int sx = std::clamp(int(std::lround((start.x() - lo.x()) / p.cell)), 0, nx - 1);
  const int sy = std::clamp(int(std::lround((start.y() - lo.y()) / p.cell)), 0, ny - 1);
  fill_layer(0);
  const int s0 = sy * nx + sx;
  F[std::size_t(s0)] = score[std::size_t(s0)];  // the start is where the systems start, allowed or not
  for (int s = 1; s < layers; ++s) {
    fill_layer(s);
    for (int i = 0; i < n; ++i) {
      G[std::size_t(i)] = kNone;
      if (!allowed[std::size_t(i)]) continue;
      const int ix = i % nx, iy = i / nx;
      int best = kNone, arg = 0;
      for (std::size_t o = 0; o < off_xy.size(); ++o) {
        const int jx = ix - off_xy[o].first, jy = iy - off_xy[o].second;
        if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
        const int v = F[std::size_t(jy * nx + jx)];
        if (v > best) {
          best = v;
          arg = int(o);
        }
      }
      if (best == kNone) continue;
      G[std::size_t(i)] = best + score[std::size_t(i)];
      if (!bound) pred[std::size_t(s) * std::size_t(n) + std::size_t(i)] = std::uint16_t(arg);
    }
    F.swap(G);
  }
  int best = kNone, arg = -1;
  for (int i = 0; i < n; ++i)
    if (F[std::size_t(i)] > best) {
      best = F[std::size_t(i)];
      arg = i;
    }
  for (const auto& f : clip) R.frames += f.valid ? 1 : 0;
  if (arg < 0) return R;  // no admissible path (the start boxed in): nothing counted
  if (bound) {
    R.within = std::min<long>(best, R.frames);
    return R;
  }
  // Estimate: back-track the nodes, interpolate per frame, re-score exactly.
  std::vector<int> nodes(static_cast<std::size_t>(layers));
  nodes[std::size_t(layers - 1)] = arg;
  for (int s = layers - 1; s > 0; --s) {
    const int i = nodes[std::size_t(s)];
    const auto& o = off_xy[pred[std::size_t(s) * std::size_t(n) + std::size_t(i)]];
    nodes[std::size_t(s - 1)] = (i / nx - o.second) * nx + (i % nx - o.first);
  }
  R.path.resize(clip.size());
  long within = 0;
  for (int k = 0; k < K; ++k) {
    const int s = std::min(layers - 1, k / step);
    const int s1 = std::min(layers - 1, s + 1);
    // Linear in time between the layers' frames: each piece at most vmax (moves <= vmax x the shortest layer gap).
    const double t0 = clip[std::size_t(s * step)].t, t1 = clip[std::size_t(std::min(K - 1, s1 * step))].t;
    const double w = s1 == s || !(t1 > t0) ? 0.0 : std::clamp((clip[std::size_t(k)].t - t0) / (t1 - t0), 0.0, 1.0);
    const Eigen::Vector2d q = (1 - w) * node(nodes[std::size_t(s)]) + w * node(nodes[std::size_t(s1)]);
    R.path[std::size_t(k)] = q;
    const ViewCeilingFrame& f = clip[std::size_t(k)];
    if (!f.valid) continue;
    const Eigen::Vector2d d = q - f.centre.head<2>();
    const double dh = d.norm();
    if (!(dh > 0) || dh > p.max_distance) continue;  // outside the model: not counted
    const double el_lo = detail::estimate_min_elevation(dh, p);
    if (el_lo > p.max_elevation) continue;  // inside the sphere even at the top elevation
    if (detail::best_line_angle(std::atan2(d.y(), d.x()), el_lo, p.max_elevation, f.axis) < thr) ++within;
  }
  R.within = within;
  return R;
}

}  // namespace act::sim
