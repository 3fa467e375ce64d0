// Planning benchmarks: the closed-form segment, the paper's KKT form, and one full re-plan
// with certified feasibility and safety checks (paper policy, with fallbacks, minimal-time
// mode), all on the same seeded random cases as the property test; the minimal-time search
// alone, the sweep (MinimalTimeSearch) against the branch and bound it replaced
// (detail::BranchAndBoundSearch), on the same cases; and the escape search on the frames
// where the cinematographer ran it on recorded runs (CMU runner clips, ACT_MOCAP_DIR).
// Each benchmark times every call individually (p99 = the 99th percentile of those
// per-call times, nearest rank, over all calls of the best repetition) and reports the
// median and p99 per call; the summary printed at the end gives ratios against the paper
// policy's re-plan and the KKT solve measured in the same run, and the clock's own cost
// (an empty call, "timer overhead", included in every latency).
// Per-call clock: steady_clock (wall; a preempted call shows up in p99 on a loaded machine),
// or with ACT_BENCH_CLOCK=cpu the thread's CPU time (excludes preemption, costs more per read).
//   build/bench/planning/bench_planning --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//   ACT_BENCH_CLOCK=cpu build/bench/planning/bench_planning ...
#include <benchmark/benchmark.h>

#include <act/cinematographer/cinematographer.hpp>
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/planning.hpp>
#include <act/sim/systems.hpp>

#include "escape_reference.hpp"
#include "planning_cases.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

using namespace act::planning;

namespace {

const std::vector<ReplanInput<double>>& cases() { return act::bench::planning_cases(); }

struct Stats { double median_ns = 0, p99_ns = 0; };
std::map<std::string, Stats>& summary() {
  static std::map<std::string, Stats> s;
  return s;
}

bool cpu_clock() {
  static const bool cpu = [] {
    const char* e = std::getenv("ACT_BENCH_CLOCK");
    return e != nullptr && std::strcmp(e, "cpu") == 0;
  }();
  return cpu;
}
inline double now_ns() {
  if (cpu_clock()) {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e9 * double(ts.tv_sec) + double(ts.tv_nsec);
  }
  return double(std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::steady_clock::now().time_since_epoch()).count());
}

// Runs f(case) per iteration over `c` (cycled), records per-call latency, publishes median /
// p99 / max counters.
template <typename C, typename F>
void timed_over(benchmark::State& state, const char* name, const std::vector<C>& c, F&& f) {
  std::vector<double> lat;
  lat.reserve(1 << 20);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& in = c[i++ % c.size()];
    const double t0 = now_ns();
    f(in);
    const double t1 = now_ns();
    if (lat.size() < lat.capacity()) lat.push_back(t1 - t0);
  }
  std::sort(lat.begin(), lat.end());
  Stats s;
  if (!lat.empty()) {
    s.median_ns = lat[lat.size() / 2];
    s.p99_ns = lat[std::min(lat.size() - 1, lat.size() * 99 / 100)];
  }
  state.counters["median_ns"] = s.median_ns;
  state.counters["p99_ns"] = s.p99_ns;
  state.counters["max_ns"] = lat.empty() ? 0.0 : lat.back();
  Stats& keep = summary()[name];
  if (keep.median_ns == 0 || s.median_ns < keep.median_ns) keep = s;  // best repetition
}

template <typename F>
void timed(benchmark::State& state, const char* name, F&& f) {
  timed_over(state, name, cases(), f);
}

void BM_TimerOverhead(benchmark::State& state) {
  timed(state, "timer overhead (empty call)", [](const ReplanInput<double>& in) { benchmark::DoNotOptimize(&in); });
}
BENCHMARK(BM_TimerOverhead);

void BM_ClosedForm(benchmark::State& state) {
  timed(state, "closed-form segment", [](const ReplanInput<double>& in) {
    const MinSnapSegment<double> seg = solve_min_snap(in.start, in.target_position, in.target_yaw, 3.0);
    benchmark::DoNotOptimize(seg);
  });
}
BENCHMARK(BM_ClosedForm);

void BM_KKT(benchmark::State& state) {
  KKTProblem<double> pb;
  pb.waypoints.resize(1);
  pb.durations = {3.0};
  timed(state, "KKT segment (paper form)", [&](const ReplanInput<double>& in) {
    pb.start = in.start;
    pb.waypoints[0] << in.target_position, in.start.yaw + act::frames::wrap_angle(in.target_yaw - in.start.yaw);
    const KKTSolution<double> s = solve_min_snap_kkt(pb);
    benchmark::DoNotOptimize(s.coefficients.data());
  });
}
BENCHMARK(BM_KKT);

void BM_CheckDynamics(benchmark::State& state) {
  timed(state, "certified dynamics check", [](const ReplanInput<double>& in) {
    const MinSnapSegment<double> seg = solve_min_snap(in.start, in.target_position, in.target_yaw, 3.0);
    benchmark::DoNotOptimize(check_dynamics(seg, DynamicLimits<double>{}));
  });
}
BENCHMARK(BM_CheckDynamics);

void replan(benchmark::State& state, const char* name, TimingPolicy timing, Fallback fallback) {
  ReplanParams<double> p;
  p.timing = timing;
  p.fallback = fallback;
  const Replanner<double> planner(p);
  ReplanOutput<double> out;
  long ok = 0, n = 0;
  timed(state, name, [&](const ReplanInput<double>& in) {
    ok += has_segment(planner.update(in, out));
    ++n;
  });
  state.counters["success"] = n ? double(ok) / double(n) : 0.0;
}
void BM_ReplanPaper(benchmark::State& s) { replan(s, "re-plan: paper policy", TimingPolicy::paper_stretch, Fallback::none); }
void BM_ReplanPaperFallbacks(benchmark::State& s) {
  replan(s, "re-plan: paper + natural/brake fallbacks", TimingPolicy::paper_stretch, Fallback::natural_then_brake);
}
void BM_ReplanMinimalTime(benchmark::State& s) {
  replan(s, "re-plan: minimal-time mode", TimingPolicy::minimal_time, Fallback::none);
}
void BM_ReplanMinimalTimeBrake(benchmark::State& s) {
  replan(s, "re-plan: minimal-time + brake fallback", TimingPolicy::minimal_time, Fallback::brake);
}
// The look-ahead (safety_guard.hpp): the forecast every frame pays, and the escape search an
// unsafe frame pays (fixed candidates, certified), on the same cases' start states and subjects.
void BM_GuardForecast(benchmark::State& state) {
  timed(state, "look-ahead forecast (every frame)", [](const ReplanInput<double>& in) {
    const MinSnapSegment<double> seg = solve_min_snap(in.start, in.target_position, in.target_yaw, 3.0);
    benchmark::DoNotOptimize(predicted_clearance(seg, 0.0, in.subject, 2.0));
  });
}
void BM_EscapePlan(benchmark::State& state) {
  const EscapePlanner<double> planner;
  EscapeOutput<double> out;
  long found = 0, n = 0;
  timed(state, "escape search (unsafe frame)", [&](const ReplanInput<double>& in) {
    found += planner.plan(in.start, in.subject, 2.5, out) == EscapeStatus::found;
    ++n;
  });
  state.counters["found"] = n ? double(found) / double(n) : 0.0;
}
// The same with the search as it was before the issue 15 speed work (escape_reference.hpp).
void BM_EscapePlanReference(benchmark::State& state) {
  const ReferenceEscapePlanner<double> planner;
  EscapeOutput<double> out;
  long found = 0, n = 0;
  timed(state, "escape search, before (unsafe frame)", [&](const ReplanInput<double>& in) {
    found += planner.plan(in.start, SubjectSet<double, 1>(in.subject), 2.5, out) == EscapeStatus::found;
    ++n;
  });
  state.counters["found"] = n ? double(found) / double(n) : 0.0;
}
BENCHMARK(BM_GuardForecast);
BENCHMARK(BM_EscapePlan);
BENCHMARK(BM_EscapePlanReference);
BENCHMARK(BM_ReplanPaper);
BENCHMARK(BM_ReplanPaperFallbacks);
BENCHMARK(BM_ReplanMinimalTime);
BENCHMARK(BM_ReplanMinimalTimeBrake);

// The minimal-time search alone (family, search object and run, as Replanner::search does),
// on the cases the Replanner actually searches (start inside the limits and outside the
// sphere): the sweep, and the branch and bound it replaced, on the same cases in the same run.
struct SearchCase {
  ReplanInput<double> in;
  MinimalTimeParams<double> options;
};
const std::vector<SearchCase>& search_cases() {
  static const std::vector<SearchCase> v = [] {
    ReplanParams<double> p;
    p.timing = TimingPolicy::minimal_time;
    const Replanner<double> planner(p);
    std::vector<SearchCase> out;
    for (const ReplanInput<double>& in : cases()) {
      if (start_violation(in.start, p.limits) != Violation::none) continue;
      if ((in.start.position - in.subject.position).norm() < p.safety_radius) continue;
      out.push_back({in, planner.search_params(in, planner.initial_duration(in), true)});
    }
    return out;
  }();
  return v;
}
template <typename Search>
void search(benchmark::State& state, const char* name) {
  const DynamicLimits<double> lim;
  long found = 0, n = 0;
  timed_over(state, name, search_cases(), [&](const SearchCase& c) {
    const MinSnapFamily<double> fam(c.in.start, c.in.target_position, c.in.target_yaw);
    const Search s(fam, lim, &c.in.subject, 2.0);
    found += s.run(c.options).found;
    ++n;
  });
  state.counters["found"] = n ? double(found) / double(n) : 0.0;
}
void BM_MinimalTimeSweep(benchmark::State& s) { search<MinimalTimeSearch<double>>(s, "minimal-T search: sweep (new)"); }
void BM_MinimalTimeBranchAndBound(benchmark::State& s) {
  search<detail::BranchAndBoundSearch<double>>(s, "minimal-T search: branch and bound (old)");
}
BENCHMARK(BM_MinimalTimeSweep);
BENCHMARK(BM_MinimalTimeBranchAndBound);

// The escape search on recorded frames: the cinematographer (default, paper mode) films the
// CMU runs, the drone flying each returned segment for one frame (the simulator's ideal
// tracking); every frame where its look-ahead searched an escape is recorded (start state,
// subject prediction, clearance wanted) and replayed here, worst case of the loop.
struct EscapeCase {
  DroneState<double> start;
  SubjectPrediction<double> subject;
  double wanted = 0;
};
const EscapeParams<double>& escape_parameters_of_the_loop() {
  static const EscapeParams<double> e = act::cinematographer::Cinematographer<double>().safety_guard().params();
  return e;
}
const std::vector<EscapeCase>& runner_frames() {
  static const std::vector<EscapeCase> v = [] {
    std::vector<EscapeCase> out;
    const char* dir = std::getenv("ACT_MOCAP_DIR");
    if (dir == nullptr) {
      std::fprintf(stderr, "bench_planning: ACT_MOCAP_DIR not set: no runner frames\n");
      return out;
    }
    for (const char* name : {"35_17.amc", "35_18.amc", "09_01.amc", "09_06.amc", "02_03.amc"}) {
      const std::filesystem::path path = std::filesystem::path(dir) / name;
      if (!std::filesystem::exists(path)) continue;
      const auto clip = act::mocap::resample(act::mocap::load_clip(path), 25.0);
      act::cinematographer::Cinematographer<double> cine;
      act::cinematographer::CinematographerOutput<double> o;
      double pitch = 0;
      DroneState<double> drone = act::sim::initial_state(clip.frames[0], {}, pitch);
      const double wanted = cine.params().planning.safety_radius + cine.params().escape.margin;
      for (std::size_t k = 0; k < clip.size(); ++k) {
        cine.update(clip.times[k], clip.frames[k], drone, o);
        if (o.escape_status != EscapeStatus::invalid_input) {  // a search ran
          EscapeCase c;
          c.start = drone;
          c.wanted = wanted;
          if (cine.safety_guard().predict(o.start_time, c.subject)) out.push_back(c);
        }
        if (o.has_segment()) drone = o.segment.state(1.0 / 25.0);
      }
    }
    std::fprintf(stderr, "bench_planning: %zu recorded escape searches on CMU runs\n", out.size());
    return out;
  }();
  return v;
}
void BM_EscapeRunnerFrames(benchmark::State& state) {
  const auto& frames = runner_frames();
  if (frames.empty()) {
    state.SkipWithError("no recorded runner frames (ACT_MOCAP_DIR)");
    return;
  }
  const EscapePlanner<double> planner(escape_parameters_of_the_loop());
  EscapeOutput<double> out;
  long found = 0, n = 0;
  timed_over(state, "escape search (recorded runner frames)", frames, [&](const EscapeCase& c) {
    found += planner.plan(c.start, c.subject, c.wanted, out) == EscapeStatus::found;
    ++n;
  });
  state.counters["found"] = n ? double(found) / double(n) : 0.0;
  state.counters["frames"] = double(frames.size());
}
BENCHMARK(BM_EscapeRunnerFrames);
// The same frames with the emergency stage act_onboard runs (--escape-emergency-scale 1.5): when
// the escape within the filming limits leaves the forecast inside r_s, a second search at 1.5x.
void BM_EscapeRunnerFramesEmergency(benchmark::State& state) {
  const auto& frames = runner_frames();
  if (frames.empty()) {
    state.SkipWithError("no recorded runner frames (ACT_MOCAP_DIR)");
    return;
  }
  EscapeParams<double> e = escape_parameters_of_the_loop();
  e.emergency_limit_scale = 1.5;
  const EscapePlanner<double> planner(e);
  EscapeOutput<double> out;
  long faster = 0, n = 0;
  timed_over(state, "escape search + emergency stage x1.5 (recorded runner frames)", frames, [&](const EscapeCase& c) {
    planner.plan(c.start, c.subject, c.wanted, out);
    faster += out.limit_scale > 1.0;
    ++n;
  });
  state.counters["faster"] = n ? double(faster) / double(n) : 0.0;
}
BENCHMARK(BM_EscapeRunnerFramesEmergency);
void BM_EscapeRunnerFramesReference(benchmark::State& state) {
  const auto& frames = runner_frames();
  if (frames.empty()) {
    state.SkipWithError("no recorded runner frames (ACT_MOCAP_DIR)");
    return;
  }
  const ReferenceEscapePlanner<double> planner(escape_parameters_of_the_loop());
  EscapeOutput<double> out;
  timed_over(state, "escape search, before (recorded runner frames)", frames, [&](const EscapeCase& c) {
    planner.plan(c.start, SubjectSet<double, 1>(c.subject), c.wanted, out);
  });
}
BENCHMARK(BM_EscapeRunnerFramesReference);

// Old vs new escape answers on every recorded search and every random case: the same segment
// bit for bit, or (reported one by one) better / worse by status, then clearance.
void compare_escapes() {
  const EscapePlanner<double> now_loop(escape_parameters_of_the_loop());
  const ReferenceEscapePlanner<double> old_loop(escape_parameters_of_the_loop());
  const EscapePlanner<double> now_default;
  const ReferenceEscapePlanner<double> old_default;
  auto rank = [](EscapeStatus st) { return st == EscapeStatus::found ? 2 : st == EscapeStatus::best_effort ? 1 : 0; };
  auto same = [](const EscapeOutput<double>& a, const EscapeOutput<double>& b) {
    if (a.status != b.status || a.segment.duration() != b.segment.duration()) return false;
    for (int ax = 0; ax < 4; ++ax)
      if (std::memcmp(a.segment.axis(ax).c.data(), b.segment.axis(ax).c.data(), sizeof(double) * 8) != 0) return false;
    return a.clearance.minimum == b.clearance.minimum && a.clearance.final == b.clearance.final &&
           a.certified_clearance == b.certified_clearance;
  };
  int identical = 0, better = 0, worse = 0, n = 0;
  Vec3<double> c_start = Vec3<double>::Zero();
  auto compare = [&](const char* what, std::size_t i, const EscapeOutput<double>& o, const EscapeOutput<double>& w) {
    ++n;
    if (same(o, w)) {
      ++identical;
      return;
    }
    // As good: a better status; or both found (reach the clearance wanted) with a move no
    // longer (the least disruptive is preferred); or both best effort with a forecast no worse
    // by the ranking (ClearanceForecast::better_than, the old one not better).
    const double lo = (o.target - c_start).norm(), lw = (w.target - c_start).norm();
    const bool up = rank(w.status) > rank(o.status) ||
                    (rank(w.status) == rank(o.status) &&
                     (o.status == EscapeStatus::found ? lw <= lo + 1e-9 : !o.clearance.better_than(w.clearance)));
    (up ? better : worse)++;
    std::printf("  %s %zu: before %s min %.4f final %.4f certified %.4f; now %s min %.4f final %.4f certified %.4f (%s)\n",
                what, i, to_string(o.status).data(), o.clearance.minimum, o.clearance.final, o.certified_clearance,
                to_string(w.status).data(), w.clearance.minimum, w.clearance.final, w.certified_clearance,
                up ? "as good" : "WORSE");
  };
  EscapeOutput<double> o, w;
  const auto& frames = runner_frames();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& c = frames[i];
    old_loop.plan(c.start, SubjectSet<double, 1>(c.subject), c.wanted, o);
    now_loop.plan(c.start, c.subject, c.wanted, w);
    c_start = c.start.position;
    compare("recorded frame", i, o, w);
  }
  const int recorded = n;
  for (std::size_t i = 0; i < cases().size(); ++i) {
    const auto& in = cases()[i];
    old_default.plan(in.start, SubjectSet<double, 1>(in.subject), 2.5, o);
    now_default.plan(in.start, in.subject, 2.5, w);
    c_start = in.start.position;
    compare("random case", i, o, w);
  }
  std::printf("\nescape, before vs now: %d recorded searches + %d random cases: %d identical, %d different but as good, "
              "%d worse\n",
              recorded, n - recorded, identical, better, worse);
  long fb = 0, again = 0, fb_random = 0, again_random = 0;
  for (const auto& c : frames) {
    now_loop.plan(c.start, c.subject, c.wanted, w);
    fb += w.fallbacks;
    again += w.retries > 0;
  }
  for (const auto& in : cases()) {
    now_default.plan(in.start, in.subject, 2.5, w);
    fb_random += w.fallbacks;
    again_random += w.retries > 0;
  }
  std::printf("deferred search: ran again after a last winner failed its certificate in %ld of %zu recorded searches "
              "and %ld of %zu random cases; the sequential search decided %ld and %ld of them\n",
              again, frames.size(), again_random, cases().size(), fb, fb_random);
  // Per-frame cost, best of 9 interleaved runs of each (thread CPU time): robust to the load
  // of a shared machine; the same frames, the same run.
  auto cpu_ns = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e9 * double(ts.tv_sec) + double(ts.tv_nsec);
  };
  auto per_frame = [&](const char* what, auto&& run_old, auto&& run_new, std::size_t n_items) {
    std::vector<double> to(n_items, 1e30), tn(n_items, 1e30);
    for (int r = 0; r < 9; ++r)
      for (std::size_t i = 0; i < n_items; ++i) {
        double t0 = cpu_ns();
        run_old(i);
        double t1 = cpu_ns();
        to[i] = std::min(to[i], t1 - t0);
        t0 = cpu_ns();
        run_new(i);
        t1 = cpu_ns();
        tn[i] = std::min(tn[i], t1 - t0);
      }
    auto q = [](std::vector<double> v, double f) {
      std::sort(v.begin(), v.end());
      return v[std::min(v.size() - 1, static_cast<std::size_t>(double(v.size()) * f))] * 1e-3;
    };
    std::printf("%s, best of 9 per item [us]: before median %.1f p99 %.1f max %.1f; now median %.1f p99 %.1f max %.1f; "
                "ratio now/before median %.2f p99 %.2f max %.2f\n",
                what, q(to, 0.5), q(to, 0.99), q(to, 1.0), q(tn, 0.5), q(tn, 0.99), q(tn, 1.0), q(tn, 0.5) / q(to, 0.5),
                q(tn, 0.99) / q(to, 0.99), q(tn, 1.0) / q(to, 1.0));
    const auto paper = summary().find("re-plan: paper policy");  // measured above, the same run
    if (paper != summary().end() && paper->second.median_ns > 0)
      std::printf("  against the paper policy's re-plan (median %.2f us, p99 %.2f us): now median %.1fx, p99 %.1fx; before "
                  "median %.1fx, p99 %.1fx\n",
                  paper->second.median_ns * 1e-3, paper->second.p99_ns * 1e-3, q(tn, 0.5) * 1e3 / paper->second.median_ns,
                  q(tn, 0.99) * 1e3 / paper->second.p99_ns, q(to, 0.5) * 1e3 / paper->second.median_ns,
                  q(to, 0.99) * 1e3 / paper->second.p99_ns);
  };
  if (!frames.empty())
    per_frame(
        "recorded runner frames", [&](std::size_t i) { old_loop.plan(frames[i].start, SubjectSet<double, 1>(frames[i].subject), frames[i].wanted, o); },
        [&](std::size_t i) { now_loop.plan(frames[i].start, frames[i].subject, frames[i].wanted, w); }, frames.size());
  per_frame(
      "random unsafe frames", [&](std::size_t i) { old_default.plan(cases()[i].start, SubjectSet<double, 1>(cases()[i].subject), 2.5, o); },
      [&](std::size_t i) { now_default.plan(cases()[i].start, cases()[i].subject, 2.5, w); }, std::min<std::size_t>(cases().size(), 1024));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (std::getenv("ACT_BENCH_NO_COMPARE") == nullptr) compare_escapes();
  const auto& s = summary();
  const auto kkt = s.find("KKT segment (paper form)");
  const auto paper = s.find("re-plan: paper policy");
  auto ratio = [&](double v, const std::map<std::string, Stats>::const_iterator& base, bool p99) {
    if (base == s.end()) return 0.0;
    const double b = p99 ? base->second.p99_ns : base->second.median_ns;
    return b > 0 ? v / b : 0.0;
  };
  std::printf("\nclock: %s\n%-42s %12s %12s %14s %14s %14s\n", cpu_clock() ? "thread CPU time" : "steady_clock (wall)",
              "per call (best repetition)", "median [us]", "p99 [us]", "median/paper", "p99/paper", "median/KKT");
  for (const auto& [name, st] : s)
    std::printf("%-42s %12.3f %12.3f %13.3fx %13.3fx %13.4fx\n", name.c_str(), st.median_ns * 1e-3, st.p99_ns * 1e-3,
                ratio(st.median_ns, paper, false), ratio(st.p99_ns, paper, true), ratio(st.median_ns, kkt, false));
  return 0;
}
