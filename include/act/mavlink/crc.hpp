// act/mavlink/crc.hpp: the MAVLink checksum, CRC-16/MCRF4XX (the "X.25" CRC of the spec):
// polynomial 0x1021 reflected (0x8408), initial value 0xFFFF, no final XOR. It covers a v2
// frame's header after STX, the payload and then the message's CRC_EXTRA byte.
//
// Written from the algorithm in the MAVLink serialization guide (mavlink.io/en/guide/
// serialization.html, "Checksum" and "CRC_EXTRA Calculation"); everything is constexpr so
// the messages' CRC_EXTRA can be computed and checked at compile time (fields.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace act::mavlink {

/// Initial value of the MAVLink checksum.
inline constexpr std::uint16_t crc_init = 0xFFFF;

/// One byte into the checksum (the spec's crc_accumulate, bitwise form).
constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) noexcept {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFFu));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<std::uint16_t>(tmp) << 8) ^
                                    (static_cast<std::uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

namespace detail {
// Slicing-by-4 tables: t[0][b] is the checksum state after byte b from state 0 (the classic
// table, crc_accumulate(b, crc) == (crc >> 8) ^ t[0][(crc ^ b) & 0xFF]); t[k][b] is that state
// after k more zero bytes. The CRC is linear in its state, so four bytes fold into four
// lookups: crc' = t[3][x0] ^ t[2][x1] ^ t[1][b2] ^ t[0][b3] with x0, x1 the state's bytes
// XOR b0, b1.
constexpr std::array<std::array<std::uint16_t, 256>, 4> make_crc_tables() noexcept {
  std::array<std::array<std::uint16_t, 256>, 4> t{};
  for (unsigned i = 0; i < 256; ++i) t[0][i] = crc_accumulate(static_cast<std::uint8_t>(i), 0);
  for (std::size_t k = 1; k < 4; ++k)
    for (unsigned i = 0; i < 256; ++i)
      t[k][i] = static_cast<std::uint16_t>((t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu]);
  return t;
}
inline constexpr std::array<std::array<std::uint16_t, 256>, 4> crc_tables = make_crc_tables();
}  // namespace detail

/// A run of bytes into the checksum (table driven, four bytes a step; equal to crc_accumulate
/// byte by byte, tests/mavlink/test_mavlink_codec.cpp checks every length 0..300).
constexpr std::uint16_t crc_accumulate(const std::uint8_t* data, std::size_t n, std::uint16_t crc) noexcept {
  const auto& t = detail::crc_tables;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const unsigned x0 = (crc ^ data[i]) & 0xFFu;
    const unsigned x1 = ((crc >> 8) ^ data[i + 1]) & 0xFFu;
    crc = static_cast<std::uint16_t>(t[3][x0] ^ t[2][x1] ^ t[1][data[i + 2]] ^ t[0][data[i + 3]]);
  }
  for (; i < n; ++i) crc = static_cast<std::uint16_t>((crc >> 8) ^ t[0][(crc ^ data[i]) & 0xFFu]);
  return crc;
}

/// The characters of a string into the checksum (CRC_EXTRA is computed over text).
constexpr std::uint16_t crc_accumulate(std::string_view s, std::uint16_t crc) noexcept {
  for (char c : s) crc = crc_accumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

/// The checksum of a whole buffer (the CRC-16/MCRF4XX check value of "123456789" is 0x6F91).
constexpr std::uint16_t crc_calculate(const std::uint8_t* data, std::size_t n) noexcept {
  return crc_accumulate(data, n, crc_init);
}

}  // namespace act::mavlink
