// act/mavlink/fields.hpp: one description of a message's fields, from which everything else
// is derived: the little-endian payload encoder and decoder, the payload lengths and the
// CRC_EXTRA byte.
//
// A message struct lists its fields in wire order in `static constexpr auto fields()`, a
// tuple of Field descriptors (name, member pointer, extension or not). Wire order is the
// MAVLink serialization rule (mavlink.io/en/guide/serialization.html, "Field Reordering"):
// the base fields sorted by the size of their element type, largest first, ties in XML order;
// then the extension fields in XML order, unsorted. check_message<M>() proves at compile time
// that a list follows that rule, that its lengths equal the lengths the spec's generated
// headers give (MIN_LEN without extensions, LEN with) and that CRC_EXTRA computed from the
// name and the base fields, by the spec's algorithm ("CRC_EXTRA Calculation"), equals the
// constant that the official definitions give. A wrong type, a wrong order or a missing base
// field therefore fails to compile.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "act/mavlink/crc.hpp"

namespace act::mavlink {

/// One field of message M: its XML name, the member holding it, and whether it is a MAVLink 2
/// extension field (after `<extensions/>` in the XML).
template <class M, class T>
struct Field {
  std::string_view name;
  T M::*member;
  bool extension;
};

/// A base (non-extension) field.
template <class M, class T>
constexpr Field<M, T> field(std::string_view name, T M::*member) noexcept {
  return {name, member, false};
}
/// An extension field.
template <class M, class T>
constexpr Field<M, T> extension(std::string_view name, T M::*member) noexcept {
  return {name, member, true};
}

namespace detail {

// The scalar wire types of MAVLink and their XML names (the names enter CRC_EXTRA).
template <class T>
struct Scalar;
template <> struct Scalar<char> { static constexpr std::string_view name = "char"; };
template <> struct Scalar<std::uint8_t> { static constexpr std::string_view name = "uint8_t"; };
template <> struct Scalar<std::int8_t> { static constexpr std::string_view name = "int8_t"; };
template <> struct Scalar<std::uint16_t> { static constexpr std::string_view name = "uint16_t"; };
template <> struct Scalar<std::int16_t> { static constexpr std::string_view name = "int16_t"; };
template <> struct Scalar<std::uint32_t> { static constexpr std::string_view name = "uint32_t"; };
template <> struct Scalar<std::int32_t> { static constexpr std::string_view name = "int32_t"; };
template <> struct Scalar<std::uint64_t> { static constexpr std::string_view name = "uint64_t"; };
template <> struct Scalar<std::int64_t> { static constexpr std::string_view name = "int64_t"; };
template <> struct Scalar<float> { static constexpr std::string_view name = "float"; };
template <> struct Scalar<double> { static constexpr std::string_view name = "double"; };

// A field's C++ type: a scalar, or std::array<scalar, N> for the XML's type[N].
template <class T>
struct WireTraits {
  using element = T;
  static constexpr std::size_t count = 1;
  static constexpr bool is_array = false;
};
template <class T, std::size_t N>
struct WireTraits<std::array<T, N>> {
  using element = T;
  static constexpr std::size_t count = N;
  static constexpr bool is_array = true;
};

template <class F>
struct FieldTraits;
template <class M, class T>
struct FieldTraits<Field<M, T>> : WireTraits<T> {
  using element = typename WireTraits<T>::element;
  static constexpr std::size_t element_size = sizeof(element);
  static constexpr std::size_t size = element_size * WireTraits<T>::count;
};

// Little-endian scalar store/load, independent of the host's byte order (shifts, not memcpy
// of integers; compilers emit one store/load on little-endian machines).
template <class U>
inline void store_unsigned(std::uint8_t* p, U u) noexcept {
  for (std::size_t i = 0; i < sizeof(U); ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}
template <class U>
inline U load_unsigned(const std::uint8_t* p) noexcept {
  U u = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) u = static_cast<U>(u | (static_cast<U>(p[i]) << (8 * i)));
  return u;
}

template <class T>
inline void store(std::uint8_t* p, T v) noexcept {
  if constexpr (std::is_same_v<T, float>) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    store_unsigned(p, u);
  } else if constexpr (std::is_same_v<T, double>) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    store_unsigned(p, u);
  } else if constexpr (sizeof(T) == 1) {
    p[0] = static_cast<std::uint8_t>(v);
  } else {
    store_unsigned(p, static_cast<std::make_unsigned_t<T>>(v));
  }
}

template <class T>
inline T load(const std::uint8_t* p) noexcept {
  if constexpr (std::is_same_v<T, float>) {
    const std::uint32_t u = load_unsigned<std::uint32_t>(p);
    float v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  } else if constexpr (std::is_same_v<T, double>) {
    const std::uint64_t u = load_unsigned<std::uint64_t>(p);
    double v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  } else if constexpr (sizeof(T) == 1) {
    return static_cast<T>(p[0]);
  } else {
    return static_cast<T>(load_unsigned<std::make_unsigned_t<T>>(p));
  }
}

template <class T>
inline void store_value(std::uint8_t* p, const T& v) noexcept {
  if constexpr (WireTraits<T>::is_array) {
    using E = typename WireTraits<T>::element;
    for (std::size_t i = 0; i < WireTraits<T>::count; ++i) store<E>(p + i * sizeof(E), v[i]);
  } else {
    store<T>(p, v);
  }
}
template <class T>
inline void load_value(const std::uint8_t* p, T& v) noexcept {
  if constexpr (WireTraits<T>::is_array) {
    using E = typename WireTraits<T>::element;
    for (std::size_t i = 0; i < WireTraits<T>::count; ++i) v[i] = load<E>(p + i * sizeof(E));
  } else {
    v = load<T>(p);
  }
}

template <class F>
constexpr std::uint16_t crc_extra_field(const F& f, std::uint16_t crc) noexcept {
  using Tr = FieldTraits<F>;
  crc = crc_accumulate(Scalar<typename Tr::element>::name, crc);
  crc = crc_accumulate(static_cast<std::uint8_t>(' '), crc);
  crc = crc_accumulate(f.name, crc);
  crc = crc_accumulate(static_cast<std::uint8_t>(' '), crc);
  if constexpr (Tr::is_array) crc = crc_accumulate(static_cast<std::uint8_t>(Tr::count), crc);
  return crc;
}

}  // namespace detail

/// Payload length of M without its extension fields (the generated headers' MIN_LEN).
template <class M>
constexpr std::size_t base_payload_length() noexcept {
  return std::apply(
      [](auto... f) { return ((f.extension ? std::size_t{0} : detail::FieldTraits<decltype(f)>::size) + ... + 0); },
      M::fields());
}

/// Payload length of M with every extension field (the generated headers' LEN).
template <class M>
constexpr std::size_t full_payload_length() noexcept {
  return std::apply([](auto... f) { return (detail::FieldTraits<decltype(f)>::size + ... + 0); }, M::fields());
}

/// CRC_EXTRA of M by the spec's algorithm: the checksum over "NAME " and, for each base field
/// in wire order, "type name " plus the array length byte for arrays; then low ^ high byte.
template <class M>
constexpr std::uint8_t compute_crc_extra() noexcept {
  std::uint16_t crc = crc_accumulate(M::msg_name, crc_init);
  crc = crc_accumulate(static_cast<std::uint8_t>(' '), crc);
  std::apply([&crc](auto... f) { ((crc = f.extension ? crc : detail::crc_extra_field(f, crc)), ...); },
             M::fields());
  return static_cast<std::uint8_t>((crc & 0xFFu) ^ (crc >> 8));
}

/// True when M's field list is in MAVLink wire order: base fields first, sorted by element
/// size (non-increasing), extension fields after them.
template <class M>
constexpr bool in_wire_order() noexcept {
  bool ok = true;
  bool seen_extension = false;
  std::size_t last_size = 8;
  std::apply(
      [&](auto... f) {
        (([&] {
           const std::size_t s = detail::FieldTraits<decltype(f)>::element_size;
           if (f.extension) {
             seen_extension = true;
           } else {
             if (seen_extension || s > last_size) ok = false;
             last_size = s;
           }
         }()),
         ...);
      },
      M::fields());
  return ok;
}

/// Every compile-time property of a message struct; used as static_assert(check_message<M>()).
template <class M>
constexpr bool check_message() noexcept {
  return in_wire_order<M>() && base_payload_length<M>() == M::min_length &&
         full_payload_length<M>() == M::max_length && compute_crc_extra<M>() == M::crc_extra &&
         M::max_length <= 255 && M::min_length >= 1;
}

namespace detail {
/// Byte offset of each field of M in its payload (wire order), computed at compile time.
template <class M>
constexpr auto field_offsets() noexcept {
  constexpr std::size_t count = std::tuple_size_v<decltype(M::fields())>;
  std::array<std::size_t, count> offsets{};
  std::size_t off = 0, i = 0;
  std::apply([&](auto... f) { ((offsets[i++] = off, off += FieldTraits<decltype(f)>::size), ...); }, M::fields());
  return offsets;
}
template <class M, std::size_t... I>
inline void store_fields(const M& msg, std::uint8_t* out, std::index_sequence<I...>) noexcept {
  constexpr auto fs = M::fields();
  constexpr auto offsets = field_offsets<M>();
  (store_value(out + offsets[I], msg.*(std::get<I>(fs).member)), ...);
}
template <class M, std::size_t... I>
inline void load_fields(const std::uint8_t* in, M& msg, std::index_sequence<I...>) noexcept {
  constexpr auto fs = M::fields();
  constexpr auto offsets = field_offsets<M>();
  (load_value(in + offsets[I], msg.*(std::get<I>(fs).member)), ...);
}
}  // namespace detail

/// Serialises every field of msg into out[0, M::max_length) and returns the MAVLink 2
/// truncated length: the index after the last non-zero byte, at least 1 (the spec keeps the
/// first payload byte even when all are zero).
template <class M>
inline std::size_t encode_payload(const M& msg, std::uint8_t* out) noexcept {
  detail::store_fields(msg, out, std::make_index_sequence<std::tuple_size_v<decltype(M::fields())>>{});
  std::size_t len = M::max_length;
  while (len > 1 && out[len - 1] == 0) --len;
  return len;
}

/// Reads every field of msg from in[0, M::max_length) (the caller zero-extends a truncated
/// payload first, see decode.hpp).
template <class M>
inline void decode_payload(const std::uint8_t* in, M& msg) noexcept {
  detail::load_fields(in, msg, std::make_index_sequence<std::tuple_size_v<decltype(M::fields())>>{});
}

}  // namespace act::mavlink

/// A base field of message struct M whose member is named exactly as the XML field:
/// ACT_MAVLINK_FIELD(Heartbeat, custom_mode) == field("custom_mode", &Heartbeat::custom_mode).
#define ACT_MAVLINK_FIELD(M, name) ::act::mavlink::field(#name, &M::name)
/// An extension field of M, likewise.
#define ACT_MAVLINK_EXTENSION(M, name) ::act::mavlink::extension(#name, &M::name)
