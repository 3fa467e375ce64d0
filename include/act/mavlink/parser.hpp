// act/mavlink/parser.hpp: MAVLink byte stream -> checked v2 frames, one byte at a time.
//
//   act::mavlink::Parser p;
//   for (std::uint8_t b : bytes)
//     if (p.push(b)) do handle(p.frame()); while (p.next());
//   // or: p.parse(data, n, [](const Frame& f) { handle(f); });
//
// A candidate frame starts at an STX byte. It is accepted when its message id is known
// (messages.hpp), its incompat flags are understood and its checksum (with the id's CRC_EXTRA)
// matches. The rules for everything else, chosen so that no intact frame is ever lost:
//
// - Resynchronisation. Bytes before an STX are discarded. When a candidate is rejected, only
//   its STX byte is discarded and the bytes buffered after it are scanned again, so a real
//   frame that starts inside a false one (a 0xFD in garbage, a truncated frame) is recovered.
//   The buffer is fixed (280 bytes); a candidate is judged at the latest when 280 bytes are
//   buffered. A rejection can uncover several complete frames at once: push() returns the
//   first, next() the following ones (call it until false), parse() does both.
// - Unknown message id (v2). Its checksum cannot be checked (CRC_EXTRA unknown), so it cannot
//   be told from garbage: it is counted (unknown_id) and rejected as soon as its header is in,
//   and its bytes are scanned again like any rejected candidate. It is not delivered.
// - Unknown incompat flag bits: counted (bad_incompat) and dropped, as the spec requires; a
//   frame with unknown incompat flags may have another layout, so its bytes are scanned again.
// - Signed frames (incompat bit 0x01): the 13-byte signature is read into Frame::signature and
//   counted (signed_frames) but NOT verified; the frame is delivered like an unsigned one.
// - MAVLink 1 frames (STX 0xFE): a v1 frame of a known id with a good checksum is skipped whole
//   (v1_frames; the codec speaks v2 only); a v1 candidate of an unknown id or with a bad
//   checksum is rejected (v1_rejected) and its bytes scanned again.
// - len longer than the message's known maximum: accepted when the checksum matches (the sender
//   knows a newer definition with more extension fields, which the spec says a receiver ignores);
//   counted (oversized); decode() reads the fields it knows and ignores the extra bytes.
//   A shorter len is the sender's zero truncation: decode() zero-extends it.
//
// - Stalled candidates. A false STX whose header claims a long payload holds the frames behind
//   it until enough bytes arrived to judge it (at most 280). On a quiet link that can take long,
//   so a transport calls abandon() when no byte came for a while (act::onboard does after
//   100 ms): the candidate at the head is given up (abandoned), its STX discarded and the rest
//   scanned again; a real frame cut short by the sender is lost either way.
//
// Accounting: stats().bytes == frame_bytes + v1_bytes + discarded_bytes + buffered(), always.
// push(), next(), abandon() are noexcept, parse() is when on_frame is; none allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#include "act/mavlink/crc.hpp"
#include "act/mavlink/frame.hpp"
#include "act/mavlink/messages.hpp"

namespace act::mavlink {

/// What a Parser has seen. Frame counters count candidates; see parser.hpp's top comment.
struct ParserStats {
  std::uint64_t bytes{};            ///< bytes pushed
  std::uint64_t frames{};           ///< v2 frames delivered (known id, good checksum)
  std::uint64_t frame_bytes{};      ///< bytes of the delivered frames
  std::uint64_t bad_crc{};          ///< v2 candidates of a known id with a checksum mismatch
  std::uint64_t unknown_id{};       ///< v2 candidates of an id this codec does not know
  std::uint64_t bad_incompat{};     ///< v2 candidates with unknown incompat flag bits (dropped)
  std::uint64_t signed_frames{};    ///< delivered frames carrying a signature (not verified); part of frames
  std::uint64_t oversized{};        ///< delivered frames with len > the id's max_length; part of frames
  std::uint64_t v1_frames{};        ///< valid MAVLink 1 frames skipped whole
  std::uint64_t v1_bytes{};         ///< bytes of those
  std::uint64_t v1_rejected{};      ///< MAVLink 1 candidates of an unknown id or with a bad checksum
  std::uint64_t abandoned{};        ///< candidates given up by abandon() before they were complete
  std::uint64_t discarded_bytes{};  ///< bytes that belonged to no delivered or skipped frame
};

class Parser {
 public:
  /// Adds one byte; true when it completed a frame (then frame() holds it; call next() until
  /// false to collect any further frames a resynchronisation uncovered).
  bool push(std::uint8_t byte) noexcept {
    buf_[n_++] = byte;
    ++stats_.bytes;
    if (n_ < need_) return false;
    return process();
  }

  /// Continues with the bytes already buffered; true when that completed another frame.
  bool next() noexcept { return n_ >= need_ && n_ > 0 && process(); }

  /// Gives up the incomplete candidate at the head of the buffer (see "Stalled candidates"):
  /// its STX is discarded and the bytes after it are scanned again. True when that completed a
  /// frame (then call next() until false). Call it while buffered() > 0 to drain everything.
  bool abandon() noexcept {
    if (n_ == 0) return false;
    ++stats_.abandoned;
    discard(1);
    return process();
  }

  /// Pushes data[0, n) and calls on_frame(const Frame&) for every frame completed, in order.
  /// Returns the number of frames.
  template <class F>
  std::size_t parse(const std::uint8_t* data, std::size_t n,
                    F&& on_frame) noexcept(noexcept(on_frame(std::declval<const Frame&>()))) {
    std::size_t frames = 0;
    std::size_t i = 0;
    while (i < n) {
      if (n_ == 0) {  // between frames: skip to the next STX without buffering
        std::size_t k = i;
        while (k < n && !is_stx(data[k])) ++k;
        stats_.bytes += k - i;
        stats_.discarded_bytes += k - i;
        i = k;
        if (i == n) break;
      }
      if (n_ + 1 < need_) {  // inside a frame whose length is known: copy up to its last byte
        std::size_t k = need_ - n_ - 1;
        if (k > n - i) k = n - i;
        std::memcpy(buf_.data() + n_, data + i, k);
        n_ += k;
        i += k;
        stats_.bytes += k;
        continue;
      }
      if (push(data[i++])) {
        do {
          ++frames;
          on_frame(static_cast<const Frame&>(frame_));
        } while (next());
      }
    }
    return frames;
  }

  /// The frame the last successful push()/next() completed.
  const Frame& frame() const noexcept { return frame_; }
  const ParserStats& stats() const noexcept { return stats_; }
  /// Bytes held for a candidate not yet judged.
  std::size_t buffered() const noexcept { return n_; }
  /// Forgets the buffered bytes (counted as discarded); keeps the statistics.
  void reset() noexcept { discard(n_); }
  /// Zeroes the statistics (bytes restarts at buffered(), so the accounting still holds).
  void reset_stats() noexcept {
    stats_ = ParserStats{};
    stats_.bytes = n_;
  }

 private:
  static bool is_stx(std::uint8_t b) noexcept { return b == stx_v2 || b == stx_v1; }

  void shift(std::size_t k) noexcept {
    if (k < n_) std::memmove(buf_.data(), buf_.data() + k, n_ - k);
    n_ -= k;
    need_ = 1;
  }
  void discard(std::size_t k) noexcept {
    stats_.discarded_bytes += k;
    shift(k);
  }

  static bool checksum_ok(const std::uint8_t* start, std::size_t covered, std::uint8_t crc_extra) noexcept {
    std::uint16_t crc = crc_accumulate(start + 1, covered - 1, crc_init);
    crc = crc_accumulate(crc_extra, crc);
    const std::uint16_t got =
        static_cast<std::uint16_t>(start[covered] | (static_cast<std::uint16_t>(start[covered + 1]) << 8));
    return crc == got;
  }

  // Judges the candidate at buf_[0]; returns true when it delivered a frame.
  bool process() noexcept {
    for (;;) {
      if (n_ == 0 || n_ < need_) return false;
      const std::uint8_t stx = buf_[0];
      if (stx == stx_v2) {
        if (n_ < header_length) {
          need_ = header_length;
          return false;
        }
        const std::uint8_t len = buf_[1];
        const std::uint8_t incompat = buf_[2];
        if ((incompat & static_cast<std::uint8_t>(~known_incompat_flags)) != 0) {
          ++stats_.bad_incompat;
          discard(1);
          continue;
        }
        const std::uint32_t id = static_cast<std::uint32_t>(buf_[7]) | (static_cast<std::uint32_t>(buf_[8]) << 8) |
                                 (static_cast<std::uint32_t>(buf_[9]) << 16);
        const MessageInfo* info = find_message(id);
        if (info == nullptr) {
          ++stats_.unknown_id;
          discard(1);
          continue;
        }
        const bool is_signed = (incompat & incompat_flag_signed) != 0;
        const std::size_t total = header_length + len + checksum_length + (is_signed ? signature_length : 0);
        if (n_ < total) {
          need_ = total;
          return false;
        }
        if (!checksum_ok(buf_.data(), header_length + len, info->crc_extra)) {
          ++stats_.bad_crc;
          discard(1);
          continue;
        }
        deliver(len, id, is_signed, len > info->max_length);
        stats_.frame_bytes += total;
        shift(total);
        return true;
      }
      if (stx == stx_v1) {
        if (n_ < v1_header_length) {
          need_ = v1_header_length;
          return false;
        }
        const std::uint8_t len = buf_[1];
        const MessageInfo* info = find_message(buf_[5]);
        if (info == nullptr) {
          ++stats_.v1_rejected;
          discard(1);
          continue;
        }
        const std::size_t total = v1_header_length + len + checksum_length;
        if (n_ < total) {
          need_ = total;
          return false;
        }
        if (!checksum_ok(buf_.data(), v1_header_length + len, info->crc_extra)) {
          ++stats_.v1_rejected;
          discard(1);
          continue;
        }
        ++stats_.v1_frames;
        stats_.v1_bytes += total;
        shift(total);
        continue;
      }
      std::size_t k = 1;  // garbage up to the next STX
      while (k < n_ && !is_stx(buf_[k])) ++k;
      discard(k);
    }
  }

  void deliver(std::uint8_t len, std::uint32_t id, bool is_signed, bool oversized) noexcept {
    frame_.len = len;
    frame_.incompat_flags = buf_[2];
    frame_.compat_flags = buf_[3];
    frame_.seq = buf_[4];
    frame_.sysid = buf_[5];
    frame_.compid = buf_[6];
    frame_.msgid = id;
    std::memcpy(frame_.payload.data(), buf_.data() + header_length, len);
    frame_.checksum = static_cast<std::uint16_t>(buf_[header_length + len] |
                                                 (static_cast<std::uint16_t>(buf_[header_length + len + 1]) << 8));
    if (is_signed) {
      std::memcpy(frame_.signature.data(), buf_.data() + header_length + len + checksum_length, signature_length);
      ++stats_.signed_frames;
    }
    if (oversized) ++stats_.oversized;
    ++stats_.frames;
  }

  std::array<std::uint8_t, max_frame_length> buf_{};
  std::size_t n_ = 0;
  std::size_t need_ = 1;  // process() has nothing to decide before n_ reaches need_
  Frame frame_{};
  ParserStats stats_{};
};

}  // namespace act::mavlink
