// Several subjects (planning/subjects.hpp, issue 14 item 3): every known person is an
// obstacle with its own predicted motion, in the re-plan's certificate (Replanner, both timing
// policies), the look-ahead guard (SafetyGuard, one memory per slot) and the escape
// (EscapePlanner, the minimum clearance over all). Cases: a plan safe from the filmed subject
// A that passes through its partner B (rejected, flagged, escaped); a partner lost to the
// tracker still guarded for subject_memory; a subject far away changes nothing, bit for bit;
// and random cases where every certified segment keeps r_s from every subject's predicted
// motion on a dense sampling. No allocation per call.
#include <act/planning/replanner.hpp>
#include <act/planning/safety_guard.hpp>

#include "alloc_counter.hpp"
#include "check.hpp"

#include "random_cases.hpp"

#include <cstring>
#include <random>

namespace pl = act::planning;
using Vec3 = Eigen::Vector3d;

namespace {
constexpr double kRs = 2.0;

// Dense minimum distance over [0, until] (holding the end) to the nearest subject of `s`.
template <int N>
double dense_clearance(const pl::MinSnapSegment<double>& seg, const pl::SubjectSet<double, N>& s, double until,
                       int n = 4000) {
  double m = 1e300;
  for (int k = 0; k <= n; ++k) {
    const double t = until * k / n;
    for (const auto& p : s) m = std::min(m, (seg.position(std::min(t, seg.duration())) - p.at(t)).norm());
  }
  return m;
}

double dense_clearance(const pl::MinSnapSegment<double>& seg, const pl::SubjectPrediction<double>& s, double until) {
  return dense_clearance(seg, pl::SubjectSet<double, 1>(s), until);
}

bool same_segment(const pl::MinSnapSegment<double>& a, const pl::MinSnapSegment<double>& b) {
  if (a.duration() != b.duration()) return false;
  for (int ax = 0; ax < 4; ++ax)
    if (std::memcmp(a.axis(ax).c.data(), b.axis(ax).c.data(), sizeof(double) * 8) != 0) return false;
  return true;
}

pl::SubjectPrediction<double> subject(Vec3 p, Vec3 v = Vec3::Zero()) {
  pl::SubjectPrediction<double> s;
  s.position = p;
  s.velocity = v;
  return s;
}
}  // namespace

int main() {
  const pl::DynamicLimits<double> lim;
  pl::EscapeParams<double> ep;
  const double wanted = kRs + ep.margin;

  // 0. The set: capacity, order, gather.
  {
    pl::SubjectSet<double, 2> s;
    ACT_CHECK(s.empty() && s.push(subject(Vec3(1, 0, 0))) && s.push(subject(Vec3(2, 0, 0))));
    ACT_CHECK(!s.push(subject(Vec3(3, 0, 0))) && s.size() == 2);
    const pl::SubjectSet<double> all = pl::gather_subjects(subject(Vec3(0, 0, 0)), s);
    ACT_CHECK(all.size() == 3 && all[0].position.x() == 0 && all[2].position.x() == 2);
    s[1].velocity.x() = NAN;
    ACT_CHECK(!s.all_finite());
  }

  // 1. The certificate. The drone flies from rest 10 m along x; the filmed subject A stands
  //    6 m to the side, the partner B stands on the way. Without B the segment is certified;
  //    with B the paper policy rejects it (B's sphere, violation_subject 1), and the
  //    minimal-time policy finds nothing (from rest the path is the straight line at every T).
  //    With B crossing the line (1 m/s along y, 6 m before it: there as the drone passes at
  //    its fastest), the minimal-time policy waits for it: its T is longer, and the segment keeps r_s from both on a dense sampling.
  for (const auto timing : {pl::TimingPolicy::paper_stretch, pl::TimingPolicy::minimal_time}) {
    pl::ReplanParams<double> rp;
    rp.timing = timing;
    const pl::Replanner<double> planner(rp);
    pl::ReplanInput<double> in;
    in.start.position = Vec3(0, 0, 2);
    in.target_position = Vec3(10, 0, 2);
    in.subject = subject(Vec3(5, 6, 1));
    pl::ReplanOutput<double> alone, both;
    const auto s_alone = planner.update(in, alone);
    ACT_CHECK(pl::has_segment(s_alone));
    in.others.push(subject(Vec3(5, 0, 1.5)));
    const auto s_both = planner.update(in, both);
    std::printf("%s: A only %s; A and B on the way %s (subject %d, t %.2f s)\n", pl::to_string(timing).data(),
                pl::to_string(s_alone).data(), pl::to_string(s_both).data(), both.violation_subject,
                both.violation_time);
    ACT_CHECK(dense_clearance(alone.segment, in.others, alone.segment.duration()) < kRs);  // B is really in the way
    ACT_CHECK(!pl::has_segment(s_both));
    // Paper policy: B's sphere is named. (Minimal time names what the segment at T0 breaks: its
    // speed limit here, the trapezoidal T0 being shorter than any feasible min-snap T.)
    if (timing == pl::TimingPolicy::paper_stretch)
      ACT_CHECK(both.violation == pl::Violation::clearance && both.violation_subject == 1);
    ACT_CHECK(s_both == (timing == pl::TimingPolicy::paper_stretch ? pl::PlanStatus::enters_safety_sphere
                                                                   : pl::PlanStatus::no_feasible_time));
    if (timing == pl::TimingPolicy::minimal_time) {
      in.others[0] = subject(Vec3(5, -6, 1.5), Vec3(0, 1, 0));
      pl::ReplanOutput<double> cross;
      const auto s_cross = planner.update(in, cross);
      const double dense = dense_clearance(cross.segment, in.subjects(), cross.segment.duration());
      std::printf("  B crossing at 1 m/s: %s, T %.3f s (alone %.3f s), dense clearance from both %.3f m\n",
                  pl::to_string(s_cross).data(), cross.segment.duration(), alone.segment.duration(), dense);
      ACT_CHECK(pl::has_segment(s_cross));
      ACT_CHECK(cross.segment.duration() > alone.segment.duration() + 0.1);
      ACT_CHECK(dense >= kRs * (1 - 1e-6));
    }
    // Starting inside B's sphere is named as such.
    in.others[0] = subject(in.start.position + Vec3(0, 1, 0));
    ACT_CHECK(planner.update(in, both) == pl::PlanStatus::start_inside_sphere && both.violation_subject == 1);
    in.others[0].position.x() = NAN;
    ACT_CHECK(planner.update(in, both) == pl::PlanStatus::invalid_input);
  }

  // 2. The escape and the guard. The drone hovers between the filmed dancer A (4 m behind it,
  //    standing) and the partner B (3.5 m ahead, coming at 1 m/s). Away from A alone is
  //    straight into B; the escape from both leaves sideways/up and keeps r_s + margin from
  //    both over the horizon (dense sampling) where the single-subject one does not.
  {
    const pl::EscapePlanner<double> planner(ep, lim, 0.3);
    pl::DroneState<double> d;
    d.position = Vec3(0, 0, 1.5);
    const auto A = subject(Vec3(-4, 0, 1));
    const auto B = subject(Vec3(3.5, 0, 1), Vec3(-1, 0, 0));
    pl::SubjectSet<double> both(A);
    both.push(B);
    pl::EscapeOutput<double> ea, eb;
    const auto sa = planner.plan(d, A, wanted, ea);
    const auto sb = planner.plan(d, both, wanted, eb);
    const double a_from_b = dense_clearance(ea.segment, B, ep.horizon);
    const double b_both = dense_clearance(eb.segment, both, ep.horizon);
    std::printf("escape from A only: %s, %.3f m from B; from both: %s, to (%.2f %.2f %.2f), %.3f m from the nearest "
                "(predicted %.3f, certified %.3f)\n",
                pl::to_string(sa).data(), a_from_b, pl::to_string(sb).data(), eb.target.x(), eb.target.y(),
                eb.target.z(), b_both, eb.clearance.minimum, eb.certified_clearance);
    ACT_CHECK(a_from_b < kRs);  // the single-subject escape runs into B
    ACT_CHECK(sb == pl::EscapeStatus::found);
    ACT_CHECK(b_both >= wanted * (1 - 1e-3));  // the 40-sample forecast, checked densely
    ACT_CHECK(dense_clearance(eb.segment, both, eb.segment.duration()) >= eb.certified_clearance * (1 - 1e-6));
    // Facing: the escape keeps facing A (element 0), not B.
    const Vec3 look = A.at(eb.segment.duration()) - eb.target;
    ACT_CHECK(std::abs(act::frames::wrap_angle(eb.segment.yaw(eb.segment.duration()) - std::atan2(look.y(), look.x()))) <
                  1e-6 ||
              std::abs(eb.segment.yaw(eb.segment.duration()) - d.yaw) < 1e-9);

    // The guard: A in slot 0, B in slot 1. The hover is flagged (B comes within r_s); the
    // escape taken is the one from both.
    pl::SafetyGuard<double> g(ep, lim, kRs, 0.3);
    pl::GuardResult<double> r;
    ACT_CHECK(g.observe(0, 0.0, A.position, A.velocity));
    ACT_CHECK(g.check(0.0, d, nullptr, r) == pl::GuardVerdict::safe && r.subjects == 1);
    ACT_CHECK(g.observe(1, 0.0, B.position, B.velocity));
    ACT_CHECK(!g.observe(pl::kMaxSubjects, 0.0, B.position, B.velocity) && !g.observe(-1, 0.0, B.position, B.velocity));
    ACT_CHECK(g.check(0.0, d, nullptr, r) == pl::GuardVerdict::escape && r.subjects == 2);
    ACT_CHECK(r.clearance.minimum < kRs);
    ACT_CHECK(same_segment(r.escape.segment, eb.segment));
    // The partner lost by the tracker at t = 0 (A still seen every frame): still guarded, by
    // its extrapolated motion, until subject_memory; then forgotten.
    for (double t = 0.2; t <= ep.subject_memory + 1e-9; t += 0.2) {
      g.observe(0, t, A.position, A.velocity);
      pl::SubjectPrediction<double> pb;
      ACT_CHECK(g.predict(1, t, pb) && (pb.position - B.at(t)).norm() < 1e-12);
      pl::DroneState<double> dt = d;
      dt.position = B.at(t) + Vec3(0, 1.0, 0.5);  // 1.1 m from where B is now
      ACT_CHECK(g.check(t, dt, nullptr, r) != pl::GuardVerdict::safe && r.subjects == 2);
    }
    const double late = ep.subject_memory + 0.05;
    g.observe(0, late, A.position, A.velocity);
    pl::DroneState<double> dl = d;
    dl.position = B.at(late) + Vec3(0, 1.0, 0.5);
    ACT_CHECK(g.check(late, dl, nullptr, r) == pl::GuardVerdict::safe && r.subjects == 1);
    // forget(): at once.
    g.observe(1, late, B.at(late), B.velocity);
    ACT_CHECK(g.check(late, dl, nullptr, r) != pl::GuardVerdict::safe && r.subjects == 2);
    g.forget(1);
    ACT_CHECK(g.check(late, dl, nullptr, r) == pl::GuardVerdict::safe && r.subjects == 1);
    // Only the partner known (slot 0 never seen): it is still guarded.
    g.reset();
    g.observe(2, 0.0, B.position, B.velocity);
    ACT_CHECK(g.check(0.0, d, nullptr, r) != pl::GuardVerdict::safe && r.subjects == 1);
  }

  // 3. A subject far away changes nothing, bit for bit (the single-subject path is the
  //    one-subject case of the set code); and random cases of the property: every certified
  //    segment (both policies) keeps r_s from every subject's predicted motion (dense
  //    sampling), every escape keeps its certified clearance from all; no allocation.
  {
    pl::ReplanParams<double> pp, pm;
    pm.timing = pl::TimingPolicy::minimal_time;
    pp.fallback = pm.fallback = pl::Fallback::natural_then_brake;
    const pl::Replanner<double> paper(pp), minimal(pm);
    const pl::EscapePlanner<double> esc(ep, lim, 0.3);
    pl::testing::RandomCases cases(20261221);
    std::mt19937 rng(1421);
    std::uniform_real_distribution<double> u(0, 1);
    auto ball = [&](double r) {
      Vec3 v;
      do v = Vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
      while (v.squaredNorm() > 1 || v.squaredNorm() < 1e-6);
      return Vec3(v.normalized() * r);
    };
    int same = 0, certified = 0, rejected_by_others = 0, bad = 0, escapes = 0, escape_bad = 0;
    const long a0 = act::test::allocations();
    const int n = 1500;
    for (int i = 0; i < n; ++i) {
      pl::ReplanInput<double> in = cases.next();
      // Far away: the same answer, bit for bit.
      if (i % 3 == 0) {
        pl::ReplanInput<double> far = in;
        far.others.push(subject(in.start.position + Vec3(5000, 0, 0)));
        for (const pl::Replanner<double>* p : {&paper, &minimal}) {
          pl::ReplanOutput<double> o1, o2;
          const auto s1 = p->update(in, o1), s2 = p->update(far, o2);
          const bool eq = s1 == s2 && (!pl::has_segment(s1) || same_segment(o1.segment, o2.segment));
          same += eq;
          if (!eq && ++bad <= 3) std::printf("  case %d: a far subject changed the answer\n", i);
        }
        pl::EscapeOutput<double> e1, e2;
        pl::SubjectSet<double> fs(in.subject);
        fs.push(far.others[0]);
        const auto s1 = esc.plan(in.start, in.subject, wanted, e1), s2 = esc.plan(in.start, fs, wanted, e2);
        const bool seg = s1 == pl::EscapeStatus::found || s1 == pl::EscapeStatus::best_effort;
        if (s1 != s2 || (seg && (!same_segment(e1.segment, e2.segment) || e1.candidates != e2.candidates))) {
          if (++bad <= 3) std::printf("  case %d: a far subject changed the escape\n", i);
        } else {
          ++same;
        }
      }
      // One to three others within 1-4 r_s of the segment's straight line, up to 2 m/s.
      const int extra = 1 + static_cast<int>(u(rng) * 3);
      for (int k = 0; k < extra; ++k) {
        const Vec3 on = in.start.position + u(rng) * (in.target_position - in.start.position).cwiseMin(20).cwiseMax(-20);
        in.others.push(subject(on + ball(kRs * (1 + 3 * u(rng))), ball(2 * u(rng))));
      }
      const pl::SubjectSet<double> all = in.subjects();
      for (const pl::Replanner<double>* p : {&paper, &minimal}) {
        pl::ReplanOutput<double> o;
        const auto s = p->update(in, o);
        if (!pl::has_segment(s)) {
          rejected_by_others += o.violation == pl::Violation::clearance && o.violation_subject > 0;
          continue;
        }
        ++certified;
        const double dense = dense_clearance(o.segment, all, o.segment.duration(), 1000);
        if (dense < kRs * (1 - 1e-6) && ++bad <= 5)
          std::printf("  case %d (%s): certified, but %.4f m from a subject\n", i, pl::to_string(s).data(), dense);
      }
      pl::EscapeOutput<double> e;
      const auto se = esc.plan(in.start, all, wanted, e);
      if (se == pl::EscapeStatus::found || se == pl::EscapeStatus::best_effort) {
        ++escapes;
        if (dense_clearance(e.segment, all, e.segment.duration(), 1000) < e.certified_clearance * (1 - 1e-6))
          ++escape_bad;
      }
    }
    const long allocs = act::test::allocations() - a0;
    std::printf("random: %d same with a far subject, %d certified segments, %d rejected for another subject, "
                "%d escapes (%d below their certificate), %d bad, %ld allocations\n",
                same, certified, rejected_by_others, escapes, escape_bad, bad, allocs);
    ACT_CHECK(bad == 0 && escape_bad == 0 && allocs == 0);
    ACT_CHECK(same == 3 * ((n + 2) / 3));
    ACT_CHECK(certified > n / 2);           // the property is exercised...
    ACT_CHECK(rejected_by_others > n / 20);  // ...and the others do reject segments
    ACT_CHECK(escapes > n / 2);
  }
  return act::test::finish();
}
