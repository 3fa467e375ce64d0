// act/mavlink/messages_vehicle.hpp: the vehicle-state messages act reads (and HEARTBEAT,
// STATUSTEXT, TIMESYNC, which it also sends). One struct per message of the official
// common.xml / minimal.xml (mavlink/mavlink, message_definitions/v1.0), fields named and typed
// as there, declared in wire order (fields.hpp), extension fields included. The CRC_EXTRA,
// MIN_LEN and LEN constants are the values the official generators produce; check_message<>()
// recomputes and static_asserts them (messages.hpp).
//
// Units are the XML's: angles in rad, positions in m (NED), times in ms/us since the
// autopilot's boot. Conversion to act's seconds on the monotonic clock happens at the
// boundary (act::onboard), not here.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "act/mavlink/fields.hpp"

namespace act::mavlink {

/// HEARTBEAT (#0, minimal.xml): presence, type and mode of a component; sent at >= 1 Hz.
struct Heartbeat {
  static constexpr std::uint32_t msg_id = 0;
  static constexpr std::string_view msg_name = "HEARTBEAT";
  static constexpr std::uint8_t crc_extra = 50;
  static constexpr std::size_t min_length = 9;
  static constexpr std::size_t max_length = 9;

  std::uint32_t custom_mode{};     ///< autopilot-specific mode (modes.hpp: PX4, ArduCopter)
  std::uint8_t type{};             ///< MAV_TYPE
  std::uint8_t autopilot{};        ///< MAV_AUTOPILOT
  std::uint8_t base_mode{};        ///< MAV_MODE_FLAG bits
  std::uint8_t system_status{};    ///< MAV_STATE
  std::uint8_t mavlink_version{3}; ///< MAVLink version, set by the protocol (3 for v2)

  static constexpr auto fields() noexcept {
    return std::make_tuple(ACT_MAVLINK_FIELD(Heartbeat, custom_mode), ACT_MAVLINK_FIELD(Heartbeat, type),
                           ACT_MAVLINK_FIELD(Heartbeat, autopilot), ACT_MAVLINK_FIELD(Heartbeat, base_mode),
                           ACT_MAVLINK_FIELD(Heartbeat, system_status),
                           ACT_MAVLINK_FIELD(Heartbeat, mavlink_version));
  }
};

/// SYS_STATUS (#1): sensors present/enabled/healthy, battery, link error counts.
struct SysStatus {
  static constexpr std::uint32_t msg_id = 1;
  static constexpr std::string_view msg_name = "SYS_STATUS";
  static constexpr std::uint8_t crc_extra = 124;
  static constexpr std::size_t min_length = 31;
  static constexpr std::size_t max_length = 43;

  std::uint32_t onboard_control_sensors_present{};  ///< MAV_SYS_STATUS_SENSOR bits
  std::uint32_t onboard_control_sensors_enabled{};  ///< MAV_SYS_STATUS_SENSOR bits
  std::uint32_t onboard_control_sensors_health{};   ///< MAV_SYS_STATUS_SENSOR bits
  std::uint16_t load{};                             ///< main loop load, d% (0..1000)
  std::uint16_t voltage_battery{};                  ///< mV, UINT16_MAX unknown
  std::int16_t current_battery{};                   ///< cA, -1 unknown
  std::uint16_t drop_rate_comm{};                   ///< c%
  std::uint16_t errors_comm{};
  std::uint16_t errors_count1{};
  std::uint16_t errors_count2{};
  std::uint16_t errors_count3{};
  std::uint16_t errors_count4{};
  std::int8_t battery_remaining{};                  ///< %, -1 unknown
  // extensions
  std::uint32_t onboard_control_sensors_present_extended{};  ///< MAV_SYS_STATUS_SENSOR_EXTENDED bits
  std::uint32_t onboard_control_sensors_enabled_extended{};
  std::uint32_t onboard_control_sensors_health_extended{};

  static constexpr auto fields() noexcept {
    using M = SysStatus;
    return std::make_tuple(
        ACT_MAVLINK_FIELD(M, onboard_control_sensors_present), ACT_MAVLINK_FIELD(M, onboard_control_sensors_enabled),
        ACT_MAVLINK_FIELD(M, onboard_control_sensors_health), ACT_MAVLINK_FIELD(M, load),
        ACT_MAVLINK_FIELD(M, voltage_battery), ACT_MAVLINK_FIELD(M, current_battery),
        ACT_MAVLINK_FIELD(M, drop_rate_comm), ACT_MAVLINK_FIELD(M, errors_comm),
        ACT_MAVLINK_FIELD(M, errors_count1), ACT_MAVLINK_FIELD(M, errors_count2),
        ACT_MAVLINK_FIELD(M, errors_count3), ACT_MAVLINK_FIELD(M, errors_count4),
        ACT_MAVLINK_FIELD(M, battery_remaining), ACT_MAVLINK_EXTENSION(M, onboard_control_sensors_present_extended),
        ACT_MAVLINK_EXTENSION(M, onboard_control_sensors_enabled_extended),
        ACT_MAVLINK_EXTENSION(M, onboard_control_sensors_health_extended));
  }
};

/// EXTENDED_SYS_STATE (#245): VTOL state and landed state.
struct ExtendedSysState {
  static constexpr std::uint32_t msg_id = 245;
  static constexpr std::string_view msg_name = "EXTENDED_SYS_STATE";
  static constexpr std::uint8_t crc_extra = 130;
  static constexpr std::size_t min_length = 2;
  static constexpr std::size_t max_length = 2;

  std::uint8_t vtol_state{};    ///< MAV_VTOL_STATE
  std::uint8_t landed_state{};  ///< MAV_LANDED_STATE

  static constexpr auto fields() noexcept {
    return std::make_tuple(ACT_MAVLINK_FIELD(ExtendedSysState, vtol_state),
                           ACT_MAVLINK_FIELD(ExtendedSysState, landed_state));
  }
};

/// HOME_POSITION (#242): home in WGS84 and in the local NED frame.
struct HomePosition {
  static constexpr std::uint32_t msg_id = 242;
  static constexpr std::string_view msg_name = "HOME_POSITION";
  static constexpr std::uint8_t crc_extra = 104;
  static constexpr std::size_t min_length = 52;
  static constexpr std::size_t max_length = 60;

  std::int32_t latitude{};    ///< degE7
  std::int32_t longitude{};   ///< degE7
  std::int32_t altitude{};    ///< mm, MSL
  float x{};                  ///< m, local NED
  float y{};                  ///< m
  float z{};                  ///< m
  std::array<float, 4> q{};   ///< world to surface normal and heading, w x y z
  float approach_x{};         ///< m, local
  float approach_y{};         ///< m
  float approach_z{};         ///< m
  // extensions
  std::uint64_t time_usec{};  ///< us since boot or UNIX epoch (0 unknown)

  static constexpr auto fields() noexcept {
    using M = HomePosition;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, latitude), ACT_MAVLINK_FIELD(M, longitude),
                           ACT_MAVLINK_FIELD(M, altitude), ACT_MAVLINK_FIELD(M, x), ACT_MAVLINK_FIELD(M, y),
                           ACT_MAVLINK_FIELD(M, z), ACT_MAVLINK_FIELD(M, q), ACT_MAVLINK_FIELD(M, approach_x),
                           ACT_MAVLINK_FIELD(M, approach_y), ACT_MAVLINK_FIELD(M, approach_z),
                           ACT_MAVLINK_EXTENSION(M, time_usec));
  }
};

/// GPS_GLOBAL_ORIGIN (#49): WGS84 origin of the local NED frame.
struct GpsGlobalOrigin {
  static constexpr std::uint32_t msg_id = 49;
  static constexpr std::string_view msg_name = "GPS_GLOBAL_ORIGIN";
  static constexpr std::uint8_t crc_extra = 39;
  static constexpr std::size_t min_length = 12;
  static constexpr std::size_t max_length = 20;

  std::int32_t latitude{};    ///< degE7
  std::int32_t longitude{};   ///< degE7
  std::int32_t altitude{};    ///< mm, MSL
  // extensions
  std::uint64_t time_usec{};  ///< us since boot or UNIX epoch (0 unknown)

  static constexpr auto fields() noexcept {
    using M = GpsGlobalOrigin;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, latitude), ACT_MAVLINK_FIELD(M, longitude),
                           ACT_MAVLINK_FIELD(M, altitude), ACT_MAVLINK_EXTENSION(M, time_usec));
  }
};

/// LOCAL_POSITION_NED (#32): position and velocity in the local NED frame.
struct LocalPositionNed {
  static constexpr std::uint32_t msg_id = 32;
  static constexpr std::string_view msg_name = "LOCAL_POSITION_NED";
  static constexpr std::uint8_t crc_extra = 185;
  static constexpr std::size_t min_length = 28;
  static constexpr std::size_t max_length = 28;

  std::uint32_t time_boot_ms{};  ///< ms since the autopilot's boot
  float x{};                     ///< m, north
  float y{};                     ///< m, east
  float z{};                     ///< m, down
  float vx{};                    ///< m/s
  float vy{};                    ///< m/s
  float vz{};                    ///< m/s

  static constexpr auto fields() noexcept {
    using M = LocalPositionNed;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, time_boot_ms), ACT_MAVLINK_FIELD(M, x), ACT_MAVLINK_FIELD(M, y),
                           ACT_MAVLINK_FIELD(M, z), ACT_MAVLINK_FIELD(M, vx), ACT_MAVLINK_FIELD(M, vy),
                           ACT_MAVLINK_FIELD(M, vz));
  }
};

/// ATTITUDE (#30): Euler angles (FRD body relative to NED) and body rates.
struct Attitude {
  static constexpr std::uint32_t msg_id = 30;
  static constexpr std::string_view msg_name = "ATTITUDE";
  static constexpr std::uint8_t crc_extra = 39;
  static constexpr std::size_t min_length = 28;
  static constexpr std::size_t max_length = 28;

  std::uint32_t time_boot_ms{};  ///< ms since boot
  float roll{};                  ///< rad, -pi..pi
  float pitch{};                 ///< rad
  float yaw{};                   ///< rad
  float rollspeed{};             ///< rad/s
  float pitchspeed{};            ///< rad/s
  float yawspeed{};              ///< rad/s

  static constexpr auto fields() noexcept {
    using M = Attitude;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, time_boot_ms), ACT_MAVLINK_FIELD(M, roll), ACT_MAVLINK_FIELD(M, pitch),
                           ACT_MAVLINK_FIELD(M, yaw), ACT_MAVLINK_FIELD(M, rollspeed),
                           ACT_MAVLINK_FIELD(M, pitchspeed), ACT_MAVLINK_FIELD(M, yawspeed));
  }
};

/// ATTITUDE_QUATERNION (#31): attitude as a quaternion (w x y z, FRD body to NED) and rates.
struct AttitudeQuaternion {
  static constexpr std::uint32_t msg_id = 31;
  static constexpr std::string_view msg_name = "ATTITUDE_QUATERNION";
  static constexpr std::uint8_t crc_extra = 246;
  static constexpr std::size_t min_length = 32;
  static constexpr std::size_t max_length = 48;

  std::uint32_t time_boot_ms{};          ///< ms since boot
  float q1{};                            ///< w
  float q2{};                            ///< x
  float q3{};                            ///< y
  float q4{};                            ///< z
  float rollspeed{};                     ///< rad/s
  float pitchspeed{};                    ///< rad/s
  float yawspeed{};                      ///< rad/s
  // extensions
  std::array<float, 4> repr_offset_q{};  ///< rotation offset to the preferred representation; zeros = none

  static constexpr auto fields() noexcept {
    using M = AttitudeQuaternion;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, time_boot_ms), ACT_MAVLINK_FIELD(M, q1), ACT_MAVLINK_FIELD(M, q2),
                           ACT_MAVLINK_FIELD(M, q3), ACT_MAVLINK_FIELD(M, q4), ACT_MAVLINK_FIELD(M, rollspeed),
                           ACT_MAVLINK_FIELD(M, pitchspeed), ACT_MAVLINK_FIELD(M, yawspeed),
                           ACT_MAVLINK_EXTENSION(M, repr_offset_q));
  }
};

/// STATUSTEXT (#253): a text message, up to 50 characters a chunk (NUL-terminated only when
/// shorter). Long texts are split into chunks sharing `id`, numbered by `chunk_seq`.
struct Statustext {
  static constexpr std::uint32_t msg_id = 253;
  static constexpr std::string_view msg_name = "STATUSTEXT";
  static constexpr std::uint8_t crc_extra = 83;
  static constexpr std::size_t min_length = 51;
  static constexpr std::size_t max_length = 54;

  std::uint8_t severity{};       ///< MAV_SEVERITY
  std::array<char, 50> text{};   ///< not NUL-terminated when exactly 50 characters long
  // extensions
  std::uint16_t id{};            ///< text id (0: single-chunk text)
  std::uint8_t chunk_seq{};      ///< chunk index within a multi-chunk text

  /// The text up to its first NUL (or all 50 characters).
  std::string_view text_view() const noexcept {
    std::size_t n = 0;
    while (n < text.size() && text[n] != '\0') ++n;
    return {text.data(), n};
  }
  /// Sets the text (truncated to 50 characters, the rest zero-filled).
  void set_text(std::string_view s) noexcept {
    text.fill('\0');
    for (std::size_t i = 0; i < s.size() && i < text.size(); ++i) text[i] = s[i];
  }

  static constexpr auto fields() noexcept {
    using M = Statustext;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, severity), ACT_MAVLINK_FIELD(M, text), ACT_MAVLINK_EXTENSION(M, id),
                           ACT_MAVLINK_EXTENSION(M, chunk_seq));
  }
};

/// TIMESYNC (#111): time synchronisation request (tc1 == 0) and reply (tc1 set).
struct Timesync {
  static constexpr std::uint32_t msg_id = 111;
  static constexpr std::string_view msg_name = "TIMESYNC";
  static constexpr std::uint8_t crc_extra = 34;
  static constexpr std::size_t min_length = 16;
  static constexpr std::size_t max_length = 18;

  std::int64_t tc1{};               ///< ns; 0 in a request, the responder's time in a reply
  std::int64_t ts1{};               ///< ns; the requester's time
  // extensions
  std::uint8_t target_system{};     ///< 0 broadcast
  std::uint8_t target_component{};  ///< 0 broadcast

  static constexpr auto fields() noexcept {
    using M = Timesync;
    return std::make_tuple(ACT_MAVLINK_FIELD(M, tc1), ACT_MAVLINK_FIELD(M, ts1),
                           ACT_MAVLINK_EXTENSION(M, target_system), ACT_MAVLINK_EXTENSION(M, target_component));
  }
};

}  // namespace act::mavlink
