// act/mavlink/messages_command.hpp: the command and set-point messages (COMMAND_LONG /
// COMMAND_ACK and the local NED position targets), as in the official common.xml; see
// messages_vehicle.hpp for the conventions.
#pragma once

#include <cstdint>
#include <string_view>

#include "act/mavlink/fields.hpp"

namespace act::mavlink {

/// COMMAND_LONG (#76): a MAV_CMD with seven float parameters (enums.hpp: MavCmd).
struct CommandLong {
  static constexpr std::uint32_t msg_id = 76;
  static constexpr std::string_view msg_name = "COMMAND_LONG";
  static constexpr std::uint8_t crc_extra = 152;
  static constexpr std::size_t min_length = 33;
  static constexpr std::size_t max_length = 33;

  float param1{};
  float param2{};
  float param3{};
  float param4{};
  float param5{};
  float param6{};
  float param7{};
  std::uint16_t command{};          ///< MAV_CMD
  std::uint8_t target_system{};
  std::uint8_t target_component{};
  std::uint8_t confirmation{};      ///< 0 first transmission, then incremented per retry

  static constexpr auto fields() noexcept {
    using M = CommandLong;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, param1), ACT_MAVLINK_FIELD(M, param2), ACT_MAVLINK_FIELD(M, param3),
                           ACT_MAVLINK_FIELD(M, param4), ACT_MAVLINK_FIELD(M, param5), ACT_MAVLINK_FIELD(M, param6),
                           ACT_MAVLINK_FIELD(M, param7), ACT_MAVLINK_FIELD(M, command),
                           ACT_MAVLINK_FIELD(M, target_system), ACT_MAVLINK_FIELD(M, target_component),
                           ACT_MAVLINK_FIELD(M, confirmation));
  }
};

/// COMMAND_ACK (#77): the result of a command.
struct CommandAck {
  static constexpr std::uint32_t msg_id = 77;
  static constexpr std::string_view msg_name = "COMMAND_ACK";
  static constexpr std::uint8_t crc_extra = 143;
  static constexpr std::size_t min_length = 3;
  static constexpr std::size_t max_length = 10;

  std::uint16_t command{};          ///< MAV_CMD acknowledged
  std::uint8_t result{};            ///< MAV_RESULT
  // extensions
  std::uint8_t progress{};          ///< % while MAV_RESULT_IN_PROGRESS (also result_param1)
  std::int32_t result_param2{};
  std::uint8_t target_system{};     ///< the sender of the command
  std::uint8_t target_component{};

  static constexpr auto fields() noexcept {
    using M = CommandAck;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, command), ACT_MAVLINK_FIELD(M, result),
                           ACT_MAVLINK_EXTENSION(M, progress), ACT_MAVLINK_EXTENSION(M, result_param2),
                           ACT_MAVLINK_EXTENSION(M, target_system), ACT_MAVLINK_EXTENSION(M, target_component));
  }
};

/// SET_POSITION_TARGET_LOCAL_NED (#84): the offboard set-point. type_mask bits
/// (enums.hpp: position_target_typemask) tell which of x..yaw_rate to ignore.
struct SetPositionTargetLocalNed {
  static constexpr std::uint32_t msg_id = 84;
  static constexpr std::string_view msg_name = "SET_POSITION_TARGET_LOCAL_NED";
  static constexpr std::uint8_t crc_extra = 143;
  static constexpr std::size_t min_length = 53;
  static constexpr std::size_t max_length = 53;

  std::uint32_t time_boot_ms{};     ///< ms since the sender's boot
  float x{};                        ///< m, in coordinate_frame (NED for MAV_FRAME_LOCAL_NED)
  float y{};                        ///< m
  float z{};                        ///< m (down)
  float vx{};                       ///< m/s
  float vy{};                       ///< m/s
  float vz{};                       ///< m/s
  float afx{};                      ///< m/s^2 (or N with FORCE_SET)
  float afy{};                      ///< m/s^2
  float afz{};                      ///< m/s^2
  float yaw{};                      ///< rad
  float yaw_rate{};                 ///< rad/s
  std::uint16_t type_mask{};        ///< POSITION_TARGET_TYPEMASK bits
  std::uint8_t target_system{};
  std::uint8_t target_component{};
  std::uint8_t coordinate_frame{};  ///< MAV_FRAME (1 = LOCAL_NED)

  static constexpr auto fields() noexcept {
    using M = SetPositionTargetLocalNed;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, time_boot_ms), ACT_MAVLINK_FIELD(M, x), ACT_MAVLINK_FIELD(M, y),
                           ACT_MAVLINK_FIELD(M, z), ACT_MAVLINK_FIELD(M, vx), ACT_MAVLINK_FIELD(M, vy),
                           ACT_MAVLINK_FIELD(M, vz), ACT_MAVLINK_FIELD(M, afx), ACT_MAVLINK_FIELD(M, afy),
                           ACT_MAVLINK_FIELD(M, afz), ACT_MAVLINK_FIELD(M, yaw), ACT_MAVLINK_FIELD(M, yaw_rate),
                           ACT_MAVLINK_FIELD(M, type_mask), ACT_MAVLINK_FIELD(M, target_system),
                           ACT_MAVLINK_FIELD(M, target_component), ACT_MAVLINK_FIELD(M, coordinate_frame));
  }
};

/// POSITION_TARGET_LOCAL_NED (#85): the set-point the autopilot is following (its echo).
struct PositionTargetLocalNed {
  static constexpr std::uint32_t msg_id = 85;
  static constexpr std::string_view msg_name = "POSITION_TARGET_LOCAL_NED";
  static constexpr std::uint8_t crc_extra = 140;
  static constexpr std::size_t min_length = 51;
  static constexpr std::size_t max_length = 51;

  std::uint32_t time_boot_ms{};
  float x{};
  float y{};
  float z{};
  float vx{};
  float vy{};
  float vz{};
  float afx{};
  float afy{};
  float afz{};
  float yaw{};
  float yaw_rate{};
  std::uint16_t type_mask{};
  std::uint8_t coordinate_frame{};

  static constexpr auto fields() noexcept {
    using M = PositionTargetLocalNed;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, time_boot_ms), ACT_MAVLINK_FIELD(M, x), ACT_MAVLINK_FIELD(M, y),
                           ACT_MAVLINK_FIELD(M, z), ACT_MAVLINK_FIELD(M, vx), ACT_MAVLINK_FIELD(M, vy),
                           ACT_MAVLINK_FIELD(M, vz), ACT_MAVLINK_FIELD(M, afx), ACT_MAVLINK_FIELD(M, afy),
                           ACT_MAVLINK_FIELD(M, afz), ACT_MAVLINK_FIELD(M, yaw), ACT_MAVLINK_FIELD(M, yaw_rate),
                           ACT_MAVLINK_FIELD(M, type_mask), ACT_MAVLINK_FIELD(M, coordinate_frame));
  }
};

}  // namespace act::mavlink
