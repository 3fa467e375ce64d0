// act/planning/safety_sphere.hpp: the r_s = 2 m safety sphere around the subject (Sec. IV.B).
//
// The paper rejects a segment that intersects the sphere; act checks it against the
// subject's *predicted* motion over the segment, not only its position now. The subject
// centre is modelled over the segment as s(t) = p + v t + a t^2 / 2 (t from the segment
// start; pass a = 0 for constant velocity, v = a = 0 for a static subject). The clearance
// condition |x(t) - s(t)|^2 - r_s^2 >= 0 is then a degree-14 polynomial in tau = t / T,
// formed exactly in the Bernstein basis and certified like the dynamic limits
// (feasibility.hpp): proof, witness, or undecided -> rejected. Slack: 1e-10 r_s^2.
// Several people (subjects.hpp): the segment must stay r_s from each one's predicted motion;
// the set's check is the single check per subject, in order, so with one subject it is the
// same computation.
#pragma once

#include <act/planning/feasibility.hpp>
#include <act/planning/subjects.hpp>

namespace act::planning {

/// Certified check that the segment stays at least `radius` from the predicted subject.
template <typename S>
CheckResult<S> check_clearance(const MinSnapSegment<S>& seg, const SubjectPrediction<S>& subject, S radius,
                               int depth = 20) noexcept {
  const S T = seg.duration();
  std::array<Bernstein<S, 7>, 3> d;
  for (int a = 0; a < 3; ++a) {
    Polynomial<S, 7> diff = seg.axis(a);
    diff.c[0] -= subject.position[a];
    diff.c[1] -= subject.velocity[a] * T;
    diff.c[2] -= S(0.5) * subject.acceleration[a] * T * T;
    d[a] = to_bernstein<S, 7>(diff);
  }
  Bernstein<S, 14> g{};
  for (int a = 0; a < 3; ++a) {
    const Bernstein<S, 14> sq = bernstein_square<S, 7>(d[a]);
    for (int i = 0; i <= 14; ++i) g[i] += sq[i];
  }
  const S r2 = radius * radius;
  for (int i = 0; i <= 14; ++i) g[i] -= r2;
  CheckResult<S> r;
  S tau = S(0);
  const SignCertificate c = certify_nonnegative<S, 14>(g, kRelativeTolerance<S> * r2, tau, depth);
  if (c != SignCertificate::nonnegative) {
    r.violation = Violation::clearance;
    r.undecided = c == SignCertificate::undecided;
    r.time = tau * T;
  }
  return r;
}

/// The same against every subject of `subjects` (each with its own predicted motion): the
/// first subject (in the set's order) whose sphere the segment may enter is reported, with
/// its index in CheckResult::subject. An empty set passes.
template <typename S, int N>
CheckResult<S> check_clearance(const MinSnapSegment<S>& seg, const SubjectSet<S, N>& subjects, S radius,
                               int depth = 20) noexcept {
  for (int i = 0; i < subjects.size(); ++i) {
    CheckResult<S> r = check_clearance(seg, subjects[i], radius, depth);
    if (!r.ok()) {
      r.subject = i;
      return r;
    }
  }
  return CheckResult<S>{};
}

}  // namespace act::planning
