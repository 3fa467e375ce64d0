// act/onboard/mavlink_connection.hpp: a MAVLink 2 connection over a Link (link.hpp): one
// receive thread reads bytes, parses them (act::mavlink::Parser) and pushes every complete
// frame, with its steady-clock receive time, into a bounded queue; the consumer takes them with
// poll() without blocking; send() encodes and sends a message from any thread.
//
//   act::onboard::MavlinkConnectionParams p;
//   p.url = "udpin:0.0.0.0:14540";                  // PX4 SITL's offboard port
//   act::onboard::MavlinkConnection mav(p);
//   mav.send(act::mavlink::Heartbeat{...});          // SendStatus::no_peer until PX4 spoke
//   act::onboard::ReceivedFrame rx;
//   while (mav.poll(rx)) act::mavlink::visit(rx.frame, ...);
//
// The queue has a fixed capacity chosen at construction and never grows: when it is full the
// newest frame is dropped and counted (stats().queue_drops), so a slow consumer loses frames
// (visibly) instead of memory or latency. The queue is single-producer (the receive thread),
// single-consumer (whoever calls poll(); one thread at a time). Frames of ids the codec does
// not know are not delivered (act::mavlink::Parser rules; counted in stats().parser).
// When no byte arrives for params.stall_timeout with a candidate frame pending, the parser's
// abandon() is called so a false start byte cannot hold real frames back on a quiet link.
//
// The receive thread wakes at least every params.poll_interval, so close() (and the
// destructor) stop it within that time (20 ms by default). poll(), send(), stats() are
// noexcept and do not allocate.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "act/core/error.hpp"
#include "act/mavlink/mavlink.hpp"
#include "act/onboard/link.hpp"

namespace act::onboard {

/// Set-up of a MavlinkConnection.
struct MavlinkConnectionParams {
  /// Link URL (link.hpp): udpin:HOST:PORT, udpout:HOST:PORT, serial:DEVICE:BAUD. No default.
  std::string url;
  /// Our MAVLink system id (1..255); an onboard computer usually shares the vehicle's, 1.
  std::uint8_t sysid = 1;
  /// Our component id (1..255); default MAV_COMP_ID_ONBOARD_COMPUTER, 191.
  std::uint8_t compid = act::mavlink::mav_component::onboard_computer;
  /// Received frames held for the consumer, at most (1..65536). Default 256.
  std::size_t queue_capacity = 256;
  /// Longest wait of the receive thread between checks of close(), s (0.001..0.1). Default 0.02.
  double poll_interval = 0.02;
  /// Idle time after which a pending partial frame is abandoned, s (0.001..10). Default 0.1.
  double stall_timeout = 0.1;

  void validate() const {
    if (url.empty()) throw InvalidParameter("url", "empty (udpin:HOST:PORT, udpout:HOST:PORT or serial:DEVICE:BAUD)");
    if (sysid == 0) throw InvalidParameter("sysid", "must be 1..255");
    if (compid == 0) throw InvalidParameter("compid", "must be 1..255");
    if (queue_capacity < 1 || queue_capacity > 65536) throw InvalidParameter("queue_capacity", "must be 1..65536");
    if (!(poll_interval >= 0.001 && poll_interval <= 0.1))
      throw InvalidParameter("poll_interval", "must be 0.001..0.1 s");
    if (!(stall_timeout >= 0.001 && stall_timeout <= 10.0))
      throw InvalidParameter("stall_timeout", "must be 0.001..10 s");
  }
};

/// One received frame and when it arrived.
struct ReceivedFrame {
  act::mavlink::Frame frame;
  std::chrono::steady_clock::time_point received;  ///< when its last byte was read
  /// received as seconds on the steady clock (act's monotonic time base)
  double received_s() const noexcept { return std::chrono::duration<double>(received.time_since_epoch()).count(); }
};

/// What a send() did.
enum class SendStatus {
  sent,         ///< the whole frame was handed to the OS
  no_peer,      ///< udpin link that has not heard from anyone yet: nothing sent
  would_block,  ///< OS buffer full: nothing (or, on serial, only part) sent
  error,        ///< OS error, or the connection is closed
};
constexpr std::string_view to_string(SendStatus s) noexcept {
  switch (s) {
    case SendStatus::sent: return "sent";
    case SendStatus::no_peer: return "no_peer";
    case SendStatus::would_block: return "would_block";
    case SendStatus::error: return "error";
  }
  return "unknown";
}

/// A consistent snapshot of a connection's counters.
struct ConnectionStats {
  std::uint64_t frames_in = 0;       ///< frames the parser delivered (queued or dropped)
  std::uint64_t frames_out = 0;      ///< frames sent
  std::uint64_t queue_drops = 0;     ///< frames dropped because the queue was full
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint64_t send_no_peer = 0;    ///< sends refused for want of a peer (udpin)
  std::uint64_t send_failures = 0;   ///< sends that would block or failed
  std::uint64_t receive_errors = 0;  ///< OS errors while reading (the thread keeps trying)
  act::mavlink::ParserStats parser{};
  /// Receive time of the last frame; the epoch (time_since_epoch() == 0) before the first.
  std::chrono::steady_clock::time_point last_receive{};
};

class MavlinkConnection {
 public:
  /// Validates params, opens the link (throws like Link::open) and starts the receive thread.
  explicit MavlinkConnection(MavlinkConnectionParams params)
      : params_((params.validate(), std::move(params))),
        link_(Link::open(params_.url)),
        encoder_(params_.sysid, params_.compid),
        slots_(params_.queue_capacity + 1) {
    thread_ = std::thread([this] { run(); });
  }
  MavlinkConnection(const MavlinkConnection&) = delete;
  MavlinkConnection& operator=(const MavlinkConnection&) = delete;
  ~MavlinkConnection() { close(); }

  const MavlinkConnectionParams& params() const noexcept { return params_; }

  /// Takes the oldest queued frame; false when none is queued. Never blocks.
  bool poll(ReceivedFrame& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail];
    tail_.store(next(tail), std::memory_order_release);
    return true;
  }

  /// Frames waiting in the queue (at most params().queue_capacity).
  std::size_t queued() const noexcept {
    const std::size_t h = head_.load(std::memory_order_acquire), t = tail_.load(std::memory_order_acquire);
    return h >= t ? h - t : h + slots_.size() - t;
  }

  /// Encodes msg with this connection's sysid/compid and the next sequence number and sends it.
  /// Thread-safe. The sequence number advances only when the frame was sent.
  template <class M>
  SendStatus send(const M& msg) noexcept {
    std::lock_guard<std::mutex> lock(send_mutex_);
    std::array<std::uint8_t, act::mavlink::max_frame_length> buf;
    act::mavlink::Encoder probe = encoder_;
    const std::size_t n = probe.encode(msg, buf);
    const IoResult r = link_.send(buf.data(), n);
    std::lock_guard<std::mutex> s(stats_mutex_);
    if (r.status == IoStatus::ok && r.bytes == n) {
      encoder_ = probe;
      ++stats_.frames_out;
      stats_.bytes_out += n;
      return SendStatus::sent;
    }
    if (r.status == IoStatus::no_peer) {
      ++stats_.send_no_peer;
      return SendStatus::no_peer;
    }
    ++stats_.send_failures;
    if (r.status == IoStatus::ok && r.bytes > 0) encoder_ = probe;  // serial: part went out, the seq is used
    return r.status == IoStatus::error ? SendStatus::error : SendStatus::would_block;
  }

  ConnectionStats stats() const noexcept {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ConnectionStats s = stats_;
    return s;
  }

  /// The link (e.g. has_peer(), local_port()); its send/receive belong to this connection.
  const Link& link() const noexcept { return link_; }

  /// Stops the receive thread (within params().poll_interval) and closes the link. Idempotent.
  void close() noexcept {
    stop_.store(true, std::memory_order_relaxed);
    if (thread_.joinable()) thread_.join();
    std::lock_guard<std::mutex> lock(send_mutex_);
    link_.close();
  }

  bool is_open() const noexcept { return !stop_.load(std::memory_order_relaxed); }

 private:
  std::size_t next(std::size_t i) const noexcept { return i + 1 == slots_.size() ? 0 : i + 1; }

  void run() noexcept {
    std::array<std::uint8_t, 2048> buf;
    const int wait_ms = static_cast<int>(params_.poll_interval * 1000.0 + 0.5);
    const auto stall = std::chrono::duration<double>(params_.stall_timeout);
    auto last_byte = std::chrono::steady_clock::now();
    std::uint64_t frames = 0, drops = 0;
    std::chrono::steady_clock::time_point last_frame{};
    auto on_frame = [&](const act::mavlink::Frame& f) {
      ++frames;
      last_frame = std::chrono::steady_clock::now();
      const std::size_t head = head_.load(std::memory_order_relaxed);
      const std::size_t n = next(head);
      if (n == tail_.load(std::memory_order_acquire)) {
        ++drops;
        return;
      }
      slots_[head].frame = f;
      slots_[head].received = last_frame;
      head_.store(n, std::memory_order_release);
    };
    while (!stop_.load(std::memory_order_relaxed)) {
      const IoResult r = link_.receive(buf.data(), buf.size(), wait_ms);
      std::uint64_t receive_error = 0;
      const auto now = std::chrono::steady_clock::now();
      if (r.status == IoStatus::ok && r.bytes > 0) {
        last_byte = now;
        parser_.parse(buf.data(), r.bytes, on_frame);
      } else if (r.status == IoStatus::error) {
        receive_error = 1;
        std::this_thread::sleep_for(std::chrono::duration<double>(params_.poll_interval));
      } else if (parser_.buffered() > 0 && now - last_byte >= stall) {
        while (parser_.buffered() > 0)
          if (parser_.abandon()) {
            on_frame(parser_.frame());
            while (parser_.next()) on_frame(parser_.frame());
          }
      }
      std::lock_guard<std::mutex> lock(stats_mutex_);
      stats_.frames_in = frames;
      stats_.queue_drops = drops;
      stats_.bytes_in += r.status == IoStatus::ok ? r.bytes : 0;
      stats_.receive_errors += receive_error;
      stats_.parser = parser_.stats();
      if (frames > 0) stats_.last_receive = last_frame;
    }
  }

  MavlinkConnectionParams params_;
  Link link_;
  act::mavlink::Encoder encoder_;
  act::mavlink::Parser parser_;  // receive thread only
  std::vector<ReceivedFrame> slots_;  // ring: capacity + 1 slots, allocated once
  std::atomic<std::size_t> head_{0};  // written by the receive thread
  std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::atomic<bool> stop_{false};
  std::mutex send_mutex_;
  mutable std::mutex stats_mutex_;
  ConnectionStats stats_{};
  std::thread thread_;
};

}  // namespace act::onboard
