// act/onboard/command_queue.hpp: COMMAND_LONG with acknowledgement, timeout and bounded
// retries (the MAVLink command protocol, mavlink.io/en/services/command.html).
//
// One command is in flight at a time (an autopilot answers each with COMMAND_ACK carrying the
// command id; two in flight with the same id could not be told apart). Each is sent, and sent
// again with `confirmation` incremented when no ACK arrives within `timeout`, at most
// `attempts` times. TEMPORARILY_REJECTED (e.g. PX4 refusing OFFBOARD before setpoints flow)
// is retried after `retry_delay`, at most `temporary_retries` times. IN_PROGRESS extends the
// wait up to `in_progress_timeout`. Every command ends as exactly one CommandResult, which
// the owner drains with pop_result(). Fixed capacity, noexcept, no allocation.
#pragma once

#include <act/core/error.hpp>
#include <act/mavlink/enums.hpp>
#include <act/mavlink/messages.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace act::onboard {

struct CommandQueueParams {
  double timeout_s = 0.5;              ///< s without ACK before re-sending (MAVSDK's default)
  int attempts = 5;                    ///< sends before giving up (timed_out)
  double retry_delay_s = 0.5;          ///< s before re-sending after TEMPORARILY_REJECTED
  int temporary_retries = 10;          ///< TEMPORARILY_REJECTED answers before giving up
  double in_progress_timeout_s = 10;   ///< s an IN_PROGRESS command may take
  void validate() const {
    if (!(timeout_s > 0) || !std::isfinite(timeout_s)) throw InvalidParameter("timeout_s", "must be finite and > 0");
    if (attempts < 1 || attempts > 100) throw InvalidParameter("attempts", "must be in [1, 100]");
    if (!(retry_delay_s >= 0) || !std::isfinite(retry_delay_s))
      throw InvalidParameter("retry_delay_s", "must be finite and >= 0");
    if (temporary_retries < 0 || temporary_retries > 1000)
      throw InvalidParameter("temporary_retries", "must be in [0, 1000]");
    if (!(in_progress_timeout_s > 0) || !std::isfinite(in_progress_timeout_s))
      throw InvalidParameter("in_progress_timeout_s", "must be finite and > 0");
  }
};

enum class CommandOutcome : std::uint8_t {
  accepted,    ///< MAV_RESULT_ACCEPTED
  refused,     ///< DENIED, UNSUPPORTED, FAILED, CANCELLED, ... (`result` says which)
  busy,        ///< TEMPORARILY_REJECTED more than temporary_retries times
  timed_out,   ///< no ACK after `attempts` sends (or IN_PROGRESS too long)
  cancelled,   ///< dropped by clear() before it completed
};

constexpr std::string_view to_string(CommandOutcome o) noexcept {
  switch (o) {
    case CommandOutcome::accepted: return "accepted";
    case CommandOutcome::refused: return "refused";
    case CommandOutcome::busy: return "busy";
    case CommandOutcome::timed_out: return "timed_out";
    case CommandOutcome::cancelled: return "cancelled";
  }
  return "unknown";
}

struct CommandResult {
  std::uint16_t command = 0;  ///< MAV_CMD
  CommandOutcome outcome = CommandOutcome::timed_out;
  mavlink::MavResult result = mavlink::MavResult::failed;  ///< the last ACK's result (when one came)
  int sends = 0;              ///< transmissions
  double finished = 0;        ///< s, when it ended
  std::uint32_t tag = 0;      ///< the owner's label (what the command was for)
};

class CommandQueue {
 public:
  static constexpr std::size_t capacity = 16;

  explicit CommandQueue(const CommandQueueParams& p = {}) : p_((p.validate(), p)) {}
  const CommandQueueParams& params() const noexcept { return p_; }

  /// Queues a command (sent by due()); false when the queue is full.
  bool push(const mavlink::CommandLong& c, std::uint32_t tag = 0) noexcept {
    if (size_ == capacity) return false;
    Slot& s = slots_[(head_ + size_) % capacity];
    s = Slot{};
    s.cmd = c;
    s.cmd.confirmation = 0;
    s.tag = tag;
    ++size_;
    return true;
  }

  /// Cancels every queued and in-flight command (each ends as `cancelled`).
  void clear(double now) noexcept {
    while (size_ > 0) finish(CommandOutcome::cancelled, mavlink::MavResult::cancelled, now);
  }

  /// The command to send now, if any (the head, first send or a retry); false when nothing is due.
  /// Ends the head as timed_out when its attempts are spent.
  bool due(double now, mavlink::CommandLong& out) noexcept {
    while (size_ > 0) {
      Slot& s = head();
      if ((s.sends == 0 && !s.delayed) || now >= s.next_send) {
        if (s.sends > 0 && !s.in_progress && s.waiting_ack && s.sends >= p_.attempts) {
          finish(CommandOutcome::timed_out, s.last_result, now);
          continue;
        }
        if (s.in_progress && now - s.first_sent > p_.in_progress_timeout_s) {
          finish(CommandOutcome::timed_out, mavlink::MavResult::in_progress, now);
          continue;
        }
        if (s.in_progress) return false;  // waiting for the final ACK
        if (s.sends == 0 && !s.delayed) s.first_sent = now;
        s.delayed = false;
        s.cmd.confirmation = static_cast<std::uint8_t>(s.sends > 255 ? 255 : s.sends);
        ++s.sends;
        s.waiting_ack = true;
        s.next_send = now + p_.timeout_s;
        out = s.cmd;
        return true;
      }
      return false;
    }
    return false;
  }

  /// An ACK from the autopilot; true when it answered the command in flight.
  bool on_ack(const mavlink::CommandAck& a, double now) noexcept {
    if (size_ == 0) return false;
    Slot& s = head();
    if (a.command != s.cmd.command || s.sends == 0) return false;
    const auto r = static_cast<mavlink::MavResult>(a.result);
    s.last_result = r;
    switch (r) {
      case mavlink::MavResult::accepted: finish(CommandOutcome::accepted, r, now); break;
      case mavlink::MavResult::temporarily_rejected:
        if (++s.temporary >= p_.temporary_retries + 1) {
          finish(CommandOutcome::busy, r, now);
        } else {
          s.waiting_ack = false;
          s.sends = 0;  // a fresh series of attempts after the delay
          s.next_send = now + p_.retry_delay_s;
          s.delayed = true;
        }
        break;
      case mavlink::MavResult::in_progress:
        s.in_progress = true;
        break;
      default: finish(CommandOutcome::refused, r, now); break;
    }
    return true;
  }

  /// The next finished command, oldest first; false when none.
  bool pop_result(CommandResult& out) noexcept {
    if (results_n_ == 0) return false;
    out = results_[results_head_];
    results_head_ = (results_head_ + 1) % capacity;
    --results_n_;
    return true;
  }

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  /// The command at the head (in flight or next), when !empty().
  std::uint16_t head_command() const noexcept { return size_ ? slots_[head_].cmd.command : 0; }

 private:
  struct Slot {
    mavlink::CommandLong cmd{};
    std::uint32_t tag = 0;
    int sends = 0;
    int temporary = 0;
    bool waiting_ack = false;
    bool in_progress = false;
    bool delayed = false;
    double first_sent = 0;
    double next_send = 0;
    mavlink::MavResult last_result = mavlink::MavResult::failed;
  };

  Slot& head() noexcept { return slots_[head_]; }

  void finish(CommandOutcome o, mavlink::MavResult r, double now) noexcept {
    const Slot& s = slots_[head_];
    CommandResult res;
    res.command = s.cmd.command;
    res.outcome = o;
    res.result = r;
    res.sends = s.sends + s.temporary;
    res.finished = now;
    res.tag = s.tag;
    if (results_n_ == capacity) {  // the owner did not drain: the oldest result is dropped
      results_head_ = (results_head_ + 1) % capacity;
      --results_n_;
    }
    results_[(results_head_ + results_n_) % capacity] = res;
    ++results_n_;
    head_ = (head_ + 1) % capacity;
    --size_;
  }

  CommandQueueParams p_;
  std::array<Slot, capacity> slots_{};
  std::size_t head_ = 0, size_ = 0;
  std::array<CommandResult, capacity> results_{};
  std::size_t results_head_ = 0, results_n_ = 0;
};

}  // namespace act::onboard
