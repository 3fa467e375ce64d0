// act/vehicle/setpoint_stream.hpp: PX4's offboard "proof of life" on the set-point stream.
//
// PX4 requires the external controller to stream set-points at more than 2 Hz before it
// may switch to OFFBOARD, and enables offboard control only after receiving the signal for
// more than a second (docs.px4.io, flight_modes/offboard: "PX4 requires that the external
// controller provides a continuous 2Hz 'proof of life' signal ... PX4 enables offboard
// control only after receiving the signal for more than a second"). In OFFBOARD, no
// set-point for COM_OF_LOSS_T (default 1 s) is offboard loss (commander's
// offboard_control_signal_lost; HealthAndArmingChecks/checks/offboardCheck.cpp).
//
// Here: a stream is a run of set-points with no gap >= 1 / min_rate_hz (0.5 s). The signal
// is present (switching to OFFBOARD allowed) when the current run has lasted at least
// entry_window_s and the last set-point is younger than 1 / min_rate_hz; it is lost when the
// last set-point is older than loss_timeout_s. (PX4's own offboardCheck.cpp tests only the
// age against COM_OF_LOSS_T; the entry window follows its documentation, and is stricter.)
#pragma once

#include <act/core/error.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

namespace act::vehicle {

struct SetpointStreamParams {
  double min_rate_hz = 2;       ///< Hz; a gap of 1 / min_rate_hz or more breaks the stream
  double entry_window_s = 1;    ///< s the stream must have lasted before OFFBOARD is allowed
  double loss_timeout_s = 1;    ///< s without a set-point = offboard loss (COM_OF_LOSS_T)

  void validate() const {
    if (!(min_rate_hz > 0 && min_rate_hz <= 1000)) throw InvalidParameter("min_rate_hz", "must be in (0, 1000] Hz");
    if (!(entry_window_s >= 0 && entry_window_s <= 60)) throw InvalidParameter("entry_window_s", "must be in [0, 60] s");
    if (!(loss_timeout_s > 0 && loss_timeout_s <= 60)) throw InvalidParameter("loss_timeout_s", "must be in (0, 60] s (COM_OF_LOSS_T range)");
  }
};

class SetpointStream {
 public:
  explicit SetpointStream(const SetpointStreamParams& p = {}) : p_(p) {
    p_.validate();
    max_gap_ = 1.0 / p_.min_rate_hz;
  }
  const SetpointStreamParams& params() const { return p_; }

  /// A valid set-point arrived at t (s).
  void on_setpoint(double t) noexcept {
    if (count_ == 0 || t - last_ >= max_gap_) start_ = t;
    last_ = t;
    ++count_;
  }
  /// Offboard may be entered at t: the stream has lasted entry_window_s and is alive.
  bool signal_present(double t) const noexcept {
    return count_ > 0 && t - last_ < max_gap_ && t - start_ >= p_.entry_window_s - 1e-9;
  }
  /// No set-point for longer than loss_timeout_s at t (or none ever).
  bool lost(double t) const noexcept { return count_ == 0 || t - last_ > p_.loss_timeout_s; }
  /// Seconds since the last set-point (infinity before the first).
  double age(double t) const noexcept { return count_ == 0 ? std::numeric_limits<double>::infinity() : t - last_; }
  /// How long the current run of set-points has lasted at t (0 when broken).
  double run_length(double t) const noexcept { return count_ == 0 || t - last_ >= max_gap_ ? 0.0 : t - start_; }
  std::uint64_t count() const noexcept { return count_; }

 private:
  SetpointStreamParams p_;
  double max_gap_ = 0.5;
  double start_ = 0, last_ = 0;
  std::uint64_t count_ = 0;
};

}  // namespace act::vehicle
