// fuzz/fuzz_mavlink_parser.cpp: libFuzzer harness for act::mavlink::Parser (and decode/visit on
// whatever it accepts). Self-contained: build with
//   clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -Iinclude
//           fuzz/fuzz_mavlink_parser.cpp -o fuzz_mavlink_parser
//   ./fuzz_mavlink_parser fuzz/corpus/mavlink_parser   (seeds: mixed valid/garbage streams)
// tests/mavlink (test_mavlink_fuzz_replay) replays the corpus and fuzz/regressions/mavlink_parser
// through this same function on every CTest run.
//
// The first input byte picks how the rest is fed (byte by byte, or in chunks of a size it
// gives); the harness traps when a property breaks:
//  - the accounting: bytes == frame_bytes + v1_bytes + discarded_bytes + buffered;
//  - a delivered frame has a known id, a matching checksum, and re-serialises to wire_length();
//  - a delivered frame decodes; its message re-encoded, parsed and decoded again is the same
//    message, bit for bit (the encoder's truncation and the decoder's zero-extension agree);
//  - feeding the same bytes byte by byte and in chunks gives the same frames;
//  - after abandon() drains the buffer, nothing stays buffered.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <tuple>

#include "act/mavlink/mavlink.hpp"

namespace {

using namespace act::mavlink;

void require(bool ok) {
  if (!ok) __builtin_trap();
}

template <class M>
bool same_bits(const M& a, const M& b) {
  bool eq = true;
  std::apply(
      [&](auto... f) {
        ((eq = eq && std::memcmp(&(a.*(f.member)), &(b.*(f.member)), sizeof(a.*(f.member))) == 0), ...);
      },
      M::fields());
  return eq;
}

struct Digest {  // order-sensitive summary of the delivered frames
  std::uint64_t frames = 0;
  std::uint64_t hash = 1469598103934665603ull;
  void add(const Frame& f) {
    ++frames;
    std::array<std::uint8_t, max_frame_length> w{};
    const std::size_t n = serialize(f, w.data(), w.size());
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ w[i]) * 1099511628211ull;
  }
};

void check_frame(const Frame& f) {
  const MessageInfo* info = find_message(f.msgid);
  require(info != nullptr);
  std::array<std::uint8_t, max_frame_length> w{};
  const std::size_t n = serialize(f, w.data(), w.size());
  require(n == f.wire_length());
  std::uint16_t crc = crc_accumulate(w.data() + 1, header_length - 1 + f.len, crc_init);
  crc = crc_accumulate(info->crc_extra, crc);
  require(crc == f.checksum);
  const bool known = visit(f, [&](const auto& msg) {
    using M = std::decay_t<decltype(msg)>;
    std::array<std::uint8_t, max_frame_length> again{};
    const std::size_t m = encode(msg, FrameHeader{f.seq, f.sysid, f.compid}, again.data(), again.size());
    require(m >= header_length + 1 + checksum_length && m <= header_length + M::max_length + checksum_length);
    Parser p;
    M back{};
    std::size_t got = 0;
    p.parse(again.data(), m, [&](const Frame& g) {
      ++got;
      require(decode(g, back));
    });
    require(got == 1 && same_bits(msg, back));
  });
  require(known);
}

void check_stats(const Parser& p) {
  const ParserStats& s = p.stats();
  require(s.bytes == s.frame_bytes + s.v1_bytes + s.discarded_bytes + p.buffered());
  require(p.buffered() < max_frame_length);
  require(s.signed_frames <= s.frames && s.oversized <= s.frames);
}

void drain(Parser& p, Digest& d) {
  while (p.buffered() > 0)
    if (p.abandon()) {
      check_frame(p.frame());
      d.add(p.frame());
      while (p.next()) {
        check_frame(p.frame());
        d.add(p.frame());
      }
    }
  require(p.buffered() == 0);
  check_stats(p);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  ++data;
  --size;

  Parser bytewise;
  Digest d1;
  for (std::size_t i = 0; i < size; ++i) {
    if (bytewise.push(data[i])) {
      do {
        check_frame(bytewise.frame());
        d1.add(bytewise.frame());
      } while (bytewise.next());
    }
    check_stats(bytewise);
  }
  drain(bytewise, d1);

  Parser chunked;
  Digest d2;
  for (std::size_t i = 0; i < size; i += chunk) {
    const std::size_t n = size - i < chunk ? size - i : chunk;
    chunked.parse(data + i, n, [&](const Frame& f) {
      check_frame(f);
      d2.add(f);
    });
    check_stats(chunked);
  }
  drain(chunked, d2);

  require(d1.frames == d2.frames && d1.hash == d2.hash);
  const ParserStats &a = bytewise.stats(), &b = chunked.stats();
  require(a.bad_crc == b.bad_crc && a.unknown_id == b.unknown_id && a.v1_frames == b.v1_frames &&
          a.discarded_bytes == b.discarded_bytes && a.abandoned == b.abandoned);
  return 0;
}
