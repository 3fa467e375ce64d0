// tests/mavlink/stream_gen.hpp: builds MAVLink byte streams for the tests, the benchmark and
// the fuzz seed corpus: random known messages as intact v2 frames (some signed), MAVLink 1
// frames, frames of unknown ids, garbage with fake STX bytes and fake headers, and damaged
// frames (bit flips, insertions, deletions, truncation). It remembers which intact frames it
// wrote so a test can check they all come out of the parser.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "act/mavlink/mavlink.hpp"
#include "mavlink_test_util.hpp"

namespace act::mavlink::test {

class StreamGen {
 public:
  explicit StreamGen(std::uint64_t seed) : rng_(seed) {}

  std::vector<std::uint8_t> bytes;              ///< the stream so far
  std::vector<std::vector<std::uint8_t>> intact;  ///< every intact v2 frame, in order
  std::size_t intact_signed = 0;
  std::size_t intact_v1 = 0;

  std::mt19937_64& rng() { return rng_; }

  /// A random known message as a v2 frame (random header, random fill mode).
  std::vector<std::uint8_t> random_frame() {
    const std::size_t which = rng_() % KnownMessages::size;
    std::size_t i = 0;
    std::vector<std::uint8_t> out;
    for_each_message([&](auto proto) {
      if (i++ != which) return;
      using M = decltype(proto);
      M m{};
      const Fill mode = (rng_() % 4 == 0) ? all_fills[rng_() % 6] : Fill::random;
      fill(m, rng_, mode);
      std::array<std::uint8_t, max_frame_length> buf{};
      const FrameHeader h{static_cast<std::uint8_t>(rng_()), static_cast<std::uint8_t>(rng_()),
                          static_cast<std::uint8_t>(rng_())};
      const std::size_t n = encode(m, h, buf.data(), buf.size());
      out.assign(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    });
    return out;
  }

  /// Sets the signed flag on an unsigned v2 frame, recomputes its checksum, appends a random
  /// 13-byte signature.
  void make_signed(std::vector<std::uint8_t>& f) {
    f[2] |= incompat_flag_signed;
    refresh_crc(f);
    for (std::size_t i = 0; i < signature_length; ++i) f.push_back(static_cast<std::uint8_t>(rng_()));
  }

  static void refresh_crc(std::vector<std::uint8_t>& f) {
    const std::uint32_t id = f[7] | (f[8] << 8) | (static_cast<std::uint32_t>(f[9]) << 16);
    const MessageInfo* info = find_message(id);
    const std::uint8_t extra = info ? info->crc_extra : 0x5A;
    const std::size_t len = f[1];
    std::uint16_t crc = crc_accumulate(f.data() + 1, header_length - 1 + len, crc_init);
    crc = crc_accumulate(extra, crc);
    f[header_length + len] = static_cast<std::uint8_t>(crc & 0xFF);
    f[header_length + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  }

  /// A valid MAVLink 1 frame of a known id below 256 (HEARTBEAT, ATTITUDE, ...).
  std::vector<std::uint8_t> v1_frame() {
    static constexpr std::uint32_t ids[] = {0, 1, 30, 31, 32, 76, 77, 111};
    const MessageInfo* info = find_message(ids[rng_() % 8]);
    std::vector<std::uint8_t> f = {stx_v1, info->min_length, static_cast<std::uint8_t>(rng_()),
                                   static_cast<std::uint8_t>(rng_()), static_cast<std::uint8_t>(rng_()),
                                   static_cast<std::uint8_t>(info->msg_id)};
    for (std::size_t i = 0; i < info->min_length; ++i) f.push_back(static_cast<std::uint8_t>(rng_()));
    std::uint16_t crc = crc_accumulate(f.data() + 1, f.size() - 1, crc_init);
    crc = crc_accumulate(info->crc_extra, crc);
    f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    f.push_back(static_cast<std::uint8_t>(crc >> 8));
    return f;
  }

  /// A well-formed v2 frame of an id the codec does not know.
  std::vector<std::uint8_t> unknown_frame() {
    std::uint32_t id;
    do id = static_cast<std::uint32_t>(rng_() % 0x1000000); while (find_message(id) != nullptr);
    const std::uint8_t len = static_cast<std::uint8_t>(1 + rng_() % 60);
    std::vector<std::uint8_t> f = {stx_v2, len, 0, 0, 1, 1, 1, static_cast<std::uint8_t>(id),
                                   static_cast<std::uint8_t>(id >> 8), static_cast<std::uint8_t>(id >> 16)};
    for (std::size_t i = 0; i < len; ++i) f.push_back(static_cast<std::uint8_t>(rng_()));
    f.push_back(0);
    f.push_back(0);
    refresh_crc(f);
    return f;
  }

  /// Random bytes, rich in STX bytes and fake headers of known ids.
  std::vector<std::uint8_t> garbage() {
    std::vector<std::uint8_t> g;
    const std::size_t n = rng_() % 64;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t r = rng_() % 16;
      if (r == 0) {
        g.push_back(stx_v2);
      } else if (r == 1) {
        g.push_back(stx_v1);
      } else if (r == 2) {  // a fake v2 header of a known id, any length, maybe "signed"
        const MessageInfo& info = message_table()[rng_() % message_table().size()];
        const std::uint8_t fake[] = {stx_v2, static_cast<std::uint8_t>(rng_()), static_cast<std::uint8_t>(rng_() % 2),
                                     0, 0, 1, 1, static_cast<std::uint8_t>(info.msg_id),
                                     static_cast<std::uint8_t>(info.msg_id >> 8),
                                     static_cast<std::uint8_t>(info.msg_id >> 16)};
        g.insert(g.end(), fake, fake + sizeof fake);
      } else if (r == 3) {  // a fake v1 header of a known id
        const std::uint8_t fake[] = {stx_v1, static_cast<std::uint8_t>(rng_()), 0, 1, 1, 0};
        g.insert(g.end(), fake, fake + sizeof fake);
      } else {
        g.push_back(static_cast<std::uint8_t>(rng_()));
      }
    }
    return g;
  }

  /// A frame damaged where its checksum covers it (never only its signature, which is not
  /// verified): a bit flip, an inserted byte, a deleted byte, or cut short.
  std::vector<std::uint8_t> damaged() {
    std::vector<std::uint8_t> f = random_frame();
    const std::size_t covered = header_length + f[1] + checksum_length;  // bytes after STX up to the checksum
    switch (rng_() % 4) {
      case 0: {
        const std::size_t at = 1 + rng_() % (covered - 1);
        f[at] = static_cast<std::uint8_t>(f[at] ^ (1u << (rng_() % 8)));
        break;
      }
      case 1: {
        const std::size_t at = 1 + rng_() % (covered - 1);
        f.insert(f.begin() + static_cast<std::ptrdiff_t>(at), static_cast<std::uint8_t>(rng_()));
        break;
      }
      case 2: {
        const std::size_t at = 1 + rng_() % (covered - 1);
        f.erase(f.begin() + static_cast<std::ptrdiff_t>(at));
        break;
      }
      default:
        f.resize(1 + rng_() % (covered - 1));
        break;
    }
    return f;
  }

  void add_intact(bool allow_signed = true) {
    std::vector<std::uint8_t> f = random_frame();
    if (allow_signed && rng_() % 8 == 0) {
      make_signed(f);
      ++intact_signed;
    }
    bytes.insert(bytes.end(), f.begin(), f.end());
    intact.push_back(std::move(f));
  }

  /// One random segment: mostly intact frames, then garbage, damage, v1 and unknown frames.
  void add_segment() {
    const std::uint64_t r = rng_() % 10;
    std::vector<std::uint8_t> s;
    if (r < 4) {
      add_intact();
      return;
    }
    if (r < 6)
      s = garbage();
    else if (r < 8)
      s = damaged();
    else if (r < 9) {
      s = v1_frame();
      ++intact_v1;
    } else
      s = unknown_frame();
    bytes.insert(bytes.end(), s.begin(), s.end());
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace act::mavlink::test
