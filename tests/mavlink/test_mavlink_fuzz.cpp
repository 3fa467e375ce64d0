// tests/mavlink/test_mavlink_fuzz.cpp: a bounded mutation loop over the parser, independent of
// clang's libFuzzer (fuzz/fuzz_mavlink_parser.cpp is the coverage-guided harness). Each round
// builds a stream of intact v2 frames (some signed) interleaved with garbage rich in fake STX
// bytes and fake headers, damaged frames (bit flips, insertions, deletions, truncation), v1
// frames and frames of unknown ids, feeds it in random chunks, and checks:
//  - nothing crashes or hangs (bounded rounds; run under ASan/UBSan by the asan preset);
//  - every intact frame comes out, in order, byte for byte. A 16-bit checksum accepts a false
//    candidate of a known id by chance (1 in 65536), and an accepted false frame covers up to
//    280 bytes, so a round with a false accept (a delivered frame that is not an intact one, or
//    a v1 frame beyond those written) may lose up to 23 intact frames per false accept; a
//    round without one must lose none. False accepts (also: a frame whose last checksum byte
//    was deleted passes when the next byte equals it, 1 in 256) are bounded at four times the
//    1/65536 rate over the candidates rejected, plus four;
//  - the counters add up: bytes == frame_bytes + v1_bytes + discarded_bytes + buffered, frames
//    equals what was delivered, v1 and signed counts equal what was written.
#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "act/mavlink/mavlink.hpp"
#include "check.hpp"
#include "stream_gen.hpp"

using namespace act::mavlink;

int main() {
  constexpr int rounds = 3000;
  constexpr int segments_per_round = 120;
  std::uint64_t total_bytes = 0, total_frames = 0, total_intact = 0, total_lost = 0, total_extra = 0, total_false = 0;
  ParserStats sum{};
  for (int round = 0; round < rounds; ++round) {
    test::StreamGen gen(0xC0FFEEu + static_cast<std::uint64_t>(round));
    for (int i = 0; i < segments_per_round; ++i) gen.add_segment();

    Parser p;
    std::vector<std::vector<std::uint8_t>> out;
    std::array<std::uint8_t, max_frame_length> wire{};
    auto collect = [&](const Frame& f) {
      const std::size_t n = serialize(f, wire.data(), wire.size());
      out.emplace_back(wire.begin(), wire.begin() + static_cast<std::ptrdiff_t>(n));
    };
    const bool bytewise = round % 4 == 0;
    std::size_t at = 0;
    while (at < gen.bytes.size()) {
      if (bytewise) {
        if (p.push(gen.bytes[at++])) {
          collect(p.frame());
          while (p.next()) collect(p.frame());
        }
      } else {
        std::size_t n = 1 + gen.rng()() % 300;
        if (n > gen.bytes.size() - at) n = gen.bytes.size() - at;
        p.parse(gen.bytes.data() + at, n, collect);
        at += n;
      }
    }

    while (p.buffered() > 0)  // the end of the stream: give up whatever waits for more bytes
      if (p.abandon()) {
        collect(p.frame());
        while (p.next()) collect(p.frame());
      }

    // intact frames as an in-order subsequence of the output
    std::size_t j = 0, lost = 0;
    for (const auto& want : gen.intact) {
      std::size_t k = j;
      while (k < out.size() && out[k] != want) ++k;
      if (k == out.size()) {
        ++lost;
      } else {
        j = k + 1;
      }
    }
    const ParserStats& s = p.stats();
    // false accepts: delivered frames that are not intact ones, and v1 frames beyond those written
    const std::size_t extra = out.size() + lost - gen.intact.size();
    const std::size_t v1_off = s.v1_frames > gen.intact_v1 ? s.v1_frames - gen.intact_v1 : gen.intact_v1 - s.v1_frames;
    const std::size_t false_accepts = extra + v1_off;
    if (false_accepts == 0) {  // then nothing may be lost and the counts are exact
      if (lost != 0) std::fprintf(stderr, "round %d: lost %zu intact frames without a false accept\n", round, lost);
      ACT_CHECK(lost == 0);
      ACT_CHECK(s.v1_frames == gen.intact_v1);
      ACT_CHECK(s.signed_frames == gen.intact_signed);
    } else {  // a false frame covers at most 280 bytes, so at most 280 / 12 intact frames
      ACT_CHECK(lost <= false_accepts * (max_frame_length / 12));
    }
    ACT_CHECK(s.bytes == gen.bytes.size());
    ACT_CHECK(s.bytes == s.frame_bytes + s.v1_bytes + s.discarded_bytes + p.buffered());
    ACT_CHECK(s.frames == out.size());
    ACT_CHECK(p.buffered() == 0);
    total_false += false_accepts;
    std::uint64_t out_bytes = 0;
    for (const auto& f : out) out_bytes += f.size();
    ACT_CHECK(out_bytes == s.frame_bytes);

    total_bytes += s.bytes;
    total_frames += s.frames;
    total_intact += gen.intact.size();
    total_lost += lost;
    total_extra += extra;
    sum.bad_crc += s.bad_crc;
    sum.unknown_id += s.unknown_id;
    sum.bad_incompat += s.bad_incompat;
    sum.v1_frames += s.v1_frames;
    sum.v1_rejected += s.v1_rejected;
    sum.signed_frames += s.signed_frames;
    sum.discarded_bytes += s.discarded_bytes;
  }
  std::printf(
      "%d rounds: %llu bytes, %llu intact frames, %llu delivered, lost %llu, extra %llu; bad_crc %llu, "
      "unknown_id %llu, bad_incompat %llu, v1 %llu, v1_rejected %llu, signed %llu, discarded %llu bytes\n",
      rounds, static_cast<unsigned long long>(total_bytes), static_cast<unsigned long long>(total_intact),
      static_cast<unsigned long long>(total_frames), static_cast<unsigned long long>(total_lost),
      static_cast<unsigned long long>(total_extra), static_cast<unsigned long long>(sum.bad_crc),
      static_cast<unsigned long long>(sum.unknown_id), static_cast<unsigned long long>(sum.bad_incompat),
      static_cast<unsigned long long>(sum.v1_frames), static_cast<unsigned long long>(sum.v1_rejected),
      static_cast<unsigned long long>(sum.signed_frames), static_cast<unsigned long long>(sum.discarded_bytes));
  // false accepts happen at the rate a 16-bit checksum allows (1 in 65536 candidates judged by
  // their checksum), not more: at most four times that, plus four
  const double judged = static_cast<double>(sum.bad_crc + sum.v1_rejected);
  std::printf("false accepts %llu (expected about %.1f)\n", static_cast<unsigned long long>(total_false),
              judged / 65536.0);
  ACT_CHECK(static_cast<double>(total_false) <= 4.0 * judged / 65536.0 + 4.0);
  // the loop exercised every rejection path
  ACT_CHECK(sum.bad_crc > 0 && sum.unknown_id > 0 && sum.bad_incompat > 0 && sum.v1_frames > 0 &&
            sum.v1_rejected > 0 && sum.signed_frames > 0);
  return act::test::finish();
}
