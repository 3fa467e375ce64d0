// act/mavlink/enums.hpp: the MAVLink enumerations act uses, values from the official
// common.xml / minimal.xml (mavlink/mavlink, message_definitions/v1.0; cross-checked against
// the generated node-mavlink mappings, mavlink-mappings 1.0.21). Value enums are enum classes
// with snake_case cases (the XML name without its prefix) and to_string(); bit masks are
// constexpr constants in a namespace, because message fields carry them OR-ed together.
// Message fields stay plain integers, as in the XML; raw(e) gives an enum's integer.
// Only the entries act uses are listed; any other value passes through the fields untouched.
#pragma once

#include <cstdint>
#include <string_view>
#include <type_traits>

namespace act::mavlink {

/// The integer of an enum value, for a message field: cmd.command = raw(MavCmd::nav_land).
template <class E>
constexpr std::underlying_type_t<E> raw(E e) noexcept {
  return static_cast<std::underlying_type_t<E>>(e);
}

/// MAV_CMD: the commands act sends in COMMAND_LONG.command.
enum class MavCmd : std::uint16_t {
  nav_loiter_unlim = 17,              ///< MAV_CMD_NAV_LOITER_UNLIM
  nav_return_to_launch = 20,          ///< MAV_CMD_NAV_RETURN_TO_LAUNCH
  nav_land = 21,                      ///< MAV_CMD_NAV_LAND
  nav_takeoff = 22,                   ///< MAV_CMD_NAV_TAKEOFF (param7: altitude, m)
  do_set_mode = 176,                  ///< MAV_CMD_DO_SET_MODE (param1 base mode, param2 custom, param3 sub)
  do_mount_configure = 204,           ///< MAV_CMD_DO_MOUNT_CONFIGURE (deprecated; gimbal v1)
  do_mount_control = 205,             ///< MAV_CMD_DO_MOUNT_CONTROL (deprecated; gimbal v1)
  component_arm_disarm = 400,         ///< MAV_CMD_COMPONENT_ARM_DISARM (param1: 1 arm, 0 disarm)
  set_message_interval = 511,         ///< MAV_CMD_SET_MESSAGE_INTERVAL (param1 id, param2 us)
  request_message = 512,              ///< MAV_CMD_REQUEST_MESSAGE (param1 id)
  do_gimbal_manager_pitchyaw = 1000,  ///< MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW
  do_gimbal_manager_configure = 1001, ///< MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE
};
constexpr std::string_view to_string(MavCmd e) noexcept {
  switch (e) {
    case MavCmd::nav_loiter_unlim: return "nav_loiter_unlim";
    case MavCmd::nav_return_to_launch: return "nav_return_to_launch";
    case MavCmd::nav_land: return "nav_land";
    case MavCmd::nav_takeoff: return "nav_takeoff";
    case MavCmd::do_set_mode: return "do_set_mode";
    case MavCmd::do_mount_configure: return "do_mount_configure";
    case MavCmd::do_mount_control: return "do_mount_control";
    case MavCmd::component_arm_disarm: return "component_arm_disarm";
    case MavCmd::set_message_interval: return "set_message_interval";
    case MavCmd::request_message: return "request_message";
    case MavCmd::do_gimbal_manager_pitchyaw: return "do_gimbal_manager_pitchyaw";
    case MavCmd::do_gimbal_manager_configure: return "do_gimbal_manager_configure";
  }
  return "unknown";
}

/// MAV_RESULT: COMMAND_ACK.result.
enum class MavResult : std::uint8_t {
  accepted = 0,
  temporarily_rejected = 1,
  denied = 2,
  unsupported = 3,
  failed = 4,
  in_progress = 5,
  cancelled = 6,
  command_long_only = 7,
  command_int_only = 8,
  command_unsupported_mav_frame = 9,
};
constexpr std::string_view to_string(MavResult e) noexcept {
  switch (e) {
    case MavResult::accepted: return "accepted";
    case MavResult::temporarily_rejected: return "temporarily_rejected";
    case MavResult::denied: return "denied";
    case MavResult::unsupported: return "unsupported";
    case MavResult::failed: return "failed";
    case MavResult::in_progress: return "in_progress";
    case MavResult::cancelled: return "cancelled";
    case MavResult::command_long_only: return "command_long_only";
    case MavResult::command_int_only: return "command_int_only";
    case MavResult::command_unsupported_mav_frame: return "command_unsupported_mav_frame";
  }
  return "unknown";
}

/// MAV_MODE_FLAG bits: HEARTBEAT.base_mode.
namespace mav_mode_flag {
inline constexpr std::uint8_t custom_mode_enabled = 1;
inline constexpr std::uint8_t test_enabled = 2;
inline constexpr std::uint8_t auto_enabled = 4;
inline constexpr std::uint8_t guided_enabled = 8;
inline constexpr std::uint8_t stabilize_enabled = 16;
inline constexpr std::uint8_t hil_enabled = 32;
inline constexpr std::uint8_t manual_input_enabled = 64;
inline constexpr std::uint8_t safety_armed = 128;
}  // namespace mav_mode_flag

/// MAV_FRAME: coordinate frames (SET_POSITION_TARGET_LOCAL_NED.coordinate_frame).
enum class MavFrame : std::uint8_t {
  global = 0,
  local_ned = 1,  ///< x north, y east, z down, origin fixed to the earth (the EKF origin)
  mission = 2,
  global_relative_alt = 3,
  local_enu = 4,
  global_int = 5,
  global_relative_alt_int = 6,
  local_offset_ned = 7,
  body_ned = 8,          ///< deprecated
  body_offset_ned = 9,   ///< deprecated
  global_terrain_alt = 10,
  global_terrain_alt_int = 11,
  body_frd = 12,
};
constexpr std::string_view to_string(MavFrame e) noexcept {
  switch (e) {
    case MavFrame::global: return "global";
    case MavFrame::local_ned: return "local_ned";
    case MavFrame::mission: return "mission";
    case MavFrame::global_relative_alt: return "global_relative_alt";
    case MavFrame::local_enu: return "local_enu";
    case MavFrame::global_int: return "global_int";
    case MavFrame::global_relative_alt_int: return "global_relative_alt_int";
    case MavFrame::local_offset_ned: return "local_offset_ned";
    case MavFrame::body_ned: return "body_ned";
    case MavFrame::body_offset_ned: return "body_offset_ned";
    case MavFrame::global_terrain_alt: return "global_terrain_alt";
    case MavFrame::global_terrain_alt_int: return "global_terrain_alt_int";
    case MavFrame::body_frd: return "body_frd";
  }
  return "unknown";
}

/// MAV_TYPE: HEARTBEAT.type (the entries act meets; others pass through as integers).
enum class MavType : std::uint8_t {
  generic = 0,
  fixed_wing = 1,
  quadrotor = 2,
  coaxial = 3,
  helicopter = 4,
  gcs = 6,
  hexarotor = 13,
  octorotor = 14,
  tricopter = 15,
  onboard_controller = 18,
  vtol_tiltrotor = 21,
  gimbal = 26,
  dodecarotor = 29,
  camera = 30,
  decarotor = 35,
  generic_multirotor = 43,
};
constexpr std::string_view to_string(MavType e) noexcept {
  switch (e) {
    case MavType::generic: return "generic";
    case MavType::fixed_wing: return "fixed_wing";
    case MavType::quadrotor: return "quadrotor";
    case MavType::coaxial: return "coaxial";
    case MavType::helicopter: return "helicopter";
    case MavType::gcs: return "gcs";
    case MavType::hexarotor: return "hexarotor";
    case MavType::octorotor: return "octorotor";
    case MavType::tricopter: return "tricopter";
    case MavType::onboard_controller: return "onboard_controller";
    case MavType::vtol_tiltrotor: return "vtol_tiltrotor";
    case MavType::gimbal: return "gimbal";
    case MavType::dodecarotor: return "dodecarotor";
    case MavType::camera: return "camera";
    case MavType::decarotor: return "decarotor";
    case MavType::generic_multirotor: return "generic_multirotor";
  }
  return "unknown";
}

/// MAV_AUTOPILOT: HEARTBEAT.autopilot.
enum class MavAutopilot : std::uint8_t {
  generic = 0,
  ardupilotmega = 3,  ///< ArduPilot (custom_mode: modes.hpp, ardupilot::CopterMode for copters)
  invalid = 8,        ///< not a flight controller (a GCS, a companion computer)
  px4 = 12,           ///< PX4 (custom_mode: modes.hpp, px4::)
};
constexpr std::string_view to_string(MavAutopilot e) noexcept {
  switch (e) {
    case MavAutopilot::generic: return "generic";
    case MavAutopilot::ardupilotmega: return "ardupilotmega";
    case MavAutopilot::invalid: return "invalid";
    case MavAutopilot::px4: return "px4";
  }
  return "unknown";
}

/// MAV_STATE: HEARTBEAT.system_status.
enum class MavState : std::uint8_t {
  uninit = 0,
  boot = 1,
  calibrating = 2,
  standby = 3,
  active = 4,
  critical = 5,
  emergency = 6,
  poweroff = 7,
  flight_termination = 8,
};
constexpr std::string_view to_string(MavState e) noexcept {
  switch (e) {
    case MavState::uninit: return "uninit";
    case MavState::boot: return "boot";
    case MavState::calibrating: return "calibrating";
    case MavState::standby: return "standby";
    case MavState::active: return "active";
    case MavState::critical: return "critical";
    case MavState::emergency: return "emergency";
    case MavState::poweroff: return "poweroff";
    case MavState::flight_termination: return "flight_termination";
  }
  return "unknown";
}

/// MAV_LANDED_STATE: EXTENDED_SYS_STATE.landed_state.
enum class MavLandedState : std::uint8_t { undefined = 0, on_ground = 1, in_air = 2, takeoff = 3, landing = 4 };
constexpr std::string_view to_string(MavLandedState e) noexcept {
  switch (e) {
    case MavLandedState::undefined: return "undefined";
    case MavLandedState::on_ground: return "on_ground";
    case MavLandedState::in_air: return "in_air";
    case MavLandedState::takeoff: return "takeoff";
    case MavLandedState::landing: return "landing";
  }
  return "unknown";
}

/// MAV_VTOL_STATE: EXTENDED_SYS_STATE.vtol_state.
enum class MavVtolState : std::uint8_t { undefined = 0, transition_to_fw = 1, transition_to_mc = 2, mc = 3, fw = 4 };
constexpr std::string_view to_string(MavVtolState e) noexcept {
  switch (e) {
    case MavVtolState::undefined: return "undefined";
    case MavVtolState::transition_to_fw: return "transition_to_fw";
    case MavVtolState::transition_to_mc: return "transition_to_mc";
    case MavVtolState::mc: return "mc";
    case MavVtolState::fw: return "fw";
  }
  return "unknown";
}

/// MAV_SEVERITY: STATUSTEXT.severity (RFC-5424 levels).
enum class MavSeverity : std::uint8_t {
  emergency = 0,
  alert = 1,
  critical = 2,
  error = 3,
  warning = 4,
  notice = 5,
  info = 6,
  debug = 7,
};
constexpr std::string_view to_string(MavSeverity e) noexcept {
  switch (e) {
    case MavSeverity::emergency: return "emergency";
    case MavSeverity::alert: return "alert";
    case MavSeverity::critical: return "critical";
    case MavSeverity::error: return "error";
    case MavSeverity::warning: return "warning";
    case MavSeverity::notice: return "notice";
    case MavSeverity::info: return "info";
    case MavSeverity::debug: return "debug";
  }
  return "unknown";
}

/// POSITION_TARGET_TYPEMASK bits: SET_POSITION_TARGET_LOCAL_NED.type_mask; a set bit means
/// "ignore this field".
namespace position_target_typemask {
inline constexpr std::uint16_t x_ignore = 1;
inline constexpr std::uint16_t y_ignore = 2;
inline constexpr std::uint16_t z_ignore = 4;
inline constexpr std::uint16_t vx_ignore = 8;
inline constexpr std::uint16_t vy_ignore = 16;
inline constexpr std::uint16_t vz_ignore = 32;
inline constexpr std::uint16_t ax_ignore = 64;
inline constexpr std::uint16_t ay_ignore = 128;
inline constexpr std::uint16_t az_ignore = 256;
inline constexpr std::uint16_t force_set = 512;  ///< afx..afz are forces, not accelerations
inline constexpr std::uint16_t yaw_ignore = 1024;
inline constexpr std::uint16_t yaw_rate_ignore = 2048;
inline constexpr std::uint16_t position_ignore = x_ignore | y_ignore | z_ignore;
inline constexpr std::uint16_t velocity_ignore = vx_ignore | vy_ignore | vz_ignore;
inline constexpr std::uint16_t acceleration_ignore = ax_ignore | ay_ignore | az_ignore;
}  // namespace position_target_typemask

/// GIMBAL_MANAGER_FLAGS bits (uint32 fields of the gimbal manager messages).
namespace gimbal_manager_flags {
inline constexpr std::uint32_t retract = 1;
inline constexpr std::uint32_t neutral = 2;
inline constexpr std::uint32_t roll_lock = 4;
inline constexpr std::uint32_t pitch_lock = 8;
inline constexpr std::uint32_t yaw_lock = 16;  ///< yaw relative to north (earth frame)
inline constexpr std::uint32_t yaw_in_vehicle_frame = 32;
inline constexpr std::uint32_t yaw_in_earth_frame = 64;
inline constexpr std::uint32_t accepts_yaw_in_earth_frame = 128;
inline constexpr std::uint32_t rc_exclusive = 256;
inline constexpr std::uint32_t rc_mixed = 512;
}  // namespace gimbal_manager_flags

/// GIMBAL_DEVICE_FLAGS bits (GIMBAL_DEVICE_ATTITUDE_STATUS.flags, uint16).
namespace gimbal_device_flags {
inline constexpr std::uint16_t retract = 1;
inline constexpr std::uint16_t neutral = 2;
inline constexpr std::uint16_t roll_lock = 4;
inline constexpr std::uint16_t pitch_lock = 8;
inline constexpr std::uint16_t yaw_lock = 16;
inline constexpr std::uint16_t yaw_in_vehicle_frame = 32;
inline constexpr std::uint16_t yaw_in_earth_frame = 64;
inline constexpr std::uint16_t accepts_yaw_in_earth_frame = 128;
inline constexpr std::uint16_t rc_exclusive = 256;
inline constexpr std::uint16_t rc_mixed = 512;
}  // namespace gimbal_device_flags

/// GIMBAL_DEVICE_ERROR_FLAGS bits (GIMBAL_DEVICE_ATTITUDE_STATUS.failure_flags).
namespace gimbal_device_error_flags {
inline constexpr std::uint32_t at_roll_limit = 1;
inline constexpr std::uint32_t at_pitch_limit = 2;
inline constexpr std::uint32_t at_yaw_limit = 4;
inline constexpr std::uint32_t encoder_error = 8;
inline constexpr std::uint32_t power_error = 16;
inline constexpr std::uint32_t motor_error = 32;
inline constexpr std::uint32_t software_error = 64;
inline constexpr std::uint32_t comms_error = 128;
inline constexpr std::uint32_t calibration_running = 256;
inline constexpr std::uint32_t no_manager = 512;
}  // namespace gimbal_device_error_flags

/// MAV_COMPONENT: component ids (a frame's compid, target_component).
namespace mav_component {
inline constexpr std::uint8_t all = 0;                 ///< MAV_COMP_ID_ALL (broadcast)
inline constexpr std::uint8_t autopilot1 = 1;          ///< MAV_COMP_ID_AUTOPILOT1
inline constexpr std::uint8_t camera = 100;            ///< MAV_COMP_ID_CAMERA
inline constexpr std::uint8_t gimbal = 154;            ///< MAV_COMP_ID_GIMBAL
inline constexpr std::uint8_t onboard_computer = 191;  ///< MAV_COMP_ID_ONBOARD_COMPUTER
}  // namespace mav_component

}  // namespace act::mavlink
