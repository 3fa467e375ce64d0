// act/mavlink/frame.hpp: a received or built MAVLink 2 frame (header fields, payload as sent,
// checksum, optional signature) and the wire constants of the v2 format
// (mavlink.io/en/guide/serialization.html, "MAVLink 2 Packet Format"):
//
//   STX 0xFD | len | incompat_flags | compat_flags | seq | sysid | compid | msgid (3 bytes LE)
//   | payload (len bytes) | checksum (2 bytes LE) | signature (13 bytes, when incompat bit 0x01)
//
// The checksum (crc.hpp) covers every byte after STX up to the payload's end, then CRC_EXTRA.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace act::mavlink {

inline constexpr std::uint8_t stx_v2 = 0xFD;  ///< MAVLink 2 start byte
inline constexpr std::uint8_t stx_v1 = 0xFE;  ///< MAVLink 1 start byte (skipped by the parser)
inline constexpr std::size_t header_length = 10;      ///< STX .. msgid
inline constexpr std::size_t v1_header_length = 6;    ///< STX len seq sysid compid msgid
inline constexpr std::size_t checksum_length = 2;
inline constexpr std::size_t signature_length = 13;   ///< link id, 6-byte timestamp, 6-byte signature
inline constexpr std::size_t max_payload_length = 255;
/// The longest v2 frame: 10 + 255 + 2 + 13 = 280 bytes.
inline constexpr std::size_t max_frame_length = header_length + max_payload_length + checksum_length + signature_length;

/// incompat_flags bit: the frame carries a 13-byte signature (MAVLINK_IFLAG_SIGNED).
inline constexpr std::uint8_t incompat_flag_signed = 0x01;
/// Every incompat_flags bit this implementation understands; a frame with another bit set
/// must be dropped (spec: "Incompatibility Flags").
inline constexpr std::uint8_t known_incompat_flags = incompat_flag_signed;

/// One MAVLink 2 frame. payload[0, len) is the payload as it was on the wire (possibly
/// truncated; decode() zero-extends it); bytes past len are unspecified.
struct Frame {
  std::uint8_t len{};             ///< payload length on the wire
  std::uint8_t incompat_flags{};
  std::uint8_t compat_flags{};
  std::uint8_t seq{};             ///< sender's sequence number (wraps at 256)
  std::uint8_t sysid{};           ///< sender system id
  std::uint8_t compid{};          ///< sender component id
  std::uint32_t msgid{};          ///< 24-bit message id
  std::uint16_t checksum{};       ///< as received (or as computed when encoded)
  std::array<std::uint8_t, max_payload_length> payload{};
  std::array<std::uint8_t, signature_length> signature{};  ///< valid when is_signed(); not verified

  bool is_signed() const noexcept { return (incompat_flags & incompat_flag_signed) != 0; }
  /// Bytes this frame occupies on the wire.
  std::size_t wire_length() const noexcept {
    return header_length + len + checksum_length + (is_signed() ? signature_length : 0);
  }
};

/// The sender fields of a frame header.
struct FrameHeader {
  std::uint8_t seq{};
  std::uint8_t sysid{};
  std::uint8_t compid{};
};

}  // namespace act::mavlink
