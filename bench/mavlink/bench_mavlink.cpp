// MAVLink codec benchmarks: encode and decode per message, and parse throughput on a mixed
// stream shaped like an autopilot's telemetry, each next to a baseline measured in the same
// run: memcpy of the same bytes (what moving them costs at all) and the checksum alone over
// them (what any MAVLink implementation must compute). The summary at the end prints the
// ratios (docs/mavlink.md quotes them).
//   build/bench/mavlink/bench_mavlink --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "act/mavlink/mavlink.hpp"
#include "mavlink_test_util.hpp"

using namespace act::mavlink;

namespace {

constexpr std::size_t kPool = 64;  // distinct messages per benchmark, cycled

template <class M>
struct Pool {
  std::vector<M> msgs;
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<Frame> parsed;
  Pool() {
    std::mt19937_64 rng(M::msg_id + 1);
    for (std::size_t i = 0; i < kPool; ++i) {
      M m{};
      test::fill(m, rng, i % 4 == 0 ? test::Fill::sparse : test::Fill::random);
      msgs.push_back(m);
      std::array<std::uint8_t, max_frame_length> buf{};
      const std::size_t n = encode(m, FrameHeader{static_cast<std::uint8_t>(i), 1, 1}, buf.data(), buf.size());
      frames.emplace_back(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
      Parser p;
      p.parse(buf.data(), n, [&](const Frame& f) { parsed.push_back(f); });
    }
  }
  static const Pool& get() {
    static const Pool p;
    return p;
  }
};

template <class M>
void BM_Encode(benchmark::State& state) {
  const auto& pool = Pool<M>::get();
  Encoder enc(1, 191);
  std::array<std::uint8_t, max_frame_length> buf{};
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const std::size_t n = enc.encode(pool.msgs[i++ % kPool], buf);
    benchmark::DoNotOptimize(buf.data());
    benchmark::ClobberMemory();
    bytes += n;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

template <class M>
void BM_Decode(benchmark::State& state) {
  const auto& pool = Pool<M>::get();
  std::size_t i = 0;
  M out{};
  for (auto _ : state) {
    decode(pool.parsed[i++ % kPool], out);
    benchmark::DoNotOptimize(&out);
    benchmark::ClobberMemory();
  }
}

// Baseline: copy the message's frame bytes (same sizes as encode writes).
template <class M>
void BM_Memcpy(benchmark::State& state) {
  const auto& pool = Pool<M>::get();
  std::array<std::uint8_t, max_frame_length> buf{};
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& f = pool.frames[i++ % kPool];
    std::memcpy(buf.data(), f.data(), f.size());
    benchmark::DoNotOptimize(buf.data());
    benchmark::ClobberMemory();
  }
}

// Baseline: the checksum alone over the frame's covered bytes plus CRC_EXTRA.
template <class M>
void BM_Crc(benchmark::State& state) {
  const auto& pool = Pool<M>::get();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& f = pool.frames[i++ % kPool];
    std::uint16_t crc = crc_accumulate(f.data() + 1, f.size() - 3, crc_init);
    crc = crc_accumulate(M::crc_extra, crc);
    benchmark::DoNotOptimize(crc);
  }
}

// A telemetry-shaped stream: per second of a PX4-like link at the usual rates, ATTITUDE 50,
// ATTITUDE_QUATERNION 50, LOCAL_POSITION_NED 30, POSITION_TARGET_LOCAL_NED 20,
// GIMBAL_DEVICE_ATTITUDE_STATUS 20, TIMESYNC 10, SYS_STATUS 2, EXTENDED_SYS_STATE 2,
// HEARTBEAT 1, STATUSTEXT 1, COMMAND_ACK 1, plus 60 frames of ids the codec does not know
// (the rest of such a link: battery, GPS, ...), in random order; 8 such seconds.
const std::vector<std::uint8_t>& mixed_stream() {
  static const std::vector<std::uint8_t> s = [] {
    std::mt19937_64 rng(7);
    std::vector<std::vector<std::uint8_t>> frames;
    auto add = [&](auto proto, int count) {
      using M = decltype(proto);
      for (int i = 0; i < count; ++i) {
        M m{};
        test::fill(m, rng, test::Fill::random);
        std::array<std::uint8_t, max_frame_length> buf{};
        const std::size_t n = encode(m, FrameHeader{0, 1, 1}, buf.data(), buf.size());
        frames.emplace_back(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
      }
    };
    for (int second = 0; second < 8; ++second) {
      add(Attitude{}, 50);
      add(AttitudeQuaternion{}, 50);
      add(LocalPositionNed{}, 30);
      add(PositionTargetLocalNed{}, 20);
      add(GimbalDeviceAttitudeStatus{}, 20);
      add(Timesync{}, 10);
      add(SysStatus{}, 2);
      add(ExtendedSysState{}, 2);
      add(Heartbeat{}, 1);
      add(Statustext{}, 1);
      add(CommandAck{}, 1);
      for (int i = 0; i < 60; ++i) {  // unknown ids (147 BATTERY_STATUS-like lengths), valid framing
        std::vector<std::uint8_t> f = {stx_v2, 36, 0, 0, 0, 1, 1, 147, 0, 0};
        for (int k = 0; k < 36; ++k) f.push_back(static_cast<std::uint8_t>(rng()));
        f.push_back(static_cast<std::uint8_t>(rng()));
        f.push_back(static_cast<std::uint8_t>(rng()));
        frames.push_back(f);
      }
    }
    std::shuffle(frames.begin(), frames.end(), rng);
    std::vector<std::uint8_t> out;
    for (const auto& f : frames) out.insert(out.end(), f.begin(), f.end());
    return out;
  }();
  return s;
}

void BM_ParseMixed(benchmark::State& state) {
  const auto& s = mixed_stream();
  std::size_t frames = 0;
  for (auto _ : state) {
    Parser p;
    frames += p.parse(s.data(), s.size(), [](const Frame& f) { benchmark::DoNotOptimize(&f); });
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
  state.counters["frames"] = static_cast<double>(frames) / static_cast<double>(state.iterations());
}

void BM_ParseMixedBytewise(benchmark::State& state) {
  const auto& s = mixed_stream();
  for (auto _ : state) {
    Parser p;
    std::size_t frames = 0;
    for (std::uint8_t b : s)
      if (p.push(b)) {
        ++frames;
        while (p.next()) ++frames;
      }
    benchmark::DoNotOptimize(frames);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
}

void BM_ParseAndDecodeMixed(benchmark::State& state) {
  const auto& s = mixed_stream();
  for (auto _ : state) {
    Parser p;
    std::uint64_t sum = 0;
    p.parse(s.data(), s.size(), [&](const Frame& f) { visit(f, [&](const auto& m) { sum += sizeof(m); }); });
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
}

void BM_MemcpyStream(benchmark::State& state) {
  const auto& s = mixed_stream();
  std::vector<std::uint8_t> dst(s.size());
  for (auto _ : state) {
    std::memcpy(dst.data(), s.data(), s.size());
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
}

void BM_CrcStream(benchmark::State& state) {
  const auto& s = mixed_stream();
  for (auto _ : state) {
    const std::uint16_t crc = crc_calculate(s.data(), s.size());
    benchmark::DoNotOptimize(crc);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
}

template <class... Ms>
void register_all(MessageList<Ms...>) {
  (benchmark::RegisterBenchmark((std::string("BM_Encode/") + std::string(Ms::msg_name)).c_str(), BM_Encode<Ms>), ...);
  (benchmark::RegisterBenchmark((std::string("BM_Decode/") + std::string(Ms::msg_name)).c_str(), BM_Decode<Ms>), ...);
  (benchmark::RegisterBenchmark((std::string("BM_Memcpy/") + std::string(Ms::msg_name)).c_str(), BM_Memcpy<Ms>), ...);
  (benchmark::RegisterBenchmark((std::string("BM_Crc/") + std::string(Ms::msg_name)).c_str(), BM_Crc<Ms>), ...);
}

// Remembers each benchmark's time (mean when repeated) and throughput for the ratio summary.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "mean") continue;
      std::string name = r.run_name.function_name;
      ns_[name] = r.GetAdjustedRealTime();
      auto it = r.counters.find("bytes_per_second");
      if (it != r.counters.end()) bps_[name] = it->second;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nRatios (same run): encode and decode time / memcpy of the frame bytes, / checksum alone\n");
    std::printf("%-30s %8s %8s %8s %8s | %7s %7s | %7s %7s\n", "message", "enc ns", "dec ns", "memcpy", "crc",
                "enc/cpy", "dec/cpy", "enc/crc", "dec/crc");
    for (const MessageInfo& m : message_table()) {
      const std::string n(m.name);
      const double e = ns_["BM_Encode/" + n], d = ns_["BM_Decode/" + n], c = ns_["BM_Memcpy/" + n],
                   k = ns_["BM_Crc/" + n];
      std::printf("%-30s %8.1f %8.1f %8.1f %8.1f | %7.1f %7.1f | %7.2f %7.2f\n", n.c_str(), e, d, c, k, e / c, d / c,
                  e / k, d / k);
    }
    const double parse = bps_["BM_ParseMixed"], bytewise = bps_["BM_ParseMixedBytewise"],
                 decode = bps_["BM_ParseAndDecodeMixed"], copy = bps_["BM_MemcpyStream"], crc = bps_["BM_CrcStream"];
    std::printf("\nMixed stream (%zu bytes): parse %.1f MB/s, push() byte by byte %.1f MB/s, parse+visit %.1f MB/s; "
                "memcpy %.1f MB/s, checksum alone %.1f MB/s\n",
                mixed_stream().size(), parse / 1e6, bytewise / 1e6, decode / 1e6, copy / 1e6, crc / 1e6);
    std::printf("parse / checksum-alone throughput = %.2f, push / checksum = %.2f, parse+visit / checksum = %.2f, "
                "memcpy / parse = %.0f\n",
                parse / crc, bytewise / crc, decode / crc, copy / parse);
  }

 private:
  std::map<std::string, double> ns_, bps_;
};

}  // namespace

BENCHMARK(BM_ParseMixed);
BENCHMARK(BM_ParseMixedBytewise);
BENCHMARK(BM_ParseAndDecodeMixed);
BENCHMARK(BM_MemcpyStream);
BENCHMARK(BM_CrcStream);

int main(int argc, char** argv) {
  register_all(KnownMessages{});
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
