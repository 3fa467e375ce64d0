// act/mavlink/decode.hpp: checked frame -> message struct, and visit(), the one switch over
// the known messages.
//
//   act::mavlink::Heartbeat hb;
//   if (act::mavlink::decode(frame, hb)) ...          // false when frame is another message
//
//   act::mavlink::visit(frame, act::mavlink::Overloaded{
//       [&](const act::mavlink::Heartbeat& m) { ... },
//       [&](const act::mavlink::CommandAck& m) { ... },
//       [](const auto&) {}});                          // every other known message
//
// decode() zero-extends a truncated payload (the MAVLink 2 rule: missing trailing bytes are
// zero) and ignores payload bytes past the fields it knows. noexcept, no allocation.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "act/mavlink/fields.hpp"
#include "act/mavlink/frame.hpp"
#include "act/mavlink/messages.hpp"

namespace act::mavlink {

/// Decodes frame into out when frame.msgid == M::msg_id; false (out untouched) otherwise.
template <class M>
bool decode(const Frame& frame, M& out) noexcept {
  if (frame.msgid != M::msg_id) return false;
  std::uint8_t payload[M::max_length] = {};
  std::memcpy(payload, frame.payload.data(), std::min<std::size_t>(frame.len, M::max_length));
  decode_payload(payload, out);
  return true;
}

/// Combines lambdas into one visitor: Overloaded{[](const Heartbeat&) {}, [](const auto&) {}}.
template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

namespace detail {
template <class V, class... Ms>
bool visit_known(const Frame& frame, V&& visitor, MessageList<Ms...>) {
  return ((frame.msgid == Ms::msg_id ? (
                                           [&] {
                                             Ms m{};
                                             decode(frame, m);
                                             visitor(static_cast<const Ms&>(m));
                                           }(),
                                           true)
                                     : false) ||
          ...);
}
}  // namespace detail

/// Decodes frame as whichever known message it is and calls visitor(const M&) with it.
/// Returns false (visitor not called) when the id is not a known message.
template <class V>
bool visit(const Frame& frame, V&& visitor) {
  return detail::visit_known(frame, visitor, KnownMessages{});
}

}  // namespace act::mavlink
