// act/mavlink/messages_gimbal.hpp: the gimbal protocol v2 messages act uses (manager
// set-points and status, device attitude), as in the official common.xml; see
// messages_vehicle.hpp for the conventions.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "act/mavlink/fields.hpp"

namespace act::mavlink {

/// GIMBAL_MANAGER_SET_ATTITUDE (#282): gimbal attitude set-point as a quaternion.
struct GimbalManagerSetAttitude {
  static constexpr std::uint32_t msg_id = 282;
  static constexpr std::string_view msg_name = "GIMBAL_MANAGER_SET_ATTITUDE";
  static constexpr std::uint8_t crc_extra = 123;
  static constexpr std::size_t min_length = 35;
  static constexpr std::size_t max_length = 35;

  std::uint32_t flags{};            ///< GIMBAL_MANAGER_FLAGS bits
  std::array<float, 4> q{};         ///< w x y z; NaN = no change (rates only)
  float angular_velocity_x{};       ///< rad/s, NaN ignored
  float angular_velocity_y{};       ///< rad/s
  float angular_velocity_z{};       ///< rad/s
  std::uint8_t target_system{};
  std::uint8_t target_component{};
  std::uint8_t gimbal_device_id{};  ///< 0 all, 1..6 non-MAVLink gimbals, else a component id

  static constexpr auto fields() noexcept {
    using M = GimbalManagerSetAttitude;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, flags), ACT_MAVLINK_FIELD(M, q),
                           ACT_MAVLINK_FIELD(M, angular_velocity_x), ACT_MAVLINK_FIELD(M, angular_velocity_y),
                           ACT_MAVLINK_FIELD(M, angular_velocity_z), ACT_MAVLINK_FIELD(M, target_system),
                           ACT_MAVLINK_FIELD(M, target_component), ACT_MAVLINK_FIELD(M, gimbal_device_id));
  }
};

/// GIMBAL_MANAGER_SET_PITCHYAW (#287): gimbal pitch/yaw set-point (angles and/or rates).
struct GimbalManagerSetPitchyaw {
  static constexpr std::uint32_t msg_id = 287;
  static constexpr std::string_view msg_name = "GIMBAL_MANAGER_SET_PITCHYAW";
  static constexpr std::uint8_t crc_extra = 1;
  static constexpr std::size_t min_length = 23;
  static constexpr std::size_t max_length = 23;

  std::uint32_t flags{};            ///< GIMBAL_MANAGER_FLAGS bits
  float pitch{};                    ///< rad, positive up, NaN ignored
  float yaw{};                      ///< rad, positive right, NaN ignored
  float pitch_rate{};               ///< rad/s, NaN ignored
  float yaw_rate{};                 ///< rad/s, NaN ignored
  std::uint8_t target_system{};
  std::uint8_t target_component{};
  std::uint8_t gimbal_device_id{};

  static constexpr auto fields() noexcept {
    using M = GimbalManagerSetPitchyaw;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, flags), ACT_MAVLINK_FIELD(M, pitch), ACT_MAVLINK_FIELD(M, yaw),
                           ACT_MAVLINK_FIELD(M, pitch_rate), ACT_MAVLINK_FIELD(M, yaw_rate),
                           ACT_MAVLINK_FIELD(M, target_system), ACT_MAVLINK_FIELD(M, target_component),
                           ACT_MAVLINK_FIELD(M, gimbal_device_id));
  }
};

/// GIMBAL_MANAGER_STATUS (#281): who controls the gimbal manager.
struct GimbalManagerStatus {
  static constexpr std::uint32_t msg_id = 281;
  static constexpr std::string_view msg_name = "GIMBAL_MANAGER_STATUS";
  static constexpr std::uint8_t crc_extra = 48;
  static constexpr std::size_t min_length = 13;
  static constexpr std::size_t max_length = 13;

  std::uint32_t time_boot_ms{};
  std::uint32_t flags{};                   ///< GIMBAL_MANAGER_FLAGS bits
  std::uint8_t gimbal_device_id{};
  std::uint8_t primary_control_sysid{};
  std::uint8_t primary_control_compid{};
  std::uint8_t secondary_control_sysid{};
  std::uint8_t secondary_control_compid{};

  static constexpr auto fields() noexcept {
    using M = GimbalManagerStatus;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, time_boot_ms), ACT_MAVLINK_FIELD(M, flags),
                           ACT_MAVLINK_FIELD(M, gimbal_device_id), ACT_MAVLINK_FIELD(M, primary_control_sysid),
                           ACT_MAVLINK_FIELD(M, primary_control_compid), ACT_MAVLINK_FIELD(M, secondary_control_sysid),
                           ACT_MAVLINK_FIELD(M, secondary_control_compid));
  }
};

/// GIMBAL_DEVICE_ATTITUDE_STATUS (#285): the gimbal's measured attitude.
struct GimbalDeviceAttitudeStatus {
  static constexpr std::uint32_t msg_id = 285;
  static constexpr std::string_view msg_name = "GIMBAL_DEVICE_ATTITUDE_STATUS";
  static constexpr std::uint8_t crc_extra = 137;
  static constexpr std::size_t min_length = 40;
  static constexpr std::size_t max_length = 49;

  std::uint32_t time_boot_ms{};
  std::array<float, 4> q{};         ///< w x y z; frame per the flags (YAW_IN_VEHICLE/EARTH_FRAME)
  float angular_velocity_x{};       ///< rad/s, NaN unknown
  float angular_velocity_y{};       ///< rad/s
  float angular_velocity_z{};       ///< rad/s
  std::uint32_t failure_flags{};    ///< GIMBAL_DEVICE_ERROR_FLAGS bits
  std::uint16_t flags{};            ///< GIMBAL_DEVICE_FLAGS bits
  std::uint8_t target_system{};
  std::uint8_t target_component{};
  // extensions
  float delta_yaw{};                ///< rad, yaw between earth and vehicle frame quaternions, NaN unknown
  float delta_yaw_velocity{};       ///< rad/s, NaN unknown
  std::uint8_t gimbal_device_id{};  ///< 1..6 when manager and device share a component, else 0

  static constexpr auto fields() noexcept {
    using M = GimbalDeviceAttitudeStatus;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, time_boot_ms), ACT_MAVLINK_FIELD(M, q),
                           ACT_MAVLINK_FIELD(M, angular_velocity_x), ACT_MAVLINK_FIELD(M, angular_velocity_y),
                           ACT_MAVLINK_FIELD(M, angular_velocity_z), ACT_MAVLINK_FIELD(M, failure_flags),
                           ACT_MAVLINK_FIELD(M, flags), ACT_MAVLINK_FIELD(M, target_system),
                           ACT_MAVLINK_FIELD(M, target_component), ACT_MAVLINK_EXTENSION(M, delta_yaw),
                           ACT_MAVLINK_EXTENSION(M, delta_yaw_velocity), ACT_MAVLINK_EXTENSION(M, gimbal_device_id));
  }
};

}  // namespace act::mavlink
