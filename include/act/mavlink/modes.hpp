// act/mavlink/modes.hpp: the autopilot-specific HEARTBEAT.custom_mode encodings act needs.
//
// PX4 (src/modules/commander/px4_custom_mode.h in PX4/PX4-Autopilot): custom_mode is a union
// { uint16 reserved; uint8 main_mode; uint8 sub_mode } read as a little-endian uint32, so
// custom_mode = main_mode << 16 | sub_mode << 24. Main modes MANUAL 1, ALTCTL 2, POSCTL 3,
// AUTO 4, ACRO 5, OFFBOARD 6, STABILIZED 7; AUTO's sub modes READY 1, TAKEOFF 2, LOITER 3,
// MISSION 4, RTL 5, LAND 6. MAV_CMD_DO_SET_MODE takes param1 = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
// param2 = main mode, param3 = sub mode.
//
// ArduCopter (ArduCopter/mode.h, Mode::Number; the ardupilotmega.xml COPTER_MODE enum):
// custom_mode is the mode number itself: STABILIZE 0, ALT_HOLD 2, AUTO 3, GUIDED 4, LOITER 5,
// RTL 6, LAND 9, BRAKE 17. DO_SET_MODE takes param1 = CUSTOM_MODE_ENABLED, param2 = the number.
#pragma once

#include <cstdint>
#include <string_view>

namespace act::mavlink {

namespace px4 {

/// PX4_CUSTOM_MAIN_MODE.
enum class MainMode : std::uint8_t {
  unknown = 0,
  manual = 1,
  altctl = 2,
  posctl = 3,
  automatic = 4,  ///< PX4's AUTO (the sub mode says which)
  acro = 5,
  offboard = 6,
  stabilized = 7,
};
constexpr std::string_view to_string(MainMode e) noexcept {
  switch (e) {
    case MainMode::unknown: return "unknown";
    case MainMode::manual: return "manual";
    case MainMode::altctl: return "altctl";
    case MainMode::posctl: return "posctl";
    case MainMode::automatic: return "automatic";
    case MainMode::acro: return "acro";
    case MainMode::offboard: return "offboard";
    case MainMode::stabilized: return "stabilized";
  }
  return "unknown";
}

/// PX4_CUSTOM_SUB_MODE_AUTO (meaningful when the main mode is automatic).
enum class AutoSubMode : std::uint8_t {
  none = 0,
  ready = 1,
  takeoff = 2,
  loiter = 3,
  mission = 4,
  rtl = 5,
  land = 6,
};
constexpr std::string_view to_string(AutoSubMode e) noexcept {
  switch (e) {
    case AutoSubMode::none: return "none";
    case AutoSubMode::ready: return "ready";
    case AutoSubMode::takeoff: return "takeoff";
    case AutoSubMode::loiter: return "loiter";
    case AutoSubMode::mission: return "mission";
    case AutoSubMode::rtl: return "rtl";
    case AutoSubMode::land: return "land";
  }
  return "unknown";
}

/// HEARTBEAT.custom_mode of a PX4 mode.
constexpr std::uint32_t custom_mode(MainMode main, AutoSubMode sub = AutoSubMode::none) noexcept {
  return (static_cast<std::uint32_t>(main) << 16) | (static_cast<std::uint32_t>(sub) << 24);
}
/// The main mode of a PX4 custom_mode (its byte 2; values past 7 read as given).
constexpr MainMode main_mode(std::uint32_t custom_mode) noexcept {
  return static_cast<MainMode>((custom_mode >> 16) & 0xFFu);
}
/// The sub mode of a PX4 custom_mode (its byte 3).
constexpr AutoSubMode sub_mode(std::uint32_t custom_mode) noexcept {
  return static_cast<AutoSubMode>((custom_mode >> 24) & 0xFFu);
}

}  // namespace px4

namespace ardupilot {

/// ArduCopter's flight mode numbers (HEARTBEAT.custom_mode; the entries act uses).
enum class CopterMode : std::uint32_t {
  stabilize = 0,
  alt_hold = 2,
  automatic = 3,  ///< AUTO
  guided = 4,
  loiter = 5,
  rtl = 6,
  land = 9,
  brake = 17,
};
constexpr std::string_view to_string(CopterMode e) noexcept {
  switch (e) {
    case CopterMode::stabilize: return "stabilize";
    case CopterMode::alt_hold: return "alt_hold";
    case CopterMode::automatic: return "automatic";
    case CopterMode::guided: return "guided";
    case CopterMode::loiter: return "loiter";
    case CopterMode::rtl: return "rtl";
    case CopterMode::land: return "land";
    case CopterMode::brake: return "brake";
  }
  return "unknown";
}

/// HEARTBEAT.custom_mode of an ArduCopter mode.
constexpr std::uint32_t custom_mode(CopterMode m) noexcept { return static_cast<std::uint32_t>(m); }
/// The ArduCopter mode of a custom_mode (any number; to_string gives "unknown" for unlisted ones).
constexpr CopterMode copter_mode(std::uint32_t custom_mode) noexcept { return static_cast<CopterMode>(custom_mode); }

}  // namespace ardupilot

}  // namespace act::mavlink
