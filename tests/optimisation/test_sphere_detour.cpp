// NLopt detour around the safety sphere: where the paper skips the waypoint (the straight
// segment enters the sphere), a certified two-segment detour reaches it; the independent
// dense sampler confirms limits and clearance against the predicted subject.
#include <act/optimisation/sphere_detour.hpp>

#include "check.hpp"
#include "random_cases.hpp"

using namespace act::planning;
using V3 = Vec3<double>;

namespace {
Violation dense_two(const act::optimisation::DetourResult& r, const ReplanInput<double>& in,
                    const ReplanParams<double>& p) {
  const Violation a = testing::dense_check(r.first, p.limits, in.subject, p.safety_radius, 2000);
  if (a != Violation::none) return a;
  SubjectPrediction<double> later = in.subject;
  const double T1 = r.first.duration();
  later.position = in.subject.at(T1);
  later.velocity = in.subject.velocity + in.subject.acceleration * T1;
  return testing::dense_check(r.second, p.limits, later, p.safety_radius, 2000);
}
}  // namespace

int main() {
  const ReplanParams<double> p;
  const Replanner<double> planner(p);
  // 1. Straight through a static subject: the paper skips, the detour goes around.
  {
    ReplanInput<double> in;
    in.start.position = V3(-5, 0, 2);
    in.target_position = V3(5, 0, 2);
    in.subject.position = V3(0, 0.3, 2);
    ReplanOutput<double> out;
    ACT_CHECK(planner.update(in, out) == PlanStatus::enters_safety_sphere);
    const auto r = act::optimisation::plan_sphere_detour(in, p);
    std::printf("static subject: ok=%d T1=%.2f T2=%.2f waypoint=(%.2f %.2f %.2f) evals=%d\n", r.ok,
                r.first.duration(), r.second.duration(), r.waypoint.x(), r.waypoint.y(), r.waypoint.z(), r.evaluations);
    ACT_CHECK(r.ok);
    ACT_CHECK(dense_two(r, in, p) == Violation::none);
    ACT_CHECK((r.second.position(r.second.duration()) - in.target_position).norm() < 1e-9);
    ACT_CHECK((r.first.velocity(0) - in.start.velocity).norm() < 1e-9);
  }
  // 2. Random cases the paper policy rejects with enters_safety_sphere: how many detours
  //    are found, and every one found passes the dense sampler.
  {
    testing::RandomCases cases(4242);
    int tried = 0, found = 0, bad = 0;
    for (int i = 0; i < 20000 && tried < 40; ++i) {
      const ReplanInput<double> in = cases.next();
      ReplanOutput<double> out;
      if (planner.update(in, out) != PlanStatus::enters_safety_sphere) continue;
      ++tried;
      const auto r = act::optimisation::plan_sphere_detour(in, p);
      if (!r.ok) continue;
      ++found;
      bad += dense_two(r, in, p) != Violation::none;
    }
    std::printf("random enters_safety_sphere cases: %d tried, %d certified detours\n", tried, found);
    ACT_CHECK(tried == 40);
    ACT_CHECK(bad == 0);
    ACT_CHECK(found >= tried / 3);
  }
  // 3. NaN input: no detour.
  {
    ReplanInput<double> in;
    in.target_position.x() = std::nan("");
    ACT_CHECK(!act::optimisation::plan_sphere_detour(in, p).ok);
  }
  // 4. Another person (issue 14) standing at the lone detour's waypoint: the detour goes around
  //    both (here over the partner) and keeps r_s from both under the dense sampler; one that
  //    ignored `others` would pass through the partner (its path goes through its waypoint).
  {
    ReplanInput<double> in;
    in.start.position = V3(-5, 0, 2);
    in.target_position = V3(5, 0, 2);
    in.subject.position = V3(0, 0.3, 2);
    const auto alone = act::optimisation::plan_sphere_detour(in, p);
    ACT_CHECK(alone.ok);
    // The partner where the lone detour passes nearest the subject's side.
    SubjectPrediction<double> partner;
    partner.position = V3(alone.waypoint.x(), alone.waypoint.y(), 2);
    ACT_CHECK(in.others.push(partner));
    const auto r = act::optimisation::plan_sphere_detour(in, p);
    double to_partner = 1e300;
    for (const auto* g : {&r.first, &r.second})
      for (int k = 0; k <= 2000 && r.ok; ++k) to_partner = std::min(to_partner, (g->position(g->duration() * k / 2000) - partner.position).norm());
    std::printf("detour with a partner on the lone detour's side: ok=%d waypoint=(%.2f %.2f %.2f) nearest the partner %.2f m\n", r.ok,
                r.waypoint.x(), r.waypoint.y(), r.waypoint.z(), to_partner);
    if (r.ok) {
      ACT_CHECK(dense_two(r, in, p) == Violation::none);
      ACT_CHECK(to_partner >= p.safety_radius);
    }
    ACT_CHECK(r.ok);  // there is room (here over the partner)
  }
  // 5. A partner walking across the way, placed on the lone detour's second segment at its
  //    middle, in time and space: the second segment is certified against the partner where it
  //    will be after the first (its prediction shifted by T1, as the subject's).
  {
    ReplanInput<double> in;
    in.start.position = V3(-5, 0, 2);
    in.target_position = V3(5, 0, 2);
    in.subject.position = V3(0, 0.3, 2);
    const auto a = act::optimisation::plan_sphere_detour(in, p);
    ACT_CHECK(a.ok);
    const double tm = a.first.duration() + 0.5 * a.second.duration();
    SubjectPrediction<double> walker;
    walker.velocity = V3(0.3, 0, 0);
    walker.position = a.second.position(0.5 * a.second.duration()) - walker.velocity * tm;
    ACT_CHECK(in.others.push(walker));
    const auto r = act::optimisation::plan_sphere_detour(in, p);
    auto nearest = [&](const act::optimisation::DetourResult& d) {
      double m = 1e300;
      for (int k = 0; k <= 2000 && d.ok; ++k) {
        const double t1 = d.first.duration() * k / 2000, t2 = d.second.duration() * k / 2000;
        m = std::min({m, (d.first.position(t1) - walker.at(t1)).norm(), (d.second.position(t2) - walker.at(d.first.duration() + t2)).norm()});
      }
      return m;
    };
    std::printf("detour with a walking partner: ok=%d T1=%.2f T2=%.2f nearest the partner %.3g m (ignoring it: %.2f m)\n", r.ok,
                r.first.duration(), r.second.duration(), nearest(r), nearest(a));
    ACT_CHECK(nearest(a) < 0.1);  // the lone detour meets the walker
    // COBYLA from its sideways guess does not find a way around a walker on its route here
    // (it stops on a speed violation): the answer is then "no detour", the safe one. What must
    // hold either way: nothing returned comes within r_s of the walker.
    ACT_CHECK(!r.ok || (dense_two(r, in, p) == Violation::none && nearest(r) >= p.safety_radius));
  }
  return act::test::finish();
}
