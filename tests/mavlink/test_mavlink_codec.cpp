// tests/mavlink/test_mavlink_codec.cpp: the codec's rules, one check each: the checksum, the
// compile-time message facts, truncation and zero-extension, the encoder's capacity and
// sequence, and every parser rule of parser.hpp (resync by rescan, unknown ids, unknown
// incompat flags, signed, v1, oversized len) with its counter; the constants and modes.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "act/mavlink/mavlink.hpp"
#include "check.hpp"
#include "mavlink_test_util.hpp"

using namespace act::mavlink;

namespace {

template <class M>
std::vector<std::uint8_t> frame_bytes(const M& msg, FrameHeader h = {7, 1, 1}) {
  std::array<std::uint8_t, max_frame_length> buf{};
  const std::size_t n = encode(msg, h, buf.data(), buf.size());
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

std::vector<Frame> parse_all(Parser& p, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> out;
  p.parse(bytes.data(), bytes.size(), [&](const Frame& f) { out.push_back(f); });
  return out;
}

void append(std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) { a.insert(a.end(), b.begin(), b.end()); }

// Recomputes the v2 checksum of a frame whose bytes a test changed on purpose.
void fix_crc(std::vector<std::uint8_t>& f, std::uint8_t crc_extra) {
  const std::size_t len = f[1];
  std::uint16_t crc = crc_accumulate(f.data() + 1, header_length - 1 + len, crc_init);
  crc = crc_accumulate(crc_extra, crc);
  f[header_length + len] = static_cast<std::uint8_t>(crc & 0xFF);
  f[header_length + len + 1] = static_cast<std::uint8_t>(crc >> 8);
}

bool stats_add_up(const Parser& p) {
  const ParserStats& s = p.stats();
  return s.bytes == s.frame_bytes + s.v1_bytes + s.discarded_bytes + p.buffered();
}

}  // namespace

int main() {
  // --- checksum: the CRC-16/MCRF4XX check value, and the table equals the bitwise form
  {
    static constexpr std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    ACT_CHECK(crc_calculate(check, sizeof check) == 0x6F91);
    std::uint16_t bitwise = crc_init;
    std::uint8_t data[256];
    for (int i = 0; i < 256; ++i) data[i] = static_cast<std::uint8_t>(i * 37 + 11);
    for (std::uint8_t b : data) bitwise = crc_accumulate(b, bitwise);
    ACT_CHECK(crc_accumulate(data, sizeof data, crc_init) == bitwise);
    std::uint8_t longer[300];
    for (int i = 0; i < 300; ++i) longer[i] = static_cast<std::uint8_t>(i * 91 + 7);
    bool all_lengths = true;
    for (std::size_t n = 0; n <= sizeof longer; ++n) {
      std::uint16_t a = 0x1234, b = 0x1234;
      for (std::size_t i = 0; i < n; ++i) a = crc_accumulate(longer[i], a);
      b = crc_accumulate(longer, n, b);
      all_lengths = all_lengths && a == b;
    }
    ACT_CHECK(all_lengths);
    static_assert(crc_calculate(check, sizeof check) == 0x6F91, "constexpr CRC");
  }

  // --- compile-time message facts are reachable at run time too
  {
    ACT_CHECK(KnownMessages::size == 18);
    ACT_CHECK(message_table().size() == 18);
    for (std::size_t i = 1; i < message_table().size(); ++i)
      ACT_CHECK(message_table()[i - 1].msg_id < message_table()[i].msg_id);
    ACT_CHECK(find_message(0) != nullptr && find_message(0)->name == "HEARTBEAT");
    ACT_CHECK(find_message(287) != nullptr && find_message(287)->crc_extra == 1);
    ACT_CHECK(find_message(2) == nullptr);
    ACT_CHECK(find_message(0xFFFFFF) == nullptr);
    ACT_CHECK(compute_crc_extra<CommandAck>() == 143);
    ACT_CHECK(base_payload_length<CommandAck>() == 3 && full_payload_length<CommandAck>() == 10);
    ACT_CHECK(compute_crc_extra<Timesync>() == 34);
  }

  // --- a known frame: HEARTBEAT of a GCS-like onboard computer, checked by hand against the
  // spec's layout (and byte for byte against node-mavlink in test_mavlink_node)
  {
    Heartbeat hb;
    hb.type = raw(MavType::onboard_controller);
    hb.autopilot = raw(MavAutopilot::invalid);
    hb.custom_mode = 0x01020304;
    const auto f = frame_bytes(hb, {5, 255, mav_component::onboard_computer});
    ACT_CHECK(f.size() == 12 + 9);
    const std::uint8_t head[] = {0xFD, 9, 0, 0, 5, 255, 191, 0, 0, 0, 0x04, 0x03, 0x02, 0x01, 18, 8, 0, 0, 3};
    ACT_CHECK(std::memcmp(f.data(), head, sizeof head) == 0);
    std::uint16_t crc = crc_calculate(f.data() + 1, 9 + 9);
    crc = crc_accumulate(Heartbeat::crc_extra, crc);
    ACT_CHECK(f[19] == (crc & 0xFF) && f[20] == (crc >> 8));
  }

  // --- truncation: trailing zeros go, at least one byte stays; zero-extension on receive
  {
    CommandAck ack;  // all zero
    auto f = frame_bytes(ack);
    ACT_CHECK(f[1] == 1);
    ack.command = 5;
    f = frame_bytes(ack);
    ACT_CHECK(f[1] == 1);
    ack.command = 400;  // 0x0190: bytes 90 01
    f = frame_bytes(ack);
    ACT_CHECK(f[1] == 2);
    ack.target_component = 1;
    f = frame_bytes(ack);
    ACT_CHECK(f[1] == 10);
    ack = CommandAck{};
    ack.command = 0x0300;
    ack.result = 0;
    ack.progress = 0;
    f = frame_bytes(ack);
    Parser p;
    const auto frames = parse_all(p, f);
    ACT_CHECK(frames.size() == 1);
    CommandAck back;
    back.progress = 99;
    back.target_system = 99;
    ACT_CHECK(frames.size() == 1 && decode(frames[0], back));
    ACT_CHECK(back.command == 0x0300 && back.progress == 0 && back.target_system == 0 && back.result_param2 == 0);
    Heartbeat wrong;
    ACT_CHECK(frames.size() == 1 && !decode(frames[0], wrong));  // id mismatch
  }

  // --- encoder: capacity, sequence numbers, re-serialisation of a parsed frame
  {
    Encoder enc(42, mav_component::onboard_computer, 254);
    Attitude att;
    att.roll = 0.5f;
    std::uint8_t small[19];  // the frame is 10 + 8 + 2 = 20 bytes
    ACT_CHECK(enc.encode(att, small, sizeof small) == 0);
    ACT_CHECK(enc.seq() == 254);  // no frame, no sequence step
    std::array<std::uint8_t, max_frame_length> buf{};
    const std::size_t n1 = enc.encode(att, buf);
    ACT_CHECK(n1 > 0 && buf[4] == 254 && buf[5] == 42 && buf[6] == 191);
    std::vector<std::uint8_t> bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n1));
    const std::size_t n2 = enc.encode(att, buf);
    ACT_CHECK(n2 == n1 && buf[4] == 255);
    const std::size_t n3 = enc.encode(att, buf);
    ACT_CHECK(n3 == n1 && buf[4] == 0);  // wraps
    ACT_CHECK(encode(att, FrameHeader{}, nullptr, 280) == 0);
    Parser p;
    const auto frames = parse_all(p, bytes);
    ACT_CHECK(frames.size() == 1);
    if (frames.size() == 1) {
      std::array<std::uint8_t, max_frame_length> again{};
      const std::size_t m = serialize(frames[0], again.data(), again.size());
      ACT_CHECK(m == bytes.size() && std::memcmp(again.data(), bytes.data(), m) == 0);
      ACT_CHECK(serialize(frames[0], again.data(), m - 1) == 0);
      ACT_CHECK(frames[0].wire_length() == bytes.size());
    }
  }

  // --- parser: garbage, a fake STX whose false frame swallows a real one, then the rescan
  {
    LocalPositionNed pos;
    pos.x = 1.0f;
    pos.time_boot_ms = 1234;
    const auto real = frame_bytes(pos);
    // fake v2 header of a known id (ATTITUDE, 30) claiming 200 payload bytes: the real frame
    // lies inside what the fake one would cover; its checksum fails and the rescan finds it
    std::vector<std::uint8_t> s = {0x00, 0x13, 0xFD, 200, 0, 0, 1, 1, 1, 30, 0, 0};
    append(s, real);
    for (int i = 0; i < 200; ++i) s.push_back(static_cast<std::uint8_t>(i));
    append(s, real);
    Parser p;
    const auto frames = parse_all(p, s);
    ACT_CHECK(frames.size() == 2);
    LocalPositionNed back;
    ACT_CHECK(frames.size() == 2 && decode(frames[0], back) && back.x == 1.0f && back.time_boot_ms == 1234);
    ACT_CHECK(p.stats().bad_crc == 1);
    ACT_CHECK(p.stats().frames == 2);
    ACT_CHECK(stats_add_up(p));
    ACT_CHECK(p.buffered() == 0);
  }

  // --- parser: several frames uncovered by one rejection come out through next()
  {
    std::vector<std::uint8_t> s = {0xFD, 250, 0, 0, 1, 1, 1, 30, 0, 0};  // fake, 250 bytes
    Heartbeat hb;
    int count = 0;
    while (s.size() < 300) {
      hb.custom_mode = static_cast<std::uint32_t>(count++);
      append(s, frame_bytes(hb));
    }
    Parser p;
    std::size_t got = 0;
    for (std::uint8_t b : s)
      if (p.push(b)) {
        ++got;
        while (p.next()) ++got;
      }
    ACT_CHECK(got == static_cast<std::size_t>(count));
    ACT_CHECK(p.stats().frames == static_cast<std::uint64_t>(count));
    ACT_CHECK(stats_add_up(p));
  }

  // --- parser: unknown id (rejected at its header, rescanned), unknown incompat flags
  {
    std::vector<std::uint8_t> unknown = {0xFD, 3, 0, 0, 1, 1, 1, 0x39, 0x30, 0, 1, 2, 3, 0xAA, 0xBB};  // id 12345
    Heartbeat hb;
    hb.custom_mode = 77;
    auto bad_flags = frame_bytes(hb);
    bad_flags[2] = 0x02;  // an incompat bit nobody knows
    fix_crc(bad_flags, Heartbeat::crc_extra);
    std::vector<std::uint8_t> s = unknown;
    append(s, bad_flags);
    append(s, frame_bytes(hb));
    Parser p;
    const auto frames = parse_all(p, s);
    ACT_CHECK(frames.size() == 1);
    ACT_CHECK(p.stats().unknown_id == 1);
    ACT_CHECK(p.stats().bad_incompat == 1);
    ACT_CHECK(stats_add_up(p));
  }

  // --- parser: a signed frame is delivered with its signature (not verified), counted
  {
    Attitude att;
    att.yaw = -1.0f;
    auto f = frame_bytes(att);
    f[2] = incompat_flag_signed;
    fix_crc(f, Attitude::crc_extra);
    for (std::uint8_t i = 0; i < signature_length; ++i) f.push_back(static_cast<std::uint8_t>(0xF0 + i));
    std::vector<std::uint8_t> s = f;
    append(s, frame_bytes(att));
    Parser p;
    const auto frames = parse_all(p, s);
    ACT_CHECK(frames.size() == 2);
    ACT_CHECK(frames.size() == 2 && frames[0].is_signed() && frames[0].signature[12] == 0xFC && !frames[1].is_signed());
    ACT_CHECK(frames.size() == 2 && frames[0].wire_length() == f.size());
    ACT_CHECK(p.stats().signed_frames == 1);
    Attitude back;
    ACT_CHECK(frames.size() == 2 && decode(frames[0], back) && back.yaw == -1.0f);
    ACT_CHECK(stats_add_up(p));
  }

  // --- parser: v1 frames skipped whole (a 0xFD inside one does not start a v2 frame)
  {
    // v1 HEARTBEAT: FE len seq sys comp id payload(9) crc
    std::vector<std::uint8_t> v1 = {0xFE, 9, 0, 1, 1, 0, 0xFD, 0xFD, 0xFD, 0xFD, 2, 3, 0x51, 4, 3};
    std::uint16_t crc = crc_calculate(v1.data() + 1, 5 + 9);
    crc = crc_accumulate(Heartbeat::crc_extra, crc);
    v1.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    v1.push_back(static_cast<std::uint8_t>(crc >> 8));
    std::vector<std::uint8_t> bad_v1 = v1;
    bad_v1[8] ^= 1;
    std::vector<std::uint8_t> unknown_v1 = {0xFE, 2, 0, 1, 1, 200, 5, 6, 7, 8};
    Heartbeat hb;
    std::vector<std::uint8_t> s = v1;
    append(s, frame_bytes(hb));
    append(s, bad_v1);
    append(s, unknown_v1);
    append(s, frame_bytes(hb));
    append(s, v1);
    Parser p;
    const auto frames = parse_all(p, s);
    ACT_CHECK(frames.size() == 2);
    ACT_CHECK(p.stats().v1_frames == 2);
    ACT_CHECK(p.stats().v1_bytes == 2 * v1.size());
    ACT_CHECK(p.stats().v1_rejected == 2);
    ACT_CHECK(stats_add_up(p));
  }

  // --- parser: len longer than the message's maximum (a newer definition): accepted, counted
  {
    Timesync ts;
    ts.tc1 = -5;
    ts.ts1 = 6;
    ts.target_system = 3;
    ts.target_component = 4;
    std::vector<std::uint8_t> f = frame_bytes(ts);
    ACT_CHECK(f[1] == 18);
    f.resize(header_length + 18);
    f.push_back(0x11);  // a 19th payload byte
    f.push_back(0x22);
    f[1] = 20;
    f.push_back(0);
    f.push_back(0);
    fix_crc(f, Timesync::crc_extra);
    Parser p;
    const auto frames = parse_all(p, f);
    ACT_CHECK(frames.size() == 1);
    Timesync back;
    ACT_CHECK(frames.size() == 1 && decode(frames[0], back) && test::same(back, ts));
    ACT_CHECK(p.stats().oversized == 1);
  }

  // --- parser: a frame split across arbitrary push()/parse() boundaries, reset()
  {
    Statustext st;
    st.severity = raw(MavSeverity::warning);
    st.set_text("Preflight Fail: Accel Uncalibrated");
    st.id = 0;
    const auto f = frame_bytes(st);
    Parser p;
    std::size_t got = 0;
    for (std::size_t cut = 0; cut <= f.size(); ++cut) {
      got += p.parse(f.data(), cut, [](const Frame&) {});
      got += p.parse(f.data() + cut, f.size() - cut, [&](const Frame& fr) {
        Statustext back;
        ACT_CHECK(decode(fr, back) && back.text_view() == "Preflight Fail: Accel Uncalibrated");
      });
    }
    ACT_CHECK(got == f.size() + 1);
    p.parse(f.data(), 5, [](const Frame&) {});
    ACT_CHECK(p.buffered() == 5);
    p.reset();
    ACT_CHECK(p.buffered() == 0 && stats_add_up(p));
    st.set_text(std::string(60, 'x'));
    ACT_CHECK(st.text_view().size() == 50);
  }

  // --- visit: one switch over the known messages
  {
    Parser p;
    std::vector<std::uint8_t> s;
    CommandAck ack;
    ack.command = raw(MavCmd::component_arm_disarm);
    ack.result = raw(MavResult::denied);
    append(s, frame_bytes(Heartbeat{}));
    append(s, frame_bytes(ack));
    append(s, frame_bytes(GimbalManagerStatus{}));
    int heartbeats = 0, acks = 0, others = 0;
    p.parse(s.data(), s.size(), [&](const Frame& f) {
      const bool known = visit(f, Overloaded{[&](const Heartbeat&) { ++heartbeats; },
                                             [&](const CommandAck& a) {
                                               acks += a.result == raw(MavResult::denied) ? 1 : 100;
                                             },
                                             [&](const auto&) { ++others; }});
      ACT_CHECK(known);
    });
    ACT_CHECK(heartbeats == 1 && acks == 1 && others == 1);
    Frame unknown;
    unknown.msgid = 4242;
    ACT_CHECK(!visit(unknown, [](const auto&) {}));
  }

  // --- constants and custom modes
  {
    ACT_CHECK(raw(MavCmd::component_arm_disarm) == 400 && raw(MavCmd::do_set_mode) == 176);
    ACT_CHECK(raw(MavCmd::nav_takeoff) == 22 && raw(MavCmd::nav_land) == 21 && raw(MavCmd::nav_loiter_unlim) == 17);
    ACT_CHECK(raw(MavCmd::nav_return_to_launch) == 20 && raw(MavCmd::set_message_interval) == 511);
    ACT_CHECK(raw(MavCmd::request_message) == 512 && raw(MavCmd::do_gimbal_manager_configure) == 1001);
    ACT_CHECK(raw(MavCmd::do_gimbal_manager_pitchyaw) == 1000 && raw(MavCmd::do_mount_control) == 205);
    ACT_CHECK(raw(MavCmd::do_mount_configure) == 204);
    ACT_CHECK(to_string(MavCmd::component_arm_disarm) == "component_arm_disarm");
    ACT_CHECK(to_string(MavResult::in_progress) == "in_progress");
    ACT_CHECK(to_string(MavFrame::local_ned) == "local_ned" && raw(MavFrame::local_ned) == 1);
    ACT_CHECK(raw(MavAutopilot::px4) == 12 && raw(MavAutopilot::ardupilotmega) == 3);
    ACT_CHECK(to_string(MavState::active) == "active" && to_string(MavLandedState::in_air) == "in_air");
    ACT_CHECK(to_string(MavSeverity::critical) == "critical" && to_string(MavType::quadrotor) == "quadrotor");
    ACT_CHECK(to_string(MavVtolState::mc) == "mc" && to_string(static_cast<MavResult>(200)) == "unknown");
    ACT_CHECK(mav_component::autopilot1 == 1 && mav_component::onboard_computer == 191 && mav_component::gimbal == 154);
    ACT_CHECK(mav_mode_flag::safety_armed == 128 && mav_mode_flag::custom_mode_enabled == 1);
    ACT_CHECK(position_target_typemask::yaw_rate_ignore == 2048 &&
              position_target_typemask::acceleration_ignore == 448);
    ACT_CHECK(gimbal_manager_flags::yaw_lock == 16 && gimbal_device_flags::yaw_in_earth_frame == 64);

    const std::uint32_t offboard = px4::custom_mode(px4::MainMode::offboard);
    ACT_CHECK(offboard == (6u << 16));
    const std::uint32_t loiter = px4::custom_mode(px4::MainMode::automatic, px4::AutoSubMode::loiter);
    ACT_CHECK(loiter == ((4u << 16) | (3u << 24)));
    ACT_CHECK(px4::main_mode(loiter) == px4::MainMode::automatic && px4::sub_mode(loiter) == px4::AutoSubMode::loiter);
    ACT_CHECK(px4::main_mode(offboard) == px4::MainMode::offboard && px4::sub_mode(offboard) == px4::AutoSubMode::none);
    ACT_CHECK(to_string(px4::MainMode::posctl) == "posctl" && to_string(px4::AutoSubMode::rtl) == "rtl");
    ACT_CHECK(px4::custom_mode(px4::MainMode::stabilized) == (7u << 16));
    ACT_CHECK(ardupilot::custom_mode(ardupilot::CopterMode::guided) == 4);
    ACT_CHECK(ardupilot::custom_mode(ardupilot::CopterMode::brake) == 17 &&
              ardupilot::custom_mode(ardupilot::CopterMode::land) == 9);
    ACT_CHECK(ardupilot::copter_mode(6) == ardupilot::CopterMode::rtl);
    ACT_CHECK(to_string(ardupilot::copter_mode(5)) == "loiter" && to_string(ardupilot::copter_mode(1)) == "unknown");
  }

  return act::test::finish();
}
