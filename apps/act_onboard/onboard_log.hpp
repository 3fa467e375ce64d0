// apps/act_onboard/onboard_log.hpp: what act_onboard records while it flies and writes when it
// exits: DIR/summary.json, DIR/frames.csv (one row per camera frame while filming, like
// act_sim's per-frame CSV, from telemetry), DIR/setpoints.csv (when each setpoint left).
// Buffers are reserved at set-up for the expected flight, so recording does not allocate per
// frame within that length. The setpoint times are recorded by the control loop; the frames
// by the camera loop in its own buffer, handed over after it stopped.
#pragma once

#include <act/cinematographer/cinematographer.hpp>
#include <act/onboard/mavlink_connection.hpp>
#include <act/onboard/offboard_session.hpp>
#include <act/sim/clip_placement.hpp>

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

struct FrameRow {
  double t = 0, clip_t = 0;
  act::onboard::SessionState state = act::onboard::SessionState::connecting;
  act::cinematographer::CinematographerStatus status = act::cinematographer::CinematographerStatus::no_subject;
  act::planning::PlanStatus plan_status = act::planning::PlanStatus::invalid_input;
  Eigen::Vector3d drone = Eigen::Vector3d::Zero(), reference = Eigen::Vector3d::Zero();
  Eigen::Vector3d subject = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double distance = std::numeric_limits<double>::quiet_NaN();
  double angle_deg = std::numeric_limits<double>::quiet_NaN();
  double gimbal_pitch = 0, gimbal_yaw = 0;
  // The look-ahead of the frame's update (safety_guard.hpp): its verdict, the plan's predicted
  // clearance (m) and, when an escape was searched, why it was or was not found.
  act::planning::GuardVerdict guard = act::planning::GuardVerdict::no_subject;
  double predicted_clearance = std::numeric_limits<double>::quiet_NaN();
  act::planning::EscapeStatus escape_status = act::planning::EscapeStatus::invalid_input;
  double escape_limit_scale = 1;  // an escape's limits over the filming ones (> 1: faster than filming)
  // --partner-clip: the partner's true centre and distance (telemetry), and the tracker's ids
  // given to the subject's and the partner's detections (-1: none, or labelled input).
  Eigen::Vector3d partner = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double partner_distance = std::numeric_limits<double>::quiet_NaN();
  int subject_id = -1, partner_id = -1;
};

class OnboardLog {
 public:
  OnboardLog(const std::string& dir, double film_s, double t_begin) : dir_(dir), t_begin_(t_begin) {
    if (!dir_.empty()) {
      std::filesystem::create_directories(dir_);
      const std::filesystem::path probe = std::filesystem::path(dir_) / ".act_onboard_write_test";
      std::ofstream f(probe);
      if (!f) throw std::runtime_error("--log " + dir_ + ": cannot write there");
      f.close();
      std::filesystem::remove(probe);
    }
    const auto n = static_cast<std::size_t>((film_s + 60) * 30);
    frames_.reserve(n);
    setpoints_.reserve(n * 3);  // 50 Hz plus margin
  }

  void set_placement(const act::sim::ClipPlacement& p, double filming_started) {
    placement_ = p;
    placed_ = true;
    filming_started_ = filming_started;
  }
  void add_frame(const FrameRow& r) { frames_.push_back(r); }
  /// --partner-clip: frames.csv gets the partner's columns.
  void set_pair(bool pair) { pair_ = pair; }
  /// m: what the plans keep over r_s for the vehicle's tracking error (reported with it).
  void set_tracking_allowance(double m) { tracking_allowance_ = m; }
  void add_setpoint(double t) { setpoints_.push_back(t); }
  /// A block of summary.json written by another part (the cameras' "perception").
  void set_block(const std::string& key, nlohmann::json v) { blocks_[key] = std::move(v); }

  double min_distance() const {
    double m = std::numeric_limits<double>::infinity();
    for (const FrameRow& r : frames_)
      if (std::isfinite(r.distance)) m = std::min(m, r.distance);
    return m;
  }
  /// |estimate - reference| (m) over the frames the session was in control: how well the
  /// vehicle flies the plan, against --tracking-allowance (p50, p99, max; NaN when none).
  std::array<double, 3> tracking_error() const {
    std::vector<double> e;
    for (const FrameRow& r : frames_)
      if (act::onboard::in_control(r.state) && r.reference.allFinite() && r.drone.allFinite())
        e.push_back((r.drone - r.reference).norm());
    if (e.empty()) return {std::nan(""), std::nan(""), std::nan("")};
    std::sort(e.begin(), e.end());
    return {e[e.size() / 2], e[std::min(e.size() - 1, e.size() * 99 / 100)], e.back()};
  }
  double within30() const {
    long n = 0, w = 0;
    for (const FrameRow& r : frames_)
      if (std::isfinite(r.angle_deg) && act::onboard::in_control(r.state)) {
        ++n;
        w += r.angle_deg <= 30.0;
      }
    return n ? double(w) / n : std::numeric_limits<double>::quiet_NaN();
  }
  const std::vector<FrameRow>& frames() const { return frames_; }

  void finish(const act::onboard::OffboardSession& s, const act::onboard::ConnectionStats& link,
              const std::string& exit_reason, double t_end, bool realtime) const {
    if (dir_.empty()) return;
    namespace fs = std::filesystem;
    using nlohmann::json;
    json j;
    const auto& st = s.stats();
    j["exit_reason"] = exit_reason;
    j["control_loop_realtime"] = realtime;
    j["final_state"] = std::string(to_string(s.state()));
    j["offboard_entered"] = st.offboard_entered >= 0;
    j["offboard_entered_t"] = st.offboard_entered;
    j["filming_started_t"] = st.filming_started;
    j["filming_started_autopilot_ms"] = st.filming_started_autopilot_ms;
    j["setpoints_sent"] = st.setpoints_sent;
    // Rate and gaps of the stream while act was in control (between the first and the last setpoint).
    std::vector<double> gaps;
    for (std::size_t i = 1; i < setpoints_.size(); ++i) gaps.push_back(setpoints_[i] - setpoints_[i - 1]);
    std::vector<double> sorted = gaps;
    std::sort(sorted.begin(), sorted.end());
    j["setpoint_rate_median_hz"] = sorted.empty() ? 0.0 : 1.0 / sorted[sorted.size() / 2];
    j["setpoint_gap_max_s"] = sorted.empty() ? 0.0 : sorted.back();
    j["setpoint_gap_max_session_s"] = st.max_setpoint_gap;
    j["segments_accepted"] = st.segments_accepted;
    j["segments_refused"] = st.segments_refused;
    j["gimbal_commands"] = st.gimbal_commands;
    j["gimbal_protocol"] = std::string(to_string(s.gimbal_protocol()));
    j["echo_matches"] = st.echo_matches;
    j["echo_mismatches"] = st.echo_mismatches;
    j["telemetry_rate_hz"] = s.telemetry_rate_hz();
    {
      const auto& cs = s.clock();
      const auto m = cs.map();
      j["clock"] = {{"status", std::string(to_string(cs.status()))},
                    {"offset_s", m.valid ? json(m.offset) : json(nullptr)},
                    {"drift", m.drift},
                    {"envelope_offset_s", std::isfinite(cs.envelope_offset()) ? json(cs.envelope_offset()) : json(nullptr)},
                    {"timesync_requests", cs.stats().requests},
                    {"timesync_replies", cs.stats().replies},
                    {"timesync_rejected", cs.stats().rejected},
                    {"rtt_min_s", cs.stats().min_rtt_s},
                    {"error_bound_s", std::isfinite(cs.error_bound()) ? json(cs.error_bound()) : json(nullptr)},
                    {"resets", cs.stats().resets},
                    {"meaning", "our steady clock = autopilot time_boot + offset_s (docs/onboard.md, Time)"}};
    }
    j["home_ned"] = {s.local_frame().home_ned.x(), s.local_frame().home_ned.y(), s.local_frame().home_ned.z()};
    if (placed_) {
      j["placement"] = {{"yaw", placement_.yaw},
                        {"pivot", {placement_.pivot.x(), placement_.pivot.y(), placement_.pivot.z()}},
                        {"shift", {placement_.shift.x(), placement_.shift.y(), placement_.shift.z()}},
                        {"frame", "W: ENU, origin at home_ned (the autopilot's local NED) on the ground"}};
    }
    j["min_distance_telemetry_m"] = frames_.empty() ? json(nullptr) : json(min_distance());
    {
      const std::array<double, 3> te = tracking_error();
      auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
      j["tracking_error_m"] = {{"p50", num(te[0])}, {"p99", num(te[1])}, {"max", num(te[2])},
                               {"allowance", tracking_allowance_},
                               {"meaning", "|telemetry position - plan reference| while in control; the plans keep "
                                           "r_s + allowance from the subject (--tracking-allowance)"}};
    }
    const double w30 = within30();
    j["within30_telemetry"] = std::isfinite(w30) ? json(w30) : json(nullptr);
    j["frames"] = frames_.size();
    // Frames that escaped faster than filming (--escape-limit-scale, --escape-emergency-scale).
    j["fast_escape_frames"] = std::count_if(frames_.begin(), frames_.end(), [](const FrameRow& r) {
      return r.guard == act::planning::GuardVerdict::escape && r.escape_limit_scale > 1;
    });
    json ev = json::array();
    for (const auto& e : s.events())
      ev.push_back({{"t", e.t}, {"state", std::string(to_string(e.state))}, {"reason", std::string(to_string(e.reason))}});
    j["events"] = ev;
    j["events_dropped"] = s.events().dropped();
    j["link"] = {{"frames_in", link.frames_in}, {"frames_out", link.frames_out}, {"queue_drops", link.queue_drops},
                 {"bad_crc", link.parser.bad_crc}, {"unknown_id", link.parser.unknown_id}};
    j["wall_time_s"] = t_end;
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);  // the whole process: both loops and the link's receive thread
    const double cpu = ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
    j["cpu_time_s"] = cpu;
    j["run_time_s"] = t_end - t_begin_;
    j["cpu_fraction_of_one_core"] = cpu / std::max(1e-9, t_end - t_begin_);
    // Jitter of the stream (interval between consecutive setpoints, s): p50 / p99 / max.
    if (!sorted.empty()) {
      j["setpoint_interval_p50_s"] = sorted[sorted.size() / 2];
      j["setpoint_interval_p99_s"] = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
      j["setpoint_interval_max_s"] = sorted.back();
    }
    for (auto it = blocks_.begin(); it != blocks_.end(); ++it) j[it.key()] = it.value();
    std::ofstream(fs::path(dir_) / "summary.json") << j.dump(2) << "\n";

    std::ofstream f(fs::path(dir_) / "frames.csv");
    f << "t,clip_t,state,status,plan_status,drone_x,drone_y,drone_z,ref_x,ref_y,ref_z,subject_x,subject_y,subject_z,"
         "distance_m,angle_to_best_view_deg,gimbal_pitch,gimbal_yaw,guard,predicted_clearance_m,escape_status,escape_limit_scale"
      << (pair_ ? ",partner_x,partner_y,partner_z,partner_distance_m,subject_track_id,partner_track_id\n" : "\n");
    char buf[512];
    for (const FrameRow& r : frames_) {
      std::snprintf(buf, sizeof buf, "%.4f,%.4f,%s,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.4f,%.4f,%s,%.4f,%s,%.2f",
                    r.t, r.clip_t, std::string(to_string(r.state)).c_str(), std::string(to_string(r.status)).c_str(),
                    act::planning::to_string(r.plan_status).data(), r.drone.x(), r.drone.y(), r.drone.z(), r.reference.x(),
                    r.reference.y(), r.reference.z(), r.subject.x(), r.subject.y(), r.subject.z(), r.distance,
                    r.angle_deg, r.gimbal_pitch, r.gimbal_yaw, act::planning::to_string(r.guard).data(),
                    r.predicted_clearance, act::planning::to_string(r.escape_status).data(),
                    r.escape_limit_scale);
      f << buf;
      if (pair_) {
        std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%.4f,%d,%d", r.partner.x(), r.partner.y(), r.partner.z(),
                      r.partner_distance, r.subject_id, r.partner_id);
        f << buf;
      }
      f << '\n';
    }
    std::ofstream g(fs::path(dir_) / "setpoints.csv");
    g << "t\n";
    for (double t : setpoints_) {
      std::snprintf(buf, sizeof buf, "%.6f\n", t);
      g << buf;
    }
  }

 private:
  std::string dir_;
  std::vector<FrameRow> frames_;
  std::vector<double> setpoints_;
  nlohmann::json blocks_ = nlohmann::json::object();
  act::sim::ClipPlacement placement_;
  bool placed_ = false, pair_ = false;
  double tracking_allowance_ = 0;
  double filming_started_ = -1;
  double t_begin_ = 0;
};

/// The one-line live status: state, mode, armed, link, subject, distance, plan status.
inline std::string status_line(const act::onboard::OffboardSession& s, const FrameRow& last, double t) {
  char buf[256];
  const bool recent = t - last.t < 0.5;
  const double age = s.estimate().position_received >= 0 ? t - s.estimate().position_received : -1;
  std::snprintf(buf, sizeof buf, "%-20s mode=%08x %s link=%s subject=%s d=%5.2fm plan=%-24s setpoints=%ld",
                std::string(to_string(s.state())).c_str(), s.autopilot_custom_mode(), s.armed() ? "armed" : "disarmed",
                age >= 0 && age < 1.0 ? "ok" : "stale", recent ? std::string(to_string(last.status)).c_str() : "-",
                recent ? last.distance : std::nan(""), recent ? act::planning::to_string(last.plan_status).data() : "-",
                s.stats().setpoints_sent);
  return buf;
}
