// act/vehicle/gimbal.hpp: the simulated camera gimbal of act_vehicle_sim: a two-axis
// (pitch, yaw) gimbal that slews toward its target at a limited rate within its range.
//
// Pitch is horizon-stabilised (relative to the horizontal plane, positive up, as MAVLink's
// gimbal protocol), so the vehicle's roll and pitch never reach the camera. Yaw is the
// motor angle relative to the vehicle's heading (positive right, i.e. clockwise seen from
// above, as NED yaw). A target yaw is either in the vehicle frame (follows the vehicle) or
// in the earth frame (NED heading; the gimbal counter-rotates as the vehicle turns). Each
// axis is an angle target or, when the angle is NaN, a rate target. Both axes move at most
// slew_rate * dt per step (a rate-limited servo: no inertia, no overshoot), pitch clamped
// to [pitch_min, pitch_max], yaw continuous (shortest way round) unless a yaw range is set.
// step() is noexcept and allocates nothing.
#pragma once

#include <act/core/error.hpp>
#include <act/core/frames.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace act::vehicle {

struct GimbalParams {
  double slew_rate_deg = 90;   ///< deg/s, per axis
  double pitch_min_deg = -90;  ///< deg (straight down)
  double pitch_max_deg = 30;   ///< deg
  double yaw_min_deg = -180;   ///< deg, relative to the vehicle; [-180, 180] = continuous
  double yaw_max_deg = 180;    ///< deg

  void validate() const {
    if (!(slew_rate_deg > 0) || !std::isfinite(slew_rate_deg)) throw InvalidParameter("slew_rate_deg", "must be finite and > 0 deg/s");
    if (!(pitch_min_deg >= -90 && pitch_min_deg < pitch_max_deg && pitch_max_deg <= 90))
      throw InvalidParameter("pitch_min_deg", "need -90 <= pitch_min_deg < pitch_max_deg <= 90");
    if (!(yaw_min_deg >= -180 && yaw_min_deg < yaw_max_deg && yaw_max_deg <= 180))
      throw InvalidParameter("yaw_min_deg", "need -180 <= yaw_min_deg < yaw_max_deg <= 180");
  }
};

enum class GimbalYawFrame {
  vehicle,  ///< yaw target relative to the vehicle's heading
  earth,    ///< yaw target is a NED heading (the gimbal holds it while the vehicle turns)
};
constexpr std::string_view to_string(GimbalYawFrame f) noexcept {
  return f == GimbalYawFrame::vehicle ? std::string_view("vehicle") : std::string_view("earth");
}

/// What the gimbal is asked to do (rad, rad/s). An angle of NaN selects the rate.
struct GimbalTarget {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double pitch = 0;         ///< rad, horizon-relative, up positive
  double yaw = 0;           ///< rad, in yaw_frame
  double pitch_rate = nan;  ///< rad/s, used when pitch is NaN
  double yaw_rate = nan;    ///< rad/s, used when yaw is NaN
  GimbalYawFrame yaw_frame = GimbalYawFrame::vehicle;
};

class Gimbal {
 public:
  explicit Gimbal(const GimbalParams& p = {}) : p_(p) {
    p_.validate();
    const double d = frames::pi<double>() / 180;
    rate_ = p_.slew_rate_deg * d;
    pmin_ = p_.pitch_min_deg * d;
    pmax_ = p_.pitch_max_deg * d;
    ymin_ = p_.yaw_min_deg * d;
    ymax_ = p_.yaw_max_deg * d;
    continuous_ = p_.yaw_min_deg <= -180 && p_.yaw_max_deg >= 180;
  }
  const GimbalParams& params() const { return p_; }

  void set_target(const GimbalTarget& t) noexcept { target_ = t; }
  const GimbalTarget& target() const noexcept { return target_; }

  /// Advances dt (s) with the vehicle at NED heading vehicle_yaw (rad).
  void step(double dt, double vehicle_yaw) noexcept {
    const double max_step = rate_ * dt;
    const double p0 = pitch_, y0 = yaw_rel_;
    // Pitch.
    double dp;
    if (std::isfinite(target_.pitch)) {
      dp = std::clamp(target_.pitch, pmin_, pmax_) - pitch_;
    } else {
      dp = (std::isfinite(target_.pitch_rate) ? target_.pitch_rate : 0.0) * dt;
    }
    pitch_ = std::clamp(pitch_ + std::clamp(dp, -max_step, max_step), pmin_, pmax_);
    // Yaw (relative to the vehicle).
    double dy;
    if (std::isfinite(target_.yaw)) {
      double rel = target_.yaw_frame == GimbalYawFrame::earth ? target_.yaw - vehicle_yaw : target_.yaw;
      if (continuous_) {
        dy = frames::wrap_angle(rel - yaw_rel_);
      } else {
        rel = std::clamp(frames::wrap_angle(rel), ymin_, ymax_);
        dy = rel - yaw_rel_;
      }
    } else {
      dy = (std::isfinite(target_.yaw_rate) ? target_.yaw_rate : 0.0) * dt;
    }
    yaw_rel_ += std::clamp(dy, -max_step, max_step);
    yaw_rel_ = continuous_ ? frames::wrap_angle(yaw_rel_) : std::clamp(yaw_rel_, ymin_, ymax_);
    at_pitch_limit_ = pitch_ <= pmin_ + 1e-12 || pitch_ >= pmax_ - 1e-12;
    at_yaw_limit_ = !continuous_ && (yaw_rel_ <= ymin_ + 1e-12 || yaw_rel_ >= ymax_ - 1e-12);
    if (dt > 0) {
      pitch_rate_ = (pitch_ - p0) / dt;
      yaw_rate_ = frames::wrap_angle(yaw_rel_ - y0) / dt;
    }
    vehicle_yaw_ = vehicle_yaw;
  }

  /// Pitch, rad, horizon-relative (up positive).
  double pitch() const noexcept { return pitch_; }
  /// Yaw relative to the vehicle's heading, rad (right positive).
  double yaw_relative() const noexcept { return yaw_rel_; }
  /// Yaw as a NED heading, rad (vehicle heading + relative yaw), at the last step.
  double yaw_earth() const noexcept { return frames::wrap_angle(vehicle_yaw_ + yaw_rel_); }
  double pitch_rate() const noexcept { return pitch_rate_; }
  /// Rate of the relative yaw, rad/s.
  double yaw_rate() const noexcept { return yaw_rate_; }
  bool at_pitch_limit() const noexcept { return at_pitch_limit_; }
  bool at_yaw_limit() const noexcept { return at_yaw_limit_; }

  /// Puts the gimbal at an attitude at once (start-up).
  void reset(double pitch = 0, double yaw_relative = 0) noexcept {
    pitch_ = std::clamp(pitch, pmin_, pmax_);
    yaw_rel_ = frames::wrap_angle(yaw_relative);
    target_ = GimbalTarget{};
    target_.pitch = pitch_;
    target_.yaw = yaw_rel_;
    pitch_rate_ = yaw_rate_ = 0;
  }

 private:
  GimbalParams p_;
  GimbalTarget target_{};
  double rate_ = 0, pmin_ = 0, pmax_ = 0, ymin_ = 0, ymax_ = 0;
  bool continuous_ = true;
  double pitch_ = 0, yaw_rel_ = 0, vehicle_yaw_ = 0;
  double pitch_rate_ = 0, yaw_rate_ = 0;
  bool at_pitch_limit_ = false, at_yaw_limit_ = false;
};

}  // namespace act::vehicle
