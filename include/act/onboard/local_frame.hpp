// act/onboard/local_frame.hpp: act's world frame W on the autopilot's local frame, and the
// conversions at the MAVLink boundary (docs/onboard.md, "Frames").
//
// The autopilot reports LOCAL_POSITION_NED in its local NED frame L (x north, y east, z down,
// origin where its estimator started) and HOME_POSITION's x, y, z in L: the take-off point on
// the ground. act's W is ENU with its origin at home, on the ground (z_W = 0 is the floor the
// viewpoint's min height and the geofence's altitudes refer to):
//
//   p_W = ned_to_enu(p_L - home_L)          p_L = enu_to_ned(p_W) + home_L
//   v_W = ned_to_enu(v_L)  (same for accelerations)
//   yaw_W = pi/2 - yaw_L  (ENU yaw from east CCW; NED yaw from north CW), yaw_rate_W = -yaw_rate_L
//
// A setpoint from a reference state (act::planning::DroneState in W) is one
// SET_POSITION_TARGET_LOCAL_NED in MAV_FRAME_LOCAL_NED with position, velocity and
// acceleration as whole groups and the yaw (type_mask = YAW_RATE_IGNORE, 0x0800): the
// autopilot's position controller gets the min-snap reference with its feed-forward terms.
// Everything here is noexcept and allocation-free; every conversion is tested
// (tests/onboard/test_local_frame.cpp).
#pragma once

#include <act/core/frames.hpp>
#include <act/mavlink/enums.hpp>
#include <act/mavlink/messages.hpp>
#include <act/planning/drone_state.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>

namespace act::onboard {

using Vec3 = Eigen::Vector3d;

/// The offset between W (ENU, origin at home on the ground) and the autopilot's local NED
/// frame: home's position in L.
struct LocalFrame {
  Vec3 home_ned = Vec3::Zero();  ///< m, HOME_POSITION x, y, z (NED, L)

  Vec3 to_world(const Vec3& p_ned) const noexcept { return frames::ned_to_enu<double>(p_ned - home_ned); }
  Vec3 to_ned(const Vec3& p_world) const noexcept { return frames::enu_to_ned<double>(p_world) + home_ned; }
  static Vec3 vector_to_world(const Vec3& v_ned) noexcept { return frames::ned_to_enu<double>(v_ned); }
  static Vec3 vector_to_ned(const Vec3& v_world) noexcept { return frames::enu_to_ned<double>(v_world); }
  /// Yaw (ENU, any real value) -> NED yaw in (-pi, pi].
  static double yaw_to_ned(double yaw_world) noexcept { return frames::yaw_enu_to_ned(yaw_world); }
  static double yaw_to_world(double yaw_ned) noexcept { return frames::yaw_ned_to_enu(yaw_ned); }
};

/// The vehicle as telemetry reports it, in W (the estimate: for safety checks and logs, never
/// the start of a re-plan; act/planning/timed_plan.hpp says why).
struct VehicleEstimate {
  Vec3 position = Vec3::Zero();  ///< m, W
  Vec3 velocity = Vec3::Zero();  ///< m/s, W
  double yaw = 0;                ///< rad, ENU
  double roll = 0, pitch = 0;    ///< rad, FRD body relative to NED (as ATTITUDE reports)
  double yaw_rate = 0;           ///< rad/s, ENU (counter-clockwise positive)
  std::uint32_t position_time_boot_ms = 0;  ///< autopilot time of the position
  double position_received = -1;  ///< s, our clock, when it arrived (< 0: never)
  double attitude_received = -1;
  bool valid() const noexcept { return position_received >= 0 && position.allFinite(); }
};

inline void apply(const mavlink::LocalPositionNed& m, const LocalFrame& f, double t, VehicleEstimate& v) noexcept {
  const Vec3 p(m.x, m.y, m.z), vel(m.vx, m.vy, m.vz);
  if (!p.allFinite() || !vel.allFinite()) return;  // an estimator without a fix sends NaN
  v.position = f.to_world(p);
  v.velocity = LocalFrame::vector_to_world(vel);
  v.position_time_boot_ms = m.time_boot_ms;
  v.position_received = t;
}

inline void apply(const mavlink::Attitude& m, double t, VehicleEstimate& v) noexcept {
  if (!std::isfinite(m.roll) || !std::isfinite(m.pitch) || !std::isfinite(m.yaw)) return;
  v.roll = m.roll;
  v.pitch = m.pitch;
  v.yaw = LocalFrame::yaw_to_world(m.yaw);
  v.yaw_rate = std::isfinite(m.yawspeed) ? -double(m.yawspeed) : 0.0;  // body z down vs up (level)
  v.attitude_received = t;
}

/// type_mask of act's setpoints: position, velocity, acceleration and yaw; the yaw rate ignored.
inline constexpr std::uint16_t setpoint_type_mask = mavlink::position_target_typemask::yaw_rate_ignore;
/// The setpoint that makes the autopilot track `ref` (W): position, velocity, acceleration
/// and yaw in MAV_FRAME_LOCAL_NED.
inline mavlink::SetPositionTargetLocalNed setpoint_from_reference(const planning::DroneState<double>& ref,
                                                                  const LocalFrame& f, std::uint32_t time_boot_ms,
                                                                  std::uint8_t target_system,
                                                                  std::uint8_t target_component) noexcept {
  mavlink::SetPositionTargetLocalNed s;
  const Vec3 p = f.to_ned(ref.position), v = LocalFrame::vector_to_ned(ref.velocity),
             a = LocalFrame::vector_to_ned(ref.acceleration);
  s.time_boot_ms = time_boot_ms;
  s.x = static_cast<float>(p.x());
  s.y = static_cast<float>(p.y());
  s.z = static_cast<float>(p.z());
  s.vx = static_cast<float>(v.x());
  s.vy = static_cast<float>(v.y());
  s.vz = static_cast<float>(v.z());
  s.afx = static_cast<float>(a.x());
  s.afy = static_cast<float>(a.y());
  s.afz = static_cast<float>(a.z());
  s.yaw = static_cast<float>(LocalFrame::yaw_to_ned(ref.yaw));
  s.yaw_rate = static_cast<float>(-ref.yaw_rate);  // sent for logs; ignored by the type mask
  s.type_mask = setpoint_type_mask;
  s.target_system = target_system;
  s.target_component = target_component;
  s.coordinate_frame = static_cast<std::uint8_t>(mavlink::MavFrame::local_ned);
  return s;
}

/// A hold at `position` (W) facing `yaw` (ENU): the same whole groups with zero velocity and
/// zero acceleration, so the autopilot brakes to the point with its own controller.
inline mavlink::SetPositionTargetLocalNed hold_setpoint(const Vec3& position, double yaw, const LocalFrame& f,
                                                        std::uint32_t time_boot_ms, std::uint8_t target_system,
                                                        std::uint8_t target_component) noexcept {
  planning::DroneState<double> r;
  r.position = position;
  r.yaw = yaw;
  return setpoint_from_reference(r, f, time_boot_ms, target_system, target_component);
}

/// The reference a setpoint encodes, back in W (for checking the autopilot's echo,
/// POSITION_TARGET_LOCAL_NED, against what was sent).
inline Vec3 setpoint_position_world(float x, float y, float z, const LocalFrame& f) noexcept {
  return f.to_world(Vec3(x, y, z));
}

}  // namespace act::onboard
