// ClockSync (act/onboard/clock_sync.hpp) against a simulated autopilot clock with a known
// offset (and drift): TIMESYNC round trips with symmetric, one-way and constant asymmetric
// delays, the lower-envelope fallback and its bias, the uint32 time_boot_ms wrap, a reboot,
// an autopilot up for more than 49.7 days, every rejection, and no allocation per message.
#include <act/onboard/clock_sync.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <random>

#include "alloc_counter.hpp"
#include "check.hpp"

using namespace act::onboard;
namespace mav = act::mavlink;

namespace {

constexpr std::uint8_t our_sys = 1, our_comp = 191;

// The autopilot's clock: a(t) = (t - theta) / (1 + drift) for our time t, so that
// t = a + theta + drift * a (ClockMap with a_ref = 0).
struct Autopilot {
  double theta = 0, drift = 0;
  double a(double t) const { return (t - theta) / (1 + drift); }
  double t_of(double a_) const { return a_ * (1 + drift) + theta; }
};

struct Delays {
  double fwd_base = 0.5e-3, back_base = 0.5e-3;  // s
  double fwd_jitter = 0, back_jitter = 0;        // s, mean of an exponential
};

double exp_draw(std::mt19937_64& rng, double mean) {
  if (mean <= 0) return 0;
  return std::exponential_distribution<double>(1.0 / mean)(rng);
}

// Runs `seconds` of 1 Hz TIMESYNC round trips and 50 Hz stamped messages (minimum latency
// stamp_latency plus exponential jitter) from t0; returns the last time.
double run(ClockSync& cs, const Autopilot& ap, const Delays& d, double t0, double seconds, std::mt19937_64& rng,
           bool answer = true, double stamp_latency = 3e-3, double a_wrap_base = 0) {
  double t = t0;
  for (int k = 0; t < t0 + seconds; ++k) {
    t = t0 + 0.02 * k;
    // A stamped message sent at autopilot time a_s, received a latency later.
    const double a_s = std::floor((ap.a(t) + a_wrap_base) * 1000.0) / 1000.0 - a_wrap_base;
    const auto ms = static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::llround((a_s + a_wrap_base) * 1000.0)) & 0xFFFFFFFFu);
    cs.on_stamped(ms, ap.t_of(a_s) + stamp_latency + exp_draw(rng, 1e-3));
    if (k % 50 == 0) {
      const mav::Timesync req = cs.make_request(t, 1, 1);
      if (!answer) continue;
      const double df = d.fwd_base + exp_draw(rng, d.fwd_jitter), db = d.back_base + exp_draw(rng, d.back_jitter);
      mav::Timesync rep;
      rep.tc1 = static_cast<std::int64_t>(std::llround((ap.a(t + df) + a_wrap_base) * 1e9));
      rep.ts1 = req.ts1;
      rep.target_system = our_sys;
      rep.target_component = our_comp;
      cs.on_timesync(rep, t + df + db, our_sys, our_comp);
    }
  }
  return t;
}

// |our time the map gives for the autopilot's time now - the truth|.
double map_error(const ClockSync& cs, const Autopilot& ap, double t, double a_wrap_base = 0) {
  const ClockMap m = cs.map();
  return std::abs(m.to_local(ap.a(t) + a_wrap_base) - t);
}

}  // namespace

int main() {
  const Autopilot ap{-1234.567, 0};  // the autopilot booted 1234.567 s before our clock's zero

  // ---- symmetric jitter: both ways 0.5 ms + exponential (mean 2 ms): the offset to < 1 ms.
  {
    std::mt19937_64 rng(1);
    ClockSync cs;
    ACT_CHECK(cs.status() == ClockSyncStatus::unsynced && !cs.map().valid);
    Delays d;
    d.fwd_jitter = d.back_jitter = 2e-3;
    const double t = run(cs, ap, d, 100.0, 60, rng);
    ACT_CHECK(cs.status() == ClockSyncStatus::timesync);
    const double err = map_error(cs, ap, t);
    std::printf("symmetric jitter: error %.1f us (bound %.2f ms), %ld replies\n", err * 1e6, cs.error_bound() * 1e3,
                cs.stats().replies);
    ACT_CHECK(err < 1e-3);
    ACT_CHECK(err <= cs.error_bound());
    ACT_CHECK(cs.stats().replies == 61);
    ACT_CHECK(std::abs(cs.map().drift) < 5e-5);
  }

  // ---- one-way jitter (requests delayed 0.5 ms + exponential 4 ms, replies 0.5 ms): each reply
  // is biased by -jitter / 2; the minimum-RTT filter keeps the least-delayed ones, so the error
  // stays < 1 ms and within the reported bound (half the largest round trip used).
  {
    std::mt19937_64 rng(2);
    ClockSync cs;
    Delays d;
    d.fwd_jitter = 4e-3;
    const double t = run(cs, ap, d, 50.0, 60, rng);
    const double err = map_error(cs, ap, t);
    std::printf("one-way jitter: error %.1f us (bound %.2f ms)\n", err * 1e6, cs.error_bound() * 1e3);
    ACT_CHECK(err < 1e-3);
    ACT_CHECK(err <= cs.error_bound());
  }

  // ---- a constant asymmetry (3 ms there, 1 ms back) is invisible to round trips: the estimate
  // is off by exactly (back - forward) / 2 = -1 ms, the limit docs/onboard.md states.
  {
    std::mt19937_64 rng(3);
    ClockSync cs;
    Delays d;
    d.fwd_base = 3e-3;
    d.back_base = 1e-3;
    const double t = run(cs, ap, d, 10.0, 20, rng);
    const double bias = cs.map().to_local(ap.a(t)) - t;
    ACT_CHECK_NEAR(bias, (d.back_base - d.fwd_base) / 2, 2e-6);
  }

  // ---- drift: the autopilot's crystal 50 ppm slow; after 2 minutes the map is still < 1 ms off
  // and the drift is fitted (a fixed offset would be 3 ms off by then).
  {
    std::mt19937_64 rng(4);
    const Autopilot slow{-20.0, 50e-6};
    ClockSync cs;
    Delays d;
    d.fwd_jitter = d.back_jitter = 1e-3;
    const double t = run(cs, slow, d, 30.0, 120, rng);
    const double err = map_error(cs, slow, t);
    std::printf("drift 50 ppm: error %.1f us, fitted %.1f ppm\n", err * 1e6, cs.map().drift * 1e6);
    ACT_CHECK(err < 1e-3);
    ACT_CHECK_NEAR(cs.map().drift, 50e-6, 20e-6);
  }

  // ---- fallback: an autopilot that never answers. The lower envelope is late by the minimum
  // latency (3 ms here), never early: bias in [0, min latency + 1 ms]; with fallback_latency_s
  // set to the known minimum the map is < 1 ms off.
  {
    std::mt19937_64 rng(5);
    ClockSync cs;
    const double t = run(cs, ap, Delays{}, 0.0, 20, rng, false);
    ACT_CHECK(cs.status() == ClockSyncStatus::fallback);
    const double bias = cs.map().to_local(ap.a(t)) - t;
    std::printf("fallback: bias %.2f ms (minimum latency 3 ms)\n", bias * 1e3);
    ACT_CHECK(bias >= 3e-3 - 1e-6 && bias <= 4e-3);
    ACT_CHECK(cs.stats().replies == 0 && cs.stats().requests > 0);
    ClockSyncParams p;
    p.fallback_latency_s = 3e-3;
    ClockSync known(p);
    std::mt19937_64 rng2(5);
    const double t2 = run(known, ap, Delays{}, 0.0, 20, rng2, false);
    ACT_CHECK(map_error(known, ap, t2) < 1e-3);
  }

  // ---- the wrap: time_boot_ms crosses 2^32 ms (49.7 days); the autopilot time stays
  // continuous, a stamp from just before the wrap arriving late maps before it, TIMESYNC
  // (tc1 in ns does not wrap) stays consistent.
  {
    std::mt19937_64 rng(6);
    ClockSync cs;
    const double W = 4294967.296;        // s
    const Autopilot near{1000.0 - (W - 3.0), 0};  // a = W - 3 s at our t = 1000
    const double t = run(cs, near, Delays{}, 1000.0, 10, rng);
    ACT_CHECK(cs.stats().wraps == 1);
    ACT_CHECK(cs.status() == ClockSyncStatus::timesync);
    ACT_CHECK(map_error(cs, near, t) < 1e-3);
    const std::uint32_t before_wrap = 0xFFFFFFFFu - 5;  // 6 ms before it
    ACT_CHECK_NEAR(cs.autopilot_time(before_wrap), W - 0.006, 1e-9);
    ACT_CHECK(cs.autopilot_time(100) > W);
    ACT_CHECK_NEAR(cs.to_local(100), near.t_of(W + 0.1), 1e-3);
  }

  // ---- an autopilot up for 60 days (time_boot_ms wrapped once before we connected): the
  // stamps are re-based to agree with TIMESYNC's tc1 (epoch_aligned), or take its wrap count
  // from the start when TIMESYNC came first.
  {
    const double W = 4294967.296;
    const Autopilot old{-(60.0 * 86400.0) + 500.0, 0};  // a = 60 days at our t = 500
    ClockSync cs;
    // stamps first (wrap count 0), then TIMESYNC
    const double a0 = old.a(500.0);
    const auto ms0 = static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::llround(a0 * 1000)) & 0xFFFFFFFFu);
    cs.on_stamped(ms0, 500.003);
    ACT_CHECK_NEAR(cs.autopilot_time(ms0), a0 - W, 1e-3);
    const mav::Timesync req = cs.make_request(500.01, 1, 1);
    mav::Timesync rep;
    rep.tc1 = static_cast<std::int64_t>(std::llround(old.a(500.0105) * 1e9));
    rep.ts1 = req.ts1;
    ACT_CHECK(cs.on_timesync(rep, 500.011, our_sys, our_comp) == ClockSyncUpdate::epoch_aligned);
    ACT_CHECK_NEAR(cs.autopilot_time(ms0), a0, 1e-3);
    // TIMESYNC first: the first stamp takes the wrap count from it.
    ClockSync cs2;
    const mav::Timesync r2 = cs2.make_request(500.0, 1, 1);
    rep.ts1 = r2.ts1;
    rep.tc1 = static_cast<std::int64_t>(std::llround(old.a(500.0005) * 1e9));
    ACT_CHECK(cs2.on_timesync(rep, 500.001, our_sys, our_comp) == ClockSyncUpdate::accepted);
    cs2.on_stamped(ms0, 500.003);
    ACT_CHECK_NEAR(cs2.autopilot_time(ms0), a0, 1e-3);
  }

  // ---- reboot: time_boot_ms steps back from 100 s to 3 s: reset (time_went_backwards), the
  // new boot's offset is found again.
  {
    std::mt19937_64 rng(7);
    ClockSync cs;
    const Autopilot first{50.0, 0};
    double t = run(cs, first, Delays{}, 150.0, 5, rng);
    ACT_CHECK(cs.status() == ClockSyncStatus::timesync);
    const Autopilot second{t + 2.0 - 3.0, 0};  // rebooted: a = 3 s at our t + 2
    ACT_CHECK(cs.on_stamped(3000, t + 2.003) == ClockSyncUpdate::reset);
    ACT_CHECK(cs.reset_reason() == ClockResetReason::time_went_backwards);
    ACT_CHECK(cs.stats().resets == 1);
    ACT_CHECK(cs.status() == ClockSyncStatus::fallback);  // until TIMESYNC answers again
    t = run(cs, second, Delays{}, t + 2.02, 5, rng);
    ACT_CHECK(cs.status() == ClockSyncStatus::timesync);
    ACT_CHECK(map_error(cs, second, t) < 1e-3);
    // a stamp a little out of order (20 ms) is not a reboot
    const std::uint32_t now_ms = static_cast<std::uint32_t>(second.a(t) * 1000);
    ACT_CHECK(cs.on_stamped(now_ms - 20, t + 0.001) == ClockSyncUpdate::accepted);
    ACT_CHECK(cs.stats().resets == 1);
  }

  // ---- rejections: requests, other targets, unknown / duplicate replies, long round trips,
  // jumps (and a reset after max_jump_replies of them), tc1 on another clock.
  {
    ClockSync cs;
    mav::Timesync m;
    m.tc1 = 0;
    m.ts1 = 5;
    ACT_CHECK(cs.on_timesync(m, 1.0, our_sys, our_comp) == ClockSyncUpdate::request);
    m.tc1 = 1000;
    m.ts1 = 123;
    ACT_CHECK(cs.on_timesync(m, 1.0, our_sys, our_comp) == ClockSyncUpdate::unknown_request);
    mav::Timesync req = cs.make_request(10.0, 1, 1);
    m.ts1 = req.ts1;
    m.target_system = 7;
    ACT_CHECK(cs.on_timesync(m, 10.001, our_sys, our_comp) == ClockSyncUpdate::not_for_us);
    m.target_system = 0;  // untargeted (old firmware): accepted
    m.tc1 = static_cast<std::int64_t>(5.0005e9);
    ACT_CHECK(cs.on_timesync(m, 10.001, our_sys, our_comp) == ClockSyncUpdate::accepted);
    ACT_CHECK(cs.on_timesync(m, 10.001, our_sys, our_comp) == ClockSyncUpdate::unknown_request);  // duplicate
    req = cs.make_request(11.0, 1, 1);
    m.ts1 = req.ts1;
    m.tc1 = static_cast<std::int64_t>(6.1e9);
    ACT_CHECK(cs.on_timesync(m, 11.2, our_sys, our_comp) == ClockSyncUpdate::rtt_rejected);  // 200 ms round trip
    for (int i = 0; i < 3; ++i) {  // the offset moves by 10 s: two rejected, the third resets
      req = cs.make_request(12.0 + i, 1, 1);
      m.ts1 = req.ts1;
      m.tc1 = static_cast<std::int64_t>((12.0 + i - 15.0) * 1e9 + 5e5);
      const ClockSyncUpdate u = cs.on_timesync(m, 12.001 + i, our_sys, our_comp);
      ACT_CHECK(u == (i < 2 ? ClockSyncUpdate::jump_rejected : ClockSyncUpdate::reset));
    }
    ACT_CHECK(cs.reset_reason() == ClockResetReason::offset_jump);
    ACT_CHECK_NEAR(cs.timesync_map().offset, 15.0, 1e-6);
    // tc1 in UNIX time (ns since 1970) while the stamps are since boot: inconsistent, not used.
    ClockSync unix_cs;
    for (int k = 0; k < 200; ++k) unix_cs.on_stamped(static_cast<std::uint32_t>(1000 + 20 * k), 100.003 + 0.02 * k);
    for (int i = 0; i < 4; ++i) {
      req = unix_cs.make_request(104.0 + i, 1, 1);
      m.ts1 = req.ts1;
      m.tc1 = static_cast<std::int64_t>(1.7e18) + static_cast<std::int64_t>(i) * 1000000000;
      unix_cs.on_timesync(m, 104.001 + i, our_sys, our_comp);
    }
    ACT_CHECK(unix_cs.stats().inconsistent >= 1);
    ACT_CHECK(unix_cs.status() == ClockSyncStatus::fallback);
    ACT_CHECK_NEAR(unix_cs.map().offset, 99.003, 1e-6);
    // validate() names the field
    bool threw = false;
    try {
      ClockSyncParams bad;
      bad.group = 0;
      ClockSync x(bad);
    } catch (const act::InvalidParameter& e) {
      threw = std::string(e.what()).find("group") != std::string::npos;
    }
    ACT_CHECK(threw);
    ACT_CHECK(to_string(ClockSyncStatus::timesync) == "timesync");
    ACT_CHECK(to_string(ClockSyncUpdate::epoch_aligned) == "epoch_aligned");
    ACT_CHECK(to_string(ClockResetReason::time_went_backwards) == "time_went_backwards");
  }

  // ---- reboots the backstep cannot see (review of issue 12).
  // Stamps at 50 Hz with 3 ms latency from our t0 for `seconds`, of an autopilot `ap`, no TIMESYNC.
  const auto stamps = [](ClockSync& cs, const Autopilot& a, double t0, double seconds, double latency = 3e-3) {
    ClockSyncUpdate last = ClockSyncUpdate::accepted;
    int resets_seen = 0;
    double reset_at = -1;
    for (int k = 0; t0 + 0.02 * k < t0 + seconds; ++k) {
      const double t = t0 + 0.02 * k;
      const double a_s = std::floor(a.a(t) * 1000.0) / 1000.0;
      last = cs.on_stamped(static_cast<std::uint32_t>(std::llround(a_s * 1000.0)), a.t_of(a_s) + latency);
      if (last == ClockSyncUpdate::reset && resets_seen++ == 0) reset_at = t;
    }
    return std::pair<int, double>(resets_seen, reset_at);
  };
  // (a) A reboot within 1 s of uptime (fallback): up 0.8 s, back 2.2 s later; the new stamps
  // step back 0.8 s only (under reboot_backstep_s), but arrive 3 s later than the envelope says:
  // envelope_jump after envelope_jump_hold_s, and the map follows the new boot.
  {
    ClockSync cs;
    const Autopilot first{100.0, 0}, second{103.0, 0};
    stamps(cs, first, 100.0, 0.8);
    ACT_CHECK(cs.status() == ClockSyncStatus::fallback && map_error(cs, first, 100.8) < 5e-3);
    const auto [n, at] = stamps(cs, second, 103.0, 3.0);
    std::printf("reboot at 0.8 s of uptime: %d reset(s) (%s), %.2f s after the first new stamp; map error %.4f s\n", n,
                std::string(to_string(cs.reset_reason())).c_str(), at - 103.0, map_error(cs, second, 106.0));
    ACT_CHECK(n == 1 && cs.reset_reason() == ClockResetReason::envelope_jump);
    ACT_CHECK(at >= 103.0 + 1.0 && at <= 103.0 + 1.1);  // the hold, then the next stamp
    ACT_CHECK(map_error(cs, second, 106.0) < 5e-3);
  }
  // (b) A reboot after 30 days of uptime (> 2^31 ms): 0 - 30 days is +19.7 days to serial-number
  // arithmetic, further ahead than our clock went: time_jumped_forward at the first new stamp;
  // with TIMESYNC, which then finds the new boot again.
  {
    std::mt19937_64 rng(11);
    ClockSync cs;
    const double up = 30 * 86400.0;
    const Autopilot first{150.0 - up, 0};
    double t = run(cs, first, Delays{}, 150.0, 5, rng);
    ACT_CHECK(cs.status() == ClockSyncStatus::timesync && map_error(cs, first, t) < 1e-3);
    const Autopilot second{t + 2.0 - 0.5, 0};  // rebooted: a = 0.5 s at our t + 2
    ACT_CHECK(cs.on_stamped(500, t + 2.003) == ClockSyncUpdate::reset);
    ACT_CHECK(cs.reset_reason() == ClockResetReason::time_jumped_forward);
    t = run(cs, second, Delays{}, t + 2.02, 5, rng);
    ACT_CHECK(cs.status() == ClockSyncStatus::timesync && cs.stats().resets == 1);
    ACT_CHECK(map_error(cs, second, t) < 1e-3);
    // The same without TIMESYNC (fallback).
    ClockSync fb;
    stamps(fb, first, 150.0, 2.0);
    ACT_CHECK(fb.on_stamped(500, 154.003) == ClockSyncUpdate::reset);
    ACT_CHECK(fb.reset_reason() == ClockResetReason::time_jumped_forward);
    const Autopilot second_fb{154.0 - 0.5, 0};
    stamps(fb, second_fb, 154.02, 2.0);
    ACT_CHECK(fb.stats().resets == 1 && map_error(fb, second_fb, 156.0) < 5e-3);
  }
  // (c) A reboot during a link outage longer than the envelope's window (fallback): stamps up
  // to 20 s of uptime, 30 s of silence, the new boot's stamps resume at 25 s of uptime (ahead
  // of the old newest by less than our clock went): envelope_jump against the envelope kept
  // from before the outage.
  {
    ClockSync cs;
    const Autopilot first{100.0, 0}, second{125.0, 0};
    stamps(cs, first, 100.0, 20.0);
    const auto [n, at] = stamps(cs, second, 150.0, 3.0);
    ACT_CHECK(n == 1 && cs.reset_reason() == ClockResetReason::envelope_jump && at <= 151.1);
    ACT_CHECK(map_error(cs, second, 153.0) < 5e-3);
  }
  // (d) Not reboots: a burst of late stamps shorter than the hold (0.6 s at 0.9 s latency), a
  // sustained latency under max_latency_s (0.3 s for 5 s), a stamp 0.9 s late followed by a
  // fresh one (its step ahead is the latencies' difference), an outage without a reboot.
  {
    ClockSync cs;
    const Autopilot a{100.0, 0};
    stamps(cs, a, 100.0, 5.0);
    ACT_CHECK(stamps(cs, a, 105.0, 0.6, 0.9).first == 0);
    ACT_CHECK(stamps(cs, a, 105.6, 5.0).first == 0);
    ACT_CHECK(stamps(cs, a, 110.6, 5.0, 0.3).first == 0);
    ACT_CHECK(cs.on_stamped(15700, a.t_of(15.7) + 0.9) == ClockSyncUpdate::accepted);  // 0.9 s late
    ACT_CHECK(cs.on_stamped(16620, a.t_of(16.62) + 0.003) == ClockSyncUpdate::accepted);  // 0.92 s ahead 23 ms later
    ACT_CHECK(stamps(cs, a, 116.64, 2.0).first == 0);
    ACT_CHECK(stamps(cs, a, 150.0, 3.0).first == 0);  // 31 s of silence, the same boot
    ACT_CHECK(cs.stats().resets == 0 && map_error(cs, a, 153.0) < 5e-3);
    ACT_CHECK(to_string(ClockResetReason::envelope_jump) == "envelope_jump");
    ACT_CHECK(to_string(ClockResetReason::time_jumped_forward) == "time_jumped_forward");
  }

  // ---- no allocation per message.
  {
    std::mt19937_64 rng(8);
    ClockSync cs;
    run(cs, ap, Delays{}, 0.0, 2, rng);
    const long before = act::test::allocations();
    run(cs, ap, Delays{}, 2.0, 30, rng);
    const long during = act::test::allocations() - before;
    ACT_CHECK(during == 0);
  }
  return act::test::finish();
}
