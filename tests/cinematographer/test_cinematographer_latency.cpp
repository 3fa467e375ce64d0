// The flight seam of the cinematographer: measurement time separate from the plan's start.
// With a perception latency L the skeleton is stamped at capture time t and the plan starts
// at now = t + L from the reference being flown. Checks: without latency the two-clock call
// is the one-clock call bit for bit; the segment starts at now from the state given; the
// viewpoint is aimed at the subject predicted at now + 1/rate (within 2 cm on a walker at
// 1 m/s with L = 0.2 s, where the stale-measurement mistake is 20 cm off); bad clocks are
// rejected without changing anything; no allocation.
#include <act/cinematographer/cinematographer.hpp>
#include <act/planning/timed_plan.hpp>

#include "check.hpp"
#include "../viewpoint/poses.hpp"

#include "alloc_counter.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace cin = act::cinematographer;
using act::planning::DroneState;
using act::planning::TimedPlan;
using V3 = Eigen::Vector3d;

namespace {

constexpr double kSpeed = 1.0;  // m/s, along +x

// A generic (non-planar) pose walking along +x at kSpeed.
act::SkeletonFrame<double> subject_at(double t) {
  return act::test::transformed(act::test::reaching_pose(), Eigen::Matrix3d::Identity(), V3(kSpeed * t, 0, 0));
}

V3 centre_of(const act::SkeletonFrame<double>& f) {
  V3 c;
  act::centroid(f, c);
  return c;
}

DroneState<double> start_state() {
  DroneState<double> s;
  s.position = V3(0, 4.5, 2.5);
  s.yaw = -act::frames::pi<double>() / 2;
  return s;
}

bool same_output(const cin::CinematographerOutput<double>& a, const cin::CinematographerOutput<double>& b) {
  bool same = a.status == b.status && a.plan_status == b.plan_status && a.retries == b.retries &&
              a.gimbal_pitch == b.gimbal_pitch && a.gimbal_yaw == b.gimbal_yaw && a.start_time == b.start_time &&
              (a.target - b.target).norm() == 0 && a.guard == b.guard;
  if (same && a.has_segment())
    for (int ax = 0; ax < 4; ++ax)
      same = same && std::memcmp(&a.segment.axis(ax), &b.segment.axis(ax), sizeof(a.segment.axis(ax))) == 0;
  return same;
}

}  // namespace

int main() {
  const double dt = 1.0 / 25;
  const cin::CinematographerParams<double> params;

  // ---- without latency the seam is the old call, bit for bit.
  {
    cin::Cinematographer<double> one(params), two(params);
    TimedPlan<double> p1, p2;
    p1.hover(start_state());
    p2.hover(start_state());
    cin::CinematographerOutput<double> o1, o2;
    bool all_same = true;
    int segments = 0;
    for (int k = 0; k < 150; ++k) {
      const double t = k * dt;
      one.update(t, subject_at(t), p1.reference(t), o1);
      two.update(t, subject_at(t), t, p2.reference(t), o2);
      all_same = all_same && same_output(o1, o2);
      if (o1.has_segment()) {
        p1.replace(o1.segment, o1.start_time);
        ++segments;
      }
      if (o2.has_segment()) p2.replace(o2.segment, o2.start_time);
    }
    ACT_CHECK(all_same);
    ACT_CHECK(segments > 50);
  }

  // ---- with latency: the segment starts at now from the reference; the viewpoint's subject
  // is where the subject will be at now + dt, not where it was at capture.
  {
    const double L = 0.2;
    cin::Cinematographer<double> seam(params), stale(params);
    TimedPlan<double> plan, plan_stale;
    plan.hover(start_state());
    plan_stale.hover(start_state());
    cin::CinematographerOutput<double> out, out_stale;
    double worst_seam = 0, worst_stale = 0, worst_start = 0;
    int compared = 0, segments = 0;
    for (int k = 0; k < 200; ++k) {
      const double t_capture = k * dt, now = t_capture + L;
      const DroneState<double> ref = plan.reference(now);
      seam.update(t_capture, subject_at(t_capture), now, ref, out);
      ACT_CHECK(out.start_time == now);
      // The mistake the seam prevents: the stale skeleton treated as if measured now.
      stale.update(now, subject_at(t_capture), plan_stale.reference(now), out_stale);
      if (out.has_segment()) {
        ++segments;
        worst_start = std::max(worst_start, (out.segment.state(0).position - ref.position).norm() +
                                                (out.segment.state(0).velocity - ref.velocity).norm());
        plan.replace(out.segment, out.start_time);
      }
      if (out_stale.has_segment()) plan_stale.replace(out_stale.segment, out_stale.start_time);
      if (k >= 30 && out.replan_tried && out_stale.replan_tried) {  // the refiner's window is full
        const V3 truth = centre_of(subject_at(now + dt));
        worst_seam = std::max(worst_seam, (out.viewpoint.subject_centre - truth).norm());
        worst_stale = std::max(worst_stale, (out_stale.viewpoint.subject_centre - truth).norm());
        ++compared;
      }
    }
    std::printf("latency %.2f s: viewpoint subject error %.4f m with the seam, %.4f m stale; start gap %.2e\n", L,
                worst_seam, worst_stale, worst_start);
    ACT_CHECK(compared > 100);
    ACT_CHECK(segments > 50);
    ACT_CHECK(worst_seam <= 0.02);
    ACT_CHECK(worst_stale >= 0.9 * kSpeed * L);  // the test can tell the two apart
    ACT_CHECK(worst_start <= 1e-9);
  }

  // ---- bad clocks: rejected, nothing changed (the next good frame proceeds as if they never came).
  {
    cin::Cinematographer<double> a(params), b(params);
    TimedPlan<double> plan;
    plan.hover(start_state());
    cin::CinematographerOutput<double> oa, ob;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 40; ++k) {
      const double t = k * dt, now = t + 0.1;
      if (k == 20) {
        a.update(t, subject_at(t), t - 0.01, plan.reference(now), oa);  // now before capture
        ACT_CHECK(oa.status == cin::CinematographerStatus::rejected_time);
        a.update(t, subject_at(t), nan, plan.reference(now), oa);
        ACT_CHECK(oa.status == cin::CinematographerStatus::rejected_time);
        a.update(t, subject_at(t), (k - 2) * dt + 0.1 - 1e-3, plan.reference(now), oa);  // now went backwards
        ACT_CHECK(oa.status == cin::CinematographerStatus::rejected_time);
        a.update(nan, subject_at(t), now, plan.reference(now), oa);
        ACT_CHECK(oa.status == cin::CinematographerStatus::rejected_time);
      }
      a.update(t, subject_at(t), now, plan.reference(now), oa);
      b.update(t, subject_at(t), now, plan.reference(now), ob);
      ACT_CHECK(same_output(oa, ob));
      if (oa.has_segment()) plan.replace(oa.segment, oa.start_time);
    }
  }

  // ---- no allocation per frame on the two-clock path.
  {
    cin::Cinematographer<double> c(params);
    TimedPlan<double> plan;
    plan.hover(start_state());
    cin::CinematographerOutput<double> o;
    const long before = act::test::allocations();
    for (int k = 0; k < 100; ++k) {
      const double t = k * dt;
      c.update(t, subject_at(t), t + 0.15, plan.reference(t + 0.15), o);
      if (o.has_segment()) plan.replace(o.segment, o.start_time);
    }
    const long after = act::test::allocations();
    ACT_CHECK(after == before);
  }
  return act::test::finish();
}
