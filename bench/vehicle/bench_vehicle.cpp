// Vehicle simulator benchmarks: one physics step of the multicopter (controller + lag +
// dynamics + ground; with and without gusts) and one step of the autopilot emulator (mode
// logic, physics, gimbal, battery, the telemetry due, the outbox drained; hovering with the
// default streams, and in OFFBOARD with 50 Hz telemetry and a 50 Hz set-point stream, with
// and without MAVLink encoding of what it sends). The summary at the end gives each as a
// ratio to the baseline measured in the same run: a bare point-mass Euler step (gravity,
// ground clamp), the least a physics step can cost. Time per step = the loop's steady-clock
// time / steps (best of the repetitions).
//   build/bench/vehicle/bench_vehicle --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <act/mavlink/encoder.hpp>
#include <act/vehicle/autopilot_emulator.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

using namespace act::vehicle;
namespace m = act::mavlink;
using V = Eigen::Vector3d;

namespace {

std::map<std::string, double>& best_ns() {
  static std::map<std::string, double> s;
  return s;
}

template <class F>
void timed(benchmark::State& state, const char* name, F&& f) {
  long n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    f();
    ++n;
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / double(n);
  auto& b = best_ns()[name];
  if (b == 0 || ns < b) b = ns;
}

void BM_Baseline_PointMass(benchmark::State& state) {
  V p(0, 0, -5), v(0.1, 0, 0);
  const V g(0, 0, 9.80665);
  const double dt = 0.002;
  timed(state, "baseline: point-mass Euler step", [&] {
    v += g * dt;
    p += v * dt;
    if (p.z() > 0) {
      p.z() = 0;
      v.z() = -5;  // bounce back up so the loop keeps working
    }
    benchmark::DoNotOptimize(p);
  });
}

void physics(benchmark::State& state, const char* name, double gusts) {
  WindParams<> w;
  w.gust_std = gusts;
  Multicopter<> mc({}, w);
  mc.reset_hovering(V(0, 0, -5), 0);
  long k = 0;
  timed(state, name, [&] {
    const double t = double(k++) * mc.dt();
    Setpoint<> sp;
    sp.position = V(std::sin(0.3 * t), std::cos(0.3 * t), -5);
    sp.velocity = V(0.3 * std::cos(0.3 * t), -0.3 * std::sin(0.3 * t), 0);
    sp.yaw = 0.1 * t;
    benchmark::DoNotOptimize(mc.step(sp, true));
  });
}
void BM_MulticopterStep(benchmark::State& s) { physics(s, "multicopter step", 0); }
void BM_MulticopterStepGusts(benchmark::State& s) { physics(s, "multicopter step, gusts", 1); }

m::CommandLong interval(std::uint32_t id, float us) {
  m::CommandLong c;
  c.target_system = 1;
  c.target_component = 1;
  c.command = m::raw(m::MavCmd::set_message_interval);
  c.param1 = float(id);
  c.param2 = us;
  return c;
}

void autopilot(benchmark::State& state, const char* name, bool offboard, bool encode) {
  AutopilotEmulator ap;
  ap.reset_airborne(V(0, 0, -5), 0);
  m::SetPositionTargetLocalNed sp;
  sp.target_system = 1;
  sp.coordinate_frame = 1;
  sp.type_mask = m::position_target_typemask::acceleration_ignore | m::position_target_typemask::yaw_rate_ignore;
  sp.z = -5;
  m::Encoder enc(1, 1);
  std::array<std::uint8_t, m::max_frame_length> buf{};
  std::size_t bytes = 0;
  auto sink = [&](const OutMessage& msg) {
    if (encode) bytes += std::visit([&](const auto& x) { return enc.encode(x, buf); }, msg);
  };
  if (offboard) {
    for (std::uint32_t id : {m::LocalPositionNed::msg_id, m::Attitude::msg_id, m::PositionTargetLocalNed::msg_id})
      ap.handle(1, 191, interval(id, 20000));
    for (int k = 0; k < 1000; ++k) {
      if (k % 10 == 0) ap.handle(1, 191, sp);
      ap.step();
      ap.drain(sink);
    }
    m::CommandLong c;
    c.target_system = 1;
    c.target_component = 1;
    c.command = m::raw(m::MavCmd::do_set_mode);
    c.param1 = 1;
    c.param2 = 6;
    ap.handle(1, 191, c);
    ap.drain(sink);
  }
  long k = 0;
  timed(state, name, [&] {
    if (offboard && k % 10 == 0) {
      sp.x = float(0.001 * double(k % 10000));
      ap.handle(1, 191, sp);
    }
    ++k;
    ap.step();
    ap.drain(sink);
  });
  benchmark::DoNotOptimize(bytes);
  state.counters["offboard"] = ap.mode() == FlightMode::px4_offboard;
}
void BM_AutopilotStepHover(benchmark::State& s) { autopilot(s, "autopilot step, hover, default streams", false, false); }
void BM_AutopilotStepOffboard(benchmark::State& s) {
  autopilot(s, "autopilot step, offboard, 50 Hz in/out", true, false);
}
void BM_AutopilotStepOffboardEncode(benchmark::State& s) {
  autopilot(s, "autopilot step, offboard, 50 Hz, encoded", true, true);
}

BENCHMARK(BM_Baseline_PointMass);
BENCHMARK(BM_MulticopterStep);
BENCHMARK(BM_MulticopterStepGusts);
BENCHMARK(BM_AutopilotStepHover);
BENCHMARK(BM_AutopilotStepOffboard);
BENCHMARK(BM_AutopilotStepOffboardEncode);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& s = best_ns();
  const auto base = s.find("baseline: point-mass Euler step");
  std::printf("\n%-44s %12s %16s\n", "per step (best repetition)", "ns", "vs baseline");
  for (const auto& [name, ns] : s)
    std::printf("%-44s %12.1f %15.1fx\n", name.c_str(), ns,
                base != s.end() && base->second > 0 ? ns / base->second : 0.0);
  return 0;
}
