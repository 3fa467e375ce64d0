// TimedPlan: the reference an autopilot loop samples at any time from the segments the camera
// loop hands over at 25 Hz. Checks the four phases against the segment itself, that re-planning
// from reference(now) keeps the sampled reference continuous up to jerk across hand-overs, the
// hover after the end, bad input refused without a change, float, and no allocation.
#include <act/planning/replanner.hpp>
#include <act/planning/timed_plan.hpp>

#include "check.hpp"

#include "alloc_counter.hpp"

#include <cmath>
#include <limits>

using namespace act::planning;
using V3 = Vec3<double>;

namespace {

bool plan_to(const DroneState<double>& start, const V3& target, double yaw, MinSnapSegment<double>& seg) {
  const Replanner<double> planner;
  ReplanInput<double> in;
  in.start = start;
  in.target_position = target;
  in.target_yaw = yaw;
  in.subject.position = V3(0, 100, 0);  // far away
  ReplanOutput<double> out;
  if (!has_segment(planner.update(in, out))) return false;
  seg = out.segment;
  return true;
}

double state_gap(const DroneState<double>& a, const DroneState<double>& b) {
  return std::max({(a.position - b.position).norm(), (a.velocity - b.velocity).norm(),
                   (a.acceleration - b.acceleration).norm(), (a.jerk - b.jerk).norm(), std::abs(a.yaw - b.yaw),
                   std::abs(a.yaw_rate - b.yaw_rate), std::abs(a.yaw_acceleration - b.yaw_acceleration),
                   std::abs(a.yaw_jerk - b.yaw_jerk)});
}

bool at_rest(const DroneState<double>& s) {
  return s.velocity.isZero(0) && s.acceleration.isZero(0) && s.jerk.isZero(0) && s.yaw_rate == 0 &&
         s.yaw_acceleration == 0 && s.yaw_jerk == 0;
}

}  // namespace

int main() {
  // ---- hover: position and yaw kept, derivatives zeroed, before any segment.
  TimedPlan<double> plan;
  ACT_CHECK(plan.phase(0.0) == PlanPhase::hover);
  DroneState<double> moving;
  moving.position = V3(1, 2, 3);
  moving.velocity = V3(0.5, 0, 0);
  moving.yaw = 0.7;
  moving.yaw_rate = 0.2;
  ACT_CHECK(plan.hover(moving));
  DroneState<double> r = plan.reference(12.0);
  ACT_CHECK((r.position - moving.position).norm() == 0 && r.yaw == moving.yaw && at_rest(r));
  ACT_CHECK(to_string(plan.phase(12.0)) == "hover");

  // ---- one segment at an absolute start time: the segment's own state, shifted.
  const double t0 = 1000.25;  // a non-zero epoch
  MinSnapSegment<double> seg;
  ACT_CHECK(plan_to(plan.reference(t0), V3(4, 2, 3.5), 2.0, seg));
  ACT_CHECK(plan.replace(seg, t0));
  const double T = seg.duration();
  ACT_CHECK(T > 1.0);
  ACT_CHECK_NEAR(plan.end_time() - plan.start_time(), T, 1e-12);
  for (int i = 0; i <= 100; ++i) {
    const double tau = T * i / 100.0;
    ACT_CHECK(state_gap(plan.reference(t0 + tau), seg.state(tau)) <= 1e-9);
    if (i < 100) ACT_CHECK(plan.phase(t0 + tau) == PlanPhase::on_segment);
  }
  ACT_CHECK(plan.phase(t0 - 0.5) == PlanPhase::before_segment);
  ACT_CHECK(state_gap(plan.reference(t0 - 0.5), seg.state(0)) == 0);
  // The start is the hover it was planned from (continuity of the hand-over).
  ACT_CHECK(state_gap(plan.reference(t0), seg.state(0)) <= 1e-12);
  ACT_CHECK((seg.state(0).position - moving.position).norm() <= 1e-12);

  // ---- after the end: hovering at the end point and end yaw, every derivative exactly zero.
  r = plan.reference(t0 + T + 3.0);
  ACT_CHECK(plan.phase(t0 + T + 3.0) == PlanPhase::after_segment);
  ACT_CHECK((r.position - V3(4, 2, 3.5)).norm() <= 1e-9);
  ACT_CHECK_NEAR(r.yaw, 2.0, 1e-9);
  ACT_CHECK(at_rest(r));
  // With the rest end condition the segment's end state is already at rest: no step at T.
  ACT_CHECK(state_gap(plan.reference(t0 + T - 1e-9), r) <= 1e-6);

  // ---- re-planning every 40 ms from reference(now): the reference an autopilot samples at
  // 1 kHz stays continuous up to jerk across every hand-over (the planner fixes the start).
  {
    TimedPlan<double> p;
    DroneState<double> start;
    start.position = V3(0, 0, 2);
    p.hover(start);
    const V3 targets[3] = {V3(3, 1, 2.5), V3(-1, 3, 2), V3(2, -2, 3)};
    double worst_jump = 0, worst_jerk_jump = 0;
    DroneState<double> prev = p.reference(0.0);
    int k = 0, replaced = 0;
    MinSnapSegment<double> next;
    for (int ms = 1; ms <= 6000; ++ms) {
      const double t = ms * 1e-3;
      if (ms % 40 == 0) {  // a frame: re-plan from the reference at now, towards a moving target
        const V3 target = targets[(k++ / 50) % 3];  // (no feasible segment: keep flying the current one)
        if (plan_to(p.reference(t), target, 0.3 * k, next) && p.replace(next, t)) ++replaced;
      }
      const DroneState<double> s = p.reference(t);
      // Sampled 1 ms apart: position, velocity and acceleration move by at most limit * 1 ms.
      worst_jump = std::max({worst_jump, (s.position - prev.position).norm() / 1.5e-3,
                             (s.velocity - prev.velocity).norm() / 2.5e-3});
      worst_jerk_jump = std::max(worst_jerk_jump, (s.jerk - prev.jerk).norm());
      prev = s;
    }
    std::printf("re-planned %d of %d frames; worst 1 ms change: %.4f of the limits, jerk %.4f m/s^3\n", replaced, k,
                worst_jump, worst_jerk_jump);
    ACT_CHECK(replaced >= k / 2);
    ACT_CHECK(worst_jump <= 1.0 + 1e-6);   // within the speed and acceleration limits: no step
    ACT_CHECK(worst_jerk_jump <= 0.2);     // jerk continuous (its change over 1 ms is small)
  }

  // ---- bad input: nothing changes.
  {
    TimedPlan<double> p;
    p.hover(moving);
    ACT_CHECK(p.replace(seg, 5.0));
    ACT_CHECK(!p.replace(seg, std::numeric_limits<double>::quiet_NaN()));
    ACT_CHECK(!p.replace(seg, std::numeric_limits<double>::infinity()));
    ACT_CHECK(!p.replace(MinSnapSegment<double>{}, 6.0));  // zero duration
    ACT_CHECK(p.start_time() == 5.0 && p.has_segment());
    DroneState<double> bad = moving;
    bad.velocity.x() = std::numeric_limits<double>::quiet_NaN();
    ACT_CHECK(!p.hover(bad));
    ACT_CHECK(p.has_segment());
    ACT_CHECK(p.reference(std::numeric_limits<double>::quiet_NaN()).all_finite());
  }

  // ---- no allocation when sampling or replacing.
  {
    const long before = act::test::allocations();
    double sum = 0;
    for (int i = 0; i < 1000; ++i) {
      plan.replace(seg, t0 + i);
      sum += plan.reference(t0 + i + 0.3).position.x();
    }
    const long after = act::test::allocations();
    ACT_CHECK(after == before);
    ACT_CHECK(std::isfinite(sum));
  }

  // ---- float: a recent epoch keeps the reference exact to float precision.
  {
    TimedPlan<float> pf;
    MinSnapSegment<float> sf;
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c <= MinSnapSegment<float>::degree; ++c) sf.axis(a).c[c] = static_cast<float>(seg.axis(a).c[c]);
    sf = MinSnapSegment<float>(std::array<MinSnapSegment<float>::AxisPolynomial, 4>{sf.axis(0), sf.axis(1), sf.axis(2), sf.axis(3)},
                               static_cast<float>(T));
    ACT_CHECK(pf.replace(sf, 60.0f));
    ACT_CHECK_NEAR(pf.reference(60.0f + 1.0f).position.x(), seg.position(1.0).x(), 1e-4);
  }
  return act::test::finish();
}
