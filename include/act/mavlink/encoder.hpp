// act/mavlink/encoder.hpp: message struct -> MAVLink 2 frame bytes.
//
// encode(msg, header, out, capacity) writes one unsigned v2 frame: the payload serialised in
// wire order with every extension field, then truncated of its trailing zero bytes (at least
// one byte is kept, as the spec requires), the checksum over header-after-STX + payload +
// CRC_EXTRA. It returns the frame length, or 0 when capacity is too
// small (out may have been written to); max_frame_length (280) bytes always suffice. The Encoder class owns the
// sender's sysid/compid and the sequence number, which advances by one per frame written (wrapping at 256). No
// allocation, no exceptions. Signing is not implemented (frames go out unsigned).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "act/mavlink/crc.hpp"
#include "act/mavlink/fields.hpp"
#include "act/mavlink/frame.hpp"

namespace act::mavlink {

/// Writes msg as one v2 frame with the given header into out[0, capacity). Returns the frame
/// length, 0 when capacity is too small.
template <class M>
std::size_t encode(const M& msg, FrameHeader header, std::uint8_t* out, std::size_t capacity) noexcept {
  if (out == nullptr) return 0;
  std::size_t len;
  if (capacity >= header_length + M::max_length + checksum_length) {  // serialise in place
    len = encode_payload(msg, out + header_length);
  } else {
    std::uint8_t payload[M::max_length];
    len = encode_payload(msg, payload);
    if (capacity < header_length + len + checksum_length) return 0;
    std::memcpy(out + header_length, payload, len);
  }
  const std::size_t total = header_length + len + checksum_length;
  out[0] = stx_v2;
  out[1] = static_cast<std::uint8_t>(len);
  out[2] = 0;  // incompat_flags: unsigned
  out[3] = 0;  // compat_flags
  out[4] = header.seq;
  out[5] = header.sysid;
  out[6] = header.compid;
  out[7] = static_cast<std::uint8_t>(M::msg_id & 0xFFu);
  out[8] = static_cast<std::uint8_t>((M::msg_id >> 8) & 0xFFu);
  out[9] = static_cast<std::uint8_t>((M::msg_id >> 16) & 0xFFu);
  std::uint16_t crc = crc_accumulate(out + 1, header_length - 1 + len, crc_init);
  crc = crc_accumulate(M::crc_extra, crc);
  out[header_length + len] = static_cast<std::uint8_t>(crc & 0xFFu);
  out[header_length + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  return total;
}

/// Re-serialises a frame as it is (header, payload[0, len), checksum, signature when signed),
/// e.g. to forward what a Parser delivered. Returns 0 when capacity is too small.
inline std::size_t serialize(const Frame& f, std::uint8_t* out, std::size_t capacity) noexcept {
  const std::size_t total = f.wire_length();
  if (out == nullptr || capacity < total) return 0;
  out[0] = stx_v2;
  out[1] = f.len;
  out[2] = f.incompat_flags;
  out[3] = f.compat_flags;
  out[4] = f.seq;
  out[5] = f.sysid;
  out[6] = f.compid;
  out[7] = static_cast<std::uint8_t>(f.msgid & 0xFFu);
  out[8] = static_cast<std::uint8_t>((f.msgid >> 8) & 0xFFu);
  out[9] = static_cast<std::uint8_t>((f.msgid >> 16) & 0xFFu);
  std::memcpy(out + header_length, f.payload.data(), f.len);
  out[header_length + f.len] = static_cast<std::uint8_t>(f.checksum & 0xFFu);
  out[header_length + f.len + 1] = static_cast<std::uint8_t>(f.checksum >> 8);
  if (f.is_signed()) std::memcpy(out + header_length + f.len + checksum_length, f.signature.data(), signature_length);
  return total;
}

/// The sending side of one MAVLink component: its system and component ids and its sequence
/// number. Not thread-safe (act::onboard::MavlinkConnection serialises sends).
class Encoder {
 public:
  Encoder(std::uint8_t sysid, std::uint8_t compid, std::uint8_t first_seq = 0) noexcept
      : sysid_(sysid), compid_(compid), seq_(first_seq) {}

  /// Writes msg as the next frame into out[0, capacity); returns its length, 0 when capacity
  /// is too small (the sequence number then does not advance).
  template <class M>
  std::size_t encode(const M& msg, std::uint8_t* out, std::size_t capacity) noexcept {
    const std::size_t n = mavlink::encode(msg, FrameHeader{seq_, sysid_, compid_}, out, capacity);
    if (n != 0) ++seq_;
    return n;
  }
  /// Same, into a fixed buffer (std::array<std::uint8_t, max_frame_length> always fits).
  template <class M, std::size_t N>
  std::size_t encode(const M& msg, std::array<std::uint8_t, N>& out) noexcept {
    return encode(msg, out.data(), N);
  }

  std::uint8_t sysid() const noexcept { return sysid_; }
  std::uint8_t compid() const noexcept { return compid_; }
  /// The sequence number the next frame will carry.
  std::uint8_t seq() const noexcept { return seq_; }
  void set_seq(std::uint8_t seq) noexcept { seq_ = seq; }

 private:
  std::uint8_t sysid_;
  std::uint8_t compid_;
  std::uint8_t seq_;
};

}  // namespace act::mavlink
