// SubjectTracker (issue 14 item 1): one update with two subjects (assignment + two refiner
// updates + two predictions for the planner) against one PolynomialRefiner update + predict,
// the single-subject path, in the same run; the tracker with one subject shows the tracker's
// own overhead. Frames: bench/refinement/refinement_frames.hpp (noisy walk, 3 % limb outliers,
// 1 % missed joints); the second subject is the same walk 1.5 m to the side,
// and the two detections come in alternating order. Per-call latency with steady_clock,
// median / p99 (run pinned: taskset -c 1 ...); the ratios are printed at the end.
#include <act/refinement/subject_tracker.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "refinement_frames.hpp"

namespace {

using Frame = act::bench::RefinementFrame;
constexpr double kDt = act::bench::kRefinementDt;

std::map<std::string, double>& medians() {
  static std::map<std::string, double> m;
  return m;
}

void report(benchmark::State& state, const char* name, std::vector<double>& ns) {
  std::sort(ns.begin(), ns.end());
  const double med = ns[ns.size() / 2];
  state.counters["median_ns"] = med;
  state.counters["p99_ns"] = ns[static_cast<std::size_t>(0.99 * double(ns.size()))];
  auto& keep = medians()[name];
  keep = keep > 0 ? std::min(keep, med) : med;  // best repetition
}

/// Frame k of a replay that keeps walking: each pass over the 20 s set starts where the last
/// ended (x = 1.2 t m), so the loop never teleports the subject.
Frame walking(const std::vector<Frame>& f, std::size_t k) {
  Frame out = f[k % f.size()];
  const double shift = 1.2 * kDt * double(f.size()) * double(k / f.size());
  for (int j = 0; j < act::kJointCount; ++j)
    if (out.valid.test(static_cast<std::size_t>(j))) out.positions(0, j) += shift;
  return out;
}

const std::vector<Frame>& second_subject() {
  static const std::vector<Frame> f = [] {
    const auto& a = act::bench::refinement_frames(1);
    std::vector<Frame> b(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      b[k] = a[k];
      for (int j = 0; j < act::kJointCount; ++j)
        if (b[k].valid.test(static_cast<std::size_t>(j))) b[k].positions(1, j) += 1.5;
    }
    return b;
  }();
  return f;
}

void BM_RefinerOneSubject(benchmark::State& state) {
  const auto& f = act::bench::refinement_frames(1);
  act::refinement::PolynomialRefiner<double> ref;
  std::vector<double> ns;
  ns.reserve(1 << 20);
  Frame refined, next;
  std::size_t k = 0;
  double t = 0;
  for (auto _ : state) {
    const Frame m = walking(f, k);
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = ref.update(t, m, refined);
    ref.predict(t + kDt, next);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(next.positions.data());
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    t += kDt;
    ++k;
  }
  report(state, "refiner, 1 subject", ns);
}
BENCHMARK(BM_RefinerOneSubject);

void run_tracker(benchmark::State& state, int subjects, const char* name) {
  const auto& a = act::bench::refinement_frames(1);
  const auto& b = second_subject();
  act::refinement::SubjectTracker<double, 4> tracker;
  act::refinement::SubjectTracker<double, 4>::Input in;
  std::vector<double> ns;
  ns.reserve(1 << 20);
  Frame next;
  std::size_t k = 0;
  double t = 0;
  long visible = 0, n = 0;
  for (auto _ : state) {
    in.clear();
    const Frame fa = walking(a, k), fb = walking(b, k);
    if (subjects == 2 && (k & 1u)) in.push(fb);
    in.push(fa);
    if (subjects == 2 && !(k & 1u)) in.push(fb);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = tracker.update(t, in);
    for (const auto& s : tracker.subjects())
      if (s.visible() && s.id >= 0) tracker.predict(s.id, t + kDt, next);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(next.positions.data());
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    visible += r.visible;
    ++n;
    t += kDt;
    ++k;
  }
  report(state, name, ns);
  state.counters["visible"] = double(visible) / double(n);
}

void BM_TrackerOneSubject(benchmark::State& state) { run_tracker(state, 1, "tracker, 1 subject"); }
void BM_TrackerTwoSubjects(benchmark::State& state) { run_tracker(state, 2, "tracker, 2 subjects"); }
BENCHMARK(BM_TrackerOneSubject);
BENCHMARK(BM_TrackerTwoSubjects);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& m = medians();
  const auto base = m.find("refiner, 1 subject");
  std::printf("\n%-24s %12s %16s\n", "per update", "median [us]", "/ refiner update");
  for (const auto& [name, med] : m)
    std::printf("%-24s %12.3f %15.2fx\n", name.c_str(), med * 1e-3,
                base != m.end() && base->second > 0 ? med / base->second : 0.0);
  return 0;
}
