// tests/vehicle/emulator_harness.hpp: drives an AutopilotEmulator in tests: steps it,
// collects what it sends with the time it was sent, sends it commands and set-points.
#pragma once

#include <act/vehicle/autopilot_emulator.hpp>

#include <cmath>
#include <functional>
#include <utility>
#include <variant>
#include <vector>

namespace act::vehicle::testing {

namespace m = act::mavlink;

constexpr std::uint8_t gcs_sys = 255, gcs_comp = 190;     // a ground station
constexpr std::uint8_t obc_sys = 1, obc_comp = 191;       // act_onboard on the companion computer

struct Harness {
  AutopilotEmulator ap;
  std::vector<std::pair<double, OutMessage>> out;

  explicit Harness(const AutopilotParams& p = {}) : ap(p) {}

  void collect() {
    ap.drain([&](const OutMessage& msg) { out.emplace_back(ap.time(), msg); });
  }
  /// Steps for `seconds`, calling each(t) before every step (t = time before the step).
  void run(double seconds, const std::function<void(double)>& each = {}) {
    const long n = std::lround(seconds / ap.dt());
    for (long k = 0; k < n; ++k) {
      if (each) each(ap.time());
      ap.step();
      collect();
    }
  }
  void clear() { out.clear(); }

  template <class M>
  std::vector<std::pair<double, M>> all() const {
    std::vector<std::pair<double, M>> r;
    for (const auto& [t, msg] : out)
      if (const M* x = std::get_if<M>(&msg)) r.emplace_back(t, *x);
    return r;
  }
  template <class M>
  std::size_t count() const { return all<M>().size(); }
  template <class M>
  bool last(M& x) const {
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (const M* p = std::get_if<M>(&it->second)) {
        x = *p;
        return true;
      }
    return false;
  }
  bool said(std::string_view needle) const {
    for (const auto& [t, st] : all<m::Statustext>())
      if (st.text_view().find(needle) != std::string_view::npos) return true;
    return false;
  }

  /// Sends a COMMAND_LONG and returns the MAV_RESULT of its ack (255 when none came).
  int command(m::MavCmd cmd, float p1 = 0, float p2 = 0, float p3 = 0, float p4 = 0, float p5 = 0, float p6 = 0,
              float p7 = 0, std::uint8_t src_sys = gcs_sys, std::uint8_t src_comp = gcs_comp,
              std::uint8_t target_sys = 1, std::uint8_t target_comp = 1) {
    return command_raw(m::raw(cmd), p1, p2, p3, p4, p5, p6, p7, src_sys, src_comp, target_sys, target_comp);
  }
  int command_raw(std::uint16_t cmd, float p1 = 0, float p2 = 0, float p3 = 0, float p4 = 0, float p5 = 0,
                  float p6 = 0, float p7 = 0, std::uint8_t src_sys = gcs_sys, std::uint8_t src_comp = gcs_comp,
                  std::uint8_t target_sys = 1, std::uint8_t target_comp = 1) {
    m::CommandLong c;
    c.command = cmd;
    c.param1 = p1; c.param2 = p2; c.param3 = p3; c.param4 = p4; c.param5 = p5; c.param6 = p6; c.param7 = p7;
    c.target_system = target_sys;
    c.target_component = target_comp;
    const std::size_t before = out.size();
    ap.handle(src_sys, src_comp, c);
    collect();
    int result = 255;
    int acks = 0;
    for (std::size_t i = before; i < out.size(); ++i)
      if (const auto* a = std::get_if<m::CommandAck>(&out[i].second)) {
        if (a->command == cmd && a->target_system == src_sys && a->target_component == src_comp) {
          result = a->result;
          ++acks;
        }
      }
    return acks == 1 ? result : (acks == 0 ? 255 : 254);
  }
  int set_mode_px4(std::uint8_t main, std::uint8_t sub = 0) {
    return command(m::MavCmd::do_set_mode, m::mav_mode_flag::custom_mode_enabled, main, sub);
  }
  int set_offboard() { return set_mode_px4(6); }
  int arm() { return command(m::MavCmd::component_arm_disarm, 1); }
  int set_interval(std::uint32_t id, float us) { return command(m::MavCmd::set_message_interval, float(id), us); }

  /// A position (+ velocity, yaw) set-point in LOCAL_NED from act_onboard.
  void setpoint(const Eigen::Vector3d& p, const Eigen::Vector3d& v = Eigen::Vector3d::Zero(), double yaw = 0,
                std::uint16_t type_mask = m::position_target_typemask::acceleration_ignore |
                                          m::position_target_typemask::yaw_rate_ignore) {
    m::SetPositionTargetLocalNed s;
    s.time_boot_ms = ap.time_boot_ms();
    s.target_system = 1;
    s.target_component = 1;
    s.coordinate_frame = m::raw(m::MavFrame::local_ned);
    s.type_mask = type_mask;
    s.x = float(p.x()); s.y = float(p.y()); s.z = float(p.z());
    s.vx = float(v.x()); s.vy = float(v.y()); s.vz = float(v.z());
    s.yaw = float(yaw);
    ap.handle(obc_sys, obc_comp, s);
    collect();
  }
  /// Streams the same set-point at rate_hz for seconds.
  void stream(double rate_hz, double seconds, const Eigen::Vector3d& p, double yaw = 0) {
    double next = ap.time();
    run(seconds, [&](double t) {
      if (t + 1e-9 >= next) {
        setpoint(p, Eigen::Vector3d::Zero(), yaw);
        next += 1.0 / rate_hz;
      }
    });
  }

  m::Heartbeat heartbeat() const {
    m::Heartbeat h;
    last(h);
    return h;
  }
};

}  // namespace act::vehicle::testing
