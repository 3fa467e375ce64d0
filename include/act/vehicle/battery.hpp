// act/vehicle/battery.hpp: the simulated flight battery of act_vehicle_sim (what SYS_STATUS
// reports). A documented model, not a cell chemistry:
//
//   current     I = I_hover (thrust / hover_thrust)^1.5  when armed (rotor power ~ T^1.5),
//               I_idle when disarmed;  I_hover = drain_pct_per_min / 100 / 60 * capacity (A)
//               so that hovering drains exactly drain_pct_per_min
//   remaining   dr/dt = -I / (capacity_mah * 3.6)                      (r in [0, 1])
//   voltage     V = cells (v_empty + (v_full - v_empty) r) - I R_internal
//
// step() is noexcept and allocates nothing.
#pragma once

#include <act/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace act::vehicle {

struct BatteryParams {
  double capacity_mah = 5000;       ///< mAh
  int cells = 4;                    ///< series cells (4S LiPo)
  double start_remaining = 1.0;     ///< fraction at start, [0, 1]
  double drain_pct_per_min = 4.0;   ///< % of capacity per minute while hovering (25 min hover)
  double idle_current_a = 0.5;      ///< A while disarmed (avionics)
  double cell_full_v = 4.2;         ///< V per cell at r = 1
  double cell_empty_v = 3.5;        ///< V per cell at r = 0
  double internal_resistance_ohm = 0.02;

  void validate() const {
    if (!(capacity_mah > 0) || !std::isfinite(capacity_mah)) throw InvalidParameter("capacity_mah", "must be finite and > 0");
    if (cells < 1 || cells > 14) throw InvalidParameter("cells", "must be in [1, 14]");
    if (!(start_remaining >= 0 && start_remaining <= 1)) throw InvalidParameter("start_remaining", "must be in [0, 1]");
    if (!(drain_pct_per_min >= 0 && drain_pct_per_min <= 100)) throw InvalidParameter("drain_pct_per_min", "must be in [0, 100] %/min");
    if (!(idle_current_a >= 0) || !std::isfinite(idle_current_a)) throw InvalidParameter("idle_current_a", "must be finite and >= 0");
    if (!(cell_empty_v > 0 && cell_empty_v < cell_full_v && cell_full_v < 5)) throw InvalidParameter("cell_full_v", "need 0 < cell_empty_v < cell_full_v < 5");
    if (!(internal_resistance_ohm >= 0) || !std::isfinite(internal_resistance_ohm)) throw InvalidParameter("internal_resistance_ohm", "must be finite and >= 0");
  }
};

class Battery {
 public:
  explicit Battery(const BatteryParams& p = {}) : p_(p) {
    p_.validate();
    remaining_ = p_.start_remaining;
    hover_current_ = p_.drain_pct_per_min / 100.0 / 60.0 * p_.capacity_mah * 3.6;
  }
  const BatteryParams& params() const { return p_; }

  /// Advances dt (s) at normalised thrust (0..1; hover_thrust at hover) when armed.
  void step(double dt, bool armed, double thrust, double hover_thrust) noexcept {
    const double x = hover_thrust > 0 ? std::max(0.0, thrust) / hover_thrust : 0.0;
    current_ = armed ? hover_current_ * x * std::sqrt(x) : p_.idle_current_a;
    remaining_ = std::max(0.0, remaining_ - current_ * dt / (p_.capacity_mah * 3.6));
  }

  double remaining() const noexcept { return remaining_; }  ///< fraction [0, 1]
  double current_a() const noexcept { return current_; }    ///< A
  double voltage_v() const noexcept {
    const double ocv = p_.cells * (p_.cell_empty_v + (p_.cell_full_v - p_.cell_empty_v) * remaining_);
    return std::max(0.0, ocv - current_ * p_.internal_resistance_ohm);
  }
  double hover_current_a() const noexcept { return hover_current_; }

 private:
  BatteryParams p_;
  double remaining_ = 1, current_ = 0, hover_current_ = 0;
};

}  // namespace act::vehicle
