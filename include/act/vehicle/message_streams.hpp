// act/vehicle/message_streams.hpp: the emulated autopilot's telemetry streams and their
// intervals, as MAV_CMD_SET_MESSAGE_INTERVAL sets them (PX4 mavlink_receiver.cpp
// set_message_interval(): param2 interval in us; < 0 stops the stream, 0 restores the
// default rate, > 0 sets 1e6 / interval Hz; HEARTBEAT and unknown ids are refused).
//
// HEARTBEAT 1 Hz (fixed), SYS_STATUS 1 Hz, EXTENDED_SYS_STATE 1 Hz, HOME_POSITION 0.5 Hz,
// GPS_GLOBAL_ORIGIN 0.1 Hz, GIMBAL_MANAGER_STATUS 5 Hz, GIMBAL_DEVICE_ATTITUDE_STATUS 10 Hz;
// LOCAL_POSITION_NED, ATTITUDE, ATTITUDE_QUATERNION and POSITION_TARGET_LOCAL_NED at a low
// default (4 Hz) until asked for more. Rates are capped at max_rate_hz (the physics rate).
// A stream fires at the first step at or after its due time; the next due time is one
// period later (so a 50 Hz stream over a 500 Hz step is exact), or one period after now
// when it fell behind. noexcept, no allocation.
#pragma once

#include <act/mavlink/messages.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace act::vehicle {

enum class Stream : std::uint8_t {
  heartbeat,
  sys_status,
  extended_sys_state,
  home_position,
  gps_global_origin,
  local_position_ned,
  attitude,
  attitude_quaternion,
  position_target_local_ned,
  gimbal_manager_status,
  gimbal_device_attitude_status,
};
inline constexpr std::size_t stream_count = 11;

constexpr std::string_view to_string(Stream s) noexcept {
  switch (s) {
    case Stream::heartbeat: return "heartbeat";
    case Stream::sys_status: return "sys_status";
    case Stream::extended_sys_state: return "extended_sys_state";
    case Stream::home_position: return "home_position";
    case Stream::gps_global_origin: return "gps_global_origin";
    case Stream::local_position_ned: return "local_position_ned";
    case Stream::attitude: return "attitude";
    case Stream::attitude_quaternion: return "attitude_quaternion";
    case Stream::position_target_local_ned: return "position_target_local_ned";
    case Stream::gimbal_manager_status: return "gimbal_manager_status";
    case Stream::gimbal_device_attitude_status: return "gimbal_device_attitude_status";
  }
  return "?";
}

constexpr std::uint32_t stream_msg_id(Stream s) noexcept {
  namespace m = mavlink;
  switch (s) {
    case Stream::heartbeat: return m::Heartbeat::msg_id;
    case Stream::sys_status: return m::SysStatus::msg_id;
    case Stream::extended_sys_state: return m::ExtendedSysState::msg_id;
    case Stream::home_position: return m::HomePosition::msg_id;
    case Stream::gps_global_origin: return m::GpsGlobalOrigin::msg_id;
    case Stream::local_position_ned: return m::LocalPositionNed::msg_id;
    case Stream::attitude: return m::Attitude::msg_id;
    case Stream::attitude_quaternion: return m::AttitudeQuaternion::msg_id;
    case Stream::position_target_local_ned: return m::PositionTargetLocalNed::msg_id;
    case Stream::gimbal_manager_status: return m::GimbalManagerStatus::msg_id;
    case Stream::gimbal_device_attitude_status: return m::GimbalDeviceAttitudeStatus::msg_id;
  }
  return 0;
}

/// The outcome of a SET_MESSAGE_INTERVAL.
enum class IntervalResult {
  accepted,
  unknown_message,   ///< not a stream of this vehicle (PX4: MAV_RESULT_FAILED)
  not_configurable,  ///< HEARTBEAT (PX4: MAV_RESULT_FAILED)
};
constexpr std::string_view to_string(IntervalResult r) noexcept {
  switch (r) {
    case IntervalResult::accepted: return "accepted";
    case IntervalResult::unknown_message: return "unknown_message";
    case IntervalResult::not_configurable: return "not_configurable";
  }
  return "?";
}

class MessageStreams {
 public:
  /// low_rate_hz: default of the state streams; max_rate_hz: cap; gimbal: the gimbal manager
  /// streams exist.
  MessageStreams(double low_rate_hz, double max_rate_hz, bool gimbal) noexcept
      : max_rate_(max_rate_hz), gimbal_(gimbal) {
    defaults_ = {1, 1, 1, 0.5, 0.1, low_rate_hz, low_rate_hz, low_rate_hz, low_rate_hz, 5, 10};
    rates_ = defaults_;
    if (!gimbal_) {
      rates_[idx(Stream::gimbal_manager_status)] = 0;
      rates_[idx(Stream::gimbal_device_attitude_status)] = 0;
    }
    next_.fill(0);
  }

  /// Whether this vehicle has a stream of msg_id; its Stream in s.
  bool find(std::uint32_t msg_id, Stream& s) const noexcept {
    for (std::size_t i = 0; i < stream_count; ++i) {
      const auto st = static_cast<Stream>(i);
      if (stream_msg_id(st) == msg_id && (gimbal_ || !is_gimbal(st))) {
        s = st;
        return true;
      }
    }
    return false;
  }

  /// SET_MESSAGE_INTERVAL(msg_id, interval_us) at time now (s).
  IntervalResult set_interval(std::uint32_t msg_id, double interval_us, double now) noexcept {
    Stream s{};
    if (msg_id == mavlink::Heartbeat::msg_id) return IntervalResult::not_configurable;
    if (!find(msg_id, s)) return IntervalResult::unknown_message;
    double rate;
    if (interval_us < -1e-5) {
      rate = 0;
    } else if (interval_us > 1e-5) {
      rate = 1e6 / interval_us;
    } else {
      rate = defaults_[idx(s)];
    }
    if (rate > max_rate_) rate = max_rate_;
    rates_[idx(s)] = rate;
    next_[idx(s)] = now;  // the first message goes out at the next step, the rest one period apart
    restart_[idx(s)] = true;
    return IntervalResult::accepted;
  }

  double rate_hz(Stream s) const noexcept { return rates_[idx(s)]; }
  double default_rate_hz(Stream s) const noexcept { return defaults_[idx(s)]; }

  /// Calls f(Stream) for every stream due at now (s) and schedules its next message.
  template <class F>
  void for_each_due(double now, F&& f) {
    for (std::size_t i = 0; i < stream_count; ++i) {
      const double r = rates_[i];
      if (!(r > 0) || now + 1e-9 < next_[i]) continue;
      const double period = 1.0 / r;
      next_[i] = restart_[i] ? now + period : next_[i] + period;
      restart_[i] = false;
      if (next_[i] <= now + 1e-9) next_[i] = now + period;
      f(static_cast<Stream>(i));
    }
  }

 private:
  static constexpr std::size_t idx(Stream s) noexcept { return static_cast<std::size_t>(s); }
  static constexpr bool is_gimbal(Stream s) noexcept {
    return s == Stream::gimbal_manager_status || s == Stream::gimbal_device_attitude_status;
  }
  std::array<double, stream_count> defaults_{};
  std::array<double, stream_count> rates_{};
  std::array<double, stream_count> next_{};
  std::array<bool, stream_count> restart_{};
  double max_rate_;
  bool gimbal_;
};

}  // namespace act::vehicle
