// tests/mavlink/test_mavlink_roundtrip.cpp: 100 000 random round trips per known message
// (encode -> parse byte by byte -> decode == original, bit for bit, header fields and the
// truncated length included), over every fill mode (random, sparse, zeros, max, min, NaN),
// with no allocation counted during encode, parse and decode.
#include <array>
#include <cstdint>
#include <cstdio>
#include <random>

#include "act/mavlink/mavlink.hpp"
#include "alloc_counter.hpp"
#include "check.hpp"
#include "mavlink_test_util.hpp"

using namespace act::mavlink;

int main() {
  constexpr int trips = 100000;
  std::mt19937_64 rng(20261215);
  test::for_each_message([&](auto proto) {
    using M = decltype(proto);
    long failures = 0, truncated = 0;
    Parser parser;
    Encoder enc(1, 1);
    std::array<std::uint8_t, max_frame_length> buf{};
    long allocations = 0;
    for (int i = 0; i < trips; ++i) {
      M msg{};
      test::fill(msg, rng, i % 8 < 2 ? test::all_fills[static_cast<std::size_t>(i / 8) % 6] : test::Fill::random);
      const auto sysid = static_cast<std::uint8_t>(rng()), compid = static_cast<std::uint8_t>(rng());
      enc = Encoder(sysid, compid, static_cast<std::uint8_t>(i));

      const long before = act::test::allocations();
      const std::size_t n = enc.encode(msg, buf);
      int frames = 0;
      for (std::size_t k = 0; k < n; ++k) frames += parser.push(buf[k]) ? 1 : 0;
      M back{};
      const bool ok = frames == 1 && decode(parser.frame(), back);
      allocations += act::test::allocations() - before;

      const Frame& f = parser.frame();
      std::uint8_t payload[M::max_length];
      const std::size_t len = encode_payload(msg, payload);
      if (!ok || !test::same(msg, back) || f.seq != static_cast<std::uint8_t>(i) || f.sysid != sysid ||
          f.compid != compid || f.msgid != M::msg_id || f.len != len || n != len + 12) {
        if (failures++ < 3) std::fprintf(stderr, "%s: round trip %d differs: %s\n", M::msg_name.data(), i,
                                         test::format_fields(msg).c_str());
      }
      truncated += len < M::max_length ? 1 : 0;
    }
    ACT_CHECK(failures == 0);
    ACT_CHECK(allocations == 0);
    ACT_CHECK(parser.stats().frames == static_cast<std::uint64_t>(trips));
    ACT_CHECK(parser.stats().discarded_bytes == 0 && parser.stats().bad_crc == 0);
    ACT_CHECK(truncated > 0);  // the zero fills truncate every message
    std::printf("%-30s %d round trips, %ld truncated, %ld failures, %ld allocations\n", M::msg_name.data(), trips,
                truncated, failures, allocations);
  });
  return act::test::finish();
}
