// Bernstein machinery and the certified checks: exact against known peaks, never missing a
// violation between samples, and the safety sphere checked against predicted motion.
#include <act/planning/closed_form.hpp>
#include <act/planning/feasibility.hpp>
#include <act/planning/safety_sphere.hpp>

#include "check.hpp"

#include <random>

using namespace act::planning;
using V3 = Vec3<double>;

int main() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);

  // 1. Conversion, product, derivative and split agree with monomial evaluation.
  for (int trial = 0; trial < 200; ++trial) {
    Polynomial<double, 7> p, q;
    for (double& c : p.c) c = U(rng) * 10;
    for (double& c : q.c) c = U(rng) * 10;
    const Bernstein<double, 7> bp = to_bernstein<double, 7>(p), bq = to_bernstein<double, 7>(q);
    const Bernstein<double, 14> bpq = bernstein_product<double, 7, 7>(bp, bq);
    const Bernstein<double, 6> bd = bernstein_derivative<double, 7>(bp);
    Bernstein<double, 7> l, r;
    bernstein_split<double, 7>(bp, l, r);
    for (int i = 0; i <= 20; ++i) {
      const double x = i / 20.0;
      ACT_CHECK_REL((bernstein_value<double, 7>(bp, x)), p(x), 1e-12);
      ACT_CHECK_REL((bernstein_value<double, 14>(bpq, x)), p(x) * q(x), 1e-11);
      ACT_CHECK_REL((bernstein_value<double, 6>(bd, x)), p.derivative(x, 1), 1e-11);
      ACT_CHECK_REL((bernstein_value<double, 7>(l, x)), p(0.5 * x), 1e-12);
      ACT_CHECK_REL((bernstein_value<double, 7>(r, x)), p(0.5 + 0.5 * x), 1e-12);
    }
  }

  // 2. certify_nonnegative: proof, witness, and the conservative "undecided".
  {
    double w = -1;
    Polynomial<double, 4> p;  // (x - 0.3)^2 (x - 0.7)^2 + 1e-4 > 0
    p.c = {0.0441 + 1e-4, -0.42, 1.42, -2.0, 1.0};
    ACT_CHECK((certify_nonnegative<double, 4>(to_bernstein<double, 4>(p), 0.0, w)) == SignCertificate::nonnegative);
    p.c[0] -= 2e-4;  // now -1e-4 at x = 0.3 and 0.7
    ACT_CHECK((certify_nonnegative<double, 4>(to_bernstein<double, 4>(p), 0.0, w)) == SignCertificate::negative);
    ACT_CHECK(p(w) < 0);
    Polynomial<double, 2> t;  // (x - 1/3)^2 touches zero at a non-dyadic point
    t.c = {1.0 / 9, -2.0 / 3, 1.0};
    ACT_CHECK((certify_nonnegative<double, 2>(to_bernstein<double, 2>(t), 0.0, w)) == SignCertificate::undecided);
    ACT_CHECK((certify_nonnegative<double, 2>(to_bernstein<double, 2>(t), 1e-10, w)) == SignCertificate::nonnegative);
  }

  const DynamicLimits<double> lim;
  // 3. Rest-to-rest peaks, just above and just below the limit: speed 35/16 d/T at T/2.
  {
    DroneState<double> s0;
    const V3 dir = V3(2, -1, 2) / 3.0;
    const double d = 5.0;
    const double T_at_limit = 35.0 / 16.0 * d / lim.max_speed;
    for (double f : {1 - 1e-7, 1 + 1e-7}) {
      const MinSnapSegment<double> seg = solve_min_snap(s0, V3(d * dir), 0.0, T_at_limit * f);
      const CheckResult<double> r = check_dynamics(seg, lim);
      ACT_CHECK(f > 1 ? r.ok() : (r.violation == Violation::speed && !r.undecided));
      if (!r.ok()) {
        ACT_CHECK(seg.velocity(r.time).norm() > lim.max_speed);
        ACT_CHECK_NEAR(r.time, seg.duration() / 2, 0.01 * seg.duration());
      }
    }
    // Acceleration: the peak of s'' (numerically) on a short, slow-enough segment.
    const MinSnapSegment<double> unit = solve_min_snap(s0, V3(d * dir), 0.0, 1.0);
    double apeak = 0;
    for (int i = 0; i <= 200000; ++i) apeak = std::max(apeak, unit.acceleration(i / 200000.0).norm());
    const double T_acc = std::sqrt(apeak / lim.max_acceleration);  // a scales with 1/T^2
    DynamicLimits<double> only_acc = lim;
    only_acc.max_speed = std::numeric_limits<double>::infinity();
    ACT_CHECK(!check_dynamics(solve_min_snap(s0, V3(d * dir), 0.0, T_acc * (1 - 1e-6)), only_acc).ok());
    ACT_CHECK(check_dynamics(solve_min_snap(s0, V3(d * dir), 0.0, T_acc * (1 + 1e-6)), only_acc).ok());
    // Yaw rate: a turn in place of 2 rad peaks at 35/16 * 2 / T.
    const double T_yaw = 35.0 / 16.0 * 2.0 / lim.max_yaw_rate;
    ACT_CHECK(check_dynamics(solve_min_snap(s0, V3(0, 0, 0), 2.0, T_yaw * (1 + 1e-7)), lim).ok());
    ACT_CHECK(check_dynamics(solve_min_snap(s0, V3(0, 0, 0), 2.0, T_yaw * (1 - 1e-7)), lim).violation ==
              Violation::yaw_rate);
  }

  // 4. Random segments: the certificate agrees with a 20,000-sample scan whenever the scan's
  //    peak is clearly away from the limit, and a "feasible" answer is never contradicted.
  {
    long contradicted = 0, agree = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      DroneState<double> s0;
      s0.velocity = V3(U(rng), U(rng), U(rng));
      s0.acceleration = V3(U(rng), U(rng), U(rng)) * 1.4;
      s0.jerk = V3(U(rng), U(rng), U(rng)) * 3;
      s0.yaw_rate = U(rng);
      const MinSnapSegment<double> seg =
          solve_min_snap(s0, V3(U(rng) * 6, U(rng) * 6, U(rng) * 2), U(rng) * 3, 2 + 6 * (U(rng) + 1));
      double v = 0, a = 0, w = 0;
      for (int i = 0; i <= 20000; ++i) {
        const double t = seg.duration() * i / 20000;
        v = std::max(v, seg.velocity(t).norm() / lim.max_speed);
        a = std::max(a, seg.acceleration(t).norm() / lim.max_acceleration);
        w = std::max(w, std::abs(seg.yaw_rate(t)) / lim.max_yaw_rate);
      }
      const double worst = std::max({v, a, w});
      const bool ok = check_dynamics(seg, lim).ok();
      if (ok && worst > 1 + 1e-9) ++contradicted;
      if (std::abs(worst - 1) > 1e-3) agree += (ok == (worst <= 1));
      else ++agree;
    }
    ACT_CHECK(contradicted == 0);
    ACT_CHECK(agree == 3000);
  }

  // 5. Safety sphere: a straight rest-to-rest pass at distance h from a static subject, and a
  //    subject whose *predicted motion* crosses the path although it starts far from it.
  {
    DroneState<double> s0;
    s0.position = V3(-5, 0, 3);
    const double h = 2.5;
    const MinSnapSegment<double> seg = solve_min_snap(s0, V3(5, 0, 3), 0.0, 8.0);
    SubjectPrediction<double> subj;
    subj.position = V3(0, h, 3);
    ACT_CHECK(check_clearance(seg, subj, h * (1 - 1e-7)).ok());
    const CheckResult<double> r = check_clearance(seg, subj, h * (1 + 1e-7));
    ACT_CHECK(r.violation == Violation::clearance && !r.undecided);
    ACT_CHECK_NEAR(r.time, 4.0, 0.05);
    subj.position = V3(0, 12, 3);  // 12 m away now, walking towards the path at 3 m/s
    subj.velocity = V3(0, -3, 0);
    ACT_CHECK((s0.position - subj.position).norm() > 10);
    const CheckResult<double> m = check_clearance(seg, subj, 2.0);
    ACT_CHECK(m.violation == Violation::clearance);
    ACT_CHECK((seg.position(m.time) - subj.at(m.time)).norm() < 2.0);
    subj.velocity = V3(0, 0, 0);
    subj.acceleration = V3(0, -0.2, 0);  // reaches y = 12 - 0.1 t^2 = 5.6 at T: clear
    ACT_CHECK(check_clearance(seg, subj, 2.0).ok());
  }
  return act::test::finish();
}
