// act_onboard flying act_vehicle_sim (or the node-mavlink autopilot) on loopback, in real time,
// judged from the VEHICLE's truth log (its true state, its received-setpoint counter, its mode),
// not from act_onboard's own telemetry. One scenario per CTest test:
//
//   flight CLIP           offboard after >= 1 s of streaming; setpoints >= 45 Hz median, no gap
//                         > 100 ms; the true path >= 2 m from the subject; speed and acceleration
//                         within the limits plus the tracking margin; within-30 near act_sim's
//   sigkill               act_onboard killed (SIGKILL) mid-flight: the vehicle's own offboard-loss
//                         action (hold) within 0.5 s of the last setpoint + COM_OF_LOSS_T
//   subject_dropout       nobody seen: hold (still), then land
//   pilot_takeover[_ardupilot]  the pilot switches mode: no setpoint 100 ms after the HEARTBEAT
//                         that reported it (PX4: 1 Hz; ArduPilot: at once), none ever after; the
//                         autopilot clock: TIMESYNC within 2 ms of the truth (PX4), the
//                         lower-envelope fallback late by the minimum latency (ArduPilot run,
//                         --timesync ignore); flight:* checks TIMESYNC too
//   link_cut              the link drops both ways: act stops (link_lost), and after the link
//                         returns it never commands again
//   geofence              a 3 m fence: the vehicle never leaves it (plus the tracking margin)
//   low_battery           the battery drains to 15 %: land
//   sigint                SIGINT: hold 2 s, then land
//   planner_stall         the camera loop stops: hold 2 s, then silence; the vehicle's own action
//   node_autopilot        a scripted PX4-like autopilot written with node-mavlink
//   cameras_sim           --cameras sim --record: as flight (rate, gaps, 2 m), perception latency and
//                         rate reported, and the recording replayed by act_perceive: the same skeletons
//   cameras_stall         --cameras recording:DIR of a 2.5 s recording that ends: hold, then land
//   flight_pair           the CMU salsa couple (60_01 + --partner-clip 61_01, issue 14), --filming
//                         group, --perception stereo (identity from the SubjectTracker): as flight
//                         (rate, gaps), the true path >= 2 m from each dancer, both dancers in the
//                         filming camera's frame (the truth: position, gimbal pitch and heading)
//                         on >= 95 % of the 25 Hz frames, no identity switch
//
//   test_onboard_closed_loop SCENARIO [CLIP]     (ACT_MOCAP_DIR: the CMU clips)
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/sim/clip_placement.hpp>
#include <act/sim/clip_replay.hpp>
#include <act/sim/metrics.hpp>
#include <act/viewpoint/view_descriptor.hpp>

#include "check.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;
namespace fs = std::filesystem;
using nlohmann::json;
using V3 = Eigen::Vector3d;

namespace {
// act_onboard's default --escape-emergency-scale: how much faster than filming an escape may fly
// when one within the filming limits would let the subject inside the sphere (its default
// --escape-limit-scale is 1: every other escape keeps the filming limits).
constexpr double kEmergencyScale = 1.5;

// ---- processes ---------------------------------------------------------------------------
pid_t spawn(const std::vector<std::string>& args, const fs::path& out) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    std::fprintf(stderr, "cannot start %s: %s\n", args[0].c_str(), std::strerror(rc));
    std::exit(1);
  }
  return pid;
}

/// Waits up to timeout s; true when it exited (status set).
bool wait_for(pid_t pid, double timeout, int& status) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (std::chrono::steady_clock::now() < end) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

void stop(pid_t pid) {
  int st = 0;
  if (waitpid(pid, &st, WNOHANG) == pid) return;
  kill(pid, SIGTERM);
  if (!wait_for(pid, 5, st)) {
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// ---- the truth log -------------------------------------------------------------------------
struct Truth {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, std::size_t> index;
  double num(std::size_t r, const std::string& c) const { return std::stod(rows[r][index.at(c)]); }
  const std::string& str(std::size_t r, const std::string& c) const { return rows[r][index.at(c)]; }
  std::size_t size() const { return rows.size(); }
};

Truth read_truth(const fs::path& p) {
  Truth t;
  std::ifstream f(p);
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cell;
    std::stringstream ss(s);
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.emplace_back();
    return out;
  };
  if (!std::getline(f, line)) return t;
  t.names = split(line);
  for (std::size_t i = 0; i < t.names.size(); ++i) t.index[t.names[i]] = i;
  while (std::getline(f, line)) {
    auto cells = split(line);
    if (cells.size() + 1 >= t.names.size()) {
      cells.resize(t.names.size());
      t.rows.push_back(std::move(cells));
    }
  }
  return t;
}

struct Run {
  fs::path dir;
  json summary;   // act_onboard's
  json vehicle;   // act_vehicle_sim's
  Truth truth;
  std::string onboard_out, vehicle_out;
};

struct Setup {
  std::string clip = "135_06";
  double vehicle_duration = 20;
  double film_duration = 10;
  std::vector<std::string> vehicle_args, onboard_args;
  double kill_at = -1;    // s after filming started (SIGKILL)
  double sigint_at = -1;  // s after filming started
  bool node = false;      // the node-mavlink autopilot instead of act_vehicle_sim
};

std::string clip_path(const std::string& name) {
  return (act::test::data_dir("ACT_MOCAP_DIR") / (name + ".amc")).string();
}

int g_port = 0;

Run fly(const std::string& name, const Setup& s) {
  Run r;
  r.dir = fs::path(ACT_TEST_WORK_DIR) / name;
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  const std::string port = std::to_string(g_port);
  pid_t vehicle;
  if (s.node) {
    vehicle = spawn({ACT_NODE_BIN, ACT_NODE_AUTOPILOT, port, std::to_string(s.vehicle_duration), (r.dir / "node.json").string()},
                    r.dir / "vehicle.out");
  } else {
    std::vector<std::string> va = {ACT_VEHICLE_SIM_BIN, "--mavlink", "udpout:127.0.0.1:" + port, "--duration",
                                   std::to_string(s.vehicle_duration), "--truth-log", (r.dir / "truth.csv").string(),
                                   "--summary", (r.dir / "vehicle.json").string(), "--quiet"};
    va.insert(va.end(), s.vehicle_args.begin(), s.vehicle_args.end());
    vehicle = spawn(va, r.dir / "vehicle.out");
  }
  std::vector<std::string> oa = {ACT_ONBOARD_BIN, "--mavlink", "udpin:127.0.0.1:" + port, "--subject-clip",
                                 clip_path(s.clip), "--duration", std::to_string(s.film_duration), "--log",
                                 (r.dir / "log").string(), "--status", "line"};
  oa.insert(oa.end(), s.onboard_args.begin(), s.onboard_args.end());
  const pid_t onboard = spawn(oa, r.dir / "onboard.out");
  int st = 0;
  if (s.kill_at >= 0 || s.sigint_at >= 0) {
    // Filming starts ~2 s after connecting (1 s of streaming, the mode switch): watch for it.
    const fs::path out = r.dir / "onboard.out";
    const auto t0 = std::chrono::steady_clock::now();
    while (slurp(out).find("filming") == std::string::npos &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(15))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::duration<double>(s.kill_at >= 0 ? s.kill_at : s.sigint_at));
    kill(onboard, s.kill_at >= 0 ? SIGKILL : SIGINT);
  }
  if (!wait_for(onboard, s.vehicle_duration + 30, st)) {
    std::fprintf(stderr, "act_onboard did not finish\n");
    stop(onboard);
  }
  if (!wait_for(vehicle, s.vehicle_duration + 30, st)) stop(vehicle);
  r.onboard_out = slurp(r.dir / "onboard.out");
  r.vehicle_out = slurp(r.dir / "vehicle.out");
  if (fs::exists(r.dir / "log" / "summary.json")) r.summary = json::parse(slurp(r.dir / "log" / "summary.json"));
  if (fs::exists(r.dir / "vehicle.json")) r.vehicle = json::parse(slurp(r.dir / "vehicle.json"));
  if (fs::exists(r.dir / "truth.csv")) r.truth = read_truth(r.dir / "truth.csv");
  return r;
}

// ---- the subject where act_onboard placed it --------------------------------------------------
struct Subject {
  act::sim::ClipReplay clip;
  act::sim::ClipPlacement place;
  double filming_ms = 0;
  V3 home = V3::Zero();
  explicit Subject(const std::string& name, const json& summary)
      : clip(act::mocap::resample(act::mocap::load_clip(clip_path(name)), 25.0)) {
    const json& p = summary.at("placement");
    place.yaw = p.at("yaw");
    for (int i = 0; i < 3; ++i) {
      place.pivot[i] = p.at("pivot")[i];
      place.shift[i] = p.at("shift")[i];
      home[i] = summary.at("home_ned")[i];
    }
    filming_ms = summary.at("filming_started_autopilot_ms");
  }
  /// The true pose at the vehicle's time_boot_ms.
  act::SkeletonFrame<double> at(double time_boot_ms) const {
    act::SkeletonFrame<double> raw, out;
    clip.pose_at(std::max(0.0, (time_boot_ms - filming_ms) * 1e-3), raw);
    place.apply(raw, out);
    return out;
  }
  V3 world(const Truth& t, std::size_t r) const {  // NED truth -> W
    return act::frames::ned_to_enu<double>(V3(t.num(r, "x"), t.num(r, "y"), t.num(r, "z")) - home);
  }
};

/// First row at or after time_boot_ms where `pred` holds; -1 if none.
template <class P>
long first_row(const Truth& t, P pred, double from_ms = 0) {
  for (std::size_t r = 0; r < t.size(); ++r)
    if (t.num(r, "time_boot_ms") >= from_ms && pred(r)) return static_cast<long>(r);
  return -1;
}

bool offboard(const Truth& t, std::size_t r) { return t.str(r, "offboard") == "1"; }

/// The time_boot_ms of the last setpoint the vehicle received (its counter's last increase).
double last_setpoint_ms(const Truth& t) {
  double last = -1, count = -1;
  for (std::size_t r = 0; r < t.size(); ++r)
    if (t.num(r, "setpoints_received") > count) {
      count = t.num(r, "setpoints_received");
      last = t.num(r, "time_boot_ms") - 1000 * t.num(r, "setpoint_age_s");
    }
  return last;
}

double act_sim_within30(const std::string& clip, double start_height) {
  const fs::path out = fs::path(ACT_TEST_WORK_DIR) / ("act_sim_" + clip);
  fs::remove_all(out);
  const pid_t p = spawn({ACT_SIM_BIN, "--clip", clip_path(clip), "--systems", "act", "--out", out.string(), "-q",
                         "--no-plots", "--start-height", std::to_string(start_height)},
                        fs::path(ACT_TEST_WORK_DIR) / ("act_sim_" + clip + ".out"));
  int st = 0;
  if (!wait_for(p, 120, st)) stop(p);
  const json j = json::parse(slurp(out / "summary.json"));
  return j.at(0).at("fraction_within_30deg");
}

bool best_view_axis(const act::SkeletonFrame<double>& f, V3& axis) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  axis = d.best_view_axis();
  return true;
}

// ---- scenarios ------------------------------------------------------------------------------------
// The autopilot's clock as act_onboard estimated it against the truth: act_vehicle_sim's boot
// on the same steady clock (both processes read CLOCK_MONOTONIC), so offset_s must equal
// boot_steady_s: within 2 ms by TIMESYNC; by the fallback late by the minimum latency
// (loopback UDP + the link's receive thread + the sim's send loop), never early.
void check_clock(const Run& r, bool timesync) {
  if (!r.summary.contains("clock") || !r.vehicle.contains("boot_steady_s")) {
    ACT_CHECK(!"act_onboard's summary has clock, act_vehicle_sim's boot_steady_s");
    return;
  }
  const json& c = r.summary.at("clock");
  const double truth = r.vehicle.at("boot_steady_s");
  const double err = c.at("offset_s").is_number() ? double(c.at("offset_s")) - truth : 1e9;
  std::printf("clock: %s, offset error %.3f ms, %d replies, rtt min %.3f ms\n", std::string(c.at("status")).c_str(),
              err * 1e3, int(c.at("timesync_replies")), double(c.at("rtt_min_s")) * 1e3);
  ACT_CHECK(c.at("status") == (timesync ? "timesync" : "fallback"));
  if (timesync) ACT_CHECK(std::abs(err) < 2e-3);
  else ACT_CHECK(err > -0.5e-3 && err < 20e-3);
}

// The bound on the vehicle's speed and acceleration over the filming limits (1.5 m/s, 2.5 m/s^2):
// 1, unless act_onboard logged an escape faster than filming (summary.json fast_escape_frames).
double limit_scale(const Run& r) {
  return r.summary.value("fast_escape_frames", -1L) > 0 ? kEmergencyScale : 1.0;
}

// What the vehicle's truth log says about a flight while in offboard (flight_*, cameras_sim).
struct FlightStats {
  bool judged = false;
  double streamed_before = 0, median_rate = 0, max_age = 0, max_v = 0, max_a = 0, min_d = 1e9, min_joint = 1e9, within = 0;
  long n_angle = 0;
  int machine_stalls = 0;
};

FlightStats judge_flight(const Run& r, const std::string& clip, double film_duration) {
  FlightStats f;
  const Truth& t = r.truth;
  const Subject subject(clip, r.summary);
  // Offboard only after >= 1 s of streaming (the vehicle's counters).
  const long off = first_row(t, [&](std::size_t i) { return offboard(t, i); });
  const long first_sp = first_row(t, [&](std::size_t i) { return t.num(i, "setpoints_received") > 0; });
  ACT_CHECK(off > 0 && first_sp >= 0);
  if (off <= 0 || first_sp < 0) return f;
  f.streamed_before = (t.num(off, "time_boot_ms") - t.num(first_sp, "time_boot_ms")) * 1e-3;
  // While in offboard: setpoint rate per second and the largest gap (the vehicle's age column).
  double &max_age = f.max_age, &max_v = f.max_v, &max_a = f.max_a, &min_d = f.min_d, &min_joint = f.min_joint;
  std::vector<double> per_second;
  double window_start = -1, window_count = 0;
  long& n_angle = f.n_angle;
  long n_within = 0;
  double next_angle_ms = 0;
  std::size_t last_off = static_cast<std::size_t>(off);
  const double film_end_ms = subject.filming_ms + 1000 * film_duration;
  // The vehicle's own lateness: how far behind its simulated time it wrote a row (its loop runs
  // on the steady clock; a late row means the vehicle process itself was not running). A gap
  // the vehicle saw while it was itself stalled is the machine's (both processes stopped: seen
  // on this shared 2-core VM under load, even for SCHED_FIFO threads), not act's stream.
  double offset = 1e9;
  for (std::size_t i = 0; i < t.size(); ++i) offset = std::min(offset, t.num(i, "t_s") - 1e-3 * t.num(i, "time_boot_ms"));
  auto late = [&](std::size_t i) { return t.num(i, "t_s") - 1e-3 * t.num(i, "time_boot_ms") - offset; };
  int& machine_stalls = f.machine_stalls;
  for (std::size_t i = static_cast<std::size_t>(off); i < t.size(); ++i) {
    const double ms = t.num(i, "time_boot_ms");
    if (!offboard(t, i) || ms > film_end_ms) break;  // filming ends with the exit hold / hand-back
    last_off = i;
    const double age = t.num(i, "setpoint_age_s");
    if (age > 0.1) {  // was the vehicle itself stalled during this gap?
      double worst_late = 0;
      for (std::size_t k = i; k > static_cast<std::size_t>(off) && 1e-3 * (ms - t.num(k, "time_boot_ms")) <= age; --k)
        worst_late = std::max(worst_late, late(k));
      if (worst_late >= 0.05) {
        if (t.num(i - 1, "setpoint_age_s") <= 0.1) ++machine_stalls;
        continue;
      }
    }
    max_age = std::max(max_age, age);
    if (window_start < 0) window_start = ms, window_count = t.num(i, "setpoints_received");
    if (ms - window_start >= 1000) {
      per_second.push_back((t.num(i, "setpoints_received") - window_count) * 1000 / (ms - window_start));
      window_start = ms;
      window_count = t.num(i, "setpoints_received");
    }
    max_v = std::max(max_v, V3(t.num(i, "vx"), t.num(i, "vy"), t.num(i, "vz")).norm());
    max_a = std::max(max_a, V3(t.num(i, "ax"), t.num(i, "ay"), t.num(i, "az")).norm());
    const act::SkeletonFrame<double> pose = subject.at(ms);
    const V3 p = subject.world(t, i);
    V3 c = V3::Constant(std::nan(""));
    if (act::centroid(pose, c)) min_d = std::min(min_d, (p - c).norm());
    for (int j = 0; j < act::kJointCount; ++j)
      if (pose.valid.test(static_cast<std::size_t>(j))) min_joint = std::min(min_joint, (p - pose.positions.col(j)).norm());
    V3 axis;
    if (ms >= next_angle_ms && ms >= subject.filming_ms && best_view_axis(pose, axis)) {  // 25 Hz, like act_sim
      next_angle_ms = ms + 40;
      const double a = act::sim::angle_to_axis_deg(p, c, axis);
      if (std::isfinite(a)) {
        ++n_angle;
        n_within += a <= 30.0;
      }
    }
  }
  std::sort(per_second.begin(), per_second.end());
  // A short clip (35_17 is 1.4 s) has too few whole seconds for a median: the mean over the span.
  const double span_rate = (t.num(last_off, "setpoints_received") - t.num(off, "setpoints_received")) * 1000 /
                           std::max(1.0, t.num(last_off, "time_boot_ms") - t.num(off, "time_boot_ms"));
  f.median_rate = per_second.size() < 3 ? span_rate : per_second[per_second.size() / 2];
  f.within = n_angle ? double(n_within) / n_angle : 0;
  f.judged = true;
  return f;
}

void flight(const std::string& clip) {
  // Start like act_sim: 1.5 m above the subject's centre (the vehicle hovers in POSCTL there).
  const act::sim::ClipReplay probe(act::mocap::resample(act::mocap::load_clip(clip_path(clip)), 25.0));
  V3 c0;
  act::centroid(probe.frame(0), c0);
  const double start_alt = c0.z() + 1.5;
  Setup s;
  s.clip = clip;
  s.film_duration = probe.duration();
  s.vehicle_duration = s.film_duration + 8;
  s.vehicle_args = {"--start-airborne", std::to_string(start_alt)};
  s.onboard_args = {"--handover", "request", "--on-exit", "hold"};
  const Run r = fly("flight_" + clip, s);
  ACT_CHECK(r.summary.value("offboard_entered", false));
  check_clock(r, true);
  if (!r.summary.contains("placement") || r.truth.size() == 0) {
    std::fprintf(stderr, "no placement / truth:\n%s\n%s\n", r.onboard_out.c_str(), r.vehicle_out.c_str());
    ACT_CHECK(false);
    return;
  }
  const FlightStats f = judge_flight(r, clip, s.film_duration);
  ACT_CHECK(f.judged);
  if (!f.judged) return;
  ACT_CHECK(f.streamed_before >= 1.0);
  const double streamed_before = f.streamed_before, median_rate = f.median_rate, max_age = f.max_age, min_d = f.min_d,
               min_joint = f.min_joint, max_v = f.max_v, max_a = f.max_a, within = f.within;
  const long n_angle = f.n_angle;
  const int machine_stalls = f.machine_stalls;
  const double sim_within = act_sim_within30(clip, start_alt - c0.z());
  std::printf("%s: streamed %.2f s before offboard; setpoints %.1f Hz median, largest age %.3f s; min distance %.2f m "
              "(nearest joint %.2f m); max |v| %.2f m/s, max |a| %.2f m/s^2; within 30 deg %.1f%% (act_sim %.1f%%, %ld frames)\n",
              clip.c_str(), streamed_before, median_rate, max_age, min_d, min_joint, max_v, max_a, 100 * within,
              100 * sim_within, n_angle);
  std::printf("%s: %d gap(s) over 100 ms while the vehicle process itself was stalled (the machine, not act's stream)\n",
              clip.c_str(), machine_stalls);
  ACT_CHECK(median_rate >= 45);
  ACT_CHECK(max_age <= 0.1);   // every gap act is responsible for
  ACT_CHECK(machine_stalls <= 3);
  ACT_CHECK(min_d >= 2.0);
  // The plan keeps 1.5 m/s and 2.5 m/s^2 while filming, an emergency escape kEmergencyScale
  // times that; the vehicle's cascade tracks it with a lag and overshoot.
  std::printf("%s: %ld frames of escapes faster than filming\n", clip.c_str(), r.summary.value("fast_escape_frames", -1L));
  ACT_CHECK(r.summary.value("fast_escape_frames", -1L) >= 0);
  ACT_CHECK(max_v <= limit_scale(r) * 1.5 * 1.2);
  ACT_CHECK(max_a <= limit_scale(r) * 2.5 * 1.6);
  ACT_CHECK(n_angle > 20 * s.film_duration);
  ACT_CHECK(std::abs(within - sim_within) <= 0.15);
}

// Issue 14: the salsa couple on the drone, judged from the vehicle's truth log (position, gimbal)
// against both dancers placed where act_onboard placed the subject (one transform, one take).
void flight_pair() {
  const std::string lead = "60_01", follow = "61_01";
  const act::sim::ClipReplay probe(act::mocap::resample(act::mocap::load_clip(clip_path(lead)), 25.0));
  V3 c0;
  act::centroid(probe.frame(0), c0);
  const double start_alt = c0.z() + 1.5;
  Setup s;
  s.clip = lead;
  s.film_duration = probe.duration();
  s.vehicle_duration = s.film_duration + 8;
  s.vehicle_args = {"--start-airborne", std::to_string(start_alt)};
  s.onboard_args = {"--handover", "request", "--on-exit", "hold", "--partner-clip", clip_path(follow), "--filming", "group",
                    "--perception", "stereo"};
  const Run r = fly("flight_pair", s);
  ACT_CHECK(r.summary.value("offboard_entered", false));
  if (!r.summary.contains("placement") || !r.summary.contains("pair") || r.truth.size() == 0) {
    std::fprintf(stderr, "no placement / pair / truth:\n%s\n%s\n", r.onboard_out.c_str(), r.vehicle_out.c_str());
    ACT_CHECK(false);
    return;
  }
  const FlightStats f = judge_flight(r, lead, s.film_duration);  // the lead: rate, gaps, 2 m, limits
  ACT_CHECK(f.judged);
  if (!f.judged) return;
  // The partner (same placement) and both in the filming camera's frame, at 25 Hz while in offboard.
  const Truth& t = r.truth;
  const Subject a(lead, r.summary), b(follow, r.summary);
  const act::PinholeCamera<double> camera;  // the filming camera act_sim scores (Zenmuse X3, 94 deg)
  double min_d_partner = 1e9, min_joint_partner = 1e9, next_ms = 0;
  long n = 0, n_both = 0;
  const double film_end_ms = a.filming_ms + 1000 * s.film_duration;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ms = t.num(i, "time_boot_ms");
    if (ms < a.filming_ms || !offboard(t, i)) continue;
    if (ms > film_end_ms) break;
    const V3 p = a.world(t, i);
    const act::SkeletonFrame<double> pa = a.at(ms), pb = b.at(ms);
    V3 c;
    if (act::centroid(pb, c)) min_d_partner = std::min(min_d_partner, (p - c).norm());
    for (int j = 0; j < act::kJointCount; ++j)
      if (pb.valid.test(static_cast<std::size_t>(j))) min_joint_partner = std::min(min_joint_partner, (p - pb.positions.col(j)).norm());
    if (ms < next_ms) continue;
    next_ms = ms + 40;
    // The camera: the gimbal's NED heading and horizon-relative pitch (the vehicle's truth).
    const double yaw_ned = std::isfinite(t.num(i, "gimbal_yaw")) ? t.num(i, "gimbal_yaw") : t.num(i, "yaw");
    const act::CameraPose<double> cam{p, act::frames::yaw_ned_to_enu(yaw_ned), t.num(i, "gimbal_pitch")};
    ++n;
    n_both += act::sim::in_frame(pa, cam, camera, 0.0) && act::sim::in_frame(pb, cam, camera, 0.0);
  }
  const double both = n ? double(n_both) / n : 0;
  const json& P = r.summary.at("pair");
  const long switches = P.value("identity_switches", -1L);
  std::printf("flight_pair: setpoints %.1f Hz median, largest age %.3f s (%d machine stalls); min distance lead %.2f m "
              "(nearest joint %.2f m), follow %.2f m (nearest joint %.2f m); both in frame %.1f%% of %ld frames; max |v| %.2f "
              "m/s, max |a| %.2f m/s^2; identity switches %ld\n",
              f.median_rate, f.max_age, f.machine_stalls, f.min_d, f.min_joint, min_d_partner, min_joint_partner, 100 * both, n,
              f.max_v, f.max_a, switches);
  ACT_CHECK(f.streamed_before >= 1.0);
  ACT_CHECK(f.median_rate >= 45);
  ACT_CHECK(f.max_age <= 0.1);
  ACT_CHECK(f.machine_stalls <= 3);
  ACT_CHECK(f.min_d >= 2.0);
  ACT_CHECK(min_d_partner >= 2.0);
  ACT_CHECK(f.max_v <= limit_scale(r) * 1.5 * 1.2);
  ACT_CHECK(f.max_a <= limit_scale(r) * 2.5 * 1.6);
  ACT_CHECK(n > 20 * s.film_duration);
  ACT_CHECK(both >= 0.95);
  ACT_CHECK(P.value("identity", "") == "subject_tracker");
  ACT_CHECK(switches == 0);
}

double latency_ms(const json& p, const char* stage, const char* q) {
  const json& l = p.at("latency_s").at(stage);
  return l.is_null() ? std::nan("") : 1e3 * double(l.at(q));
}

// act_onboard --cameras sim: the simulated stereo camera renders the placed clip from the pose
// history's pose at each capture instant; the perception thread (stand-in detector, real SGBM)
// feeds the cinematographer. Judged like flight_* from the vehicle's truth log, plus the
// perception's rate and latency, then the recording (--record) replayed by act_perceive must give
// the same skeletons as live, byte for byte (log/skeletons.csv against the replay's CSV).
void cameras_sim() {
  const std::string clip = "135_06";
  const act::sim::ClipReplay probe(act::mocap::resample(act::mocap::load_clip(clip_path(clip)), 25.0));
  V3 c0;
  act::centroid(probe.frame(0), c0);
  const fs::path rec = fs::path(ACT_TEST_WORK_DIR) / "cameras_sim_recording";
  fs::remove_all(rec);
  Setup s;
  s.clip = clip;
  s.film_duration = probe.duration();
  s.vehicle_duration = s.film_duration + 8;
  s.vehicle_args = {"--start-airborne", std::to_string(c0.z() + 1.5)};
  s.onboard_args = {"--handover", "request", "--on-exit", "hold", "--cameras", "sim", "--record", rec.string()};
  const Run r = fly("cameras_sim", s);
  ACT_CHECK(r.summary.value("offboard_entered", false));
  if (!r.summary.contains("perception") || !r.summary.contains("placement") || r.truth.size() == 0) {
    std::fprintf(stderr, "no perception / placement / truth:\n%s\n%s\n", r.onboard_out.c_str(), r.vehicle_out.c_str());
    ACT_CHECK(false);
    return;
  }
  const FlightStats f = judge_flight(r, clip, s.film_duration);
  const json& p = r.summary.at("perception");
  // The camera is fixed to the body (no gimbal in the simulated rig): late in the clip the subject
  // walks past the drone and out of the stereo view; the subject-lost hold is then the right answer.
  long lost = 0;
  double first_lost = -1;
  for (const auto& e : r.summary.value("events", json::array()))
    if (e.at("reason") == "subject_lost") {
      if (lost++ == 0) first_lost = double(e.at("t")) - r.summary.value("filming_started_t", 0.0);
    }
  std::printf("cameras_sim: setpoints %.1f Hz median, largest age %.3f s (%d machine stalls); min distance %.2f m (nearest "
              "joint %.2f m); within 30 deg %.1f%%; subject lost %ld times (first at %.2f s of filming); max |v| %.2f m/s "
              "(%ld frames of escapes faster than filming)\n",
              f.median_rate, f.max_age, f.machine_stalls, f.min_d, f.min_joint, 100 * f.within, lost, first_lost, f.max_v,
              r.summary.value("fast_escape_frames", -1L));
  std::printf("cameras_sim: perception %ld pairs processed (%.1f Hz of the camera's %.0f Hz), %zu skeletons used; render "
              "%.1f ms/pair; latency capture->skeleton p50 %.1f ms p99 %.1f ms (capture->pair p50 %.1f, rectify %.2f, "
              "detect %.3f, depth %.1f ms); age at use p50 %.1f ms p99 %.1f ms; dropped %s\n",
              long(p.at("processed")), double(p.at("processed_rate_hz")), double(p.at("camera_rate_hz")),
              std::size_t(p.at("skeletons_used")), 1e3 * double(p.value("sim_render_mean_s", 0.0)),
              latency_ms(p, "total", "p50"), latency_ms(p, "total", "p99"), latency_ms(p, "capture_to_pair", "p50"),
              latency_ms(p, "rectify", "p50"), latency_ms(p, "detect", "p50"), latency_ms(p, "depth", "p50"),
              latency_ms(p, "age_at_use", "p50"), latency_ms(p, "age_at_use", "p99"), p.at("dropped").dump().c_str());
  ACT_CHECK(f.judged && f.streamed_before >= 1.0);
  ACT_CHECK(f.median_rate >= 45);
  ACT_CHECK(f.max_age <= 0.1);
  ACT_CHECK(f.machine_stalls <= 3);
  ACT_CHECK(f.min_d >= 2.0);
  ACT_CHECK(f.max_v <= limit_scale(r) * 1.5 * 1.2);
  ACT_CHECK(lost == 0 || first_lost >= 15.0);  // perception kept the subject while it was in view
  ACT_CHECK(std::isfinite(latency_ms(p, "total", "p50")) && std::isfinite(latency_ms(p, "total", "p99")));
  ACT_CHECK(std::isfinite(latency_ms(p, "age_at_use", "p99")));
  ACT_CHECK(double(p.at("processed_rate_hz")) >= 3.0);  // what the 2 cores give is reported above
  ACT_CHECK(long(p.at("recording").at("pairs_recorded")) >= 20);
  // The replay: act_perceive on the recording (the stand-in's recorded keypoints, the same SGBM).
  const fs::path replay = r.dir / "replay.csv";
  const pid_t pp = spawn({ACT_PERCEIVE_BIN, "--recording", rec.string(), "--csv", replay.string()}, r.dir / "replay.out");
  int st = 0;
  if (!wait_for(pp, 120, st)) stop(pp);
  const std::string live = slurp(r.dir / "log" / "skeletons.csv"), again = slurp(replay);
  const long rows = static_cast<long>(std::count(live.begin(), live.end(), '\n')) - 1;
  std::printf("cameras_sim: replay of %ld recorded pairs (%ld skeleton rows): %s\n", long(p.at("recording").at("pairs_recorded")),
              rows, live == again ? "the same skeletons, byte for byte" : "DIFFERENT");
  ACT_CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  ACT_CHECK(rows == long(p.at("recording").at("pairs_recorded")) * act::kJointCount);
  ACT_CHECK(!live.empty() && live == again);
}

// A perception that stops delivering (a camera that stalls: here a replay of a 2.5 s recording
// that ends) must end in the subject-lost failsafe, hold then land, the setpoint stream alive.
void cameras_stall() {
  const fs::path rec = fs::path(ACT_TEST_WORK_DIR) / "cameras_stall_recording";
  fs::remove_all(rec);
  Setup a;
  a.vehicle_duration = 10;
  a.film_duration = 2.5;
  a.vehicle_args = {"--start-airborne", "2.4"};
  a.onboard_args = {"--handover", "request", "--cameras", "sim", "--record", rec.string()};
  const Run ra = fly("cameras_stall_record", a);
  const long recorded = ra.summary.contains("perception") ? long(ra.summary.at("perception").at("recording").at("pairs_recorded")) : 0;
  ACT_CHECK(recorded >= 5);
  // How long the replay lasts: the recorded capture times' span (the perception ran through the
  // exit hold too). The replay starts at filming, so skeletons stop then.
  double first = std::nan(""), last = std::nan("");
  {
    std::ifstream ts(rec / "timestamps.csv");
    std::string line;
    std::getline(ts, line);
    while (std::getline(ts, line)) {
      std::stringstream ss(line);
      std::string cell;
      for (int k = 0; k < 5 && std::getline(ss, cell, ','); ++k) {
      }
      const double v = std::stod(cell);  // left_capture_s, the 5th column
      if (std::isnan(first)) first = v;
      last = v;
    }
  }
  const double span = last - first;
  ACT_CHECK(span > 1.0);
  Setup s;
  s.vehicle_duration = 18;
  s.film_duration = 30;
  s.vehicle_args = {"--start-airborne", "2.4"};
  s.onboard_args = {"--handover", "request", "--cameras", "recording:" + rec.string(), "--subject-lost-after", "5"};
  const Run r = fly("cameras_stall", s);
  const Truth& t = r.truth;
  const double fs_t = r.summary.value("filming_started_t", 0.0), fs_ms = r.summary.value("filming_started_autopilot_ms", 0.0);
  double hold_t = -1, land_t = -1;
  for (const auto& e : r.summary.value("events", json::array())) {
    if (e.at("reason") == "subject_lost" && hold_t < 0) hold_t = double(e.at("t")) - fs_t;
    if (e.at("reason") == "subject_lost_long" && land_t < 0) land_t = double(e.at("t")) - fs_t;
  }
  const long land = first_row(t, [&](std::size_t i) { return t.str(i, "mode") == "AUTO.LAND"; });
  const double land_mode_t = land > 0 ? (t.num(land, "time_boot_ms") - fs_ms) * 1e-3 : -1;
  const json p = r.summary.value("perception", json::object());
  const long ended = p.contains("dropped") ? p.at("dropped").value("pair_end_of_stream", 0L) : 0;
  std::printf("cameras_stall: %ld pairs recorded over %.2f s; replayed %ld, then the stream ended (%ld empty takes); hold at %.2f s of "
              "filming, land asked at %.2f s, AUTO.LAND at %.2f s; largest setpoint gap %.3f s; landed: %s\n",
              recorded, span, p.value("processed", 0L), ended, hold_t, land_t, land_mode_t, r.summary.value("setpoint_gap_max_s", 9.0),
              t.size() && t.str(t.size() - 1, "landed") == "1" ? "yes" : "no");
  ACT_CHECK(p.value("processed", 0L) >= 3 && ended > 0);
  // no skeleton after the span: not seen after --perception-timeout (0.5 s), hold 1 s later
  ACT_CHECK(hold_t >= span + 0.5 + 1.0 - 0.3 && hold_t <= span + 0.5 + 1.0 + 0.7);
  ACT_CHECK(land_t >= 0 && std::abs(land_t - hold_t - 4.0) <= 0.1);
  ACT_CHECK(land > 0 && land_mode_t - land_t <= 0.5);
  ACT_CHECK(r.summary.value("setpoint_gap_max_s", 9.0) <= 0.15);  // never a frozen loop
  ACT_CHECK(t.size() && t.str(t.size() - 1, "landed") == "1");
}

void sigkill() {
  Setup s;
  s.vehicle_duration = 16;
  s.vehicle_args = {"--start-airborne", "2.4"};
  s.onboard_args = {"--handover", "request"};
  s.kill_at = 4.0;
  const Run r = fly("sigkill", s);
  const Truth& t = r.truth;
  const double last = last_setpoint_ms(t);
  const long loiter = first_row(t, [&](std::size_t i) { return t.str(i, "mode") == "AUTO.LOITER"; });
  ACT_CHECK(last > 0 && loiter > 0);
  if (loiter < 0) return;
  const double switch_ms = t.num(loiter, "time_boot_ms");
  std::printf("sigkill: last setpoint at %.0f ms, hold (AUTO.LOITER) at %.0f ms: %.3f s later (COM_OF_LOSS_T 1 s)\n", last,
              switch_ms, (switch_ms - last) * 1e-3);
  ACT_CHECK(switch_ms - last >= 1000 - 50);
  ACT_CHECK(switch_ms - last <= 1000 + 500);
  // And it holds: 3 s after the switch it is still (the hold's own braking done).
  const long later = first_row(t, [&](std::size_t) { return true; }, switch_ms + 3000);
  ACT_CHECK(later > 0 && V3(t.num(later, "vx"), t.num(later, "vy"), t.num(later, "vz")).norm() < 0.1);
  ACT_CHECK(!fs::exists(r.dir / "log" / "summary.json"));  // killed: nothing written, nothing needed
}

void subject_dropout() {
  Setup s;
  s.vehicle_duration = 18;
  s.film_duration = 30;
  s.vehicle_args = {"--start-airborne", "2.4"};
  s.onboard_args = {"--handover", "request", "--inject-subject-dropout", "2:30", "--subject-lost-after", "5"};
  const Run r = fly("subject_dropout", s);
  const Truth& t = r.truth;
  const double fs_ms = r.summary.value("filming_started_autopilot_ms", 0.0), fs_t = r.summary.value("filming_started_t", 0.0);
  double hold_t = -1, land_t = -1;
  for (const auto& e : r.summary.value("events", json::array())) {
    if (e.at("reason") == "subject_lost" && hold_t < 0) hold_t = double(e.at("t")) - fs_t;
    if (e.at("reason") == "subject_lost_long" && land_t < 0) land_t = double(e.at("t")) - fs_t;
  }
  // Nobody from 2 s of filming: the refiner bridges up to ~0.6 s with its prediction, then
  // 1 s of no subject -> hold; 5 s -> land.
  ACT_CHECK(hold_t >= 3.0 && hold_t <= 3.7);
  ACT_CHECK(land_t >= 0 && std::abs(land_t - hold_t - 4.0) <= 0.1);
  const long held = first_row(t, [&](std::size_t) { return true; }, fs_ms + 1000 * (hold_t + 1.5));
  const double v_held = held > 0 ? V3(t.num(held, "vx"), t.num(held, "vy"), t.num(held, "vz")).norm() : 1e9;
  const long land = first_row(t, [&](std::size_t i) { return t.str(i, "mode") == "AUTO.LAND"; });
  const double land_mode_t = land > 0 ? (t.num(land, "time_boot_ms") - fs_ms) * 1e-3 : -1;
  std::printf("subject_dropout: hold at %.2f s of filming (|v| %.3f m/s 1.5 s later, in offboard), land asked at %.2f s, "
              "AUTO.LAND at %.2f s; landed at the end: %s\n",
              hold_t, v_held, land_t, land_mode_t, t.size() && t.str(t.size() - 1, "landed") == "1" ? "yes" : "no");
  ACT_CHECK(v_held < 0.15 && held > 0 && offboard(t, static_cast<std::size_t>(held)));
  ACT_CHECK(land > 0 && land_mode_t - land_t <= 0.5);
  ACT_CHECK(t.size() && t.str(t.size() - 1, "landed") == "1");
}

// The pilot flicks the mode switch at 7 s. act learns it from the HEARTBEAT: PX4 sends it at a
// constant 1 Hz (the change shows up to 1 s late), ArduPilot at once on a mode change. Either
// way no setpoint may leave act 100 ms after that HEARTBEAT, and act never asks for the mode back.
void pilot_takeover(bool ardupilot) {
  Setup s;
  s.vehicle_duration = 14;
  s.vehicle_args = {"--start-airborne", "2.4", "--event", "7:pilot_posctl"};
  s.onboard_args = {"--handover", "request"};
  if (ardupilot) {
    s.vehicle_args.insert(s.vehicle_args.end(), {"--autopilot", "ardupilot", "--timesync", "ignore"});
    s.onboard_args.insert(s.onboard_args.end(), {"--autopilot", "ardupilot"});
  }
  const Run r = fly(ardupilot ? "pilot_takeover_ardupilot" : "pilot_takeover", s);
  check_clock(r, !ardupilot);  // the ArduPilot run's vehicle ignores TIMESYNC: the fallback
  const json& v = r.vehicle;
  ACT_CHECK(!v.is_null() && !v.at("pilot_takeover_s").is_null() && !v.at("pilot_takeover_reported_s").is_null());
  if (v.is_null() || v.at("pilot_takeover_s").is_null() || v.at("pilot_takeover_reported_s").is_null()) return;
  const double takeover = v.at("pilot_takeover_s"), reported = v.at("pilot_takeover_reported_s");
  const long after = v.at("setpoints_after_takeover");
  const double last = v.at("last_setpoint_after_takeover_s").is_null() ? takeover : double(v.at("last_setpoint_after_takeover_s"));
  std::printf("pilot_takeover (%s): at %.3f s, reported by HEARTBEAT at %.3f s; %ld setpoints after the switch, the last "
              "%.3f s after the HEARTBEAT; act: %s\n",
              ardupilot ? "ardupilot" : "px4", takeover, reported, after, last - reported,
              r.summary.value("final_state", std::string("?")).c_str());
  ACT_CHECK(reported - takeover <= (ardupilot ? 0.01 : 1.0 + 0.05));
  ACT_CHECK(last - reported <= 0.1);
  ACT_CHECK(v.at("offboard_requests_after_takeover") == 0);
  ACT_CHECK(r.summary.value("final_state", std::string()) == "pilot_override");
}

void link_cut() {
  Setup s;
  s.vehicle_duration = 16;
  s.vehicle_args = {"--start-airborne", "2.4", "--event", "6:link_cut", "--event", "9:link_restore"};
  s.onboard_args = {"--handover", "request"};
  const Run r = fly("link_cut", s);
  const Truth& t = r.truth;
  ACT_CHECK(r.summary.value("final_state", std::string()) == "link_lost");
  bool timeout = false;
  for (const auto& e : r.summary.value("events", json::array())) timeout = timeout || e.at("reason") == "heartbeat_timeout";
  ACT_CHECK(timeout);
  // After the link returns (9 s) no setpoint ever arrives again.
  const long restore = first_row(t, [&](std::size_t) { return true; }, 9000);
  const double at_restore = restore > 0 ? t.num(restore, "setpoints_received") : -1;
  const double at_end = t.size() ? t.num(t.size() - 1, "setpoints_received") : -2;
  std::printf("link_cut: setpoints at the restore %.0f, at the end %.0f; act: %s\n", at_restore, at_end,
              r.summary.value("final_state", std::string("?")).c_str());
  ACT_CHECK(restore > 0 && at_end == at_restore);
}

void geofence() {
  Setup s;
  s.vehicle_duration = 22;
  s.film_duration = 14;
  s.clip = "35_17";  // the runner pushes the drone back, out of a small fence
  s.vehicle_args = {"--start-airborne", "2.4"};
  s.onboard_args = {"--handover", "request", "--geofence-radius", "3"};
  const Run r = fly("geofence", s);
  const Truth& t = r.truth;
  const V3 home(r.summary.value("home_ned", json::array({0, 0, 0}))[0], r.summary.value("home_ned", json::array({0, 0, 0}))[1], 0);
  double max_r = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (offboard(t, i)) max_r = std::max(max_r, std::hypot(t.num(i, "x") - home.x(), t.num(i, "y") - home.y()));
  std::printf("geofence: largest distance from home in offboard %.2f m (fence 3 m); %ld segments refused\n", max_r,
              r.summary.value("segments_refused", 0L));
  ACT_CHECK(max_r <= 3.0 + 0.3);
  ACT_CHECK(r.summary.value("segments_refused", 0L) > 0);
}

void low_battery() {
  Setup s;
  s.vehicle_duration = 16;
  s.vehicle_args = {"--start-airborne", "2.4", "--battery-start", "18", "--battery-drain", "60"};
  s.onboard_args = {"--handover", "request"};
  const Run r = fly("low_battery", s);
  const Truth& t = r.truth;
  const long land = first_row(t, [&](std::size_t i) { return t.str(i, "mode") == "AUTO.LAND"; });
  ACT_CHECK(land > 0);
  if (land > 0) {
    std::printf("low_battery: AUTO.LAND at battery %.3f\n", t.num(land, "battery"));
    ACT_CHECK(t.num(land, "battery") <= 0.15 + 0.01);
  }
  bool low = false;
  for (const auto& e : r.summary.value("events", json::array())) low = low || e.at("reason") == "low_battery";
  ACT_CHECK(low);
}

void sigint() {
  Setup s;
  s.vehicle_duration = 16;
  s.vehicle_args = {"--start-airborne", "2.4"};
  s.onboard_args = {"--handover", "request", "--on-exit", "land"};
  s.sigint_at = 4.0;
  const Run r = fly("sigint", s);
  const Truth& t = r.truth;
  ACT_CHECK(r.summary.value("exit_reason", std::string()) == "sigint");
  double hold_t = -1;
  for (const auto& e : r.summary.value("events", json::array()))
    if (e.at("state") == "exit_hold") hold_t = e.at("t");
  const long land = first_row(t, [&](std::size_t i) { return t.str(i, "mode") == "AUTO.LAND"; });
  ACT_CHECK(hold_t > 0 && land > 0);
  const double fs_ms = r.summary.value("filming_started_autopilot_ms", 0.0), fs_t = r.summary.value("filming_started_t", 0.0);
  if (land > 0 && hold_t > 0) {
    const double land_after_hold = (t.num(land, "time_boot_ms") - fs_ms) * 1e-3 - (hold_t - fs_t);
    std::printf("sigint: exit hold, AUTO.LAND %.2f s later (exit_hold_s 2)\n", land_after_hold);
    ACT_CHECK(land_after_hold >= 1.9 && land_after_hold <= 2.6);
  }
}

// The camera loop stops for 5 s at 3 s of filming: act holds for 2 s after 0.5 s without a frame,
// then stops streaming; the vehicle's own offboard-loss action (COM_OF_LOSS_T, 1 s) takes over.
void planner_stall() {
  Setup s;
  s.vehicle_duration = 16;
  s.vehicle_args = {"--start-airborne", "2.4"};
  s.onboard_args = {"--handover", "request", "--inject-planner-stall", "3:5"};
  const Run r = fly("planner_stall", s);
  const Truth& t = r.truth;
  const double fs_ms = r.summary.value("filming_started_autopilot_ms", 0.0);
  const double last = last_setpoint_ms(t);
  const long loiter = first_row(t, [&](std::size_t i) { return t.str(i, "mode") == "AUTO.LOITER"; });
  ACT_CHECK(loiter > 0);
  if (loiter < 0) return;
  const double stop_at = (last - fs_ms) * 1e-3, loiter_at = (t.num(loiter, "time_boot_ms") - fs_ms) * 1e-3;
  std::printf("planner_stall: last setpoint at %.2f s of filming (stall at 3 s + 0.5 s + 2 s hold), AUTO.LOITER at %.2f s\n",
              stop_at, loiter_at);
  ACT_CHECK(stop_at >= 5.4 && stop_at <= 5.8);
  ACT_CHECK(loiter_at - stop_at >= 0.95 && loiter_at - stop_at <= 1.5);
  ACT_CHECK(r.summary.value("final_state", std::string()) == "planner_stalled");
  // During the hold the vehicle tracked one fixed point (the setpoint it tracks, from its log),
  // and braked: slower than 0.1 m/s within 1.5 s.
  double spread = 0, slowest = 1e9;
  V3 first = V3::Constant(std::nan(""));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ft = (t.num(i, "time_boot_ms") - fs_ms) * 1e-3;
    if (ft < 3.6 || ft > stop_at - 0.1) continue;
    const V3 sp(t.num(i, "sp_x"), t.num(i, "sp_y"), t.num(i, "sp_z"));
    if (!first.allFinite()) first = sp;
    spread = std::max(spread, (sp - first).norm());
    if (ft <= 5.0) slowest = std::min(slowest, V3(t.num(i, "vx"), t.num(i, "vy"), t.num(i, "vz")).norm());
  }
  std::printf("planner_stall: hold setpoint moved %.4f m; slowest %.3f m/s by 1.5 s into the hold\n", spread, slowest);
  ACT_CHECK(first.allFinite() && spread < 1e-3);
  ACT_CHECK(slowest < 0.1);
}

void node_autopilot() {
  Setup s;
  s.node = true;
  s.vehicle_duration = 14;
  s.film_duration = 8;
  s.onboard_args = {"--handover", "request"};
  const Run r = fly("node_autopilot", s);
  const json log = json::parse(slurp(r.dir / "node.json"));
  std::vector<double> t;
  for (const auto& sp : log.at("setpoints"))
    if (sp.at("main") == 6) t.push_back(sp.at("t"));
  std::vector<double> gaps;
  for (std::size_t i = 1; i < t.size(); ++i) gaps.push_back(t[i] - t[i - 1]);
  std::sort(gaps.begin(), gaps.end());
  const double median = gaps.empty() ? 0 : 1 / gaps[gaps.size() / 2], worst = gaps.empty() ? 1 : gaps.back();
  std::printf("node_autopilot: %zu setpoints in OFFBOARD, %.1f Hz median, largest gap %.3f s; node-mavlink parsed %d "
              "frames, %d unknown, %d offboard refusals; act: %s\n",
              t.size(), median, worst, int(log.at("parsed")), int(log.at("unknown")), int(log.at("offboard_refusals")),
              r.summary.value("final_state", std::string("?")).c_str());
  ACT_CHECK(t.size() > 45 * 7);
  // Timing is asserted against act_vehicle_sim (flight_*); here the receive times are node's
  // event loop (a garbage collector and 5 ms timers), so only the rate and coarse gaps.
  ACT_CHECK(median >= 45 && worst <= 0.25);
  ACT_CHECK(log.at("unknown") == 0);
  ACT_CHECK(log.at("offboard_refusals") == 0);  // the 1 s of streaming came first
  ACT_CHECK(log.at("intervals").at("32") == 20000);
  ACT_CHECK(r.summary.value("final_state", std::string()) == "handed_back");
  bool masks = true;
  for (const auto& sp : log.at("setpoints")) masks = masks && sp.at("mask") == 0x0800 && sp.at("frame") == 1;
  ACT_CHECK(masks);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: test_onboard_closed_loop SCENARIO [CLIP]\n");
    return 2;
  }
  const std::string sc = argv[1];
  // One UDP port per scenario, so CTest may run them side by side.
  const std::map<std::string, int> ports = {{"flight", 14710}, {"sigkill", 14720}, {"subject_dropout", 14730},
                                            {"pilot_takeover", 14740}, {"pilot_takeover_ardupilot", 14745}, {"link_cut", 14750}, {"geofence", 14760},
                                            {"low_battery", 14770}, {"sigint", 14780}, {"planner_stall", 14785}, {"node_autopilot", 14790},
                                            {"cameras_sim", 14820}, {"cameras_stall", 14830}, {"flight_pair", 14840}};
  g_port = ports.count(sc) ? ports.at(sc) + (argc > 2 ? static_cast<int>(std::hash<std::string>{}(argv[2]) % 9) : 0) : 14799;
  act::test::data_dir("ACT_MOCAP_DIR");
  if (sc == "flight") flight(argc > 2 ? argv[2] : "135_06");
  else if (sc == "sigkill") sigkill();
  else if (sc == "subject_dropout") subject_dropout();
  else if (sc == "pilot_takeover") pilot_takeover(false);
  else if (sc == "pilot_takeover_ardupilot") pilot_takeover(true);
  else if (sc == "link_cut") link_cut();
  else if (sc == "geofence") geofence();
  else if (sc == "low_battery") low_battery();
  else if (sc == "sigint") sigint();
  else if (sc == "planner_stall") planner_stall();
  else if (sc == "node_autopilot") node_autopilot();
  else if (sc == "cameras_sim") cameras_sim();
  else if (sc == "cameras_stall") cameras_stall();
  else if (sc == "flight_pair") flight_pair();
  else {
    std::fprintf(stderr, "unknown scenario %s\n", sc.c_str());
    return 2;
  }
  return act::test::finish();
}
