// tests/onboard/test_mavlink_connection.cpp: act::onboard::MavlinkConnection over UDP loopback
// (frames both ways, the udpin side replying to its sender), over a pseudo-terminal (serial
// with the real termios set-up, a stalled false start abandoned), a slow consumer (the bounded
// queue drops and counts, never grows), concurrent senders (one sequence), no allocation in
// send/poll, parameter errors, and shutdown within the documented time.
#include <pty.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "act/onboard/mavlink_connection.hpp"
#include "alloc_counter.hpp"
#include "check.hpp"

using namespace act::onboard;
namespace mav = act::mavlink;
using Clock = std::chrono::steady_clock;

namespace {

MavlinkConnectionParams params_for(const std::string& url, std::uint8_t sysid, std::uint8_t compid,
                                   std::size_t capacity = 256) {
  MavlinkConnectionParams p;
  p.url = url;
  p.sysid = sysid;
  p.compid = compid;
  p.queue_capacity = capacity;
  return p;
}

// Polls until n frames arrived or 3 s passed.
std::vector<ReceivedFrame> collect(MavlinkConnection& c, std::size_t n) {
  std::vector<ReceivedFrame> out;
  const auto until = Clock::now() + std::chrono::seconds(3);
  ReceivedFrame rx;
  while (out.size() < n && Clock::now() < until) {
    if (c.poll(rx))
      out.push_back(rx);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return out;
}

// Waits until the connection's frames_in stops changing (nothing more in flight).
void settle(const MavlinkConnection& c) {
  std::uint64_t last = ~0ull;
  for (int i = 0; i < 300; ++i) {
    const std::uint64_t now = c.stats().frames_in;
    if (now == last) return;
    last = now;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
}

}  // namespace

int main() {
  // ---- parameters
  {
    MavlinkConnectionParams p;
    ACT_CHECK_THROWS(p.validate(), act::InvalidParameter, "url: empty");
    p.url = "udpin:127.0.0.1:0";
    p.validate();
    p.queue_capacity = 0;
    ACT_CHECK_THROWS(p.validate(), act::InvalidParameter, "queue_capacity");
    p.queue_capacity = 8;
    p.sysid = 0;
    ACT_CHECK_THROWS(p.validate(), act::InvalidParameter, "sysid");
    p.sysid = 1;
    p.poll_interval = 0.5;
    ACT_CHECK_THROWS(p.validate(), act::InvalidParameter, "poll_interval");
    p.poll_interval = 0.02;
    p.stall_timeout = 0;
    ACT_CHECK_THROWS(p.validate(), act::InvalidParameter, "stall_timeout");
    ACT_CHECK_THROWS(MavlinkConnection(params_for("udpin:0.0.0.0:99999", 1, 1)), act::InvalidParameter, "port");
    ACT_CHECK_THROWS(MavlinkConnection(params_for("serial:/dev/act_no_such_tty:57600", 1, 1)), std::system_error,
                     "No such file or directory");
  }

  // ---- UDP loopback, both ways; udpin replies to the sender
  {
    MavlinkConnection vehicle(params_for("udpin:127.0.0.1:0", 1, mav::mav_component::autopilot1));
    ACT_CHECK(vehicle.params().queue_capacity == 256);
    ACT_CHECK(vehicle.send(mav::Heartbeat{}) == SendStatus::no_peer);
    ACT_CHECK(vehicle.stats().send_no_peer == 1);
    const std::string url = "udpout:127.0.0.1:" + std::to_string(vehicle.link().local_port());
    MavlinkConnection onboard(params_for(url, 1, mav::mav_component::onboard_computer));

    const auto t0 = Clock::now();
    mav::Heartbeat hb;
    hb.type = mav::raw(mav::MavType::onboard_controller);
    hb.autopilot = mav::raw(mav::MavAutopilot::invalid);
    for (std::uint32_t i = 0; i < 50; ++i) {
      hb.custom_mode = i;
      ACT_CHECK(onboard.send(hb) == SendStatus::sent);
    }
    const auto got = collect(vehicle, 50);
    ACT_CHECK(got.size() == 50);
    for (std::size_t i = 0; i < got.size(); ++i) {
      mav::Heartbeat back;
      ACT_CHECK(mav::decode(got[i].frame, back) && back.custom_mode == i && back.type == hb.type);
      ACT_CHECK(got[i].frame.seq == static_cast<std::uint8_t>(i) && got[i].frame.sysid == 1 &&
                got[i].frame.compid == mav::mav_component::onboard_computer);
      ACT_CHECK(got[i].received >= t0 && got[i].received <= Clock::now());
      if (i > 0) ACT_CHECK(got[i].received >= got[i - 1].received);
    }
    ACT_CHECK(vehicle.link().has_peer());

    mav::CommandAck ack;
    ack.command = mav::raw(mav::MavCmd::component_arm_disarm);
    ack.result = mav::raw(mav::MavResult::accepted);
    for (int i = 0; i < 20; ++i) ACT_CHECK(vehicle.send(ack) == SendStatus::sent);
    const auto acks = collect(onboard, 20);
    ACT_CHECK(acks.size() == 20);
    for (const auto& a : acks) {
      mav::CommandAck back;
      ACT_CHECK(mav::decode(a.frame, back) && back.command == 400 && a.frame.compid == 1);
    }
    settle(vehicle);  // the receive thread updates the counters just after queueing a batch
    settle(onboard);
    const ConnectionStats vs = vehicle.stats(), os = onboard.stats();
    ACT_CHECK(os.frames_out == 50 && vs.frames_in == 50 && vs.frames_out == 20 && os.frames_in == 20);
    ACT_CHECK(vs.parser.frames == 50 && vs.parser.bad_crc == 0 && vs.queue_drops == 0);
    ACT_CHECK(vs.bytes_in == vs.parser.bytes && vs.bytes_in == os.bytes_out);
    ACT_CHECK(vs.last_receive >= got.back().received);

    // no allocation in send() and poll()
    const long before = act::test::allocations();
    ReceivedFrame rx;
    for (int i = 0; i < 100; ++i) {
      onboard.send(hb);
      vehicle.poll(rx);
    }
    const long allocated = act::test::allocations() - before;
    if (allocated != 0) std::printf("send/poll allocated %ld times\n", allocated);
    ACT_CHECK(allocated == 0);

    // shutdown within the documented time (poll_interval, 20 ms; generous bound for loaded CI)
    const auto c0 = Clock::now();
    vehicle.close();
    const double close_s = std::chrono::duration<double>(Clock::now() - c0).count();
    std::printf("close() took %.1f ms\n", close_s * 1e3);
    ACT_CHECK(close_s < 0.25);
    ACT_CHECK(!vehicle.is_open());
    ACT_CHECK(vehicle.send(hb) == SendStatus::error);
    vehicle.close();  // idempotent
  }

  // ---- a slow consumer: the queue holds its capacity, drops (and counts) the rest
  {
    constexpr std::size_t capacity = 16;
    MavlinkConnection vehicle(params_for("udpin:127.0.0.1:0", 1, 1, capacity));
    MavlinkConnection onboard(params_for("udpout:127.0.0.1:" + std::to_string(vehicle.link().local_port()), 1, 191));
    mav::LocalPositionNed pos;
    for (std::uint32_t i = 0; i < 400; ++i) {
      pos.time_boot_ms = i;
      onboard.send(pos);
      if (i % 8 == 7) std::this_thread::sleep_for(std::chrono::microseconds(500));  // let the OS keep up
      ACT_CHECK(vehicle.queued() <= capacity);
    }
    settle(vehicle);
    const ConnectionStats s = vehicle.stats();
    std::printf("slow consumer: %llu frames in, %zu queued, %llu dropped\n",
                static_cast<unsigned long long>(s.frames_in), vehicle.queued(),
                static_cast<unsigned long long>(s.queue_drops));
    ACT_CHECK(vehicle.queued() == capacity);
    ACT_CHECK(s.queue_drops > 0);
    ACT_CHECK(s.frames_in == capacity + s.queue_drops);
    ReceivedFrame rx;
    std::uint32_t polled = 0, last = 0;
    bool in_order = true;
    while (vehicle.poll(rx)) {  // the oldest frames were kept, in order (UDP may have lost some)
      mav::LocalPositionNed back;
      ACT_CHECK(mav::decode(rx.frame, back));
      in_order = in_order && (polled == 0 || back.time_boot_ms > last);
      last = back.time_boot_ms;
      ++polled;
    }
    ACT_CHECK(in_order && last < 100);
    ACT_CHECK(polled == capacity);
    // room again: new frames are queued
    onboard.send(pos);
    ACT_CHECK(collect(vehicle, 1).size() == 1);
  }

  // ---- concurrent senders share one sequence
  {
    MavlinkConnection vehicle(params_for("udpin:127.0.0.1:0", 1, 1, 1024));
    MavlinkConnection onboard(params_for("udpout:127.0.0.1:" + std::to_string(vehicle.link().local_port()), 1, 191));
    std::atomic<int> sent{0};
    std::vector<std::thread> senders;
    for (int t = 0; t < 4; ++t)
      senders.emplace_back([&] {
        mav::Attitude att;
        for (int i = 0; i < 100; ++i) {
          while (onboard.send(att) != SendStatus::sent) std::this_thread::yield();
          ++sent;
          if (i % 10 == 9) std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
      });
    for (auto& s : senders) s.join();
    const auto got = collect(vehicle, 400);
    settle(vehicle);
    // UDP may drop datagrams under load; what arrives must be intact frames whose sequence
    // numbers advance by one per frame sent: each step is 1 + the frames lost in between
    ACT_CHECK(sent.load() == 400 && onboard.stats().frames_out == 400);
    ACT_CHECK(got.size() >= 200);
    std::size_t steps = 0;
    bool increasing = true;
    for (std::size_t i = 1; i < got.size(); ++i) {
      const std::size_t d = static_cast<std::uint8_t>(got[i].frame.seq - got[i - 1].frame.seq);
      increasing = increasing && d >= 1;
      steps += d;
    }
    ACT_CHECK(increasing);
    ACT_CHECK(got.empty() || steps <= 399);
    const ConnectionStats vs = vehicle.stats();
    ACT_CHECK(vs.parser.bad_crc == 0 && vs.parser.discarded_bytes == 0);
    if (got.size() == 400) ACT_CHECK(steps == 399);
  }

  // ---- serial through a pseudo-terminal; a stalled false start is abandoned
  {
    int master = -1, slave = -1;
    char name[128] = {};
    ACT_CHECK(::openpty(&master, &slave, name, nullptr, nullptr) == 0);
    if (master >= 0) {
      MavlinkConnectionParams p = params_for(std::string("serial:") + name + ":921600", 1, 191);
      p.stall_timeout = 0.05;
      MavlinkConnection fc(p);
      // the autopilot side writes frames into the master
      mav::Encoder autopilot(1, 1);
      std::vector<std::uint8_t> bytes;
      std::array<std::uint8_t, mav::max_frame_length> buf{};
      for (int i = 0; i < 10; ++i) {
        mav::Attitude att;
        att.time_boot_ms = static_cast<std::uint32_t>(i);
        const std::size_t n = autopilot.encode(att, buf);
        bytes.insert(bytes.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
      }
      ACT_CHECK(::write(master, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()));
      const auto got = collect(fc, 10);
      ACT_CHECK(got.size() == 10);
      for (std::size_t i = 0; i < got.size(); ++i) {
        mav::Attitude back;
        ACT_CHECK(mav::decode(got[i].frame, back) && back.time_boot_ms == i);
      }
      // a false STX claiming 200 bytes, then one real heartbeat, then silence: without
      // abandon() the heartbeat would wait for 200 more bytes
      const std::uint8_t fake[] = {0xFD, 200, 0, 0, 1, 1, 1, 30, 0, 0};
      const std::size_t n = autopilot.encode(mav::Heartbeat{}, buf);
      ACT_CHECK(::write(master, fake, sizeof fake) == static_cast<ssize_t>(sizeof fake));
      ACT_CHECK(::write(master, buf.data(), n) == static_cast<ssize_t>(n));
      const auto hb = collect(fc, 1);
      ACT_CHECK(hb.size() == 1 && hb[0].frame.msgid == mav::Heartbeat::msg_id);
      settle(fc);
      ACT_CHECK(fc.stats().parser.abandoned >= 1);
      // and the other way: the connection writes, the autopilot side parses
      ACT_CHECK(fc.send(mav::Heartbeat{}) == SendStatus::sent);
      mav::Parser ap;
      std::size_t frames = 0;
      std::uint8_t in[256];
      for (int i = 0; i < 200 && frames == 0; ++i) {
        const ssize_t r = ::read(master, in, sizeof in);
        if (r > 0) frames += ap.parse(in, static_cast<std::size_t>(r), [](const mav::Frame&) {});
        else std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      ACT_CHECK(frames == 1);
      fc.close();
      ::close(master);
      ::close(slave);
    }
  }
  return act::test::finish();
}
