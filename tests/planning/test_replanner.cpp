// Replanner: structured edge cases, the paper policy's bookkeeping, parameter validation,
// and the minimal-time mode against the paper policy on the same random cases.
#include "check.hpp"
#include "random_cases.hpp"

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

// Counts heap allocations, to prove update() allocates nothing.
#include "alloc_counter.hpp"

using namespace act::planning;
using V3 = Vec3<double>;

namespace {

ReplanInput<double> far_subject_input() {
  ReplanInput<double> in;
  in.start.position = V3(0, 0, 3);
  in.subject.position = V3(0, 50, 0);
  return in;
}

bool dense_ok(const ReplanOutput<double>& out, const ReplanInput<double>& in, const ReplanParams<double>& p) {
  return testing::dense_check(out.segment, p.limits, in.subject, p.safety_radius, 2000) == Violation::none;
}

}  // namespace

int main() {
  const ReplanParams<double> paper;
  const Replanner<double> planner(paper);
  ReplanParams<double> exact_p;
  exact_p.timing = TimingPolicy::minimal_time;
  const Replanner<double> exact(exact_p);
  ReplanOutput<double> out;

  // NaN / inf anywhere -> invalid_input, no segment.
  {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    for (int which = 0; which < 5; ++which) {
      ReplanInput<double> in = far_subject_input();
      in.target_position = V3(3, 0, 3);
      if (which == 0) in.start.velocity.x() = nan;
      if (which == 1) in.target_position.y() = nan;
      if (which == 2) in.target_yaw = inf;
      if (which == 3) in.subject.velocity.z() = nan;
      if (which == 4) in.start.yaw_jerk = -inf;
      ACT_CHECK(planner.update(in, out) == PlanStatus::invalid_input);
      ACT_CHECK(exact.update(in, out) == PlanStatus::invalid_input);
      ACT_CHECK(!has_segment(out.status));
    }
  }
  // Zero distance from rest: a segment that stays put.
  {
    ReplanInput<double> in = far_subject_input();
    in.target_position = in.start.position;
    ACT_CHECK(planner.update(in, out) == PlanStatus::ok);
    ACT_CHECK_NEAR(out.segment.duration(), paper.min_duration, 1e-15);
    ACT_CHECK((out.segment.position(0.02) - in.start.position).norm() < 1e-15);
    // ... and while flying at 1 m/s: the paper's T0 (trapezoid of 0 m -> min_duration) ignores
    // the velocity; five stretches of 0.04 s do not reach a feasible T, minimal_time does.
    in.start.velocity = V3(1, 0, 0);
    ACT_CHECK(planner.update(in, out) == PlanStatus::infeasible_after_retries);
    ACT_CHECK(out.retries == 5 && out.violation != Violation::none);
    ACT_CHECK(exact.update(in, out) == PlanStatus::ok);
    std::printf("zero distance at 1 m/s: minimal_time T=%.3f\n", out.segment.duration());
    ACT_CHECK(dense_ok(out, in, paper));
  }
  // Tiny and huge distances. 1 km from rest: T0 = 1000/1.5 + 0.6, peak 35/16 d/T needs
  // T >= 1458.3 s = 2.185 T0, so the paper policy needs exactly 5 stretches (1.2^5 = 2.49).
  {
    ReplanInput<double> in = far_subject_input();
    in.target_position = in.start.position + V3(1e-9, -1e-9, 1e-9);
    ACT_CHECK(planner.update(in, out) == PlanStatus::ok);
    in.subject.position = V3(0, -50, 0);
    in.target_position = in.start.position + V3(0, 1000, 0);
    in.subject.position = V3(-50, 500, 0);
    ACT_CHECK(planner.update(in, out) == PlanStatus::ok_after_stretch);
    ACT_CHECK(out.retries == 5);
    ACT_CHECK_REL(out.segment.duration(), (1000 / 1.5 + 0.6) * std::pow(1.2, 5), 1e-12);
    ACT_CHECK(dense_ok(out, in, paper));
    const double T_paper = out.segment.duration();
    ACT_CHECK(exact.update(in, out) == PlanStatus::ok);
    ACT_CHECK(std::abs(out.segment.duration() - 35.0 / 16.0 * 1000 / 1.5) <= 2 * exact_p.time_resolution);
    ACT_CHECK(out.segment.duration() < T_paper);
    ACT_CHECK(dense_ok(out, in, paper));
  }
  // Start at the limits: at vmax toward the target, decelerating at amax -> plannable;
  // at vmax and accelerating outward, or above the limit -> start_exceeds_limits.
  {
    ReplanInput<double> in = far_subject_input();
    in.start.velocity = V3(paper.limits.max_speed, 0, 0);
    in.start.acceleration = V3(-paper.limits.max_acceleration, 0, 0);
    in.target_position = in.start.position + V3(3, 0, 0);
    for (const Replanner<double>* r : {&planner, &exact}) {
      const PlanStatus st = r->update(in, out);
      std::printf("start at vmax and -amax: %s T=%.3f\n", to_string(st).data(), out.segment.duration());
      ACT_CHECK(has_segment(st) && dense_ok(out, in, paper));
    }
    in.start.acceleration = V3(0, 0.1, 0);
    in.start.velocity = V3(1.5, 0, 0) * (1 + 1e-6);
    ACT_CHECK(planner.update(in, out) == PlanStatus::start_exceeds_limits && out.violation == Violation::speed);
    in.start.velocity = V3(1.5, 0, 0);
    in.start.acceleration = V3(0.1, 0, 0);
    ACT_CHECK(planner.update(in, out) == PlanStatus::start_exceeds_limits && out.violation == Violation::speed);
    in.start.velocity = V3(0, 0, 0);
    in.start.acceleration = V3(0, 2.5, 0);
    in.start.jerk = V3(0, 1, 0);
    ACT_CHECK(exact.update(in, out) == PlanStatus::start_exceeds_limits && out.violation == Violation::acceleration);
    in.start.acceleration = V3(0, 0, 0);
    in.start.jerk = V3(0, 0, 0);
    in.start.yaw_rate = -2;
    ACT_CHECK(planner.update(in, out) == PlanStatus::start_exceeds_limits && out.violation == Violation::yaw_rate);
  }
  // Start inside the sphere; a target whose straight path crosses the sphere.
  {
    ReplanInput<double> in = far_subject_input();
    in.subject.position = in.start.position + V3(1.5, 0, 0);
    in.target_position = in.start.position + V3(-3, 0, 0);
    ACT_CHECK(planner.update(in, out) == PlanStatus::start_inside_sphere && out.violation == Violation::clearance);
    in.subject.position = in.start.position + V3(3, 0.5, 0);
    in.target_position = in.start.position + V3(6, 0, 0);
    ACT_CHECK(planner.update(in, out) == PlanStatus::enters_safety_sphere && out.violation == Violation::clearance);
    ACT_CHECK(out.violation_time > 0);
  }
  // Yaw across +-pi: 179 deg -> -179 deg is a 2 deg turn, not 358 deg.
  {
    ReplanInput<double> in = far_subject_input();
    in.start.yaw = 179 * M_PI / 180;
    in.target_yaw = -179 * M_PI / 180;
    in.target_position = in.start.position;
    ACT_CHECK(planner.update(in, out) == PlanStatus::ok);
    ACT_CHECK_NEAR(out.segment.yaw(out.segment.duration()), 181 * M_PI / 180, 1e-12);
    ACT_CHECK_NEAR(out.segment.yaw_wrapped(out.segment.duration()), -179 * M_PI / 180, 1e-12);
  }
  // Parameter validation names the field.
  {
    ReplanParams<double> p;
    p.limits.max_speed = 0;
    ACT_CHECK_THROWS(Replanner<double>(p), act::InvalidParameter, "limits.max_speed");
    p = {};
    p.stretch_factor = 1.0;
    ACT_CHECK_THROWS(Replanner<double>(p), act::InvalidParameter, "stretch_factor");
    p = {};
    p.safety_radius = std::numeric_limits<double>::quiet_NaN();
    ACT_CHECK_THROWS(Replanner<double>(p), act::InvalidParameter, "safety_radius");
    p = {};
    p.end = EndCondition::brake;
    ACT_CHECK_THROWS(Replanner<double>(p), act::InvalidParameter, "end");
    p = {};
    p.max_duration = p.min_duration;
    ACT_CHECK_THROWS(Replanner<double>(p), act::InvalidParameter, "max_duration");
  }
  // The floor (ReplanParams::min_z, act's addition; off by default). A drone descending at
  // 1 m/s, 0.4 m above a target at the 0.8 m floor: the segment overshoots under the target
  // (as act_onboard's re-plans did, into its geofence); with the floor the planner refuses it
  // (below_floor) on both timing policies, and the segments it does return stay above it.
  {
    ReplanInput<double> in;
    in.start.position = V3(0, 0, 1.2);
    in.start.velocity = V3(0.3, 0, -1.0);
    in.target_position = V3(1.0, 0, 0.8);
    in.subject.position = V3(10, 0, 1);
    auto lowest = [](const MinSnapSegment<double>& g) {
      double m = 1e9;
      for (int k = 0; k <= 2000; ++k) m = std::min(m, g.position(g.duration() * k / 2000.0).z());
      return m;
    };
    for (TimingPolicy t : {TimingPolicy::paper_stretch, TimingPolicy::minimal_time}) {
      ReplanParams<double> p;
      p.timing = t;
      ReplanOutput<double> free_out, floor_out;
      const PlanStatus free_st = Replanner<double>(p).update(in, free_out);
      p.min_z = 0.8;
      const PlanStatus floor_st = Replanner<double>(p).update(in, floor_out);
      std::printf("floor, %s: without %s (lowest z %.3f m), with a 0.8 m floor %s\n", to_string(t).data(),
                  to_string(free_st).data(), has_segment(free_st) ? lowest(free_out.segment) : NAN,
                  to_string(floor_st).data());
      ACT_CHECK(has_segment(free_st) && lowest(free_out.segment) < 0.8 - 0.05);
      ACT_CHECK(floor_st == PlanStatus::below_floor);
      // Level flight at the floor's height plus 0.5 m: unaffected by it.
      ReplanInput<double> level = in;
      level.start.velocity = V3(0.3, 0, 0);
      level.start.position.z() = level.target_position.z() = 1.3;
      ACT_CHECK(has_segment(Replanner<double>(p).update(level, floor_out)) && lowest(floor_out.segment) >= 1.3 - 1e-9);
      // From below the floor the floor is the start's height: a climb back is allowed.
      ReplanInput<double> low = in;
      low.start.position.z() = 0.6;
      low.start.velocity = V3(0.3, 0, 0);
      ACT_CHECK(has_segment(Replanner<double>(p).update(low, floor_out)) && lowest(floor_out.segment) >= 0.6 - 1e-9);
    }
    ReplanParams<double> p;
    p.min_z = std::numeric_limits<double>::quiet_NaN();
    ACT_CHECK_THROWS(Replanner<double>(p), act::InvalidParameter, "min_z");
    p.min_z = std::numeric_limits<double>::infinity();
    ACT_CHECK_THROWS(Replanner<double>(p), act::InvalidParameter, "min_z");
  }
  // Paper policy bookkeeping, and minimal_time vs paper on the same random cases:
  // minimal_time succeeds whenever the paper does (its horizon covers 1.2^5 T0), with T no
  // longer; just below the minimal T the segment is certified infeasible.
  {
    testing::RandomCases cases(99);
    long paper_ok = 0, exact_ok = 0, exact_not_paper = 0;
    for (int i = 0; i < 3000; ++i) {
      const ReplanInput<double> in = cases.next();
      ReplanOutput<double> po, eo;
      const PlanStatus ps = planner.update(in, po), es = exact.update(in, eo);
      if (has_segment(ps)) {
        ++paper_ok;
        ACT_CHECK_REL(po.segment.duration(), po.initial_duration * std::pow(1.2, po.retries), 1e-12);
        ACT_CHECK(ps == (po.retries == 0 ? PlanStatus::ok : PlanStatus::ok_after_stretch));
        ACT_CHECK(has_segment(es));
        if (has_segment(es)) ACT_CHECK(eo.segment.duration() <= po.segment.duration() + exact_p.time_resolution);
      }
      if (has_segment(es)) {
        ++exact_ok;
        exact_not_paper += !has_segment(ps);
        const double T = eo.segment.duration();
        const double d = (in.target_position - in.start.position).norm();
        const double lower = std::max({exact_p.min_duration, d / 1.5,
                                       std::abs(act::frames::wrap_angle(in.target_yaw - in.start.yaw)) / 1.5});
        if (T > lower + 2 * exact_p.time_resolution) {
          const MinimalTimeSearch<double> s(MinSnapFamily<double>(in.start, in.target_position, in.target_yaw),
                                            exact_p.limits, &in.subject, exact_p.safety_radius);
          ACT_CHECK(!s.certified(T - 2 * exact_p.time_resolution, 20));
        }
      }
    }
    std::printf("3000 random cases: paper ok %ld, minimal_time ok %ld (%ld where the paper fails)\n", paper_ok,
                exact_ok, exact_not_paper);
    ACT_CHECK(exact_ok >= paper_ok);
  }
  // Own yaw timing: the yaw reaches its target within its own trapezoidal time and holds; the
  // position axes are those of the shared timing; the start state (yaw included) is kept.
  {
    ReplanParams<double> shared_p, own_p;
    own_p.yaw_timing = YawTiming::own;
    const Replanner<double> shared(shared_p), own(own_p);
    ReplanInput<double> in = far_subject_input();
    in.start.yaw = 0.3;
    in.start.yaw_rate = 0.4;
    in.start.yaw_acceleration = -0.5;
    in.start.yaw_jerk = 1.0;
    in.target_position = V3(6, 2, 3);  // a long move: T of several seconds
    in.target_yaw = 1.2;
    ReplanOutput<double> a, b;
    ACT_CHECK(has_segment(shared.update(in, a)));
    ACT_CHECK(has_segment(own.update(in, b)));
    const double T = b.segment.duration(), Ty = b.segment.yaw_duration();
    std::printf("own yaw timing: T %.3f s (shared %.3f s), T_yaw %.3f s\n", T, a.segment.duration(), Ty);
    ACT_CHECK(Ty < 0.6 * T);
    ACT_CHECK_NEAR(T, a.segment.duration(), 1e-12);
    for (int ax = 0; ax < 3; ++ax)
      for (int j = 0; j < 8; ++j) ACT_CHECK_NEAR(b.segment.axis(ax).c[j], a.segment.axis(ax).c[j], 1e-12);
    const auto s0 = b.segment.state(0);
    ACT_CHECK_NEAR(s0.yaw, 0.3, 1e-12);
    ACT_CHECK_NEAR(s0.yaw_rate, 0.4, 1e-12);
    ACT_CHECK_NEAR(s0.yaw_acceleration, -0.5, 1e-12);
    ACT_CHECK_NEAR(s0.yaw_jerk, 1.0, 1e-9);
    ACT_CHECK_NEAR(b.segment.yaw(Ty), 1.2, 1e-12);
    ACT_CHECK_NEAR(b.segment.yaw(0.5 * (Ty + T)), 1.2, 1e-12);  // held after T_yaw
    ACT_CHECK_NEAR(b.segment.yaw_rate(Ty), 0.0, 1e-12);
    double max_rate = 0;
    for (int k = 0; k <= 4000; ++k) max_rate = std::max(max_rate, std::abs(b.segment.yaw_rate(T * k / 4000.0)));
    ACT_CHECK(max_rate <= own_p.limits.max_yaw_rate * (1 + 1e-9));
    // At the shared timing the yaw is still far from its target when the own one has arrived.
    ACT_CHECK(std::abs(a.segment.yaw(Ty) - 1.2) > 0.2);
    ReplanParams<double> bad = own_p;
    bad.timing = TimingPolicy::minimal_time;
    ACT_CHECK_THROWS(Replanner<double>{bad}, act::InvalidParameter, "yaw_timing");
  }
  // update_fallback(in, primary) gives what update() gives with the fallback, without
  // re-running the primary policy: same status and segment, fewer checks.
  {
    testing::RandomCases cases(11);
    ReplanParams<double> none_p, both_p;
    both_p.fallback = Fallback::natural_then_brake;
    const Replanner<double> primary(none_p), full(both_p);
    long compared = 0, mismatches = 0, fewer = 0;
    for (int i = 0; i < 2000; ++i) {
      const ReplanInput<double> in = cases.next();
      ReplanOutput<double> a, b, c;
      const PlanStatus s0 = primary.update(in, a);
      if (has_segment(s0)) continue;
      const PlanStatus s1 = full.update(in, b);
      const PlanStatus s2 = full.update_fallback(in, s0, c);
      ++compared;
      bool same = s1 == s2;
      if (same && has_segment(s1))
        for (int ax = 0; ax < 4; ++ax)
          for (int j = 0; j < 8; ++j) same = same && b.segment.axis(ax).c[j] == c.segment.axis(ax).c[j];
      mismatches += same ? 0 : 1;
      fewer += c.checks < b.checks ? 1 : 0;
    }
    std::printf("update_fallback: %ld failing cases compared, %ld mismatches, %ld with fewer checks\n", compared,
                mismatches, fewer);
    ACT_CHECK(compared > 100);
    ACT_CHECK(mismatches == 0);
    ACT_CHECK(fewer > compared / 2);
  }
  // No allocation in the per-frame path, for every policy and fallback.
  {
    std::vector<ReplanInput<double>> ins;
    testing::RandomCases cases(5);
    for (int i = 0; i < 500; ++i) ins.push_back(cases.next());
    std::vector<Replanner<double>> planners;
    for (TimingPolicy t : {TimingPolicy::paper_stretch, TimingPolicy::minimal_time})
      for (Fallback f : {Fallback::none, Fallback::natural_end, Fallback::brake, Fallback::natural_then_brake}) {
        ReplanParams<double> p;
        p.timing = t;
        p.fallback = f;
        planners.emplace_back(p);
      }
    ReplanOutput<double> o;
    const long before = act::test::allocations();
    for (const auto& pl : planners)
      for (const auto& in : ins) pl.update(in, o);
    const long after = act::test::allocations();  // read before ACT_CHECK builds its message string
    ACT_CHECK(after == before);
  }
  return act::test::finish();
}
