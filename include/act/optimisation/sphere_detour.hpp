// act/optimisation/sphere_detour.hpp: a detour around the safety sphere (beyond the paper).
//
// Sec. IV.B skips a waypoint whose segment enters the r_s sphere around the subject. This
// plans around it instead: two min-snap segments start -> w -> target through an optimised
// intermediate waypoint w, in the paper's KKT form (min_snap_kkt.hpp, C^k at w, the same
// end condition as the re-planner). NLopt's COBYLA (derivative-free, inequality
// constraints; NLopt C API, target NLopt::nlopt) chooses w and the two durations to
// minimise T1 + T2 subject to sampled speed, acceleration, yaw-rate and clearance margins
// (aiming `margin` beyond r_s and `limit_margin` inside the limits, so the sampling error
// of these margins does not matter). The optimiser's
// answer is then *certified* exactly like a single segment (feasibility.hpp,
// safety_sphere.hpp, the subject prediction shifted by T1 for the second segment); only a
// certified detour is returned. This is a slow path: it allocates (KKT, NLopt) and takes
// milliseconds; call it when the re-planner answers enters_safety_sphere.
#pragma once

#include <act/planning/min_snap_kkt.hpp>
#include <act/planning/replanner.hpp>

#include <nlopt.h>

#include <algorithm>
#include <cmath>

namespace act::optimisation {

struct DetourParams {
  int max_evaluations = 600;   ///< NLopt evaluations
  int samples = 48;            ///< per segment, for the optimiser's (uncertified) margins
  double margin = 0.05;        ///< m, extra clearance the optimiser aims for
  double limit_margin = 0.02;  ///< the optimiser aims for limits * (1 - limit_margin)

  /// At set-up, by whoever builds the parameters (plan_sphere_detour is called per frame).
  void validate() const {
    if (max_evaluations < 1) throw InvalidParameter("DetourParams::max_evaluations", "must be >= 1");
    if (samples < 2) throw InvalidParameter("DetourParams::samples", "must be >= 2");
    if (!(margin >= 0 && margin <= 10)) throw InvalidParameter("DetourParams::margin", "must be in [0, 10] m");
    if (!(limit_margin >= 0 && limit_margin < 1)) throw InvalidParameter("DetourParams::limit_margin", "must be in [0, 1)");
  }
};

struct DetourResult {
  bool ok = false;  ///< a certified two-segment detour was found
  planning::MinSnapSegment<double> first, second;
  planning::Vec3<double> waypoint = planning::Vec3<double>::Zero();
  planning::Violation violation = planning::Violation::none;  ///< what the best candidate still broke
  int evaluations = 0;
  double total_duration() const noexcept { return first.duration() + second.duration(); }
};

namespace detail {

struct DetourProblem {
  const planning::ReplanInput<double>* in = nullptr;
  const planning::ReplanParams<double>* p = nullptr;
  const DetourParams* o = nullptr;
  double yaw_end = 0;
  int evaluations = 0;
  // Cached last evaluation (COBYLA asks objective and constraints at the same x).
  double last_x[5] = {NAN, NAN, NAN, NAN, NAN};
  double margins[4] = {0, 0, 0, 0};
  planning::MinSnapSegment<double> a, b;
  bool solved = false;

  void build(const double* x) {
    if (std::equal(x, x + 5, last_x)) return;
    std::copy(x, x + 5, last_x);
    ++evaluations;
    planning::KKTProblem<double> pb;
    pb.start = in->start;
    const double T1 = x[3], T2 = x[4];
    const double yaw_w = in->start.yaw + (yaw_end - in->start.yaw) * T1 / (T1 + T2);
    pb.waypoints = {Eigen::Vector4d(x[0], x[1], x[2], yaw_w),
                    Eigen::Vector4d(in->target_position.x(), in->target_position.y(), in->target_position.z(), yaw_end)};
    pb.durations = {T1, T2};
    pb.end = p->end;
    pb.coupled = false;  // same solution as the coupled form, less work
    const planning::KKTSolution<double> s = planning::solve_min_snap_kkt(pb);
    solved = s.ok;
    if (!solved) {
      std::fill(margins, margins + 4, 1e3);
      return;
    }
    a = s.segment(0);
    b = s.segment(1);
    double v = 0, acc = 0, w = 0, clr = 1e300;
    for (int seg = 0; seg < 2; ++seg) {
      const planning::MinSnapSegment<double>& g = seg == 0 ? a : b;
      const double t0 = seg == 0 ? 0.0 : T1;
      for (int k = 0; k <= o->samples; ++k) {
        const double t = g.duration() * k / o->samples;
        v = std::max(v, g.velocity(t).norm());
        acc = std::max(acc, g.acceleration(t).norm());
        w = std::max(w, std::abs(g.yaw_rate(t)));
        clr = std::min(clr, (g.position(t) - in->subject.at(t0 + t)).norm());
        for (const planning::SubjectPrediction<double>& q : in->others) clr = std::min(clr, (g.position(t) - q.at(t0 + t)).norm());
      }
    }
    const double k = 1 - o->limit_margin;
    margins[0] = v / (k * p->limits.max_speed) - 1;
    margins[1] = acc / (k * p->limits.max_acceleration) - 1;
    margins[2] = w / (k * p->limits.max_yaw_rate) - 1;
    margins[3] = 1 - clr / (p->safety_radius + o->margin);
  }
};

inline double detour_objective(unsigned, const double* x, double*, void* data) {
  static_cast<DetourProblem*>(data)->build(x);
  return x[3] + x[4];
}
template <int K>
double detour_constraint(unsigned, const double* x, double*, void* data) {
  auto* pr = static_cast<DetourProblem*>(data);
  pr->build(x);
  return pr->margins[K];
}

}  // namespace detail

/// Plans a certified two-segment detour from in.start to in.target_position around the
/// predicted subject and every other known person (in.others), within p.limits. Set-up style validation is the caller's (p comes
/// from a constructed Replanner); NaN input returns ok = false.
inline DetourResult plan_sphere_detour(const planning::ReplanInput<double>& in,
                                       const planning::ReplanParams<double>& p, const DetourParams& o = {}) {
  using planning::Vec3;
  DetourResult res;
  if (!in.start.all_finite() || !in.target_position.allFinite() || !std::isfinite(in.target_yaw) ||
      !in.subject.all_finite() || !in.others.all_finite())
    return res;
  detail::DetourProblem pr;
  pr.in = &in;
  pr.p = &p;
  pr.o = &o;
  pr.yaw_end = in.start.yaw + frames::wrap_angle(in.target_yaw - in.start.yaw);

  // Initial guess: the straight path's midpoint pushed out of the sphere, sideways.
  const Vec3<double> d = in.target_position - in.start.position;
  const double T0 = planning::trapezoidal_time(d.norm(), p.limits.max_speed, p.limits.max_acceleration);
  const Vec3<double> mid = 0.5 * (in.start.position + in.target_position);
  const Vec3<double> s_mid = in.subject.at(0.75 * T0 + 0.5);
  Vec3<double> side = mid - s_mid;
  if (d.norm() > 1e-9) side -= side.dot(d) / d.squaredNorm() * d;
  if (side.norm() < 1e-6) side = d.cross(Vec3<double>::UnitZ());
  if (side.norm() < 1e-6) side = Vec3<double>::UnitX();
  const Vec3<double> w0 = mid + side.normalized() * (p.safety_radius + o.margin) * 1.5;
  auto leg_time = [&](double len) {
    return std::max(0.3, 1.6 * planning::trapezoidal_time(len, p.limits.max_speed, p.limits.max_acceleration));
  };
  double x[5] = {w0.x(), w0.y(), w0.z(), leg_time((w0 - in.start.position).norm()),
                 leg_time((in.target_position - w0).norm())};
  const double span = d.norm() + 4 * p.safety_radius;
  double lb[5], ub[5];
  for (int i = 0; i < 3; ++i) {
    lb[i] = mid[i] - span;
    ub[i] = mid[i] + span;
  }
  lb[3] = lb[4] = 0.1;
  ub[3] = ub[4] = std::max(60.0, 4 * (x[3] + x[4]));

  nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, 5);
  nlopt_set_lower_bounds(opt, lb);
  nlopt_set_upper_bounds(opt, ub);
  nlopt_set_min_objective(opt, detail::detour_objective, &pr);
  nlopt_add_inequality_constraint(opt, detail::detour_constraint<0>, &pr, 1e-6);
  nlopt_add_inequality_constraint(opt, detail::detour_constraint<1>, &pr, 1e-6);
  nlopt_add_inequality_constraint(opt, detail::detour_constraint<2>, &pr, 1e-6);
  nlopt_add_inequality_constraint(opt, detail::detour_constraint<3>, &pr, 1e-6);
  nlopt_set_maxeval(opt, o.max_evaluations);
  nlopt_set_xtol_rel(opt, 1e-5);
  const double step[5] = {0.5, 0.5, 0.5, 0.3, 0.3};
  nlopt_set_initial_step(opt, step);
  double f = 0;
  nlopt_optimize(opt, x, &f);
  nlopt_destroy(opt);

  pr.last_x[0] = NAN;  // rebuild at the returned x
  pr.build(x);
  res.evaluations = pr.evaluations;
  res.waypoint = Vec3<double>(x[0], x[1], x[2]);
  if (!pr.solved) return res;
  res.first = pr.a;
  res.second = pr.b;
  // Certify: both segments within limits, clearance against the prediction (shifted by T1).
  planning::CheckResult<double> c = planning::check_dynamics(pr.a, p.limits, p.certify_depth);
  if (c.ok()) c = planning::check_dynamics(pr.b, p.limits, p.certify_depth);
  // Every known person (ReplanInput::subjects(): the filmed one and the others) is an obstacle.
  const planning::SubjectSet<double> all = in.subjects();
  if (c.ok()) c = planning::check_clearance(pr.a, all, p.safety_radius, p.certify_depth);
  if (c.ok()) {
    const double T1 = pr.a.duration();
    planning::SubjectSet<double> later = all;
    for (int i = 0; i < later.size(); ++i) {
      later[i].position = all[i].at(T1);
      later[i].velocity = all[i].velocity + all[i].acceleration * T1;
    }
    c = planning::check_clearance(pr.b, later, p.safety_radius, p.certify_depth);
  }
  res.violation = c.violation;
  res.ok = c.ok();
  return res;
}

}  // namespace act::optimisation
