// act/mavlink/messages.hpp: the set of messages act::mavlink knows, as one type list, plus the
// run-time table (id -> CRC_EXTRA, lengths, name) the parser checks frames against.
//
// Adding a message: write its struct like those in messages_*.hpp (fields in wire order,
// constants from the official definitions), add it to KnownMessages, and the static_assert
// below checks its CRC_EXTRA, order and lengths; the parser, visit() and the tests pick it up.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "act/mavlink/fields.hpp"
#include "act/mavlink/messages_command.hpp"
#include "act/mavlink/messages_gimbal.hpp"
#include "act/mavlink/messages_vehicle.hpp"

namespace act::mavlink {

/// A compile-time list of message structs.
template <class... Ms>
struct MessageList {
  static constexpr std::size_t size = sizeof...(Ms);
};

/// Every message this codec encodes and decodes.
using KnownMessages =
    MessageList<Heartbeat, SysStatus, ExtendedSysState, HomePosition, GpsGlobalOrigin, CommandLong, CommandAck,
                SetPositionTargetLocalNed, PositionTargetLocalNed, LocalPositionNed, Attitude, AttitudeQuaternion,
                Statustext, GimbalManagerSetAttitude, GimbalManagerSetPitchyaw, GimbalManagerStatus,
                GimbalDeviceAttitudeStatus, Timesync>;

namespace detail {
template <class... Ms>
constexpr bool check_all(MessageList<Ms...>) noexcept {
  return (check_message<Ms>() && ...);
}
template <class... Ms>
constexpr bool ids_unique(MessageList<Ms...>) noexcept {
  constexpr std::uint32_t ids[] = {Ms::msg_id...};
  for (std::size_t i = 0; i < sizeof...(Ms); ++i)
    for (std::size_t j = i + 1; j < sizeof...(Ms); ++j)
      if (ids[i] == ids[j]) return false;
  return true;
}
}  // namespace detail

// CRC_EXTRA recomputed from each struct's name and base fields equals the official value,
// every field list is in wire order and the lengths equal the official MIN_LEN / LEN.
static_assert(detail::check_all(KnownMessages{}), "a message struct disagrees with its MAVLink definition");
static_assert(detail::ids_unique(KnownMessages{}), "two message structs share an id");

/// What the parser needs to know of a message id.
struct MessageInfo {
  std::uint32_t msg_id;
  std::uint8_t crc_extra;
  std::uint8_t min_length;  ///< payload bytes without extensions
  std::uint8_t max_length;  ///< payload bytes with every extension
  std::string_view name;    ///< the XML name, e.g. "HEARTBEAT"
};

namespace detail {
template <class... Ms>
constexpr std::array<MessageInfo, sizeof...(Ms)> make_info_table(MessageList<Ms...>) noexcept {
  std::array<MessageInfo, sizeof...(Ms)> t{MessageInfo{Ms::msg_id, Ms::crc_extra,
                                                       static_cast<std::uint8_t>(Ms::min_length),
                                                       static_cast<std::uint8_t>(Ms::max_length), Ms::msg_name}...};
  // insertion sort by id so find_message() can binary-search
  for (std::size_t i = 1; i < t.size(); ++i)
    for (std::size_t j = i; j > 0 && t[j - 1].msg_id > t[j].msg_id; --j) {
      const MessageInfo tmp = t[j];
      t[j] = t[j - 1];
      t[j - 1] = tmp;
    }
  return t;
}
inline constexpr auto message_table = make_info_table(KnownMessages{});
}  // namespace detail

/// The known messages' info, sorted by id.
constexpr const auto& message_table() noexcept { return detail::message_table; }

/// The info of message id, or nullptr when this codec does not know it.
constexpr const MessageInfo* find_message(std::uint32_t msg_id) noexcept {
  const auto& t = detail::message_table;
  std::size_t lo = 0, hi = t.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (t[mid].msg_id < msg_id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < t.size() && t[lo].msg_id == msg_id ? &t[lo] : nullptr;
}

}  // namespace act::mavlink
