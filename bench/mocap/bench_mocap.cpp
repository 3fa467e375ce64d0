// Load time of the largest clips (135_06.amc with 135.asf, 3261 frames; 60_01_scaled.bvh,
// 2242 frames), with two baselines measured in the same run: reading the file bytes
// (the I/O floor) and a typical iostream tokenizer (>> std::string, std::stod) over
// the same file. Median and p99 over repetitions (docs/skeleton.md has the figures).
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path clip_dir() {
  const char* e = std::getenv("ACT_MOCAP_DIR");
  return fs::path(e != nullptr && *e != '\0' ? e : ACT_MOCAP_DIR_DEFAULT);
}

bool have(benchmark::State& state, const fs::path& p) {
  if (fs::exists(p)) return true;
  state.SkipWithError(("clip not found: " + p.string() + " (set ACT_MOCAP_DIR)").c_str());
  return false;
}

void BM_load_amc_135_06(benchmark::State& state) {
  const fs::path p = clip_dir() / "135_06.amc";
  if (!have(state, p)) return;
  for (auto _ : state) benchmark::DoNotOptimize(act::mocap::load_clip(p));
}

void BM_load_bvh_60_01_scaled(benchmark::State& state) {
  const fs::path p = clip_dir() / "60_01_scaled.bvh";
  if (!have(state, p)) return;
  for (auto _ : state) benchmark::DoNotOptimize(act::mocap::load_clip(p));
}

template <int Which>
void BM_baseline_read_bytes(benchmark::State& state) {
  const fs::path p = clip_dir() / (Which == 0 ? "135_06.amc" : "60_01_scaled.bvh");
  if (!have(state, p)) return;
  for (auto _ : state) benchmark::DoNotOptimize(act::mocap::read_text_file(p));
}

template <int Which>
void BM_baseline_iostream_tokens(benchmark::State& state) {
  const fs::path p = clip_dir() / (Which == 0 ? "135_06.amc" : "60_01_scaled.bvh");
  if (!have(state, p)) return;
  for (auto _ : state) {
    std::ifstream in(p);
    std::string tok;
    double sum = 0;
    while (in >> tok) {
      if ((tok[0] >= '0' && tok[0] <= '9') || tok[0] == '-' || tok[0] == '.') sum += std::stod(tok);
    }
    benchmark::DoNotOptimize(sum);
  }
}

void BM_resample_135_06_to_30hz(benchmark::State& state) {
  const fs::path p = clip_dir() / "135_06.amc";
  if (!have(state, p)) return;
  const auto seq = act::mocap::load_clip(p);
  for (auto _ : state) benchmark::DoNotOptimize(act::mocap::resample(seq, 30.0));
}

double p99(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[std::min(s.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(s.size() - 1) + 0.5))];
}

void configure(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(60)->ComputeStatistics("p99", p99)->ReportAggregatesOnly(true);
}

}  // namespace

BENCHMARK(BM_load_amc_135_06)->Apply(configure);
BENCHMARK(BM_baseline_read_bytes<0>)->Apply(configure);
BENCHMARK(BM_baseline_iostream_tokens<0>)->Apply(configure);
BENCHMARK(BM_load_bvh_60_01_scaled)->Apply(configure);
BENCHMARK(BM_baseline_read_bytes<1>)->Apply(configure);
BENCHMARK(BM_baseline_iostream_tokens<1>)->Apply(configure);
BENCHMARK(BM_resample_135_06_to_30hz)->Apply(configure);

BENCHMARK_MAIN();
