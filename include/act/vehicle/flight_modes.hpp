// act/vehicle/flight_modes.hpp: the flight modes the autopilot emulator knows, their names
// and HEARTBEAT encodings for the two flavours, and what each one flies.
//
// PX4 (src/modules/commander/px4_custom_mode.h): custom_mode = main << 16 | sub << 24;
// POSCTL 3, AUTO 4 with sub modes TAKEOFF 2 / LOITER 3 / RTL 5 / LAND 6, OFFBOARD 6.
// base_mode as PX4's get_mavlink_mode_state(): CUSTOM_MODE_ENABLED, SAFETY_ARMED when armed,
// MANUAL_INPUT | STABILIZE | GUIDED in POSCTL, AUTO | STABILIZE | GUIDED in AUTO.* and OFFBOARD.
// ArduCopter (ArduCopter/mode.h): custom_mode is the mode number: STABILIZE 0, ALT_HOLD 2,
// GUIDED 4, LOITER 5, RTL 6, LAND 9, POSHOLD 16, BRAKE 17; base_mode CUSTOM_MODE_ENABLED |
// STABILIZE (| GUIDED in GUIDED, | AUTO in RTL/LAND), SAFETY_ARMED when armed.
#pragma once

#include <act/mavlink/enums.hpp>
#include <act/mavlink/modes.hpp>

#include <cstdint>
#include <string_view>

namespace act::vehicle {

enum class AutopilotFlavour { px4, ardupilot };
constexpr std::string_view to_string(AutopilotFlavour f) noexcept {
  return f == AutopilotFlavour::px4 ? std::string_view("px4") : std::string_view("ardupilot");
}

/// Every mode of either flavour (a PX4 vehicle only enters the px4_ ones, an ArduPilot one
/// only the copter_ ones).
enum class FlightMode {
  px4_posctl,
  px4_auto_takeoff,
  px4_auto_loiter,
  px4_auto_rtl,
  px4_auto_land,
  px4_offboard,
  copter_stabilize,
  copter_alt_hold,
  copter_guided,
  copter_loiter,
  copter_rtl,
  copter_land,
  copter_poshold,
  copter_brake,
};
constexpr std::string_view to_string(FlightMode m) noexcept {
  switch (m) {
    case FlightMode::px4_posctl: return "px4_posctl";
    case FlightMode::px4_auto_takeoff: return "px4_auto_takeoff";
    case FlightMode::px4_auto_loiter: return "px4_auto_loiter";
    case FlightMode::px4_auto_rtl: return "px4_auto_rtl";
    case FlightMode::px4_auto_land: return "px4_auto_land";
    case FlightMode::px4_offboard: return "px4_offboard";
    case FlightMode::copter_stabilize: return "copter_stabilize";
    case FlightMode::copter_alt_hold: return "copter_alt_hold";
    case FlightMode::copter_guided: return "copter_guided";
    case FlightMode::copter_loiter: return "copter_loiter";
    case FlightMode::copter_rtl: return "copter_rtl";
    case FlightMode::copter_land: return "copter_land";
    case FlightMode::copter_poshold: return "copter_poshold";
    case FlightMode::copter_brake: return "copter_brake";
  }
  return "?";
}

/// The name a ground station shows (truth log, summary, STATUSTEXT).
constexpr std::string_view display_name(FlightMode m) noexcept {
  switch (m) {
    case FlightMode::px4_posctl: return "POSCTL";
    case FlightMode::px4_auto_takeoff: return "AUTO.TAKEOFF";
    case FlightMode::px4_auto_loiter: return "AUTO.LOITER";
    case FlightMode::px4_auto_rtl: return "AUTO.RTL";
    case FlightMode::px4_auto_land: return "AUTO.LAND";
    case FlightMode::px4_offboard: return "OFFBOARD";
    case FlightMode::copter_stabilize: return "STABILIZE";
    case FlightMode::copter_alt_hold: return "ALT_HOLD";
    case FlightMode::copter_guided: return "GUIDED";
    case FlightMode::copter_loiter: return "LOITER";
    case FlightMode::copter_rtl: return "RTL";
    case FlightMode::copter_land: return "LAND";
    case FlightMode::copter_poshold: return "POSHOLD";
    case FlightMode::copter_brake: return "BRAKE";
  }
  return "?";
}

/// What a mode flies (the emulator's guidance; docs/vehicle_sim.md).
enum class Guidance {
  hold,     ///< hold the stopping point and heading (a pilot with centred sticks; LOITER, BRAKE)
  takeoff,  ///< climb vertically to the take-off altitude
  land,     ///< descend at the landing speed where it is
  rtl,      ///< climb to the return altitude, fly home, land
  track,    ///< follow the external set-point (OFFBOARD, GUIDED)
};
constexpr std::string_view to_string(Guidance g) noexcept {
  switch (g) {
    case Guidance::hold: return "hold";
    case Guidance::takeoff: return "takeoff";
    case Guidance::land: return "land";
    case Guidance::rtl: return "rtl";
    case Guidance::track: return "track";
  }
  return "?";
}

constexpr Guidance guidance(FlightMode m) noexcept {
  switch (m) {
    case FlightMode::px4_auto_takeoff: return Guidance::takeoff;
    case FlightMode::px4_auto_land:
    case FlightMode::copter_land: return Guidance::land;
    case FlightMode::px4_auto_rtl:
    case FlightMode::copter_rtl: return Guidance::rtl;
    case FlightMode::px4_offboard:
    case FlightMode::copter_guided: return Guidance::track;
    default: return Guidance::hold;
  }
}

constexpr bool is_px4(FlightMode m) noexcept { return m <= FlightMode::px4_offboard; }

/// HEARTBEAT.custom_mode.
constexpr std::uint32_t custom_mode(FlightMode m) noexcept {
  namespace px4 = mavlink::px4;
  namespace ap = mavlink::ardupilot;
  switch (m) {
    case FlightMode::px4_posctl: return px4::custom_mode(px4::MainMode::posctl);
    case FlightMode::px4_auto_takeoff: return px4::custom_mode(px4::MainMode::automatic, px4::AutoSubMode::takeoff);
    case FlightMode::px4_auto_loiter: return px4::custom_mode(px4::MainMode::automatic, px4::AutoSubMode::loiter);
    case FlightMode::px4_auto_rtl: return px4::custom_mode(px4::MainMode::automatic, px4::AutoSubMode::rtl);
    case FlightMode::px4_auto_land: return px4::custom_mode(px4::MainMode::automatic, px4::AutoSubMode::land);
    case FlightMode::px4_offboard: return px4::custom_mode(px4::MainMode::offboard);
    case FlightMode::copter_stabilize: return ap::custom_mode(ap::CopterMode::stabilize);
    case FlightMode::copter_alt_hold: return ap::custom_mode(ap::CopterMode::alt_hold);
    case FlightMode::copter_guided: return ap::custom_mode(ap::CopterMode::guided);
    case FlightMode::copter_loiter: return ap::custom_mode(ap::CopterMode::loiter);
    case FlightMode::copter_rtl: return ap::custom_mode(ap::CopterMode::rtl);
    case FlightMode::copter_land: return ap::custom_mode(ap::CopterMode::land);
    case FlightMode::copter_poshold: return 16;
    case FlightMode::copter_brake: return ap::custom_mode(ap::CopterMode::brake);
  }
  return 0;
}

/// HEARTBEAT.base_mode.
constexpr std::uint8_t base_mode(FlightMode m, bool armed) noexcept {
  namespace f = mavlink::mav_mode_flag;
  std::uint8_t b = f::custom_mode_enabled | f::stabilize_enabled;
  if (armed) b |= f::safety_armed;
  switch (m) {
    case FlightMode::px4_posctl: b |= f::manual_input_enabled | f::guided_enabled; break;
    case FlightMode::px4_auto_takeoff:
    case FlightMode::px4_auto_loiter:
    case FlightMode::px4_auto_rtl:
    case FlightMode::px4_auto_land:
    case FlightMode::px4_offboard: b |= f::auto_enabled | f::guided_enabled; break;
    case FlightMode::copter_guided: b |= f::guided_enabled; break;
    case FlightMode::copter_rtl:
    case FlightMode::copter_land: b |= f::auto_enabled; break;
    default: b |= f::manual_input_enabled; break;
  }
  return b;
}

/// The ArduCopter mode of a DO_SET_MODE param2, when the emulator flies it.
constexpr bool copter_mode_from_number(std::uint32_t number, FlightMode& out) noexcept {
  switch (number) {
    case 0: out = FlightMode::copter_stabilize; return true;
    case 2: out = FlightMode::copter_alt_hold; return true;
    case 4: out = FlightMode::copter_guided; return true;
    case 5: out = FlightMode::copter_loiter; return true;
    case 6: out = FlightMode::copter_rtl; return true;
    case 9: out = FlightMode::copter_land; return true;
    case 16: out = FlightMode::copter_poshold; return true;
    case 17: out = FlightMode::copter_brake; return true;
    default: return false;
  }
}

}  // namespace act::vehicle
