// EscapePlanner and SafetyGuard (planning/escape.hpp, planning/safety_guard.hpp): a runner
// heading at a hovering drone (the case the paper's per-segment check loses), the guard's
// verdicts, and a random property test of every escape segment returned: it starts at the
// start state (C^3), stays within the limits and above the floor, ends at rest, and keeps the
// clearance it certifies, on a dense sampling; no allocation per call; a call's stack use
// (its scratch is the planner's workspace) fits a small flight-stack thread.
#include <act/planning/safety_guard.hpp>

#include "alloc_counter.hpp"
#include "check.hpp"

#include "random_cases.hpp"

#include <pthread.h>

#include <cstdlib>
#include <cstring>

#include <random>

namespace pl = act::planning;
using Vec3 = Eigen::Vector3d;

namespace {
// Dense sampled minimum distance to the predicted subject over [0, until], holding the end.
double dense_clearance(const pl::MinSnapSegment<double>& seg, const pl::SubjectPrediction<double>& s, double until) {
  double m = 1e300;
  for (int k = 0; k <= 4000; ++k) {
    const double t = until * k / 4000.0;
    m = std::min(m, (seg.position(std::min(t, seg.duration())) - s.at(t)).norm());
  }
  return m;
}

constexpr double kFloor = 0.3;  // m, W: the escapes' floor given to the planner (ground + min height)

// The runner case (the simulator's start): a drone hovering 4 m ahead of a subject, 1.5 m
// above its centre, facing it; the subject running at it at `speed`.
pl::DroneState<double> hovering_ahead() {
  pl::DroneState<double> d;
  d.position = Vec3(4, 0, 2.5);
  d.yaw = M_PI;
  return d;
}
pl::SubjectPrediction<double> runner(double speed) {
  pl::SubjectPrediction<double> s;
  s.position = Vec3(0, 0, 1.0);
  s.velocity = Vec3(speed, 0, 0);
  return s;
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ACT_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define ACT_TEST_SANITIZED 1
#endif
#endif

// The bytes of stack `f` uses on a thread of its own: the thread's stack (kStack bytes) is
// painted first, the untouched part measured after; minus what an empty thread touches (its
// TLS and descriptor live in that stack). -1 if the thread cannot be started.
template <typename F>
long stack_use(F f) {
  constexpr std::size_t kStack = 256 * 1024;
  auto touched = [&](void* (*body)(void*), void* arg) -> long {
    void* mem = nullptr;
    if (posix_memalign(&mem, 4096, kStack) != 0) return -1;
    std::memset(mem, 0xA5, kStack);
    pthread_attr_t a;
    pthread_t t;
    pthread_attr_init(&a);
    const bool ok = pthread_attr_setstack(&a, mem, kStack) == 0 && pthread_create(&t, &a, body, arg) == 0;
    pthread_attr_destroy(&a);
    if (ok) pthread_join(t, nullptr);
    std::size_t untouched = 0;
    const auto* b = static_cast<const unsigned char*>(mem);
    while (untouched < kStack && b[untouched] == 0xA5) ++untouched;
    std::free(mem);
    return ok ? long(kStack - untouched) : -1;
  };
  const long empty = touched([](void*) -> void* { return nullptr; }, nullptr);
  const long used = touched(
      [](void* g) -> void* {
        (*static_cast<F*>(g))();
        return nullptr;
      },
      &f);
  return empty < 0 || used < 0 ? -1 : used - empty;
}

// Every property an escape segment must have; returns false (and says why) on the first breach.
bool escape_ok(const pl::DroneState<double>& start, const pl::SubjectPrediction<double>& subj,
               const pl::EscapeOutput<double>& e, const pl::DynamicLimits<double>& lim) {
  const auto& seg = e.segment;
  const auto s0 = seg.state(0);
  const double T = seg.duration();
  bool ok = (s0.position - start.position).norm() < 1e-9 && (s0.velocity - start.velocity).norm() < 1e-9 &&
            (s0.acceleration - start.acceleration).norm() < 1e-9 && (s0.jerk - start.jerk).norm() < 1e-8 &&
            std::abs(s0.yaw - start.yaw) < 1e-9 && std::abs(s0.yaw_rate - start.yaw_rate) < 1e-9;
  if (!ok) std::printf("  start state not kept\n");
  const auto sT = seg.state(T);
  if (sT.velocity.norm() > 1e-9 || sT.acceleration.norm() > 1e-9) {
    std::printf("  does not end at rest\n");
    ok = false;
  }
  for (int k = 0; k <= 2000 && ok; ++k) {
    const double t = T * k / 2000.0;
    if (seg.velocity(t).norm() > lim.max_speed * (1 + 1e-6) || seg.acceleration(t).norm() > lim.max_acceleration * (1 + 1e-6) ||
        std::abs(seg.yaw_rate(t)) > lim.max_yaw_rate * (1 + 1e-6)) {
      std::printf("  limit exceeded at t = %.3f: |v| %.4f |a| %.4f yaw rate %.4f\n", t, seg.velocity(t).norm(),
                  seg.acceleration(t).norm(), seg.yaw_rate(t));
      ok = false;
    }
    if (seg.position(t).z() < e.floor - 1e-9) {
      std::printf("  below the floor at t = %.3f\n", t);
      ok = false;
    }
  }
  const double dense = dense_clearance(seg, subj, T);
  if (dense < e.certified_clearance * (1 - 1e-6)) {
    std::printf("  certified clearance %.4f but dense minimum %.4f\n", e.certified_clearance, dense);
    ok = false;
  }
  return ok;
}
}  // namespace

int main() {
  const pl::DynamicLimits<double> lim;  // the paper's 1.5 m/s, 2.5 m/s^2 (+ yaw 1.5 rad/s)
  pl::EscapeParams<double> p;       // 2 s horizon, 0.5 m margin
  const double rs = 2.0, wanted = rs + p.margin;
  const pl::EscapePlanner<double> planner(p, lim, kFloor);

  // 1. A runner heading at a drone hovering 4 m ahead of it and 1.5 m above its centre (the
  //    simulator's start): staying put brings the subject's centre to 1.5 m. At 3 m/s the
  //    escape keeps r_s over the whole horizon; at 4.5 m/s no segment from rest can (a C^3
  //    start at rest ramps its acceleration up), but the escape still gains the most it can.
  for (double speed : {3.0, 4.5}) {
    const pl::DroneState<double> d = hovering_ahead();
    const pl::SubjectPrediction<double> s = runner(speed);
    const double stay = pl::predicted_clearance(d.position, s, p.horizon).minimum;
    pl::EscapeOutput<double> e;
    const auto st = planner.plan(d, s, wanted, e);
    const double dense = dense_clearance(e.segment, s, p.horizon);
    std::printf("runner %.1f m/s: hovering keeps %.3f m; escape %s, T %.2f s, to (%.2f %.2f %.2f), predicted %.3f m, "
                "dense %.3f m, certified %.3f m, %d candidates\n",
                speed, stay, pl::to_string(st).data(), e.segment.duration(), e.target.x(), e.target.y(), e.target.z(),
                e.clearance.minimum, dense, e.certified_clearance, e.candidates);
    ACT_CHECK(stay < 1.6);
    ACT_CHECK(st == pl::EscapeStatus::found || st == pl::EscapeStatus::best_effort);
    if (speed < 4) ACT_CHECK(dense >= rs);         // the sphere holds over the whole horizon
    ACT_CHECK(dense >= stay + 0.3);
    ACT_CHECK_NEAR(e.clearance.minimum, dense, 0.05);  // the 40-sample forecast is close to the dense one
    ACT_CHECK(escape_ok(d, s, e, lim));
    ACT_CHECK(e.target.z() > d.position.z());      // over the runner: the way out here
  }

  // 1a. An escape may be faster than filming (EscapeParams::limit_scale; act_onboard's opt-in
  //     --escape-limit-scale 1.5): the 4.5 m/s runner again, the escape certified against
  //     2.25 m/s and 3.75 m/s^2 keeps more clearance than within the paper's limits, and stays
  //     within its own.
  {
    const pl::DroneState<double> d = hovering_ahead();
    const pl::SubjectPrediction<double> s = runner(4.5);
    pl::EscapeParams<double> fast = p;
    fast.limit_scale = 1.5;
    pl::DynamicLimits<double> lim15 = lim;
    lim15.max_speed *= 1.5;
    lim15.max_acceleration *= 1.5;
    pl::EscapeOutput<double> e1, e15;
    planner.plan(d, s, wanted, e1);
    const auto st = pl::EscapePlanner<double>(fast, lim, kFloor).plan(d, s, wanted, e15);
    const double d1 = dense_clearance(e1.segment, s, p.horizon), d15 = dense_clearance(e15.segment, s, p.horizon);
    std::printf("runner 4.5 m/s, escape limits x1.5: %s, dense %.3f m (x1: %.3f m)\n", pl::to_string(st).data(), d15, d1);
    ACT_CHECK(st == pl::EscapeStatus::found || st == pl::EscapeStatus::best_effort);
    ACT_CHECK(d15 > d1 + 0.1);
    ACT_CHECK(escape_ok(d, s, e15, lim15));
    double vmax = 0, amax = 0;  // it does use the extra speed or acceleration
    for (int k = 0; k <= 2000; ++k) {
      const double t = e15.segment.duration() * k / 2000.0;
      vmax = std::max(vmax, e15.segment.velocity(t).norm());
      amax = std::max(amax, e15.segment.acceleration(t).norm());
    }
    std::printf("  its peak speed %.2f m/s, acceleration %.2f m/s^2\n", vmax, amax);
    ACT_CHECK(vmax > lim.max_speed || amax > lim.max_acceleration);
    ACT_CHECK_THROWS(pl::EscapePlanner<double>([] { pl::EscapeParams<double> q; q.limit_scale = 0.9; return q; }(), lim),
                     act::InvalidParameter, "escape.limit_scale");
  }

  // 1a'. The emergency stage (EscapeParams::emergency_limit_scale; act_onboard's default 1.5):
  //      faster limits only when the escape within the filming ones leaves the forecast inside
  //      r_s. The 3 m/s runner is escaped within the filming limits (the stage does not run:
  //      the same answer as without it, limit_scale 1); the 4.5 m/s one is not (x1: inside
  //      r_s), and the answer is then the x1.5 search's, bit for bit, certified against its
  //      limits. none_feasible at x1 also goes to the stage.
  {
    pl::EscapeParams<double> em = p;
    em.emergency_limit_scale = 1.5;
    pl::EscapeParams<double> fast = p;
    fast.limit_scale = 1.5;
    const pl::EscapePlanner<double> emergency(em, lim, kFloor), fast_planner(fast, lim, kFloor);
    pl::DynamicLimits<double> lim15 = lim;
    lim15.max_speed *= 1.5;
    lim15.max_acceleration *= 1.5;
    const pl::DroneState<double> d = hovering_ahead();
    for (const double speed : {3.0, 4.5}) {
      const pl::SubjectPrediction<double> s = runner(speed);
      pl::EscapeOutput<double> e1, ee, e15;
      const auto st1 = planner.plan(d, s, wanted, e1);
      const auto ste = emergency.plan(d, s, wanted, ee);
      fast_planner.plan(d, s, wanted, e15);
      std::printf("runner %.1f m/s, emergency stage: x1 %s %.3f m -> %s %.3f m at x%.1f, %d candidates (x1: %d)\n", speed,
                  pl::to_string(st1).data(), e1.clearance.minimum, pl::to_string(ste).data(), ee.clearance.minimum,
                  ee.limit_scale, ee.candidates, e1.candidates);
      ACT_CHECK(e1.limit_scale == 1.0);
      if (e1.clearance.minimum >= rs) {
        ACT_CHECK(ee.limit_scale == 1.0 && ste == st1 && ee.candidates == e1.candidates);
        ACT_CHECK(ee.clearance.minimum == e1.clearance.minimum && ee.target == e1.target);
      } else {
        ACT_CHECK(ee.limit_scale == 1.5);
        ACT_CHECK(ee.clearance.minimum == e15.clearance.minimum && ee.target == e15.target);
        ACT_CHECK(ee.clearance.minimum > e1.clearance.minimum + 0.1);
        ACT_CHECK(ee.candidates == e1.candidates + e15.candidates);
        ACT_CHECK(escape_ok(d, s, ee, lim15));
      }
      ACT_CHECK(speed < 4 ? e1.clearance.minimum >= rs : e1.clearance.minimum < rs);  // both branches ran
    }
    // emergency_radius: the stage's own threshold (act_onboard: r_s without its tracking
    // allowance). The 4.5 m/s runner's x1 answer (1.81 m) is above 1.5 m: no stage; under 1.9 m: the stage.
    for (const double radius : {1.5, 1.9}) {
      pl::EscapeParams<double> er = em;
      er.emergency_radius = radius;
      pl::EscapeOutput<double> e1, ee;
      planner.plan(d, runner(4.5), wanted, e1);
      pl::EscapePlanner<double>(er, lim, kFloor).plan(d, runner(4.5), wanted, ee);
      std::printf("runner 4.5 m/s, emergency_radius %.1f m: x%.1f, %.3f m\n", radius, ee.limit_scale, ee.clearance.minimum);
      ACT_CHECK(ee.limit_scale == (e1.clearance.minimum < radius ? 1.5 : 1.0));
      ACT_CHECK(radius < 1.8 ? ee.limit_scale == 1.0 : ee.limit_scale == 1.5);  // both branches ran
    }
    // A start the filming limits cannot certify anything from (faster than them): the stage
    // finds an escape within its own.
    pl::DroneState<double> quick = d;
    quick.velocity = Vec3(0, 2.0, 0);
    const pl::SubjectPrediction<double> s = runner(3.0);
    pl::EscapeOutput<double> e1, ee;
    const auto st1 = planner.plan(quick, s, wanted, e1);
    const auto ste = emergency.plan(quick, s, wanted, ee);
    std::printf("moving at 2 m/s (over the filming 1.5): x1 %s -> %s at x%.1f\n", pl::to_string(st1).data(),
                pl::to_string(ste).data(), ee.limit_scale);
    ACT_CHECK(st1 == pl::EscapeStatus::none_feasible);
    ACT_CHECK(ste == pl::EscapeStatus::found || ste == pl::EscapeStatus::best_effort);
    ACT_CHECK(ee.limit_scale == 1.5 && escape_ok(quick, s, ee, lim15));
    ACT_CHECK_THROWS(
        pl::EscapePlanner<double>([] { pl::EscapeParams<double> q; q.emergency_limit_scale = std::nan(""); return q; }(), lim),
        act::InvalidParameter, "escape.emergency_limit_scale");
    ACT_CHECK_THROWS(pl::EscapePlanner<double>([] { pl::EscapeParams<double> q; q.emergency_radius = -1; return q; }(), lim),
                     act::InvalidParameter, "escape.emergency_radius");
  }

  // 1b. A call's stack: the per-call scratch (forecast grids, the deferred search's tables,
  //     candidates; 43 KB with one subject, 76 KB with up to four, on the stack before) is the
  //     planner's workspace, so an escape fits a small flight-stack thread: the runner (one
  //     subject, both searches) and four subjects (the deferred search), each under 32 KB
  //     (~8 KB measured, g++ 12 -O3; the deepest certificate's subdivision included).
  //     Sanitizers enlarge frames: not measured there.
#ifndef ACT_TEST_SANITIZED
  {
    const pl::DroneState<double> d = hovering_ahead();
    const pl::SubjectPrediction<double> s = runner(4.5);
    pl::SubjectSet<double, pl::kMaxSubjects> four;
    for (int i = 0; i < pl::kMaxSubjects; ++i) {
      pl::SubjectPrediction<double> o = s;
      o.position += Vec3(0.5 * i, 1.5 * i - 2.0, 0.0);
      four.push(o);
    }
    pl::EscapeParams<double> seq = p;
    seq.search = pl::EscapeSearch::sequential;
    const pl::EscapePlanner<double> sequential(seq, lim, kFloor);
    pl::EscapeOutput<double> e1, e2, e4;
    pl::EscapeStatus st1{}, st2{}, st4{};
    const long one = stack_use([&] { st1 = planner.plan(d, s, wanted, e1); });
    const long one_seq = stack_use([&] { st2 = sequential.plan(d, s, wanted, e2); });
    const long many = stack_use([&] { st4 = planner.plan(d, four, wanted, e4); });
    std::printf("stack of one escape: %ld B (one subject), %ld B (sequential search), %ld B (four subjects)\n", one,
                one_seq, many);
    ACT_CHECK(st1 == pl::EscapeStatus::found || st1 == pl::EscapeStatus::best_effort);
    ACT_CHECK(st2 == st1);
    ACT_CHECK(st4 == pl::EscapeStatus::found || st4 == pl::EscapeStatus::best_effort);
    ACT_CHECK(one > 0 && one < 32 * 1024);
    ACT_CHECK(one_seq > 0 && one_seq < 32 * 1024);
    ACT_CHECK(many > 0 && many < 32 * 1024);
  }
#endif

  // 2. The guard: safe plan, plan to replace, inside the sphere, lost subject, bad input.
  {
    pl::SafetyGuard<double> g(p, lim, rs);
    pl::GuardResult<double> r;
    pl::DroneState<double> d;
    d.position = Vec3(6, 0, 2.5);
    ACT_CHECK(g.check(0.0, d, nullptr, r) == pl::GuardVerdict::no_subject);  // nothing observed yet
    g.observe(0.0, Vec3(0, 0, 1), Vec3::Zero());
    ACT_CHECK(g.check(0.0, d, nullptr, r) == pl::GuardVerdict::safe);
    ACT_CHECK_NEAR(r.clearance.minimum, std::sqrt(36 + 2.25), 1e-12);
    // A walker at 1.4 m/s toward a hovering drone 3 m away: unsafe within 2 s, escape gains.
    d.position = Vec3(3, 0, 1.5);
    g.observe(0.0, Vec3(0, 0, 1), Vec3(1.4, 0, 0));
    ACT_CHECK(g.check(0.0, d, nullptr, r) == pl::GuardVerdict::escape);
    ACT_CHECK(r.clearance.minimum < wanted && r.escape.clearance.better_than(r.clearance, p.hysteresis));
    // The committed escape, checked a frame later from where it has taken the drone: safe, or
    // a better escape, never a worse plan.
    g.commit(0.0, r.escape.segment);
    const double before = r.escape.clearance.minimum;
    const auto d1 = r.escape.segment.state(0.04);
    const auto v1 = g.check(0.04, d1, nullptr, r);
    ACT_CHECK(v1 == pl::GuardVerdict::safe || v1 == pl::GuardVerdict::escape || v1 == pl::GuardVerdict::no_better_escape);
    ACT_CHECK(r.clearance.minimum >= before - 0.1);
    // Inside the sphere (1.2 m from a standing subject), hovering (nothing committed after
    // reset): every plan's minimum is the distance now; the escape is the one that gets out.
    g.reset();
    d = pl::DroneState<double>{};
    d.position = Vec3(1.2, 0, 1.0);
    g.observe(1.0, Vec3(0, 0, 1), Vec3::Zero());
    ACT_CHECK(g.check(1.0, d, nullptr, r) == pl::GuardVerdict::escape);
    ACT_CHECK(r.escape.clearance.final > 1.2 + 1.0);  // well out of it at the end of the horizon
    ACT_CHECK(r.escape.clearance.minimum >= 1.2 - 1e-3);  // and never closer on the way
    // Subject not seen for more than subject_memory: nothing to guard.
    ACT_CHECK(g.check(1.0 + p.subject_memory + 0.01, d, nullptr, r) == pl::GuardVerdict::no_subject);
    // Non-finite observations are ignored; a NaN drone state is not guarded.
    g.observe(3.0, Vec3(NAN, 0, 0), Vec3::Zero());
    ACT_CHECK(g.check(3.0, d, nullptr, r) == pl::GuardVerdict::no_subject);
    g.observe(3.0, Vec3(0, 0, 1), Vec3::Zero());
    pl::DroneState<double> bad = d;
    bad.velocity.x() = NAN;
    ACT_CHECK(g.check(3.0, bad, nullptr, r) == pl::GuardVerdict::no_subject);
    pl::EscapeOutput<double> e;
    ACT_CHECK(planner.plan(bad, pl::SubjectPrediction<double>{}, wanted, e) == pl::EscapeStatus::invalid_input);
    ACT_CHECK_THROWS(pl::EscapePlanner<double>([] { pl::EscapeParams<double> q; q.horizon = 0; return q; }(), lim),
                     act::InvalidParameter, "escape.horizon");
    ACT_CHECK_THROWS(pl::SafetyGuard<double>(p, lim, -1.0), act::InvalidParameter, "safety_radius");
    ACT_CHECK_THROWS(pl::EscapePlanner<double>(p, lim, std::nan("")), act::InvalidParameter, "min_z");
    // The floor is the planner's argument: a drone 0.2 m above a 1.4 m floor, a runner
    // coming at it, escapes without going below the floor.
    const pl::EscapePlanner<double> high(p, lim, 1.4);
    pl::DroneState<double> low;
    low.position = Vec3(4, 0, 1.6);
    low.yaw = M_PI;
    pl::SubjectPrediction<double> run;
    run.position = Vec3(0, 0, 1.0);
    run.velocity = Vec3(3, 0, 0);
    pl::EscapeOutput<double> eh;
    const auto sh = high.plan(low, run, wanted, eh);
    ACT_CHECK(sh == pl::EscapeStatus::found || sh == pl::EscapeStatus::best_effort);
    ACT_CHECK(high.min_z() == 1.4);
    for (int k = 0; k <= 400; ++k) ACT_CHECK(eh.segment.position(eh.segment.duration() * k / 400.0).z() >= 1.4 - 1e-9);
    ACT_CHECK(eh.floor == 1.4);
    // Starting below the floor (act_onboard --cameras sim, a CI run: the re-planned segments had
    // dipped to 0.74 m under the 0.8 m floor; this is that frame's reference state and the
    // guard's prediction of a walker 3.4 m away coming at 1 m/s): with the floor held absolute no
    // candidate qualified (none_feasible, 57 frames in a row) and the drone flew on into the
    // walker (0.67 m in one run). The second search (floor_slack lower) gets it out.
    {
      const pl::EscapePlanner<double> onboard(p, lim, 0.8);
      pl::DroneState<double> ds;
      ds.position = Vec3(0.26035735003437899, -0.02484747283231473, 0.73873629593699275);
      ds.velocity = Vec3(-0.7083495304397085, -0.4447955013344122, -0.026088919331067925);
      ds.acceleration = Vec3(-0.84579998173895687, 0.55864116292440325, 0.073269996805458537);
      ds.jerk = Vec3(0.57390606730059945, 0.9024873454035649, -0.031400857288538794);
      ds.yaw = 1.4594130765095035;
      ds.yaw_rate = -0.44687235199000602;
      ds.yaw_acceleration = -0.14389614797777481;
      ds.yaw_jerk = 0.35877813517658674;
      pl::SubjectPrediction<double> walker;
      walker.position = Vec3(0.17328946728790395, 3.3340440230807675, 0.82995417287312379);
      walker.velocity = Vec3(0.10245772310901945, -0.99445633552256707, -0.16351645971457424);
      pl::EscapeOutput<double> eb;
      const auto sb = onboard.plan(ds, walker, wanted, eb);
      const double floor = 0.8 - p.floor_slack;
      const double stay = pl::predicted_clearance(ds.position, walker, p.horizon).minimum;
      std::printf("below the floor (z %.3f m, floor 0.8 m): escape %s, floor kept %.3f m, predicted %.3f m (hovering %.3f m)\n",
                  ds.position.z(), pl::to_string(sb).data(), eb.floor, eb.clearance.minimum, stay);
      ACT_CHECK(sb == pl::EscapeStatus::found);
      ACT_CHECK_NEAR(eb.floor, floor, 1e-12);
      ACT_CHECK(eb.clearance.minimum >= wanted && stay < rs);
      double lowest = 1e9;
      for (int k = 0; k <= 400; ++k) lowest = std::min(lowest, eb.segment.position(eb.segment.duration() * k / 400.0).z());
      ACT_CHECK(lowest >= floor - 1e-9);
      // The same frame 0.4 m higher: the escape stays above the floor itself.
      pl::DroneState<double> above = ds;
      above.position.z() = 1.2;
      ACT_CHECK(onboard.plan(above, walker, wanted, eb) == pl::EscapeStatus::found && eb.floor == 0.8);
      // floor_slack 0: the floor is absolute, and nothing passes (the behaviour before).
      pl::EscapeParams<double> hard = p;
      hard.floor_slack = 0;
      ACT_CHECK(pl::EscapePlanner<double>(hard, lim, 0.8).plan(ds, walker, wanted, eb) == pl::EscapeStatus::none_feasible);
    }
  }

  // 3. Random starts (moving, within the limits) and subjects (anywhere within 6 m, up to 5 m/s):
  //    every escape returned keeps every property; and it allocates nothing. The deferred
  //    search (the default) against the sequential one: the same segment, or one at least as
  //    good (a better status; both found and a move no longer; both best effort and a forecast
  //    the sequential one does not beat). The emergency stage (x1.5) on the same cases: every
  //    answer keeps the properties at the limits it reports, none is worse than the x1 answer.
  {
    std::mt19937 rng(20261214);
    std::uniform_real_distribution<double> u(-1, 1);
    int found = 0, best = 0, none = 0, bad = 0, same = 0, as_good = 0, worse = 0, fallbacks = 0, retried = 0, lowered = 0;
    pl::EscapeParams<double> ps = p;
    ps.search = pl::EscapeSearch::sequential;
    const pl::EscapePlanner<double> sequential(ps, lim, kFloor);
    pl::EscapeParams<double> pe = p;
    pe.emergency_limit_scale = 1.5;
    const pl::EscapePlanner<double> emergency(pe, lim, kFloor);
    pl::DynamicLimits<double> lim15 = lim;
    lim15.max_speed *= 1.5;
    lim15.max_acceleration *= 1.5;
    int staged = 0, rescued = 0, em_bad = 0;
    auto rank = [](pl::EscapeStatus st) { return st == pl::EscapeStatus::found ? 2 : st == pl::EscapeStatus::best_effort; };
    const long a0 = act::test::allocations();
    const int n = 3000;
    for (int i = 0; i < n; ++i) {
      pl::DroneState<double> d;
      d.position = Vec3(3 * u(rng), 3 * u(rng), 1.5 + 1.2 * u(rng));
      Vec3 v(u(rng), u(rng), u(rng));
      d.velocity = v.normalized() * (0.9 * lim.max_speed * std::abs(u(rng)));
      Vec3 a(u(rng), u(rng), u(rng));
      d.acceleration = a.normalized() * (0.8 * lim.max_acceleration * std::abs(u(rng)));
      d.jerk = Vec3(u(rng), u(rng), u(rng)) * 3;
      d.yaw = M_PI * u(rng);
      d.yaw_rate = 0.8 * lim.max_yaw_rate * u(rng);
      pl::SubjectPrediction<double> s;
      s.position = d.position + Vec3(6 * u(rng), 6 * u(rng), 0);
      s.position.z() = 1.0;
      s.velocity = Vec3(u(rng), u(rng), 0).normalized() * (5 * std::abs(u(rng)));
      pl::EscapeOutput<double> e, q, em;
      const auto st = planner.plan(d, s, wanted, e);
      const auto sq = sequential.plan(d, s, wanted, q);
      const auto se = emergency.plan(d, s, wanted, em);
      if (se == pl::EscapeStatus::none_feasible) {
        em_bad += st != pl::EscapeStatus::none_feasible;
      } else {
        staged += em.limit_scale > 1;
        rescued += em.clearance.minimum >= rs && (st == pl::EscapeStatus::none_feasible || e.clearance.minimum < rs);
        const bool worse_than_x1 = st != pl::EscapeStatus::none_feasible && e.clearance.better_than(em.clearance);
        if ((worse_than_x1 || !escape_ok(d, s, em, em.limit_scale > 1 ? lim15 : lim)) && ++em_bad <= 3)
          std::printf("  case %d: the emergency stage's answer failed\n", i);
      }
      fallbacks += e.fallbacks;
      retried += e.retries > 0;
      bool identical = st == sq && e.clearance.minimum == q.clearance.minimum && e.clearance.final == q.clearance.final &&
                       e.certified_clearance == q.certified_clearance && e.segment.duration() == q.segment.duration();
      for (int ax = 0; ax < 4 && identical; ++ax)
        identical = std::memcmp(e.segment.axis(ax).c.data(), q.segment.axis(ax).c.data(), sizeof(double) * 8) == 0;
      if (identical) {
        ++same;
      } else if (rank(st) > rank(sq) ||
                 (rank(st) == rank(sq) && (st == pl::EscapeStatus::found
                                               ? (e.target - d.position).norm() <= (q.target - d.position).norm() + 1e-9
                                               : !q.clearance.better_than(e.clearance)))) {
        ++as_good;
      } else if (++worse <= 3) {
        std::printf("  case %d: deferred %s %.4f / %.4f, sequential %s %.4f / %.4f\n", i, pl::to_string(st).data(),
                    e.clearance.minimum, e.clearance.final, pl::to_string(sq).data(), q.clearance.minimum,
                    q.clearance.final);
      }
      if (st == pl::EscapeStatus::none_feasible) {
        ++none;
        continue;
      }
      (st == pl::EscapeStatus::found ? found : best)++;
      lowered += e.floor < kFloor;
      // The floor is kFloor, or floor_slack below it when nothing stays above kFloor.
      if ((!escape_ok(d, s, e, lim) || !(e.floor == kFloor || e.floor == kFloor - p.floor_slack)) && ++bad <= 3)
        std::printf("  case %d failed\n", i);
    }
    const long allocs = act::test::allocations() - a0;
    std::printf("random: %d found, %d best effort (%d of these escapes with the floor %.1f m lower), %d none feasible, %d bad, %ld allocations\n",
                found, best, lowered, p.floor_slack, none, bad, allocs);
    std::printf("deferred vs sequential search: %d identical, %d different but as good, %d worse (ran again after a "
                "failed last winner %d times, the sequential one decided %d)\n",
                same, as_good, worse, retried, fallbacks);
    std::printf("emergency stage x1.5: %d answers at x1.5, %d brought from inside r_s (or none) to >= r_s, %d bad\n",
                staged, rescued, em_bad);
    ACT_CHECK(bad == 0);
    ACT_CHECK(em_bad == 0);
    ACT_CHECK(rescued > 0);
    ACT_CHECK(worse == 0);
    ACT_CHECK(same >= n * 95 / 100);
    ACT_CHECK(allocs == 0);
    ACT_CHECK(found > n / 2);     // most situations have a way out
    ACT_CHECK(none < n / 20);     // and almost all have some certified segment
  }
  // The deferred search's tables (forecast.hpp, RestResponses / RestStart) against the exact
  // Horner sums of the same segments: random moving starts, one or two subjects, candidates at
  // the limits (the escape's lengths) in random directions. The forecast distances and the
  // floor's Bernstein coefficients stay far inside the margin the search decides with
  // (RestStart::error), and the dynamics witnesses agree with sampled_violation and
  // dense_violation of the exact segment.
  {
    std::mt19937 rng(515);
    std::uniform_real_distribution<double> u(-1, 1);
    constexpr int K = pl::detail::RestResponses<double>::K;
    const double kT[] = {0.6, 0.9, 1.3, 1.6, 2.0, 2.5, 3.0};
    std::array<pl::detail::RestResponses<double>, 7> R;
    std::array<double, K> t{};
    for (int k = 0; k <= p.samples; ++k) t[k] = p.horizon * k / p.samples;
    for (int i = 0; i < 7; ++i) R[i].set(kT[i], t, p.samples);
    double worst = 0, worst_bern = 0;  // largest gap / margin
    long witness_differ = 0, sampled_over = 0, dense_over = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
      pl::DroneState<double> d;
      d.position = Vec3(10 * u(rng), 10 * u(rng), 1.5 + 1.2 * u(rng));
      d.velocity = Vec3(u(rng), u(rng), u(rng)).normalized() * (0.9 * lim.max_speed * std::abs(u(rng)));
      d.acceleration = Vec3(u(rng), u(rng), u(rng)).normalized() * (0.8 * lim.max_acceleration * std::abs(u(rng)));
      d.jerk = Vec3(u(rng), u(rng), u(rng)) * 3;
      pl::SubjectSet<double, 2> subjects;
      for (int j = 0; j < 1 + i % 2; ++j) {
        pl::SubjectPrediction<double> s;
        s.position = d.position + Vec3(6 * u(rng), 6 * u(rng), 0);
        s.position.z() = 1.0;
        s.velocity = Vec3(u(rng), u(rng), 0).normalized() * (5 * std::abs(u(rng)));
        s.acceleration = Vec3(u(rng), u(rng), 0);
        subjects.push(s);
      }
      pl::detail::ForecastGrid<double> grid;
      grid.set(subjects, p.horizon, p.samples);
      const double Tm = 3.0, Lm = std::min(lim.max_acceleration * Tm * Tm / 7.513, lim.max_speed * Tm / 2.1875) +
                                     d.velocity.norm() * Tm * 0.5;
      const double eps = pl::detail::RestStart<double, 2>::error(d, subjects, p.horizon, Lm, Tm);
      for (int ti = 0; ti < 7; ++ti) {
        pl::detail::RestStart<double, 2> rest;
        rest.set(R[ti], d, grid);
        const double T = kT[ti];
        const auto z0 = act::planning::to_bernstein<double, 7>(pl::MinSnapFamily<double>(d, d.position, 0.0).at(T).axis(2));
        const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
        const double L = (i % 3 == 0 ? 0.6 : 1.0) *
                         (std::min(lim.max_acceleration * T * T / 7.513, lim.max_speed * T / 2.1875) +
                          std::max(0.0, d.velocity.dot(dir)) * T * 0.5);
        const Vec3 disp = (d.position + L * dir) - d.position;
        const pl::MinSnapSegment<double> seg = pl::MinSnapFamily<double>(d, d.position + L * dir, 0.0).at(T);
        const Vec3 end = pl::detail::end_point(seg);
        std::array<double, K> d2;
        rest.all2(R[ti], disp, d2);
        for (int k = 0; k <= p.samples; ++k) {
          const double exact = std::sqrt(pl::detail::grid_sample2(seg, end, grid, k));
          worst = std::max({worst, std::abs(std::sqrt(d2[k]) - exact) / eps,
                            std::abs(std::sqrt(rest.sample2(R[ti], disp, k)) - exact) / eps});
        }
        const auto zb = act::planning::to_bernstein<double, 7>(seg.axis(2));
        for (int b = 0; b <= 7; ++b) worst_bern = std::max(worst_bern, std::abs(z0[b] + (b >= 4 ? disp.z() : 0.0) - zb[b]) / eps);
        const bool s_exact = !pl::sampled_violation(seg, lim).ok(), d_exact = pl::detail::dense_violation(seg, lim);
        witness_differ += (rest.witness(R[ti], disp, lim, false) != s_exact) + (rest.witness(R[ti], disp, lim, true) != d_exact);
        sampled_over += s_exact;
        dense_over += d_exact;
        ++n;
      }
    }
    std::printf("tables vs exact sums, %ld candidates: largest forecast gap %.2e of the margin, Bernstein %.2e; witnesses "
                "(sampled %ld, dense %ld over the limits) differ in %ld\n",
                n, worst, worst_bern, sampled_over, dense_over, witness_differ);
    ACT_CHECK(worst < 1e-3);       // the margin is more than 1000x the gap
    ACT_CHECK(worst_bern < 1e-3);
    ACT_CHECK(sampled_over > n / 20 && dense_over > sampled_over);  // the cases include both sides of the limits
    ACT_CHECK(witness_differ == 0);
  }
  // MinSnapFamily::retarget (the escape search's per-candidate family) gives the same
  // coefficients as a new family, bit for bit: rest and natural ends, targets on the start's
  // axes (zero moves), yaw across +-pi.
  {
    pl::testing::RandomCases cases(77);
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<double> u(-5, 5);
    long differ = 0;
    for (int i = 0; i < 2000; ++i) {
      const pl::ReplanInput<double> in = cases.next();
      const pl::EndCondition end = i % 3 == 0 ? pl::EndCondition::natural : pl::EndCondition::rest;
      pl::MinSnapFamily<double> fam(in.start, in.start.position, in.start.yaw, end);
      for (int j = 0; j < 5; ++j) {
        Vec3 target = in.start.position + Vec3(u(rng), u(rng), u(rng));
        if (j == 1) target.z() = in.start.position.z();
        if (j == 2) target = in.start.position;
        const double yaw = j == 3 ? in.start.yaw : u(rng);
        fam.retarget(in.start, target, yaw);
        const pl::MinSnapFamily<double> fresh(in.start, target, yaw, end);
        for (int a = 0; a < 4; ++a)
          differ += std::memcmp(fam.cubics_in_T(a).data(), fresh.cubics_in_T(a).data(), sizeof(double) * 32) != 0;
        differ += fam.end_yaw() != fresh.end_yaw();
      }
    }
    ACT_CHECK(differ == 0);
  }
  return act::test::finish();
}
