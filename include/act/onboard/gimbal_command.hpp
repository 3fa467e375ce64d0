// act/onboard/gimbal_command.hpp: the cinematographer's gimbal output as MAVLink.
//
// The camera loop gives a pitch (rad, up positive, about the horizontal) and a pan (rad, the
// world yaw of the optical axis, ENU from east CCW) per frame
// (CinematographerOutput::gimbal_pitch / gimbal_yaw). Three ways to send them:
//
//   manager_attitude  GIMBAL_MANAGER_SET_ATTITUDE (gimbal protocol v2, what PX4's gimbal
//                     manager accepts): a quaternion in the earth frame (NED), roll 0,
//                     flags YAW_IN_EARTH_FRAME | YAW_LOCK (the older flag of the same meaning);
//   manager_pitchyaw  GIMBAL_MANAGER_SET_PITCHYAW (ArduPilot 4.3+): pitch and yaw in rad, yaw
//                     in the earth frame (NED heading, clockwise), same flags;
//   mount_control     MAV_CMD_DO_MOUNT_CONTROL (gimbal v1, older set-ups without a manager):
//                     pitch, roll, yaw in degrees, yaw relative to the vehicle's nose
//                     (clockwise), mount mode MAV_MOUNT_MODE_MAVLINK_TARGETING (2).
// Frames: NED yaw = pi/2 - ENU yaw; FRD Euler pitch positive = nose up (docs/onboard.md).
#pragma once

#include <act/core/frames.hpp>
#include <act/mavlink/enums.hpp>
#include <act/mavlink/messages.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <string_view>

namespace act::onboard {

enum class GimbalProtocol : std::uint8_t {
  automatic,         ///< the manager if the autopilot announces one (GIMBAL_MANAGER_STATUS), else mount_control
  manager_attitude,  ///< GIMBAL_MANAGER_SET_ATTITUDE (PX4)
  manager_pitchyaw,  ///< GIMBAL_MANAGER_SET_PITCHYAW (ArduPilot 4.3+)
  mount_control,     ///< MAV_CMD_DO_MOUNT_CONTROL (older set-ups)
  none,              ///< no gimbal commands
};

constexpr std::string_view to_string(GimbalProtocol g) noexcept {
  switch (g) {
    case GimbalProtocol::automatic: return "automatic";
    case GimbalProtocol::manager_attitude: return "manager_attitude";
    case GimbalProtocol::manager_pitchyaw: return "manager_pitchyaw";
    case GimbalProtocol::mount_control: return "mount_control";
    case GimbalProtocol::none: return "none";
  }
  return "unknown";
}

inline constexpr std::uint32_t gimbal_earth_frame_flags =
    mavlink::gimbal_manager_flags::yaw_in_earth_frame | mavlink::gimbal_manager_flags::yaw_lock;

/// Earth-frame (NED) attitude quaternion (w, x, y, z) of a camera at `pitch` (up positive)
/// and world pan `pan_enu`, no roll: R = Rz(yaw_ned) Ry(pitch) in FRD/NED.
inline std::array<float, 4> gimbal_quaternion_ned(double pitch, double pan_enu) noexcept {
  const double yaw_ned = frames::yaw_enu_to_ned(pan_enu);
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw_ned, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY());
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
}

inline mavlink::GimbalManagerSetAttitude gimbal_set_attitude(double pitch, double pan_enu, std::uint8_t target_system,
                                                             std::uint8_t target_component) noexcept {
  mavlink::GimbalManagerSetAttitude m;
  m.flags = gimbal_earth_frame_flags;
  m.q = gimbal_quaternion_ned(pitch, pan_enu);
  const float nan = std::nanf("");
  m.angular_velocity_x = m.angular_velocity_y = m.angular_velocity_z = nan;
  m.target_system = target_system;
  m.target_component = target_component;
  m.gimbal_device_id = 0;  // every gimbal of the manager
  return m;
}

inline mavlink::GimbalManagerSetPitchyaw gimbal_set_pitchyaw(double pitch, double pan_enu, std::uint8_t target_system,
                                                             std::uint8_t target_component) noexcept {
  mavlink::GimbalManagerSetPitchyaw m;
  m.flags = gimbal_earth_frame_flags;
  m.pitch = static_cast<float>(pitch);
  m.yaw = static_cast<float>(frames::yaw_enu_to_ned(pan_enu));
  m.pitch_rate = m.yaw_rate = std::nanf("");
  m.target_system = target_system;
  m.target_component = target_component;
  m.gimbal_device_id = 0;
  return m;
}

/// MAV_CMD_DO_MOUNT_CONTROL: yaw relative to the vehicle's nose (`vehicle_yaw_enu`), clockwise.
inline mavlink::CommandLong gimbal_mount_control(double pitch, double pan_enu, double vehicle_yaw_enu,
                                                 std::uint8_t target_system, std::uint8_t target_component) noexcept {
  constexpr double deg = 180.0 / frames::pi<double>();
  mavlink::CommandLong c;
  c.command = mavlink::raw(mavlink::MavCmd::do_mount_control);
  c.param1 = static_cast<float>(pitch * deg);
  c.param2 = 0.0f;                                                         // roll
  c.param3 = static_cast<float>(-frames::wrap_angle(pan_enu - vehicle_yaw_enu) * deg);  // clockwise from the nose
  c.param7 = 2.0f;  // MAV_MOUNT_MODE_MAVLINK_TARGETING
  c.target_system = target_system;
  c.target_component = target_component;
  return c;
}

}  // namespace act::onboard
