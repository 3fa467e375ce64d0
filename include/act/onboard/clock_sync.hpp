// act/onboard/clock_sync.hpp: the autopilot's clock on ours. The autopilot stamps its
// telemetry with time_boot_ms (uint32 ms since its boot; TIMESYNC's tc1 is the same clock in
// ns on PX4); act's time is seconds on its own monotonic clock. ClockSync estimates the map
//
//   t_ours = a + offset + drift * (a - a_ref)        a: the autopilot's time, s since its boot
//
// (ClockMap) from two sources (docs/onboard.md, "Time: the autopilot's clock and ours"):
//
//  1. TIMESYNC round trips (MAVLink timesync protocol, mavlink.io/en/services/timesync.html):
//     we send tc1 = 0, ts1 = our time t_s (ns); the autopilot answers tc1 = its time a,
//     ts1 echoed; we receive at t_r. Each reply gives offset_i = (t_s + t_r) / 2 - a with
//     error (d_back - d_fwd) / 2, |error| <= rtt_i / 2 (rtt_i = t_r - t_s): the shortest round
//     trips carry the least asymmetry. The filter keeps the last `window` accepted replies
//     (rtt <= max_rtt_s), splits them into groups of `group` consecutive replies and keeps the
//     minimum-RTT reply of each group (a running minimum-RTT filter: jitter rejected), then
//     fits a line offset(a) through those points by least squares: the mean is the offset,
//     the slope the drift (clamped to max_drift; fitted only once the points span
//     min_drift_span_s, else 0). A constant asymmetry delta (one direction always slower by
//     delta) biases the estimate by delta / 2: no round-trip method can see it.
//  2. Fallback, when the autopilot does not answer (ArduPilot may not route TIMESYNC to a
//     companion; older firmware): the lower envelope of the stamped messages,
//     offset ~ min over fallback_window_s of (t_receive - a_stamp). Every message arrives after
//     it was stamped, so this is the offset plus the minimum latency (transport + the
//     autopilot's send delay): biased late by that minimum, never early. fallback_latency_s,
//     when the minimum latency is known, is subtracted.
//
// Autopilot time: time_boot_ms is unwrapped (it wraps after 2^32 ms = 49.7 days) by serial-
// number arithmetic against the newest stamp, so stamps a little out of order map correctly
// and a wrap continues the count; when TIMESYNC is known the wrap count is chosen to agree
// with tc1 (an autopilot up for more than 49.7 days). A reboot resets everything (the owner
// drops what it kept in the old clock, e.g. the pose history), detected three ways:
//  - time_went_backwards: a stamp more than reboot_backstep_s before the newest one;
//  - time_jumped_forward: a stamp further after the newest one than our clock advanced since
//    it came (plus max_latency_s + reboot_backstep_s): what a reboot after more than 2^31 ms
//    (24.8 days) of uptime looks like to serial-number arithmetic (0 - 30 days is +19.7 days);
//  - envelope_jump: outside TIMESYNC, every stamp for envelope_jump_hold_s (and at least 3)
//    arriving more than max_latency_s later than the envelope says: the boot moved later, a
//    reboot too early in the old boot (within reboot_backstep_s of uptime) to step back far
//    enough. The new anchor is the new stamps' envelope. Under TIMESYNC the replies' own
//    offset_jump does it: a run of max_jump_replies replies that disagree with the estimate by
//    > max_offset_jump_s. Not seen: a reboot whose boot moved by less than max_latency_s.
// A TIMESYNC offset later than the envelope by more than consistency_tolerance_s is impossible
// for the clock of the stamps (messages would arrive before they were sent), and one earlier by
// more than max_latency_s implausible (tc1 in UNIX time, another clock): it is not used (status
// fallback, stats().inconsistent).
//
// Sign: offset = ours - autopilot's (to_local adds it). noexcept per message, no allocation
// (fixed arrays). Not thread-safe: the control loop owns it and publishes map() (the pose
// history carries it to the perception threads, pose_history.hpp).
#pragma once

#include <act/core/error.hpp>
#include <act/mavlink/messages.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>

namespace act::onboard {

/// t_ours = a + offset + drift * (a - a_ref), a the autopilot's time (s since its boot).
struct ClockMap {
  double offset = 0;  ///< s, ours - autopilot's at a_ref
  double drift = 0;   ///< s/s, d(offset)/da (ppm * 1e-6)
  double a_ref = 0;   ///< s, autopilot time the offset refers to
  bool valid = false;
  double to_local(double a) const noexcept { return a + offset + drift * (a - a_ref); }
  double to_autopilot(double t) const noexcept { return (t - offset + drift * a_ref) / (1 + drift); }
};

/// Where the map in use comes from.
enum class ClockSyncStatus : std::uint8_t {
  unsynced,  ///< nothing yet: no stamped message, no TIMESYNC reply
  fallback,  ///< lower envelope of the stamped messages (late by the minimum latency)
  timesync,  ///< TIMESYNC round trips (min_replies accepted)
};
constexpr std::string_view to_string(ClockSyncStatus s) noexcept {
  switch (s) {
    case ClockSyncStatus::unsynced: return "unsynced";
    case ClockSyncStatus::fallback: return "fallback";
    case ClockSyncStatus::timesync: return "timesync";
  }
  return "unknown";
}

/// What one input did.
enum class ClockSyncUpdate : std::uint8_t {
  accepted,         ///< a TIMESYNC reply or a stamp used
  request,          ///< a TIMESYNC request (tc1 == 0) from the other side: not ours to use
  not_for_us,       ///< a reply targeted at another system / component
  unknown_request,  ///< a reply to no request of ours in flight (another requester's, a duplicate)
  rtt_rejected,     ///< round trip negative, non-finite or > max_rtt_s
  jump_rejected,    ///< offset far from the estimate (counted toward a reset)
  inconsistent,     ///< the TIMESYNC offset disagrees with the envelope: not the stamps' clock, not used
  wrapped,          ///< a stamp crossed the 2^32 ms wrap (used)
  reset,            ///< a reboot or a persistent jump: everything reset (reset_reason()); the input was used
  epoch_aligned,    ///< the stamps' wrap count was changed to agree with TIMESYNC (stamps re-based)
  invalid,          ///< non-finite time
};
constexpr std::string_view to_string(ClockSyncUpdate u) noexcept {
  switch (u) {
    case ClockSyncUpdate::accepted: return "accepted";
    case ClockSyncUpdate::request: return "request";
    case ClockSyncUpdate::not_for_us: return "not_for_us";
    case ClockSyncUpdate::unknown_request: return "unknown_request";
    case ClockSyncUpdate::rtt_rejected: return "rtt_rejected";
    case ClockSyncUpdate::jump_rejected: return "jump_rejected";
    case ClockSyncUpdate::inconsistent: return "inconsistent";
    case ClockSyncUpdate::wrapped: return "wrapped";
    case ClockSyncUpdate::reset: return "reset";
    case ClockSyncUpdate::epoch_aligned: return "epoch_aligned";
    case ClockSyncUpdate::invalid: return "invalid";
  }
  return "unknown";
}

/// Why the estimate was last reset.
enum class ClockResetReason : std::uint8_t {
  none,
  time_went_backwards,  ///< a stamp > reboot_backstep_s before the newest: the autopilot rebooted
  offset_jump,          ///< max_jump_replies TIMESYNC replies in a row far from the estimate
  time_jumped_forward,  ///< a stamp further ahead than our clock went: a reboot after > 24.8 days of uptime
  envelope_jump,        ///< stamps persistently later than the envelope (fallback): the boot moved, a reboot
};
constexpr std::string_view to_string(ClockResetReason r) noexcept {
  switch (r) {
    case ClockResetReason::none: return "none";
    case ClockResetReason::time_went_backwards: return "time_went_backwards";
    case ClockResetReason::offset_jump: return "offset_jump";
    case ClockResetReason::time_jumped_forward: return "time_jumped_forward";
    case ClockResetReason::envelope_jump: return "envelope_jump";
  }
  return "unknown";
}

struct ClockSyncParams {
  static constexpr int max_window = 64;
  double max_rtt_s = 0.1;             ///< s, longer TIMESYNC round trips are rejected (a 57600 baud link: ~10 ms)
  int window = 32;                    ///< accepted replies kept (32 s at 1 Hz)
  int group = 4;                      ///< the minimum-RTT reply of each group of this many consecutive ones is used
  int min_replies = 3;                ///< accepted replies before status timesync
  double max_drift = 2e-4;            ///< s/s, |fitted drift| clamp (crystals: <= 100 ppm)
  double min_drift_span_s = 8;        ///< s of autopilot time the points must span before a drift is fitted
  double max_offset_jump_s = 0.25;    ///< s, a reply this far from the estimate is a jump
  int max_jump_replies = 3;           ///< jumps in a row: reset (offset_jump)
  double consistency_tolerance_s = 0.05;  ///< s, TIMESYNC offset may exceed the envelope by this (asymmetry)
  double max_latency_s = 0.5;         ///< s, a minimum latency above this is implausible: a TIMESYNC offset this
                                      ///< far before the envelope is another clock (tc1 in UNIX time)
  double fallback_window_s = 10;      ///< s, window of the lower envelope (on our clock)
  double fallback_latency_s = 0;      ///< s, known minimum latency subtracted from the envelope (0: unknown)
  double reboot_backstep_s = 1;       ///< s, a stamp this far before the newest one: reboot
  double envelope_jump_hold_s = 1;    ///< s, stamps later than the envelope by > max_latency_s this long: reboot

  void validate() const {
    auto pos = [](double v, const char* f) {
      if (!(v > 0) || !std::isfinite(v)) throw InvalidParameter(f, "must be finite and > 0");
    };
    pos(max_rtt_s, "max_rtt_s");
    if (window < 1 || window > max_window) throw InvalidParameter("window", "must be in [1, 64]");
    if (group < 1 || group > window) throw InvalidParameter("group", "must be in [1, window]");
    if (min_replies < 1 || min_replies > window) throw InvalidParameter("min_replies", "must be in [1, window]");
    if (!(max_drift >= 0 && max_drift < 0.01)) throw InvalidParameter("max_drift", "must be in [0, 0.01)");
    pos(min_drift_span_s, "min_drift_span_s");
    pos(max_offset_jump_s, "max_offset_jump_s");
    if (max_jump_replies < 1 || max_jump_replies > 100) throw InvalidParameter("max_jump_replies", "must be in [1, 100]");
    pos(consistency_tolerance_s, "consistency_tolerance_s");
    pos(max_latency_s, "max_latency_s");
    pos(fallback_window_s, "fallback_window_s");
    if (!(fallback_latency_s >= 0) || !std::isfinite(fallback_latency_s))
      throw InvalidParameter("fallback_latency_s", "must be finite and >= 0");
    pos(reboot_backstep_s, "reboot_backstep_s");
    pos(envelope_jump_hold_s, "envelope_jump_hold_s");
  }
};

struct ClockSyncStats {
  long requests = 0;         ///< TIMESYNC requests made
  long replies = 0;          ///< replies accepted
  long rejected = 0;         ///< replies rejected (any reason but request / not_for_us)
  long inconsistent = 0;     ///< replies whose estimate disagreed with the envelope
  long stamps = 0;           ///< stamped messages used
  long wraps = 0;            ///< time_boot_ms wraps crossed
  long resets = 0;
  double last_rtt_s = -1;    ///< s, of the last accepted reply
  double min_rtt_s = -1;     ///< s, smallest accepted
};

class ClockSync {
 public:
  static constexpr std::int64_t wrap_ms = std::int64_t{1} << 32;

  explicit ClockSync(const ClockSyncParams& p = {}) : p_((p.validate(), p)) {}
  const ClockSyncParams& params() const noexcept { return p_; }

  // ---- TIMESYNC --------------------------------------------------------------------------
  /// The request to send at our time t (tc1 = 0, ts1 = t in ns), remembered until answered.
  mavlink::Timesync make_request(double t, std::uint8_t target_system, std::uint8_t target_component) noexcept {
    mavlink::Timesync m;
    m.tc1 = 0;
    m.ts1 = std::isfinite(t) ? static_cast<std::int64_t>(std::llround(t * 1e9)) : 0;
    m.target_system = target_system;
    m.target_component = target_component;
    pending_[pending_next_] = m.ts1;
    pending_valid_[pending_next_] = true;
    pending_next_ = (pending_next_ + 1) % pending_.size();
    ++stats_.requests;
    return m;
  }

  /// A TIMESYNC received at our time t_recv; our_system / our_component: the requester's ids.
  ClockSyncUpdate on_timesync(const mavlink::Timesync& m, double t_recv, std::uint8_t our_system,
                              std::uint8_t our_component) noexcept {
    if (m.tc1 == 0) return ClockSyncUpdate::request;
    if ((m.target_system != 0 && m.target_system != our_system) ||
        (m.target_component != 0 && m.target_component != our_component))
      return ClockSyncUpdate::not_for_us;
    if (!std::isfinite(t_recv)) return reject(ClockSyncUpdate::invalid);
    bool found = false;
    for (std::size_t i = 0; i < pending_.size(); ++i)
      if (pending_valid_[i] && pending_[i] == m.ts1) {
        pending_valid_[i] = false;  // a duplicate reply is not a second sample
        found = true;
      }
    if (!found) return reject(ClockSyncUpdate::unknown_request);
    const double t_send = static_cast<double>(m.ts1) * 1e-9;
    const double rtt = t_recv - t_send;
    if (!(rtt >= 0) || rtt > p_.max_rtt_s) return reject(ClockSyncUpdate::rtt_rejected);
    const double a = static_cast<double>(m.tc1) * 1e-9;
    const double offset = 0.5 * (t_send + t_recv) - a;

    ClockSyncUpdate result = ClockSyncUpdate::accepted;
    if (ts_map_.valid && std::abs(offset - (ts_map_.to_local(a) - a)) > p_.max_offset_jump_s) {
      if (++jumps_ < p_.max_jump_replies) return reject(ClockSyncUpdate::jump_rejected);
      reset(ClockResetReason::offset_jump);
      result = ClockSyncUpdate::reset;
    }
    jumps_ = 0;
    samples_[sample_next_] = Sample{a, offset, rtt};
    sample_next_ = (sample_next_ + 1) % p_.window;
    sample_count_ = std::min(sample_count_ + 1, p_.window);
    ++stats_.replies;
    stats_.last_rtt_s = rtt;
    stats_.min_rtt_s = stats_.min_rtt_s < 0 ? rtt : std::min(stats_.min_rtt_s, rtt);
    fit();
    // The stamps' wrap count agrees with tc1 (an autopilot up for more than 49.7 days).
    if (have_stamp_ && ts_map_.valid && result == ClockSyncUpdate::accepted) {
      const std::int64_t k = wraps_between(ts_map_.to_autopilot(t_recv), static_cast<double>(newest_ms_) * 1e-3);
      if (k != 0) {
        newest_ms_ += k * wrap_ms;
        clear_envelope();
        result = ClockSyncUpdate::epoch_aligned;
      }
    }
    if (result == ClockSyncUpdate::accepted && !consistent(t_recv)) {
      ++stats_.inconsistent;
      return ClockSyncUpdate::inconsistent;
    }
    return result;
  }

  // ---- stamped messages -------------------------------------------------------------------
  /// A message stamped time_boot_ms received at our time t_recv: the wrap and reboot checks and
  /// the lower envelope. Call it for every stamped message before autopilot_time() of its stamp.
  ClockSyncUpdate on_stamped(std::uint32_t time_boot_ms, double t_recv) noexcept {
    if (!std::isfinite(t_recv)) return ClockSyncUpdate::invalid;
    ClockSyncUpdate result = ClockSyncUpdate::accepted;
    if (have_stamp_) {
      const std::int64_t d = serial_delta(time_boot_ms);
      // How far the autopilot's clock may have gone since the newest stamp: as far as ours
      // (with the drift), plus what that stamp's latency and this one's can differ by.
      const double ahead_max =
          (t_recv - newest_recv_t_) * (1 + p_.max_drift) + p_.max_latency_s + p_.reboot_backstep_s;
      if (static_cast<double>(d) < -p_.reboot_backstep_s * 1000.0) {
        reset(ClockResetReason::time_went_backwards);
        result = ClockSyncUpdate::reset;
      } else if (static_cast<double>(d) * 1e-3 > ahead_max) {
        reset(ClockResetReason::time_jumped_forward);
        result = ClockSyncUpdate::reset;
      } else if (envelope_jumped(time_boot_ms, t_recv)) {
        reset(ClockResetReason::envelope_jump);
        result = ClockSyncUpdate::reset;
      } else if (d > 0) {
        if (time_boot_ms < newest_raw_) {
          ++stats_.wraps;
          result = ClockSyncUpdate::wrapped;
        }
        newest_ms_ += d;
        newest_raw_ = time_boot_ms;
        newest_recv_t_ = t_recv;
      }
    }
    if (!have_stamp_) {
      // The first stamp (after a reset): the wrap count from TIMESYNC when known, else 0.
      const std::int64_t k =
          ts_map_.valid ? std::max<std::int64_t>(0, wraps_between(ts_map_.to_autopilot(t_recv), time_boot_ms * 1e-3)) : 0;
      newest_ms_ = static_cast<std::int64_t>(time_boot_ms) + k * wrap_ms;
      newest_raw_ = time_boot_ms;
      newest_recv_t_ = t_recv;
      have_stamp_ = true;
    }
    ++stats_.stamps;
    add_envelope(t_recv - autopilot_time(time_boot_ms), t_recv);
    if (!(jump_count_ > 0) && envelope_valid(t_recv)) envelope_ref_ = envelope(t_recv);
    return result;
  }

  /// The autopilot time (s since its boot, unwrapped) of a stamp near the newest one seen.
  double autopilot_time(std::uint32_t time_boot_ms) const noexcept {
    if (!have_stamp_) return static_cast<double>(time_boot_ms) * 1e-3;
    return static_cast<double>(newest_ms_ + serial_delta(time_boot_ms)) * 1e-3;
  }

  // ---- the map ---------------------------------------------------------------------------
  ClockSyncStatus status() const noexcept {
    if (ts_map_.valid && sample_count_ >= p_.min_replies && ts_consistent_) return ClockSyncStatus::timesync;
    if (envelope_valid(last_t_)) return ClockSyncStatus::fallback;
    return ClockSyncStatus::unsynced;
  }
  /// The map in use (valid = false while unsynced).
  ClockMap map() const noexcept {
    switch (status()) {
      case ClockSyncStatus::timesync: return ts_map_;
      case ClockSyncStatus::fallback: {
        ClockMap m;
        m.offset = envelope(last_t_) - p_.fallback_latency_s;
        m.valid = true;
        return m;
      }
      case ClockSyncStatus::unsynced: break;
    }
    return ClockMap{};
  }
  /// The TIMESYNC map alone (valid once a reply was accepted), whatever status() is.
  const ClockMap& timesync_map() const noexcept { return ts_map_; }
  /// The lower envelope min(t_receive - a) over the window ending at the newest stamp (NaN none).
  double envelope_offset() const noexcept {
    return envelope_valid(last_t_) ? envelope(last_t_) : std::numeric_limits<double>::quiet_NaN();
  }
  /// Our time of a stamp (NaN while unsynced).
  double to_local(std::uint32_t time_boot_ms) const noexcept {
    const ClockMap m = map();
    return m.valid ? m.to_local(autopilot_time(time_boot_ms)) : std::numeric_limits<double>::quiet_NaN();
  }
  /// A worst-case bound on the TIMESYNC estimate's error from delays alone: half the largest
  /// round trip of the replies used (each reply's error is within rtt / 2). NaN without replies.
  double error_bound() const noexcept { return used_rtt_max_ > 0 ? 0.5 * used_rtt_max_ : std::numeric_limits<double>::quiet_NaN(); }
  ClockResetReason reset_reason() const noexcept { return reset_reason_; }
  const ClockSyncStats& stats() const noexcept { return stats_; }

 private:
  struct Sample {
    double a = 0, offset = 0, rtt = 0;
  };

  ClockSyncUpdate reject(ClockSyncUpdate why) noexcept {
    ++stats_.rejected;
    return why;
  }

  // Whole wraps of 2^32 ms between the autopilot's time now (from TIMESYNC) and a stamp just
  // received (0 unless the rest is a plausible latency: tc1 on another clock must not re-base).
  std::int64_t wraps_between(double a_now, double a_stamp) const noexcept {
    const double w = static_cast<double>(wrap_ms) * 1e-3;
    const double k = std::round((a_now - a_stamp) / w);
    if (!std::isfinite(k) || std::abs(k) > 1e6) return 0;
    const double rest = a_now - a_stamp - k * w;
    return rest >= -p_.consistency_tolerance_s && rest <= p_.max_latency_s ? static_cast<std::int64_t>(k) : 0;
  }

  std::int64_t serial_delta(std::uint32_t ms) const noexcept {
    const std::uint32_t d = ms - newest_raw_;  // modulo 2^32
    return d >= 0x80000000u ? static_cast<std::int64_t>(d) - wrap_ms : static_cast<std::int64_t>(d);
  }

  // The envelope_jump rule (fallback only; TIMESYNC has its own): is this stamp one more of a
  // run, envelope_jump_hold_s long and at least 3 stamps, each later than the envelope known
  // before the run (envelope_ref_, kept through a link outage) by more than max_latency_s?
  bool envelope_jumped(std::uint32_t time_boot_ms, double t_recv) noexcept {
    const double value = t_recv - autopilot_time(time_boot_ms);
    if (status() == ClockSyncStatus::timesync || !std::isfinite(envelope_ref_) || !(value > envelope_ref_ + p_.max_latency_s)) {
      jump_count_ = 0;
      return false;
    }
    if (jump_count_++ == 0) jump_since_ = t_recv;
    return jump_count_ >= 3 && t_recv - jump_since_ >= p_.envelope_jump_hold_s;
  }

  void reset(ClockResetReason why) noexcept {
    reset_reason_ = why;
    newest_recv_t_ = 0;
    ++stats_.resets;
    have_stamp_ = false;
    newest_ms_ = 0;
    newest_raw_ = 0;
    clear_envelope();
    sample_count_ = sample_next_ = 0;
    ts_map_ = ClockMap{};
    ts_consistent_ = true;
    used_rtt_max_ = 0;
    jumps_ = 0;
  }

  // The minimum-RTT reply of each group of `group` consecutive replies (newest-aligned), then
  // a least-squares line offset(a) through them.
  void fit() noexcept {
    std::array<Sample, ClockSyncParams::max_window> pts{};
    int n = 0;
    const int g = p_.group;
    const int groups = std::max(1, sample_count_ / g);
    used_rtt_max_ = 0;
    for (int k = 0; k < groups; ++k) {
      const Sample* best = nullptr;
      for (int j = 0; j < g && k * g + j < sample_count_; ++j) {
        const int idx = ((sample_next_ - 1 - (k * g + j)) % p_.window + p_.window) % p_.window;
        if (best == nullptr || samples_[idx].rtt < best->rtt) best = &samples_[idx];
      }
      if (best == nullptr) continue;
      pts[n++] = *best;
      used_rtt_max_ = std::max(used_rtt_max_, best->rtt);
    }
    double ma = 0, mo = 0;
    for (int i = 0; i < n; ++i) ma += pts[i].a, mo += pts[i].offset;
    ma /= n;
    mo /= n;
    double saa = 0, sao = 0, amin = pts[0].a, amax = pts[0].a;
    for (int i = 0; i < n; ++i) {
      saa += (pts[i].a - ma) * (pts[i].a - ma);
      sao += (pts[i].a - ma) * (pts[i].offset - mo);
      amin = std::min(amin, pts[i].a);
      amax = std::max(amax, pts[i].a);
    }
    double drift = 0;
    if (n >= 2 && amax - amin >= p_.min_drift_span_s && saa > 0) drift = std::clamp(sao / saa, -p_.max_drift, p_.max_drift);
    ts_map_ = ClockMap{mo, drift, ma, true};
  }

  // A boot clock's offset can never be later than the envelope (every message is received
  // after it was stamped).
  bool consistent(double t) noexcept {
    ts_consistent_ = true;
    if (!ts_map_.valid || !envelope_valid(t)) return true;
    const double ts_offset = t - ts_map_.to_autopilot(t);
    const double env = envelope(t);
    ts_consistent_ = ts_offset <= env + p_.consistency_tolerance_s && ts_offset >= env - p_.max_latency_s;
    return ts_consistent_;
  }

  // ---- the lower envelope: the minimum per bucket of window / buckets seconds ----
  static constexpr int buckets = 10;
  double bucket_len() const noexcept { return p_.fallback_window_s / buckets; }
  void clear_envelope() noexcept {
    for (auto& b : bucket_) b = Bucket{};
    envelope_ref_ = std::numeric_limits<double>::quiet_NaN();
    jump_count_ = 0;
  }
  void add_envelope(double value, double t) noexcept {
    if (!std::isfinite(value)) return;
    last_t_ = std::max(last_t_, t);
    const auto idx = static_cast<std::int64_t>(std::floor(t / bucket_len()));
    Bucket& b = bucket_[static_cast<std::size_t>(((idx % buckets) + buckets) % buckets)];
    if (!b.used || b.index != idx) b = Bucket{idx, value, true};
    else b.min = std::min(b.min, value);
    if (ts_map_.valid) consistent(t);
  }
  bool envelope_valid(double t) const noexcept { return std::isfinite(envelope(t)); }
  double envelope(double t) const noexcept {
    if (!std::isfinite(t)) return std::numeric_limits<double>::quiet_NaN();
    const auto idx = static_cast<std::int64_t>(std::floor(t / bucket_len()));
    double m = std::numeric_limits<double>::infinity();
    for (const Bucket& b : bucket_)
      if (b.used && b.index > idx - buckets && b.index <= idx) m = std::min(m, b.min);
    return std::isfinite(m) ? m : std::numeric_limits<double>::quiet_NaN();
  }
  struct Bucket {
    std::int64_t index = 0;
    double min = 0;
    bool used = false;
  };

  ClockSyncParams p_;
  std::array<std::int64_t, 8> pending_{};
  std::array<bool, 8> pending_valid_{};
  std::size_t pending_next_ = 0;
  std::array<Sample, ClockSyncParams::max_window> samples_{};
  int sample_next_ = 0, sample_count_ = 0;
  ClockMap ts_map_{};
  bool ts_consistent_ = true;
  double used_rtt_max_ = 0;
  int jumps_ = 0;
  bool have_stamp_ = false;
  std::int64_t newest_ms_ = 0;
  std::uint32_t newest_raw_ = 0;
  double newest_recv_t_ = 0;  ///< our time the newest stamp came
  double envelope_ref_ = std::numeric_limits<double>::quiet_NaN();  ///< the envelope before a run of late stamps
  int jump_count_ = 0;        ///< stamps of the current run later than envelope_ref_ + max_latency_s
  double jump_since_ = 0;     ///< our time the run began
  std::array<Bucket, buckets> bucket_{};
  double last_t_ = -std::numeric_limits<double>::infinity();
  ClockResetReason reset_reason_ = ClockResetReason::none;
  ClockSyncStats stats_{};
};

}  // namespace act::onboard
