// One full cinematographer update (refine + predict + viewpoint + re-plan with certified
// checks), the paper's Table I stages that add up to 39.68 + 20.51 + 12.67 = 72.86 ms per
// frame on a Jetson TX2; target here < 10 us median on one core. And one 10 s clip
// simulated end to end without video (ACT and Active Track), target < 0.2 s.
//
// Input: the CMU walk 120_11 (10.4 s) at 25 Hz from ACT_MOCAP_DIR, replayed in a loop with
// the drone flying each returned segment for one frame (the simulator's ideal tracking), so
// every call sees a realistic start state; at each loop the drone and the loop are reset
// (untimed), as a new flight: the subject does not teleport onto the drone. Without
// ACT_MOCAP_DIR a constructed walking T-pose is used (and said so). BM_CinematographerRunner
// replays the run 35_17 the same way: the runner comes at the drone, most frames run the
// look-ahead escape search (the worst case of the loop). Per-call latencies with steady_clock: median_ns / p99_ns
// counters. Run pinned: taskset -c 1 build/bench/cinematographer/bench_cinematographer
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/cinematographer/group.hpp>
#include <act/sim/systems.hpp>
#include <act/viewpoint/metrics.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

act::SkeletonSequence<double> constructed_walk() {
  act::SkeletonSequence<double> q;
  q.frame_rate_hz = 25;
  for (int k = 0; k < 260; ++k) {
    const double t = k / 25.0;
    act::SkeletonFrame<double> f;
    for (int j = 0; j < act::kJointCount; ++j)
      f.set(static_cast<act::Joint>(j), Eigen::Vector3d(0.8 * t + (j >= 5 ? 0.3 * std::sin(6 * t + j) : 0.0),
                                                        0.1 * (j % 4) - 0.15, 0.13 * (13 - j)));
    q.push_back(t, f);
  }
  return q;
}

act::SkeletonSequence<double> load_or_constructed(const char* name) {
  const char* dir = std::getenv("ACT_MOCAP_DIR");
  if (dir != nullptr && std::filesystem::exists(std::filesystem::path(dir) / name))
    return act::mocap::resample(act::mocap::load_clip(std::filesystem::path(dir) / name), 25.0);
  std::fprintf(stderr, "bench_cinematographer: ACT_MOCAP_DIR not set, using a constructed walk for %s\n", name);
  return constructed_walk();
}

const act::SkeletonSequence<double>& clip() {
  static const act::SkeletonSequence<double> s = load_or_constructed("120_11.amc");
  return s;
}
const act::SkeletonSequence<double>& runner_clip() {
  static const act::SkeletonSequence<double> s = load_or_constructed("35_17.amc");
  return s;
}

std::map<std::string, double>& medians() {  // benchmark name -> median ns, for the ratios printed at the end
  static std::map<std::string, double> m;
  return m;
}

void report(benchmark::State& st, std::vector<double>& ns) {
  std::sort(ns.begin(), ns.end());
  st.counters["median_ns"] = ns[ns.size() / 2];
  st.counters["p99_ns"] = ns[std::min(ns.size() - 1, ns.size() * 99 / 100)];
  st.counters["max_ns"] = ns.back();
}

template <typename Step, typename Restart>
void drive(benchmark::State& st, const act::SkeletonSequence<double>& c, Step&& step, Restart&& restart) {
  std::vector<double> ns;
  ns.reserve(1 << 20);
  std::size_t k = 0;
  double t_offset = 0;
  for (auto _ : st) {
    if (k == c.size()) {  // loop the clip as a new flight: times keep increasing
      st.PauseTiming();
      restart();
      st.ResumeTiming();
      k = 0;
      t_offset += c.duration() + 1.0 / 25.0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    step(t_offset + c.times[k], c.frames[k]);
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    ++k;
  }
  report(st, ns);
}
template <typename Step>
void drive(benchmark::State& st, Step&& step) {
  drive(st, clip(), step, [] {});
}

act::planning::DroneState<double> start_state(const act::SkeletonSequence<double>& c = clip()) {
  double pitch = 0;
  return act::sim::initial_state(c.frames[0], {}, pitch);
}

// The full ACT update.
void full_update(benchmark::State& st, const act::SkeletonSequence<double>& c) {
  act::cinematographer::Cinematographer<double> cine;
  act::cinematographer::CinematographerOutput<double> out;
  auto drone = start_state(c);
  long escapes = 0, frames = 0;
  drive(
      st, c,
      [&](double t, const act::SkeletonFrame<double>& f) {
        cine.update(t, f, drone, out);
        benchmark::DoNotOptimize(out.gimbal_pitch);
        if (out.has_segment()) drone = out.segment.state(1.0 / 25.0);
        escapes += out.escape_status != act::planning::EscapeStatus::invalid_input;  // a search ran
        ++frames;
      },
      [&] {
        cine.reset();
        drone = start_state(c);
      });
  st.counters["searched"] = frames ? double(escapes) / double(frames) : 0.0;
}
void BM_CinematographerUpdate(benchmark::State& st) { full_update(st, clip()); }
void BM_CinematographerRunner(benchmark::State& st) { full_update(st, runner_clip()); }
BENCHMARK(BM_CinematographerUpdate)->MinTime(2.0);
BENCHMARK(BM_CinematographerRunner)->MinTime(1.0);

// Its stages alone, on the same data (the ratio to the full update shows the loop's overhead).
void BM_StageRefinePredict(benchmark::State& st) {
  act::refinement::PolynomialRefiner<double> r;
  act::SkeletonFrame<double> refined, pred;
  drive(st, [&](double t, const act::SkeletonFrame<double>& f) {
    r.update(t, f, refined);
    r.predict(t + 0.04, pred);
    benchmark::DoNotOptimize(pred.positions.data());
  });
}
BENCHMARK(BM_StageRefinePredict)->MinTime(1.0);

void BM_StageViewpoint(benchmark::State& st) {
  act::viewpoint::ViewpointSelector<double> sel;
  const auto drone = start_state();
  drive(st, [&](double t, const act::SkeletonFrame<double>& f) {
    auto vp = sel.update(f, t, {drone.position, drone.yaw});
    benchmark::DoNotOptimize(vp.position.data());
  });
}
BENCHMARK(BM_StageViewpoint)->MinTime(1.0);

// The Active Track baseline's update (tracker-only: no refinement, no PCA).
void BM_ActiveTrackUpdate(benchmark::State& st) {
  act::cinematographer::ActiveTrack<double> at;
  act::cinematographer::ActiveTrackOutput<double> out;
  auto drone = start_state();
  at.reset(drone, clip().frames[0], 0.0);
  drive(
      st, clip(),
      [&](double t, const act::SkeletonFrame<double>& f) {
        at.update(t, f, drone, out);
        benchmark::DoNotOptimize(out.gimbal_pitch);
        if (out.has_segment()) drone = out.segment.state(1.0 / 25.0);
      },
      [&] {
        drone = start_state();
        at.reset(drone, clip().frames[0], 0.0);
      });
}
BENCHMARK(BM_ActiveTrackUpdate)->MinTime(1.0);

bool axis_of(const act::SkeletonFrame<double>& f, Eigen::Vector3d& a) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  a = d.best_view_axis();
  return true;
}

// A whole 10 s clip through the simulator (both systems, metrics, 10 path samples per
// frame), as act_sim runs it without --video. Time per clip and system.
void BM_SimulateClip(benchmark::State& st) {
  const act::sim::ClipReplay replay(clip());
  act::sim::SimParams sp;
  sp.best_view_axis = &axis_of;
  act::sim::PerfectPerception perfect;
  const bool act_system = st.range(0) == 0;
  for (auto _ : st) {
    if (act_system) {
      act::sim::ActSystem<> s;
      auto r = act::sim::simulate<act::sim::Segment>(replay, s, perfect, sp, "120_11", "act");
      benchmark::DoNotOptimize(r.summary.frames);
    } else {
      act::sim::ActiveTrackSystem s;
      s.set_first_pose(replay.frame(0));
      auto r = act::sim::simulate<act::sim::Segment>(replay, s, perfect, sp, "120_11", "activetrack");
      benchmark::DoNotOptimize(r.summary.frames);
    }
  }
  st.counters["clip_s"] = replay.duration();
  st.SetLabel(act_system ? "act" : "activetrack");
}
BENCHMARK(BM_SimulateClip)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Issue 14: the salsa couple (60_01 lead + 61_01 follow, same take) at 25 Hz. One update of
// the single-subject loop on the lead (the partner unknown), of the group loop filming both
// (two refiners, the group view, two spheres) and of the group loop aimed at the lead with
// the partner an obstacle; the ratios to the single update are printed at the end (same run).
// Without ACT_MOCAP_DIR the constructed walk and a copy 1 m beside it.
struct Pair {
  act::SkeletonSequence<double> a, b;
};
const Pair& salsa() {
  static const Pair p = [] {
    Pair q;
    q.a = load_or_constructed("60_01.amc");
    q.b = load_or_constructed("61_01.amc");
    if (q.b.size() < q.a.size() || !std::getenv("ACT_MOCAP_DIR")) {
      q.b = q.a;
      for (auto& f : q.b.frames)
        for (int j = 0; j < act::kJointCount; ++j) f.positions(1, j) += 1.0;
    }
    return q;
  }();
  return p;
}

template <typename Step, typename Restart>
void drive_pair(benchmark::State& st, const char* key, Step&& step, Restart&& restart) {
  const Pair& c = salsa();
  std::vector<double> ns;
  ns.reserve(1 << 20);
  std::size_t k = 0;
  double t_offset = 0;
  for (auto _ : st) {
    if (k == c.a.size()) {
      st.PauseTiming();
      restart();
      st.ResumeTiming();
      k = 0;
      t_offset += c.a.duration() + 1.0 / 25.0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    step(t_offset + c.a.times[k], k);
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    ++k;
  }
  report(st, ns);
  medians()[key] = st.counters["median_ns"];
}

void BM_SalsaSingle(benchmark::State& st) {
  act::cinematographer::Cinematographer<double> cine;
  act::cinematographer::CinematographerOutput<double> out;
  auto drone = start_state(salsa().a);
  drive_pair(
      st, "single",
      [&](double t, std::size_t k) {
        cine.update(t, salsa().a.frames[k], drone, out);
        benchmark::DoNotOptimize(out.gimbal_pitch);
        if (out.has_segment()) drone = out.segment.state(1.0 / 25.0);
      },
      [&] {
        cine.reset();
        drone = start_state(salsa().a);
      });
}
void group_update(benchmark::State& st, act::cinematographer::GroupMode mode) {
  using G = act::cinematographer::GroupCinematographer<double, 4>;
  G::Params p;
  p.mode = mode;
  G cine(p);
  G::Input in;
  in.count = 2;
  G::Output out;
  auto drone = start_state(salsa().a);
  drive_pair(
      st, mode == act::cinematographer::GroupMode::group ? "group" : "target",
      [&](double t, std::size_t k) {
        in.measured[0] = salsa().a.frames[k];
        in.measured[1] = salsa().b.frames[k];
        cine.update(t, in, drone, out);
        benchmark::DoNotOptimize(out.loop.gimbal_pitch);
        if (out.has_segment()) drone = out.loop.segment.state(1.0 / 25.0);
      },
      [&] {
        cine.reset();
        drone = start_state(salsa().a);
      });
}
void BM_SalsaGroup(benchmark::State& st) { group_update(st, act::cinematographer::GroupMode::group); }
void BM_SalsaTarget(benchmark::State& st) { group_update(st, act::cinematographer::GroupMode::target); }
BENCHMARK(BM_SalsaSingle)->MinTime(1.0);
BENCHMARK(BM_SalsaGroup)->MinTime(1.0);
BENCHMARK(BM_SalsaTarget)->MinTime(1.0);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& m = medians();
  const auto single = m.find("single");
  if (single != m.end())
    for (const char* n : {"group", "target"}) {
      const auto it = m.find(n);
      if (it != m.end())
        std::printf("salsa, median per update: two subjects (%s mode) / one subject = %.2f (%.0f ns / %.0f ns)\n", n,
                    it->second / single->second, it->second, single->second);
    }
  return 0;
}
