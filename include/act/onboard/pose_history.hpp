// act/onboard/pose_history.hpp: the vehicle's recent poses, to put a camera frame captured at
// our time t into W with the pose the vehicle had at t (issue 12: camera -> body -> world).
//
// Two streams, as the autopilot sends them: positions (LOCAL_POSITION_NED, in W: position and
// velocity) and attitudes (ATTITUDE / ATTITUDE_QUATERNION, as the rotation B (FLU) -> W (ENU),
// act/core/frames.hpp, and the body rates in B), each stamped with the autopilot's own time
// `a` (ClockSync::autopilot_time of its time_boot_ms) and kept in its own fixed ring of
// `capacity` samples. The two are never paired by arrival: a query maps our t to the
// autopilot's a with the ClockMap the producer published (clock_sync.hpp) and interpolates
// each stream at a: the position and velocity linearly, the attitude by slerp, the rates
// linearly. After the newest sample by at most max_extrapolation_s the stream is
// extrapolated (position with the last velocity, attitude with the last body rates); later
// it is stale. Bracketing samples more than max_gap_s apart: gap (a dropped stream is not
// bridged). The query's status is the worse of the two streams' (PoseQueryStatus).
//
// Threads: one producer (the control loop that parses MAVLink: push_*, set_clock, clear) and
// any number of readers (query), without locks: a sequence lock. The producer makes the
// sequence odd, writes, makes it even again (release); a reader reads the sequence (acquire),
// the data, fences (acquire) and rereads the sequence, retrying when it was odd or changed,
// at most max_read_attempts times, then answers `contended`. Every shared word is a
// std::atomic read and written relaxed, so a torn read is only ever a discarded retry, never
// a data race (H.-J. Boehm, "Can seqlocks get along with programming language memory
// models?", 2012). The producer never waits for a reader and never allocates; a reader never
// blocks the producer. Indices are reduced modulo the capacity, so a torn read cannot leave
// the arrays. Capacity is allocated at construction; nothing after.
#pragma once

#include <act/core/error.hpp>
#include <act/core/pose_interpolation.hpp>
#include <act/onboard/clock_sync.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

namespace act::onboard {

struct PoseHistoryParams {
  int capacity = 256;                 ///< samples kept per stream (5.1 s at 50 Hz, 2.6 s at 100 Hz)
  double max_gap_s = 0.1;             ///< s, bracketing samples further apart: gap (5 missed 50 Hz samples)
  double max_extrapolation_s = 0.05;  ///< s past the newest sample still answered (extrapolated); later: stale
  int max_read_attempts = 64;         ///< sequence-lock retries before a query answers `contended`

  void validate() const {
    if (capacity < 2 || capacity > (1 << 20)) throw InvalidParameter("capacity", "must be in [2, 2^20]");
    if (!(max_gap_s > 0) || !std::isfinite(max_gap_s)) throw InvalidParameter("max_gap_s", "must be finite and > 0");
    if (!(max_extrapolation_s >= 0) || !std::isfinite(max_extrapolation_s))
      throw InvalidParameter("max_extrapolation_s", "must be finite and >= 0");
    if (max_read_attempts < 1) throw InvalidParameter("max_read_attempts", "must be >= 1");
  }
};

/// What a query found, best first (a combined status is the worse of the two streams').
enum class PoseQueryStatus : std::uint8_t {
  ok,              ///< interpolated between two samples (or exactly on one)
  extrapolated,    ///< after the newest sample by <= max_extrapolation_s: extrapolated with its velocity / rates
  before_history,  ///< before the oldest sample kept (no pose)
  stale,           ///< after the newest sample by > max_extrapolation_s (no pose)
  gap,             ///< the bracketing samples are > max_gap_s apart (no pose)
  empty,           ///< no sample of the stream yet (no pose)
  no_clock,        ///< no clock map published: our time cannot be put on the autopilot's
  contended,       ///< the producer kept writing through max_read_attempts reads (no pose)
};
constexpr std::string_view to_string(PoseQueryStatus s) noexcept {
  switch (s) {
    case PoseQueryStatus::ok: return "ok";
    case PoseQueryStatus::extrapolated: return "extrapolated";
    case PoseQueryStatus::before_history: return "before_history";
    case PoseQueryStatus::stale: return "stale";
    case PoseQueryStatus::gap: return "gap";
    case PoseQueryStatus::empty: return "empty";
    case PoseQueryStatus::no_clock: return "no_clock";
    case PoseQueryStatus::contended: return "contended";
  }
  return "unknown";
}
constexpr bool has_pose(PoseQueryStatus s) noexcept { return s == PoseQueryStatus::ok || s == PoseQueryStatus::extrapolated; }

/// What a push did.
enum class PosePushStatus : std::uint8_t {
  stored,
  out_of_order,  ///< not after the newest sample of its stream (a duplicate, a late datagram): dropped
  not_finite,    ///< NaN / inf (an estimator without a fix): dropped
};
constexpr std::string_view to_string(PosePushStatus s) noexcept {
  switch (s) {
    case PosePushStatus::stored: return "stored";
    case PosePushStatus::out_of_order: return "out_of_order";
    case PosePushStatus::not_finite: return "not_finite";
  }
  return "unknown";
}

/// The vehicle at one of our times.
struct PoseQuery {
  PoseQueryStatus status = PoseQueryStatus::empty;           ///< the worse of the two below
  PoseQueryStatus position_status = PoseQueryStatus::empty;
  PoseQueryStatus attitude_status = PoseQueryStatus::empty;
  double t = 0;                                              ///< s, our clock (asked)
  double autopilot_time = 0;                                 ///< s, the autopilot's clock (ClockMap)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();        ///< m, W
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();        ///< m/s, W
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< rotation B (FLU) -> W (ENU)
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();      ///< rad/s, B (FLU)
  bool valid() const noexcept { return has_pose(status); }
};

class PoseHistory {
 public:
  explicit PoseHistory(const PoseHistoryParams& p = {})
      : p_((p.validate(), p)),
        pos_(static_cast<std::size_t>(p.capacity), position_stride),
        att_(static_cast<std::size_t>(p.capacity), attitude_stride) {}
  PoseHistory(const PoseHistory&) = delete;
  PoseHistory& operator=(const PoseHistory&) = delete;
  const PoseHistoryParams& params() const noexcept { return p_; }

  // ---- the producer (one thread) -------------------------------------------------------------
  /// A position (W) and velocity (W) at autopilot time a (s).
  PosePushStatus push_position(double a, const Eigen::Vector3d& p_w, const Eigen::Vector3d& v_w) noexcept {
    if (!std::isfinite(a) || !p_w.allFinite() || !v_w.allFinite()) return PosePushStatus::not_finite;
    const double v[position_stride] = {a, p_w.x(), p_w.y(), p_w.z(), v_w.x(), v_w.y(), v_w.z()};
    return push(pos_, v);
  }
  /// An attitude (B -> W, normalised here) and body rates (B) at autopilot time a (s).
  PosePushStatus push_attitude(double a, const Eigen::Quaterniond& q_w_b, const Eigen::Vector3d& rates_b) noexcept {
    if (!std::isfinite(a) || !q_w_b.coeffs().allFinite() || !rates_b.allFinite() || !(q_w_b.norm() > 0.5))
      return PosePushStatus::not_finite;
    const Eigen::Quaterniond q = q_w_b.normalized();
    const double v[attitude_stride] = {a, q.w(), q.x(), q.y(), q.z(), rates_b.x(), rates_b.y(), rates_b.z()};
    return push(att_, v);
  }
  /// The map from the autopilot's clock to ours that queries use (republish when it changes).
  void set_clock(const ClockMap& m) noexcept {
    begin_write();
    clock_[0].store(m.offset, std::memory_order_relaxed);
    clock_[1].store(m.drift, std::memory_order_relaxed);
    clock_[2].store(m.a_ref, std::memory_order_relaxed);
    clock_valid_.store(m.valid, std::memory_order_relaxed);
    end_write();
  }
  /// Forgets every sample (an autopilot reboot: its clock restarted); the clock map is kept.
  void clear() noexcept {
    begin_write();
    pos_.count.store(0, std::memory_order_relaxed);
    att_.count.store(0, std::memory_order_relaxed);
    end_write();
  }

  // ---- readers (any thread) ------------------------------------------------------------------
  /// The pose at our time t. noexcept, no allocation, no lock.
  PoseQuery query(double t) const noexcept {
    PoseQuery q;
    q.t = t;
    for (int attempt = 0; attempt < p_.max_read_attempts; ++attempt) {
      const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
      if ((s1 & 1u) != 0) continue;
      read(t, q);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s1) return q;
    }
    q = PoseQuery{};
    q.t = t;
    q.status = q.position_status = q.attitude_status = PoseQueryStatus::contended;
    return q;
  }
  /// Samples currently kept (producer's view; readers get a momentary value).
  std::size_t position_samples() const noexcept { return kept(pos_); }
  std::size_t attitude_samples() const noexcept { return kept(att_); }

 private:
  static constexpr std::size_t position_stride = 7;  // a, p(3), v(3)
  static constexpr std::size_t attitude_stride = 8;  // a, q(w x y z), rates(3)

  struct Ring {
    Ring(std::size_t capacity, std::size_t stride_)
        : cap(capacity), stride(stride_), data(new std::atomic<double>[capacity * stride_]) {
      for (std::size_t i = 0; i < cap * stride; ++i) data[i].store(0.0, std::memory_order_relaxed);
    }
    std::size_t cap, stride;
    std::unique_ptr<std::atomic<double>[]> data;
    std::atomic<std::uint64_t> count{0};  // samples pushed since the last clear
    double at(std::uint64_t i, std::size_t field) const noexcept {
      return data[(i % cap) * stride + field].load(std::memory_order_relaxed);
    }
  };

  void begin_write() noexcept {
    seq_.store(seq_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
  }
  void end_write() noexcept { seq_.store(seq_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  static std::size_t kept(const Ring& r) noexcept {
    return static_cast<std::size_t>(std::min<std::uint64_t>(r.count.load(std::memory_order_relaxed), r.cap));
  }

  PosePushStatus push(Ring& r, const double* v) noexcept {
    const std::uint64_t n = r.count.load(std::memory_order_relaxed);
    if (n > 0 && !(v[0] > r.at(n - 1, 0))) return PosePushStatus::out_of_order;
    begin_write();
    const std::size_t base = static_cast<std::size_t>(n % r.cap) * r.stride;
    for (std::size_t k = 0; k < r.stride; ++k) r.data[base + k].store(v[k], std::memory_order_relaxed);
    r.count.store(n + 1, std::memory_order_relaxed);
    end_write();
    return PosePushStatus::stored;
  }

  static int rank(PoseQueryStatus s) noexcept { return static_cast<int>(s); }

  // Finds the samples around a in r: lo <= a < hi (or the newest when a is past it).
  struct Bracket {
    PoseQueryStatus status = PoseQueryStatus::empty;
    std::uint64_t lo = 0, hi = 0;
    double w = 0;   // interpolation weight of hi
    double dt = 0;  // extrapolation from lo
  };
  Bracket bracket(const Ring& r, double a) const noexcept {
    Bracket b;
    const std::uint64_t count = r.count.load(std::memory_order_relaxed);
    if (count == 0) return b;
    const std::uint64_t n = std::min<std::uint64_t>(count, r.cap);
    // The search and the weights are act::bracket_time's (shared with the recorded pose log's
    // pose_at); the statuses are the history's.
    const TimeBracket tb = bracket_time([&r](std::uint64_t i) { return r.at(i, 0); }, count - n, count - 1, a);
    b.lo = tb.lo;
    b.hi = tb.hi;
    switch (tb.where) {
      case TimeBracket::Where::before: b.status = PoseQueryStatus::before_history; break;
      case TimeBracket::Where::after:
        b.dt = tb.dt;
        b.status = b.dt == 0 ? PoseQueryStatus::ok
                   : b.dt <= p_.max_extrapolation_s ? PoseQueryStatus::extrapolated
                                                    : PoseQueryStatus::stale;
        break;
      case TimeBracket::Where::inside:
        b.w = tb.w;
        b.status = tb.t1 - tb.t0 <= p_.max_gap_s ? PoseQueryStatus::ok : PoseQueryStatus::gap;
        break;
    }
    return b;
  }

  void read(double t, PoseQuery& q) const noexcept {
    if (!clock_valid_.load(std::memory_order_relaxed) || !std::isfinite(t)) {
      q.status = q.position_status = q.attitude_status = PoseQueryStatus::no_clock;
      return;
    }
    ClockMap m;
    m.offset = clock_[0].load(std::memory_order_relaxed);
    m.drift = clock_[1].load(std::memory_order_relaxed);
    m.a_ref = clock_[2].load(std::memory_order_relaxed);
    m.valid = true;
    const double a = m.to_autopilot(t);
    q.autopilot_time = a;

    const Bracket bp = bracket(pos_, a);
    q.position_status = bp.status;
    if (has_pose(bp.status)) {
      const Eigen::Vector3d p0(pos_.at(bp.lo, 1), pos_.at(bp.lo, 2), pos_.at(bp.lo, 3));
      const Eigen::Vector3d v0(pos_.at(bp.lo, 4), pos_.at(bp.lo, 5), pos_.at(bp.lo, 6));
      if (bp.lo == bp.hi) {
        q.position = p0 + v0 * bp.dt;
        q.velocity = v0;
      } else {
        const Eigen::Vector3d p1(pos_.at(bp.hi, 1), pos_.at(bp.hi, 2), pos_.at(bp.hi, 3));
        const Eigen::Vector3d v1(pos_.at(bp.hi, 4), pos_.at(bp.hi, 5), pos_.at(bp.hi, 6));
        q.position = lerp(p0, p1, bp.w);
        q.velocity = lerp(v0, v1, bp.w);
      }
    }
    const Bracket ba = bracket(att_, a);
    q.attitude_status = ba.status;
    if (has_pose(ba.status)) {
      const Eigen::Quaterniond q0(att_.at(ba.lo, 1), att_.at(ba.lo, 2), att_.at(ba.lo, 3), att_.at(ba.lo, 4));
      const Eigen::Vector3d w0(att_.at(ba.lo, 5), att_.at(ba.lo, 6), att_.at(ba.lo, 7));
      if (ba.lo == ba.hi) {
        const double angle = w0.norm() * ba.dt;
        const Eigen::Quaterniond dq = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w0.normalized()))
                                                : Eigen::Quaterniond::Identity();
        q.attitude = (q0 * dq).normalized();  // body rates: the increment on the right
        q.body_rates = w0;
      } else {
        const Eigen::Quaterniond q1(att_.at(ba.hi, 1), att_.at(ba.hi, 2), att_.at(ba.hi, 3), att_.at(ba.hi, 4));
        const Eigen::Vector3d w1(att_.at(ba.hi, 5), att_.at(ba.hi, 6), att_.at(ba.hi, 7));
        q.attitude = interpolate_attitude(q0, q1, ba.w);
        q.body_rates = lerp(w0, w1, ba.w);
      }
    }
    q.status = rank(q.position_status) >= rank(q.attitude_status) ? q.position_status : q.attitude_status;
  }

  PoseHistoryParams p_;
  Ring pos_, att_;
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<double> clock_[3] = {};
  std::atomic<bool> clock_valid_{false};
};

}  // namespace act::onboard
