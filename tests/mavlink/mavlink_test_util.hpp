// tests/mavlink/mavlink_test_util.hpp: what the MAVLink tests share: random message fill
// (seeded, with edge modes), bitwise equality of two messages, a one-line text form of a
// message (the exchange format with tests/mavlink/node/check.js), and for_each_message.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>

#include "act/mavlink/mavlink.hpp"

namespace act::mavlink::test {

/// How fill() chooses field values.
enum class Fill {
  random,  ///< uniform over the type (floats: mostly finite, some NaN/inf/-0); strings of random length
  sparse,  ///< random, but each field zero with probability 1/2 (varied truncation)
  zeros,   ///< every field zero: the payload truncates to one byte
  max,     ///< numeric max; floats FLT_MAX; strings full length (50 characters)
  min,     ///< numeric min (negative for signed); floats -FLT_MAX
  nan,     ///< floats quiet NaN, integers random
};

inline constexpr Fill all_fills[] = {Fill::random, Fill::sparse, Fill::zeros, Fill::max, Fill::min, Fill::nan};

inline const char* fill_name(Fill f) {
  switch (f) {
    case Fill::random: return "random";
    case Fill::sparse: return "sparse";
    case Fill::zeros: return "zeros";
    case Fill::max: return "max";
    case Fill::min: return "min";
    case Fill::nan: return "nan";
  }
  return "?";
}

namespace detail {

template <class T>
struct IsCharArray : std::false_type {};
template <std::size_t N>
struct IsCharArray<std::array<char, N>> : std::true_type {};
template <class T>
inline constexpr bool is_char_array_v = IsCharArray<T>::value;

inline float random_float(std::mt19937_64& rng) {
  const std::uint64_t r = rng();
  switch (r % 16) {
    case 0: return std::numeric_limits<float>::quiet_NaN();
    case 1: return (r >> 8) & 1 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
    case 2: return -0.0f;
    case 3: {  // any bit pattern except a non-canonical NaN (node-mavlink canonicalises NaN)
      const std::uint32_t u = static_cast<std::uint32_t>(r >> 16);
      float f;
      std::memcpy(&f, &u, sizeof f);
      return std::isnan(f) ? std::numeric_limits<float>::quiet_NaN() : f;
    }
    default: return std::uniform_real_distribution<float>(-1000.0f, 1000.0f)(rng);
  }
}

template <class T>
T scalar(std::mt19937_64& rng, Fill mode) {
  if (mode == Fill::zeros || (mode == Fill::sparse && (rng() & 1))) return T{};
  if constexpr (std::is_floating_point_v<T>) {
    if (mode == Fill::max) return std::numeric_limits<T>::max();
    if (mode == Fill::min) return std::numeric_limits<T>::lowest();
    if (mode == Fill::nan) return std::numeric_limits<T>::quiet_NaN();
    return static_cast<T>(random_float(rng));
  } else {
    if (mode == Fill::max) return std::numeric_limits<T>::max();
    if (mode == Fill::min) return std::numeric_limits<T>::min();
    using U = std::make_unsigned_t<T>;
    return static_cast<T>(static_cast<U>(rng()));
  }
}

template <class T>
void fill_value(T& v, std::mt19937_64& rng, Fill mode) {
  if constexpr (is_char_array_v<T>) {
    v.fill('\0');
    std::size_t n = 0;
    if (mode == Fill::max || mode == Fill::min)
      n = v.size();
    else if (mode != Fill::zeros && !(mode == Fill::sparse && (rng() & 1)))
      n = rng() % (v.size() + 1);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<char>(1 + rng() % 255);  // bytes 1..255
  } else if constexpr (mavlink::detail::WireTraits<T>::is_array) {
    for (auto& e : v) e = scalar<typename mavlink::detail::WireTraits<T>::element>(rng, mode);
  } else {
    v = scalar<T>(rng, mode);
  }
}

template <class T>
void format_value(std::ostringstream& os, const T& v) {
  if constexpr (is_char_array_v<T>) {
    char hex[3];
    for (char c : v) {
      std::snprintf(hex, sizeof hex, "%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      os << hex;
    }
  } else if constexpr (mavlink::detail::WireTraits<T>::is_array) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) os << ',';
      format_value(os, v[i]);
    }
  } else if constexpr (std::is_same_v<T, float>) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    char hex[9];
    std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(u));
    os << hex;
  } else if constexpr (std::is_signed_v<T>) {
    os << static_cast<long long>(v);
  } else {
    os << static_cast<unsigned long long>(v);
  }
}

template <class T>
bool parse_value(const std::string& s, T& v) {
  if constexpr (is_char_array_v<T>) {
    v.fill('\0');
    if (s.size() % 2 != 0 || s.size() / 2 > v.size()) return false;
    for (std::size_t i = 0; i < s.size() / 2; ++i)
      v[i] = static_cast<char>(std::stoul(s.substr(2 * i, 2), nullptr, 16));
    return true;
  } else if constexpr (mavlink::detail::WireTraits<T>::is_array) {
    std::size_t start = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t comma = s.find(',', start);
      const std::string part = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!parse_value(part, v[i])) return false;
      if (comma == std::string::npos) return i + 1 == v.size();
      start = comma + 1;
    }
    return false;
  } else if constexpr (std::is_same_v<T, float>) {
    const std::uint32_t u = static_cast<std::uint32_t>(std::stoul(s, nullptr, 16));
    std::memcpy(&v, &u, sizeof v);
    return true;
  } else if constexpr (std::is_signed_v<T>) {
    v = static_cast<T>(std::stoll(s));
    return true;
  } else {
    v = static_cast<T>(std::stoull(s));
    return true;
  }
}

}  // namespace detail

/// Sets every field of m (extensions included) by mode.
template <class M>
void fill(M& m, std::mt19937_64& rng, Fill mode) {
  std::apply([&](auto... f) { (detail::fill_value(m.*(f.member), rng, mode), ...); }, M::fields());
}

/// Bitwise equality of every field (NaN equals the same NaN).
template <class M>
bool same(const M& a, const M& b) {
  bool eq = true;
  std::apply(
      [&](auto... f) {
        ((eq = eq && std::memcmp(&(a.*(f.member)), &(b.*(f.member)), sizeof(a.*(f.member))) == 0), ...);
      },
      M::fields());
  return eq;
}

/// "name=value name=value ..." in wire order: integers decimal, floats as 8 hex digits of their
/// bits, arrays comma-separated, char arrays as the hex of all their bytes.
template <class M>
std::string format_fields(const M& m) {
  std::ostringstream os;
  bool first = true;
  std::apply(
      [&](auto... f) {
        (([&] {
           if (!first) os << ' ';
           first = false;
           os << f.name << '=';
           detail::format_value(os, m.*(f.member));
         }()),
         ...);
      },
      M::fields());
  return os.str();
}

/// Reads "name=value" tokens (format_fields' form) into m; false on an unknown or bad token.
template <class M>
bool parse_fields(std::istringstream& in, M& m) {
  std::string tok;
  std::size_t n = 0;
  while (in >> tok) {
    const std::size_t eq = tok.find('=');
    if (eq == std::string::npos) return false;
    const std::string name = tok.substr(0, eq), value = tok.substr(eq + 1);
    bool found = false, ok = true;
    std::apply(
        [&](auto... f) {
          (([&] {
             if (!found && f.name == name) {
               found = true;
               try {
                 ok = detail::parse_value(value, m.*(f.member));
               } catch (...) {
                 ok = false;
               }
             }
           }()),
           ...);
        },
        M::fields());
    if (!found || !ok) return false;
    ++n;
  }
  return n == std::tuple_size_v<decltype(M::fields())>;
}

/// Calls f(M{}) for every known message type M.
template <class F, class... Ms>
void for_each_message_impl(F&& f, MessageList<Ms...>) {
  (f(Ms{}), ...);
}
template <class F>
void for_each_message(F&& f) {
  for_each_message_impl(f, KnownMessages{});
}

}  // namespace act::mavlink::test
