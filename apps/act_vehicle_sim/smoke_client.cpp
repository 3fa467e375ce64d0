// act_vehicle_sim_smoke: CTest's smoke test of act_vehicle_sim, a tiny MAVLink client made of
// act::mavlink and act::onboard. It listens on an ephemeral UDP port, starts the app sending
// to it, and checks that the app
//   - sends HEARTBEAT (sysid 1, compid 1, quadrotor, PX4) and, once the client has sent its
//     own HEARTBEAT, answers SET_MESSAGE_INTERVAL(LOCAL_POSITION_NED, 20 ms) with ACCEPTED;
//   - then streams LOCAL_POSITION_NED at 50 Hz: the rate measured from the client's receive
//     times over 2 s is within 10 %, and time_boot_ms advances 20 ms a message;
//   - counts the set-points the client sends (summary), exits 0 at --duration, and writes a
//     truth log with the documented header and about 100 rows a second.
//   act_vehicle_sim_smoke PATH_TO_act_vehicle_sim OUT_DIR
#include <act/onboard/mavlink_connection.hpp>

#include "client_util.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace m = act::mavlink;
using clock_type = std::chrono::steady_clock;

using act_vehicle_sim::client::check;

namespace {

double seconds_since(clock_type::time_point t0) { return std::chrono::duration<double>(clock_type::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: act_vehicle_sim_smoke PATH_TO_act_vehicle_sim OUT_DIR\n";
    return 2;
  }
  const std::string sim = argv[1];
  const std::filesystem::path out = argv[2];
  std::filesystem::create_directories(out);
  const std::string truth = (out / "truth.csv").string(), summary = (out / "summary.json").string();
  std::filesystem::remove(truth);
  std::filesystem::remove(summary);

  act::onboard::MavlinkConnectionParams cp;
  cp.url = "udpin:127.0.0.1:0";
  act::onboard::MavlinkConnection mav(cp);
  const unsigned port = mav.link().local_port();
  const double duration = 6.0;

  const pid_t pid = act_vehicle_sim::client::spawn(
      sim, {"--mavlink", "udpout:127.0.0.1:" + std::to_string(port), "--duration", std::to_string(duration),
            "--truth-log", truth, "--summary", summary, "--start-airborne", "3", "--quiet"});
  if (pid < 0) return 2;

  const auto t0 = clock_type::now();
  bool got_heartbeat = false, heartbeat_ok = false, acked = false, ack_ok = false;
  std::vector<double> lp_times;
  std::vector<std::uint32_t> lp_boot_ms;
  double ack_time = -1, last_request = -10;
  int setpoints_sent = 0;
  double next_setpoint = 0;
  act::onboard::ReceivedFrame rx;
  while (seconds_since(t0) < duration + 3) {
    while (mav.poll(rx)) {
      const double t = std::chrono::duration<double>(rx.received - t0).count();
      m::visit(rx.frame, m::Overloaded{
                             [&](const m::Heartbeat& h) {
                               if (!got_heartbeat) {
                                 heartbeat_ok = rx.frame.sysid == 1 && rx.frame.compid == 1 &&
                                                h.type == m::raw(m::MavType::quadrotor) &&
                                                h.autopilot == m::raw(m::MavAutopilot::px4);
                               }
                               got_heartbeat = true;
                             },
                             [&](const m::CommandAck& a) {
                               if (a.command == m::raw(m::MavCmd::set_message_interval) && !acked) {
                                 acked = true;
                                 ack_ok = a.result == m::raw(m::MavResult::accepted) && a.target_system == cp.sysid &&
                                          a.target_component == cp.compid;
                                 ack_time = t;
                               }
                             },
                             [&](const m::LocalPositionNed& l) {
                               if (acked) {
                                 lp_times.push_back(t);
                                 lp_boot_ms.push_back(l.time_boot_ms);
                               }
                             },
                             [](const auto&) {}});
    }
    const double now = seconds_since(t0);
    if (got_heartbeat && !acked && now - last_request > 0.5) {
      m::Heartbeat hb;
      hb.type = m::raw(m::MavType::onboard_controller);
      hb.autopilot = m::raw(m::MavAutopilot::invalid);
      mav.send(hb);
      m::CommandLong c;
      c.target_system = 1;
      c.target_component = 1;
      c.command = m::raw(m::MavCmd::set_message_interval);
      c.param1 = float(m::LocalPositionNed::msg_id);
      c.param2 = 20000;
      mav.send(c);
      last_request = now;
    }
    // 30 set-points at 10 Hz once the stream runs (counted by the summary).
    if (acked && setpoints_sent < 30 && now >= next_setpoint) {
      m::SetPositionTargetLocalNed s;
      s.target_system = 1;
      s.target_component = 1;
      s.coordinate_frame = m::raw(m::MavFrame::local_ned);
      s.type_mask = m::position_target_typemask::velocity_ignore | m::position_target_typemask::acceleration_ignore |
                    m::position_target_typemask::yaw_rate_ignore;
      s.z = -3;
      if (mav.send(s) == act::onboard::SendStatus::sent) ++setpoints_sent;
      next_setpoint = now + 0.1;
    }
    int code = 0;
    if (act_vehicle_sim::client::exited(pid, code)) {
      check(code == 0, "act_vehicle_sim exits 0 at --duration");
      goto exited;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  act_vehicle_sim::client::kill_child(pid);
  check(false, "act_vehicle_sim exits within --duration + 3 s");
exited:
  check(got_heartbeat && heartbeat_ok, "HEARTBEAT from sysid 1 compid 1, quadrotor, PX4");
  check(acked && ack_ok, "SET_MESSAGE_INTERVAL(LOCAL_POSITION_NED, 20000 us) -> COMMAND_ACK ACCEPTED to us");
  // Rate over the 2 s after the first second following the ack (the stream is steady then).
  int n = 0;
  double first = -1, last = -1;
  for (double t : lp_times)
    if (t >= ack_time + 0.5 && t <= ack_time + 2.5) {
      if (first < 0) first = t;
      last = t;
      ++n;
    }
  const double rate = n > 1 ? (n - 1) / (last - first) : 0;
  check(rate > 45 && rate < 55, "LOCAL_POSITION_NED at 50 Hz +-10 % from receive times: " + std::to_string(rate) + " Hz (" +
                                    std::to_string(n) + " messages)");
  int steps20 = 0;
  for (std::size_t i = 1; i < lp_boot_ms.size(); ++i) steps20 += lp_boot_ms[i] - lp_boot_ms[i - 1] == 20;
  check(lp_boot_ms.size() > 50 && steps20 >= int(lp_boot_ms.size()) - 3, "time_boot_ms advances 20 ms a message");
  // Truth log.
  std::ifstream log(truth);
  std::string header, line;
  std::getline(log, header);
  check(header.rfind("time_boot_ms,t_s,x,y,z,vx,vy,vz,ax,ay,az,roll,pitch,yaw,mode,armed,landed,offboard,", 0) == 0,
        "truth log header");
  int rows = 0;
  std::string last_row;
  while (std::getline(log, line)) {
    ++rows;
    last_row = line;
  }
  check(rows > 0.9 * 100 * duration && rows <= 100 * duration + 1, "truth log at 100 Hz: " + std::to_string(rows) + " rows");
  check(last_row.find(",POSCTL,1,0,0,") != std::string::npos, "truth log: hovering in POSCTL, armed, not landed");
  // Summary.
  const std::string js = act_vehicle_sim::client::read_file(summary);
  check(js.find("\"setpoints_received\":" + std::to_string(setpoints_sent)) != std::string::npos,
        "summary counts the " + std::to_string(setpoints_sent) + " set-points sent");
  check(js.find("\"final\":{\"mode\":\"POSCTL\"") != std::string::npos, "summary: final mode");
  return act_vehicle_sim::client::finish();
}
