// act_vehicle_sim_offboard: CTest's end-to-end check of act_vehicle_sim's offboard rules over
// UDP, with 20 ms one-way latency and a scripted link cut. A client made of act::mavlink and
// act::onboard streams set-points at 50 Hz and checks that
//   - OFFBOARD is refused after 0.5 s of stream (TEMPORARILY_REJECTED) and accepted after 1.3 s;
//   - the vehicle flies to the set-point (2, 0, -5) in OFFBOARD;
//   - a command's round trip is at least twice the latency;
//   - the link cut at 5 s drops everything both ways (no telemetry for 1.5 s), the vehicle
//     switches to AUTO.LOITER COM_OF_LOSS_T (1 s) after the last set-point it received, holds
//     there, and stays in AUTO.LOITER when the link and the set-points come back;
//   - the summary and the truth log say so.
//   act_vehicle_sim_offboard PATH_TO_act_vehicle_sim OUT_DIR
#include <act/onboard/mavlink_connection.hpp>

#include "client_util.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

namespace m = act::mavlink;
using act_vehicle_sim::client::check;
using clock_type = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: act_vehicle_sim_offboard PATH_TO_act_vehicle_sim OUT_DIR\n";
    return 2;
  }
  const std::filesystem::path out = argv[2];
  std::filesystem::create_directories(out);
  const std::string truth = (out / "truth.csv").string(), summary = (out / "summary.json").string();
  std::filesystem::remove(summary);

  act::onboard::MavlinkConnectionParams cp;
  cp.url = "udpin:127.0.0.1:0";
  act::onboard::MavlinkConnection mav(cp);
  const double duration = 8.0, latency = 0.02;
  const pid_t pid = act_vehicle_sim::client::spawn(
      argv[1], {"--mavlink", "udpout:127.0.0.1:" + std::to_string(mav.link().local_port()), "--start-airborne", "5",
                "--latency", std::to_string(latency), "--event", "5:link_cut", "--event", "6.5:link_restore",
                "--duration", std::to_string(duration), "--truth-log", truth, "--summary", summary, "--quiet"});
  if (pid < 0) return 2;

  const auto t0 = clock_type::now();
  auto now = [&] { return std::chrono::duration<double>(clock_type::now() - t0).count(); };
  double stream_start = -1, next_sp = 0, interval_sent = -1, rtt = -1;
  int offboard_early = -1, offboard_late = -1;
  bool interval_acked = false;
  std::uint32_t last_custom_mode = 0, max_gap_ms = 0, prev_lp_ms = 0;
  double x_in_offboard = 0;
  int exit_code = -1;
  act::onboard::ReceivedFrame rx;
  while (now() < duration + 3) {
    while (mav.poll(rx)) {
      m::visit(rx.frame, m::Overloaded{
                             [&](const m::Heartbeat& h) {
                               last_custom_mode = h.custom_mode;
                               if (stream_start < 0) stream_start = now();
                             },
                             [&](const m::CommandAck& a) {
                               if (a.command == m::raw(m::MavCmd::set_message_interval) && !interval_acked) {
                                 interval_acked = true;
                                 rtt = now() - interval_sent;
                               }
                               if (a.command == m::raw(m::MavCmd::do_set_mode)) {
                                 (offboard_early < 0 ? offboard_early : offboard_late) = a.result;
                               }
                             },
                             [&](const m::LocalPositionNed& l) {
                               if (prev_lp_ms != 0) max_gap_ms = std::max(max_gap_ms, l.time_boot_ms - prev_lp_ms);
                               prev_lp_ms = l.time_boot_ms;
                               if (l.time_boot_ms > 4500 && l.time_boot_ms < 5000) x_in_offboard = l.x;
                             },
                             [](const auto&) {}});
    }
    const double t = now();
    if (stream_start >= 0) {
      if (!interval_acked && (interval_sent < 0 || t - interval_sent > 0.5)) {
        m::CommandLong c;
        c.target_system = c.target_component = 1;
        c.command = m::raw(m::MavCmd::set_message_interval);
        c.param1 = float(m::LocalPositionNed::msg_id);
        c.param2 = 20000;
        mav.send(c);
        interval_sent = t;
      }
      if (t >= next_sp) {
        m::SetPositionTargetLocalNed s;
        s.target_system = s.target_component = 1;
        s.coordinate_frame = m::raw(m::MavFrame::local_ned);
        s.type_mask = m::position_target_typemask::acceleration_ignore | m::position_target_typemask::yaw_rate_ignore;
        s.x = t - stream_start > 1.5 ? 2.0f : 0.0f;
        s.z = -5;
        mav.send(s);
        next_sp = t + 0.02;
      }
      auto set_offboard = [&] {
        m::CommandLong c;
        c.target_system = c.target_component = 1;
        c.command = m::raw(m::MavCmd::do_set_mode);
        c.param1 = m::mav_mode_flag::custom_mode_enabled;
        c.param2 = 6;
        mav.send(c);
      };
      static bool early_sent = false, late_sent = false;
      if (!early_sent && t - stream_start > 0.5) {
        set_offboard();
        early_sent = true;
      }
      if (!late_sent && t - stream_start > 1.3 && offboard_early >= 0) {
        set_offboard();
        late_sent = true;
      }
    }
    if (act_vehicle_sim::client::exited(pid, exit_code)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (exit_code < 0) act_vehicle_sim::client::kill_child(pid);
  check(exit_code == 0, "act_vehicle_sim exits 0");
  check(offboard_early == m::raw(m::MavResult::temporarily_rejected), "OFFBOARD after 0.5 s of stream: TEMPORARILY_REJECTED");
  check(offboard_late == m::raw(m::MavResult::accepted), "OFFBOARD after 1.3 s of stream: ACCEPTED");
  check(rtt >= 2 * latency, "command round trip " + std::to_string(rtt) + " s >= 2 x latency");
  check(std::abs(x_in_offboard - 2) < 0.3, "flew to the set-point in OFFBOARD: x = " + std::to_string(x_in_offboard));
  check(max_gap_ms >= 1400, "link cut: no telemetry for " + std::to_string(max_gap_ms) + " ms");
  check(last_custom_mode == m::px4::custom_mode(m::px4::MainMode::automatic, m::px4::AutoSubMode::loiter),
        "after the link came back: AUTO.LOITER (set-points resumed, no return to OFFBOARD)");
  const std::string js = act_vehicle_sim::client::read_file(summary);
  check(js.find("\"offboard_losses\":1,") != std::string::npos, "summary: one offboard loss");
  const auto fa = js.find("\"failsafe_actions\":[{\"t\":");
  double t_loss = -1;
  if (fa != std::string::npos) t_loss = std::atof(js.c_str() + fa + 25);
  check(t_loss > 5.9 && t_loss < 6.1, "offboard loss at " + std::to_string(t_loss) + " s (cut at 5 s + COM_OF_LOSS_T)");
  check(js.find("\"kind\":\"offboard_loss\",\"mode\":\"AUTO.LOITER\"") != std::string::npos, "loss action: AUTO.LOITER");
  check(js.find("{\"t\":5,\"kind\":\"link_cut\"}") != std::string::npos, "summary lists the link cut");
  check(js.find("\"final\":{\"mode\":\"AUTO.LOITER\"") != std::string::npos, "summary: final mode AUTO.LOITER");
  const std::string log = act_vehicle_sim::client::read_file(truth);
  check(log.find(",OFFBOARD,1,0,1,") != std::string::npos, "truth log: rows in OFFBOARD with offboard active");
  check(log.find("link_cut") != std::string::npos && log.find("offboard_loss:AUTO.LOITER") != std::string::npos,
        "truth log: the events column");
  return act_vehicle_sim::client::finish();
}
