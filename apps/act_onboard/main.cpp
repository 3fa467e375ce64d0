// act_onboard: the example app on the drone. Connects to a PX4 / ArduPilot autopilot over
// MAVLink v2 (UDP or serial), takes over in offboard / guided mode when the pilot allows it
// (or, with --arm, arms and takes off itself), films the subject with the ACT cinematographer,
// streams its plan as setpoints at 50 Hz, aims the gimbal, and gives control back safely
// whenever anything goes wrong (act::onboard::OffboardSession; docs/onboard.md).
//
// The subject here is a CMU MoCap clip replayed in real time (--subject-clip), placed like
// act_sim's start, 4 m in front of the drone where filming starts, and seen through the
// simulator's perception models (--perception perfect|stereo) from the vehicle's reported pose,
// or, with --cameras sim|live|sbs:|recording:, made from stereo images by the perception thread
// (perception_thread.hpp; docs/onboard.md "Cameras on the drone"); --record DIR keeps them.
//
//   act_vehicle_sim &                                        (a simulated PX4-like vehicle)
//   act_onboard --subject-clip 135_06 --handover request --log out
//
// Threads: the control loop (this thread, SCHED_FIFO when allowed: link in, session, setpoints
// out, status line) owns the session; the camera loop (perception + Cinematographer at 25 Hz)
// talks to it through a one-slot mailbox the control loop only ever try-locks, so a camera
// thread preempted inside it can delay a setpoint by one 5 ms turn, never block the stream.
#include <act/cinematographer/cinematographer.hpp>
#include <act/cinematographer/group.hpp>
#include <act/cinematographer/tracked_group.hpp>
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/onboard/mavlink_connection.hpp>
#include <act/onboard/offboard_session.hpp>
#include <act/sim/clip_placement.hpp>
#include <act/sim/clip_replay.hpp>
#include <act/sim/metrics.hpp>
#include <act/sim/perception_model.hpp>
#include <act/viewpoint/view_descriptor.hpp>

#include "onboard_log.hpp"
#include "perception_thread.hpp"

#include <act_apps/cli.hpp>
#include <act_apps/clips.hpp>
#include <act_apps/output.hpp>

#include <CLI/CLI.hpp>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
namespace ob = act::onboard;
namespace cin = act::cinematographer;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int s) { g_signal.store(s); }

// The setpoint stream is a real-time job (PX4 drops out of offboard after COM_OF_LOSS_T without
// it): the control loop asks for SCHED_FIFO, as flight software on a companion computer does.
// Without the privilege (CAP_SYS_NICE) it runs at normal priority; summary.json says which.
bool make_realtime(int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
}

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

struct Window {  // a fault injected over [start, start + length) of filming time
  double start = -1, length = 0;
  bool contains(double t) const { return start >= 0 && t >= start && t < start + length; }
};

/// START:DURATION (s) -> a window; false when malformed.
bool parse_window(const std::string& s, Window& w) {
  const auto colon = s.find(':');
  if (colon == std::string::npos) return false;
  double a = 0, b = 0;
  if (!act::apps::detail::read_double(s.substr(0, colon), a) || !act::apps::detail::read_double(s.substr(colon + 1), b))
    return false;
  if (!(a >= 0) || !(b > 0) || !std::isfinite(a) || !std::isfinite(b)) return false;
  w.start = a;
  w.length = b;
  return true;
}

CLI::Validator window_check(const std::string& option) {
  return CLI::Validator(
      [option](std::string& s) -> std::string {
        Window w;
        return parse_window(s, w) ? std::string() : "expects START:DURATION in seconds (START >= 0, DURATION > 0), got '" + s + "'";
      },
      "START:DURATION", "WINDOW");
}

bool best_view_axis(const act::SkeletonFrame<double>& f, Eigen::Vector3d& axis) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  axis = d.best_view_axis();
  return true;
}

struct Options {
  std::string mavlink = "udpin:0.0.0.0:14540";
  std::string autopilot = "px4";
  std::string clip = "synthetic:walker";
  std::string partner_clip;        // issue 14: the partner, same take and capture frame as --subject-clip
  std::string filming = "group";   // with --partner-clip: group (the pair's view) or target (the subject, the partner an obstacle)
  std::string perception = "perfect";
  double perception_latency = 0;
  double duration = 0;  // 0: the clip's length
  std::string log_dir;
  bool arm = false;
  double takeoff_alt = 0;
  std::string handover = "pilot";
  std::string on_exit = "hold";
  std::string gimbal = "auto";
  double distance = 4.0;
  double setpoint_rate = 50;
  double fence_radius = 50, fence_max_alt = 30, fence_min_alt = 0.5;
  double low_battery = 0.15;
  double hold_after = 1, lost_after = 10;
  double connect_timeout = 60;
  int sysid = 1, compid = 191;
  std::string status = "auto";
  std::string stall_arg, dropout_arg;
  std::uint64_t seed = 1;
  bool no_realtime = false;
  act_onboard::CamerasOptions cam;  // --cameras ...: the perception thread (empty: the MoCap truth)
  double perception_timeout = 0.5;
  double tracking_allowance = 0.3;  // m over r_s: the sphere the plans keep covers the vehicle, not only its reference
  double escape_limit_scale = 1;  // an escape's speed / acceleration limits over the filming ones (EscapeParams::limit_scale)
  double escape_emergency_scale = 1.5;  // the same, only when the sphere would break otherwise (emergency_limit_scale)
  std::string heading = "auto";  // the body's yaw: paper, face-subject, auto (face-subject with --cameras)
};

// What the two loops exchange. The camera loop locks; the control loop only try-locks.
struct Mailbox {
  std::mutex mutex;
  ob::PlanSnapshot snapshot;                  // control -> camera: the latest plan and state
  bool frame_ready = false;                   // camera -> control: one frame, taken once
  ob::PlannerFrame frame;
  bool has_segment = false;
  act::planning::MinSnapSegment<double> segment;
  FrameRow last_row;                          // camera -> status line
};

// The camera loop: perception + Cinematographer, at the camera rate.
class CameraLoop {
 public:
  CameraLoop(const Options& o, const act::sim::ClipReplay& clip, Mailbox& mailbox, double film_s,
             act_onboard::SubjectShared& subject, act_onboard::SkeletonMail* mail, act_onboard::PerceptionThread* perception,
             const act::sim::ClipReplay* partner = nullptr)
      : o_(o), clip_(clip), partner_clip_(partner), mailbox_(mailbox), cine_(params(o)), subject_(subject), mail_(mail),
        perception_thread_(perception) {
    rng_.seed(o.seed);  // the order of the two detections (--partner-clip with the tracker)
    rows_.reserve(static_cast<std::size_t>((film_s + 60) * 30));
    if (o.perception == "stereo") {
      act::sim::StereoNoiseParams np;
      np.seed = o.seed;
      perception_ = std::make_unique<act::sim::StereoPerception>(act::sim::StereoCameraModel{}, np);
      np.seed = o.seed + 1;  // the partner's own noise stream (act_sim's)
      partner_perception_ = std::make_unique<act::sim::StereoPerception>(act::sim::StereoCameraModel{}, np);
    } else {
      perception_ = std::make_unique<act::sim::PerfectPerception>();
      partner_perception_ = std::make_unique<act::sim::PerfectPerception>();
    }
    if (partner_clip_ != nullptr) {  // the pair: the GroupCinematographer, identity from the tracker with stereo noise
      Group::Params gp;
      gp.loop = params(o);
      gp.mode = o.filming == "target" ? cin::GroupMode::target : cin::GroupMode::group;
      gp.target = 0;  // index 0: the subject (labelled), or the person the drone faces at the start (tracked)
      group_ = std::make_unique<Group>(gp);
      if (o.perception == "stereo") tracked_ = std::make_unique<Tracked>();
    }
    if (!o.stall_arg.empty()) parse_window(o.stall_arg, stall_);  // checked at parse
    if (!o.dropout_arg.empty()) parse_window(o.dropout_arg, dropout_);
  }

  static cin::CinematographerParams<double> params(const Options& o) {
    cin::CinematographerParams<double> p;  // the paper's values, act's retreat and escape
    p.viewpoint.ground_z = 0;              // W's origin is home, on the ground
    p.viewpoint.min_height = std::max(p.viewpoint.min_height, o.fence_min_alt + 0.3);  // inside the geofence
    // The planner certifies r_s on the reference; the vehicle flies it to within its tracking
    // error (the simulated PX4 here: p99 0.22 m, up to 0.15 m toward a walker in CI runs), so the
    // sphere the plans keep is r_s plus that allowance (docs/onboard.md, "Safety sphere").
    p.planning.safety_radius += o.tracking_allowance;
    // Re-planned segments overshoot their targets: certified 0.1 m above the geofence floor, so
    // the session never refuses one for dipping out of the fence (ReplanParams::min_z).
    p.planning.min_z = o.fence_min_alt + 0.1;
    // Getting out of the way may be faster than filming (a brisk walker outpaces 1.5 m/s); opt-in:
    // with the body-fixed cameras a fast escape can lose the subject (docs/onboard.md).
    p.escape.limit_scale = o.escape_limit_scale;
    // ... and when an escape within those limits would still let the subject inside the sphere,
    // one at these (the vehicle's limits are higher than the filming ones; the subject may leave
    // the body-fixed cameras' view for a moment, which beats being hit).
    p.escape.emergency_limit_scale = o.escape_emergency_scale;  // no stage when <= --escape-limit-scale
    // Only when even the reference would break the sphere itself (r_s, not r_s + allowance): in
    // the allowance the faster escapes cost the truth flight 135_06 ~4 points of within-30
    // (9 runs against 5) and kept no more distance.
    p.escape.emergency_radius = cin::CinematographerParams<double>{}.planning.safety_radius;
    // The stereo rig that perceives the subject is fixed to the body: with the paper's heading
    // (the viewpoint's yaw over the segment's time) a walker crossing the view left the rig's
    // field (yaw 38 deg off the subject's bearing, subject lost at 10-14 s in several
    // --cameras sim runs); the body then faces the subject on the yaw's own time (act_sim
    // --heading face-subject). Without cameras (the MoCap truth) the paper's, as act_sim.
    const bool face = o.heading == "face-subject" || (o.heading == "auto" && !o.cam.cameras.empty());
    if (face) {
      p.heading = cin::Heading::face_subject;
      p.planning.yaw_timing = act::planning::YawTiming::own;
    }
    return p;
  }

  void run(const std::atomic<bool>& stop) {
    const double period = 1.0 / cin::CinematographerParams<double>{}.camera_rate_hz;
    double next = now_s();
    bool stalled_once = false;
    ob::PlanSnapshot snap;
    while (!stop.load()) {
      next += period;
      std::this_thread::sleep_until(Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(next))));
      const double now = now_s();
      if (now > next + period) next = now;  // behind (a stall): do not try to catch up
      {
        std::lock_guard<std::mutex> lock(mailbox_.mutex);
        snap = mailbox_.snapshot;
      }
      ob::PlannerFrame pf;
      pf.now = now;
      pf.plan_version = snap.plan_version;
      has_row_ = false;
      if (snap.filming && snap.filming_started >= 0) {
        const double tf = now - snap.filming_started;
        if (!stalled_once && stall_.contains(tf)) {  // fault injection: this loop stops for a while
          stalled_once = true;
          std::this_thread::sleep_for(std::chrono::duration<double>(stall_.length));
          next = now_s();
          continue;
        }
        frame(now, tf, snap, pf);
      }
      std::lock_guard<std::mutex> lock(mailbox_.mutex);
      mailbox_.frame = pf;
      mailbox_.has_segment = pf.segment != nullptr;
      if (pf.segment != nullptr) mailbox_.segment = *pf.segment;
      mailbox_.frame_ready = true;
      if (has_row_) mailbox_.last_row = row_;
    }
  }

  /// After the loop has stopped: the placement and every frame recorded.
  void write_to(OnboardLog& log) const {
    if (placed_) log.set_placement(placement_, filming_started_);
    for (const FrameRow& r : rows_) log.add_frame(r);
    if (partner_clip_ != nullptr) {
      log.set_pair(true);
      nlohmann::json p = {{"partner_clip", o_.partner_clip}, {"filming", o_.filming},
                          {"placement", "the subject's (the same take, the same capture frame)"},
                          {"identity", tracked_ ? "subject_tracker" : "labelled"}};
      if (tracked_) {
        p["identity_switches"] = switches_;
        p["target_is_subject"] = target_is_subject_;
      }
      log.set_block("pair", p);
    }
  }

 private:
  void frame(double now, double tf, const ob::PlanSnapshot& snap, ob::PlannerFrame& pf) {
    if (!placed_) {  // the clip starts here: its first pose `distance` in front of the drone
      placement_ = act::sim::place_in_front(clip_.frame(0), snap.estimate.position, snap.estimate.yaw, o_.distance);
      placed_ = true;
      filming_started_ = snap.filming_started;
      cine_.reset();
      if (group_) group_->reset();
      if (tracked_) tracked_->reset();
      std::lock_guard<std::mutex> lock(subject_.m);  // the simulated camera films it from now on
      subject_.place = placement_;
      subject_.filming_started = filming_started_;
      subject_.placed = true;
    }
    if (mail_ != nullptr) {
      from_cameras(now, tf, snap, pf);
    } else {
      from_mocap(now, tf, snap, pf);
    }
    record_row(now, snap);
  }

  // --cameras: the perception thread's latest skeleton, used once, at its capture time. No new
  // skeleton: no update (the plan being flown stays); the subject counts as seen for
  // --perception-timeout after the last skeleton that showed it, so a perception that delivers
  // nothing (a stalled camera, a replay that ended) leads to the subject-lost failsafe.
  void from_cameras(double now, double tf, const ob::PlanSnapshot& snap, ob::PlannerFrame& pf) {
    bool fresh = false;
    double tc = 0;
    std::uint64_t seq = 0;
    {
      std::lock_guard<std::mutex> lock(mail_->m);
      if (mail_->fresh) {
        fresh = true;
        measured_ = mail_->skeleton;
        tc = mail_->t_capture;
        seq = mail_->seq;
        mail_->fresh = false;
      }
    }
    pf.segment = nullptr;
    if (fresh && tc > last_capture_ && tc <= now) {
      if (dropout_.contains(tf)) {
        measured_.valid.reset();
        measured_.positions.setConstant(std::numeric_limits<double>::quiet_NaN());
      }
      cine_.update(tc, measured_, now, snap.plan.reference(now), out_);
      last_capture_ = tc;
      last_fresh_ = now;
      perception_thread_->add_use(seq, now - tc);
      seen_ = out_.status != cin::CinematographerStatus::no_subject && out_.status != cin::CinematographerStatus::rejected_time;
      pf.segment = out_.has_segment() ? &out_.segment : nullptr;
    } else if (!(now - last_fresh_ <= o_.perception_timeout)) {
      seen_ = false;
    }
    pf.subject_seen = seen_;
    pf.gimbal_valid = true;
    pf.gimbal_pitch = out_.gimbal_pitch;
    pf.gimbal_yaw = out_.gimbal_yaw;
  }

  void from_mocap(double now, double tf, const ob::PlanSnapshot& snap, ob::PlannerFrame& pf) {
    const double t_capture = now - o_.perception_latency;
    const double clip_t = std::max(0.0, t_capture - snap.filming_started);
    clip_.pose_at(clip_t, raw_);
    placement_.apply(raw_, truth_);
    if (dropout_.contains(tf)) {
      measured_.valid.reset();
      measured_.positions.setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      perception_->measure(t_capture, truth_, snap.estimate.position, snap.estimate.yaw, measured_);
    }
    if (group_) {
      pair_frame(t_capture, clip_t, tf, now, snap);
    } else {
      cine_.update(t_capture, measured_, now, snap.plan.reference(now), out_);
    }
    const cin::CinematographerOutput<double>& out = this->out();
    pf.subject_seen = out.status != cin::CinematographerStatus::no_subject &&
                      out.status != cin::CinematographerStatus::rejected_time;
    pf.segment = out.has_segment() ? &out.segment : nullptr;
    pf.gimbal_valid = true;
    pf.gimbal_pitch = out.gimbal_pitch;
    pf.gimbal_yaw = out.gimbal_yaw;
  }

  // --partner-clip: the partner measured like the subject, then the group's frame: labelled
  // (index 0 the subject, 1 the partner) with --perception perfect; with stereo both skeletons
  // unlabelled, in an order shuffled per frame (--seed), through the SubjectTracker
  // (TrackedGroupInput: index 0 the person the drone faces when filming starts).
  void pair_frame(double t_capture, double clip_t, double tf, double now, const ob::PlanSnapshot& snap) {
    partner_clip_->pose_at(clip_t, raw_);
    placement_.apply(raw_, partner_truth_);
    if (dropout_.contains(tf)) {
      partner_measured_.valid.reset();
      partner_measured_.positions.setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      partner_perception_->measure(t_capture, partner_truth_, snap.estimate.position, snap.estimate.yaw, partner_measured_);
    }
    subject_id_ = partner_id_ = -1;
    if (tracked_) {
      const bool swap = (rng_() >> 63) != 0;
      det_.clear();
      det_.push(swap ? partner_measured_ : measured_);
      det_.push(swap ? measured_ : partner_measured_);
      tracked_->update(t_capture, det_, snap.estimate.position, snap.estimate.yaw);
      subject_id_ = tracked_->id_of_detection(swap ? 1 : 0);
      partner_id_ = tracked_->id_of_detection(swap ? 0 : 1);
      // Judged against the truth (the log only): a person's id differing from its first.
      if (first_id_[0] < 0) first_id_[0] = subject_id_;
      if (first_id_[1] < 0) first_id_[1] = partner_id_;
      if ((subject_id_ >= 0 && subject_id_ != first_id_[0]) || (partner_id_ >= 0 && partner_id_ != first_id_[1])) ++switches_;
      target_is_subject_ = tracked_->id_at(0) >= 0 && tracked_->id_at(0) == first_id_[0];
      group_->update(t_capture, tracked_->input(), now, snap.plan.reference(now), gout_);
    } else {
      gin_.count = 2;
      gin_.measured[0] = measured_;
      gin_.measured[1] = partner_measured_;
      group_->update(t_capture, gin_, now, snap.plan.reference(now), gout_);
    }
  }

  const cin::CinematographerOutput<double>& out() const { return group_ ? gout_.loop : out_; }

  void record_row(double now, const ob::PlanSnapshot& snap) {
    // Footage metrics from telemetry (the estimate), against the placed truth at now.
    clip_.pose_at(std::max(0.0, now - snap.filming_started), raw_);
    placement_.apply(raw_, truth_now_);
    FrameRow& row = row_;
    row = FrameRow{};
    has_row_ = true;
    row.t = now;
    row.clip_t = now - snap.filming_started;
    row.state = snap.state;
    const cin::CinematographerOutput<double>& out = this->out();
    row.status = out.status;
    row.plan_status = out.plan_status;
    row.drone = snap.estimate.position;
    row.reference = snap.plan.reference(now).position;
    Eigen::Vector3d c, axis;
    if (act::centroid(truth_now_, c)) {
      row.subject = c;
      row.distance = (snap.estimate.position - c).norm();
      if (best_view_axis(truth_now_, axis)) row.angle_deg = act::sim::angle_to_axis_deg(snap.estimate.position, c, axis);
    }
    row.gimbal_pitch = out.gimbal_pitch;
    row.gimbal_yaw = out.gimbal_yaw;
    row.guard = out.guard;
    row.predicted_clearance = out.predicted_clearance;
    row.escape_status = out.escape_status;
    row.escape_limit_scale = out.escape_limit_scale;
    if (partner_clip_ != nullptr) {
      partner_clip_->pose_at(std::max(0.0, now - snap.filming_started), raw_);
      placement_.apply(raw_, partner_now_);
      if (act::centroid(partner_now_, c)) {
        row.partner = c;
        row.partner_distance = (snap.estimate.position - c).norm();
      }
      row.subject_id = subject_id_;
      row.partner_id = partner_id_;
    }
    rows_.push_back(row);  // reserved for the flight at set-up
  }

  using Group = cin::GroupCinematographer<double, 4>;
  using Tracked = cin::TrackedGroupInput<double, 4>;
  const Options& o_;
  const act::sim::ClipReplay& clip_;
  const act::sim::ClipReplay* partner_clip_;
  Mailbox& mailbox_;
  cin::Cinematographer<double> cine_;
  cin::CinematographerOutput<double> out_;
  std::unique_ptr<act::sim::PerceptionModel> perception_, partner_perception_;
  std::unique_ptr<Group> group_;
  Group::Output gout_;
  Group::Input gin_;
  std::unique_ptr<Tracked> tracked_;
  Tracked::Detections det_;
  std::mt19937_64 rng_;
  int first_id_[2] = {-1, -1};
  int subject_id_ = -1, partner_id_ = -1;
  long switches_ = 0;
  bool target_is_subject_ = false;
  act::SkeletonFrame<double> partner_truth_, partner_measured_, partner_now_;
  act::sim::ClipPlacement placement_;
  bool placed_ = false, has_row_ = false;
  double filming_started_ = -1;
  FrameRow row_;
  std::vector<FrameRow> rows_;
  act::SkeletonFrame<double> raw_, truth_, truth_now_, measured_;
  Window stall_, dropout_;
  act_onboard::SubjectShared& subject_;
  act_onboard::SkeletonMail* mail_;
  act_onboard::PerceptionThread* perception_thread_;
  double last_capture_ = -1e300, last_fresh_ = -1e300;
  bool seen_ = false;
};

template <class M>
void send(ob::MavlinkConnection& link, const M& m, OnboardLog& log, double t) {
  const ob::SendStatus s = link.send(m);
  if constexpr (std::is_same_v<M, act::mavlink::SetPositionTargetLocalNed>)
    if (s == ob::SendStatus::sent) log.add_setpoint(t);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"act_onboard: ACT on the drone: MAVLink v2 to a PX4 / ArduPilot autopilot (docs/onboard.md)"};
  app.option_defaults()->always_capture_default();
  app.add_option("--mavlink", o.mavlink, "Link to the autopilot: udpin:HOST:PORT (PX4 SITL: udpin:0.0.0.0:14540), udpout:HOST:PORT, serial:DEVICE:BAUD");
  app.add_option("--autopilot", o.autopilot, "px4 (OFFBOARD) or ardupilot (GUIDED)")->check(act::apps::one_of({"px4", "ardupilot"}));
  app.add_option("--subject-clip", o.clip,
                 "The subject: a CMU clip file, a name in $ACT_MOCAP_DIR (e.g. 135_06), or synthetic:walker / synthetic:dancer (no data needed)")
      ->check(act::apps::clip_exists());
  auto* partner_opt = app.add_option("--partner-clip", o.partner_clip,
                 "Issue 14, filming a couple: the partner's clip, recorded in the same take and capture frame as --subject-clip "
                 "(e.g. --subject-clip 60_01 --partner-clip 61_01, the CMU salsa couple), placed with the subject's transform; "
                 "filmed with the GroupCinematographer (--filming); with --perception stereo both skeletons go unlabelled "
                 "through the SubjectTracker. Not with --cameras (the perception thread reconstructs one person)")
      ->check(act::apps::clip_exists());
  auto* filming_opt = app.add_option("--filming", o.filming,
                 "With --partner-clip: group (the pair's view: both in frame) or target (the paper's view of the person the "
                 "drone faces when filming starts, the other an obstacle); act_sim's act-group / act-target")
      ->check(act::apps::one_of({"group", "target"}));
  app.add_option("--perception", o.perception, "perfect (the MoCap truth) or stereo (act_sim's stereo noise model, from the reported pose)")
      ->check(act::apps::one_of({"perfect", "stereo"}));
  app.add_option("--perception-latency", o.perception_latency, "s from a skeleton's capture to its use (the two-clock seam)")
      ->check(act::apps::finite_range(0.0, 1.0, "s"));
  app.add_option("--duration", o.duration, "s of filming, then the --on-exit action (0: the clip's length)")->check(act::apps::finite_range(0.0, 3600.0, "s"));
  app.add_option("--log", o.log_dir, "Directory for summary.json, frames.csv and setpoints.csv")->check(act::apps::output_dir());
  app.add_flag("--arm", o.arm, "Arm (and take off with --takeoff-alt) and request offboard; otherwise the pilot does");
  app.add_option("--takeoff-alt", o.takeoff_alt, "m above home to take off to (needs --arm)")->check(act::apps::finite_range(0.0, 100.0, "m"));
  app.add_option("--handover", o.handover, "pilot: wait for the pilot to select OFFBOARD/GUIDED; request: ask for it once airborne")
      ->check(act::apps::one_of({"pilot", "request"}));
  app.add_option("--on-exit", o.on_exit, "On SIGINT/SIGTERM or at the end: hold, then hand back (loiter) or land")
      ->check(act::apps::one_of({"hold", "land"}));
  app.add_option("--gimbal", o.gimbal, "auto (the manager if announced, else mount), manager (PX4: SET_ATTITUDE), pitchyaw (ArduPilot), mount, none")
      ->check(act::apps::one_of({"auto", "manager", "pitchyaw", "mount", "none"}));
  app.add_option("--start-distance", o.distance, "m: the clip's first pose is placed this far in front of the drone")->check(act::apps::finite_range(2.5, 20.0, "m"));
  app.add_option("--setpoint-rate", o.setpoint_rate, "Hz")->check(act::apps::finite_range(5.0, 200.0, "Hz"));
  app.add_option("--geofence-radius", o.fence_radius, "m from home")->check(act::apps::finite_range(1.0, 10000.0, "m"));
  app.add_option("--geofence-max-alt", o.fence_max_alt, "m above home")->check(act::apps::finite_range(1.0, 1000.0, "m"));
  app.add_option("--geofence-min-alt", o.fence_min_alt, "m above home (act's viewpoints stay 0.3 m above it)")->check(act::apps::finite_range(0.0, 100.0, "m"));
  app.add_option("--tracking-allowance", o.tracking_allowance,
                 "m added to the 2 m safety sphere the plans keep: how far the vehicle may be from its reference (summary.json tracking_error_m)")
      ->check(act::apps::finite_range(0.0, 0.9, "m"));
  app.add_option("--escape-limit-scale", o.escape_limit_scale,
                 "An escape's speed and acceleration limits over the filming ones (1.5 m/s, 2.5 m/s^2); 1.5 allows 2.25 m/s, 3.75 m/s^2")
      ->check(act::apps::finite_range(1.0, 3.0));
  app.add_option("--escape-emergency-scale", o.escape_emergency_scale,
                 "The same for an escape only when one within --escape-limit-scale would still let the subject inside the safety sphere (1: never)")
      ->check(act::apps::finite_range(1.0, 3.0));
  app.add_option("--heading", o.heading,
                 "The body's yaw: paper (to the viewpoint's yaw over the segment's time), face-subject (to the subject's "
                 "bearing on the yaw's own time: body-fixed cameras keep it in view), auto (face-subject with --cameras, "
                 "else paper)")
      ->check(act::apps::one_of({"auto", "paper", "face-subject"}));
  app.add_option("--low-battery", o.low_battery, "Land at or below this fraction of battery (SYS_STATUS)")->check(act::apps::finite_range(0.0, 0.99));
  app.add_option("--subject-hold-after", o.hold_after, "s without the subject before holding")->check(act::apps::finite_range(0.1, 60.0, "s"));
  app.add_option("--subject-lost-after", o.lost_after, "s without the subject before landing")->check(act::apps::finite_range(0.2, 600.0, "s"));
  app.add_option("--connect-timeout", o.connect_timeout, "s to wait for the autopilot before giving up")->check(act::apps::finite_range(1.0, 3600.0, "s"));
  app.add_option("--sysid", o.sysid, "our MAVLink system id")->check(act::apps::integer_range<int>(1, 255));
  app.add_option("--compid", o.compid, "our MAVLink component id (191: onboard computer)")->check(act::apps::integer_range<int>(1, 255));
  app.add_option("--status", o.status, "The live status line: auto (on a terminal), line (one per second), none")
      ->check(act::apps::one_of({"auto", "line", "none"}));
  app.add_option("--seed", o.seed, "Seed of the stereo perception noise")
      ->check(act::apps::integer_range<std::uint64_t>(0, std::numeric_limits<std::uint64_t>::max()));
  app.add_flag("--no-realtime", o.no_realtime, "Do not ask for SCHED_FIFO for the control loop");
  app.add_option("--inject-planner-stall", o.stall_arg, "Test: the camera loop stops at START s of filming for DURATION s (START:DURATION)")
      ->check(window_check("--inject-planner-stall"));
  app.add_option("--inject-subject-dropout", o.dropout_arg, "Test: perception sees nobody from START for DURATION s of filming (START:DURATION)")
      ->check(window_check("--inject-subject-dropout"));
  // Cameras (docs/onboard.md "Cameras on the drone"): the perception thread instead of the MoCap truth.
  const CLI::Validator cameras_check(
      [](std::string& s) -> std::string {
        if (s == "sim" || s == "live") return {};
        if (s.rfind("sbs:", 0) == 0) return s.size() > 4 ? std::string() : "sbs: needs a camera after it (sbs:0, sbs:/dev/video0, sbs:gst:...)";
        if (s.rfind("recording:", 0) == 0) {
          std::error_code ec;
          const fs::path d = s.substr(10);
          return fs::is_regular_file(d / act::perception::recording::kTimestamps, ec)
                     ? std::string()
                     : "recording:" + d.string() + ": no stereo recording there (" + (d / "timestamps.csv").string() + " missing)";
        }
        return "expects sim, live (with --left-camera/--right-camera), sbs:CAMERA or recording:DIR, got '" + s + "'";
      },
      "sim|live|sbs:CAMERA|recording:DIR", "CAMERAS");
  const CLI::Validator spec_check(
      [](std::string& s) -> std::string {
        try {
          act::perception::CameraSpec::parse(s, "camera");
        } catch (const std::exception& e) {
          return e.what();
        }
        return {};
      },
      "CAMERA", "CAMERA_SPEC");
  app.add_option("--cameras", o.cam.cameras,
                 "Perception from cameras: sim (a simulated stereo camera rendering the placed clip), live (--left-camera, "
                 "--right-camera), sbs:CAMERA (one side-by-side stereo device), recording:DIR (replay a --record DIR); "
                 "default: none, the MoCap truth through --perception")
      ->check(cameras_check);
  app.add_option("--left-camera", o.cam.left, "Left camera: an index (0), a device (/dev/video0), gst:PIPELINE (ending in appsink) or a video file")
      ->check(spec_check);
  app.add_option("--right-camera", o.cam.right, "Right camera (as --left-camera)")->check(spec_check);
  app.add_option("--calib", o.cam.calib, "Stereo calibration file (act_calibrate; with its camera mount R_BC/t_BC), needed by live cameras")
      ->check(CLI::ExistingFile);
  auto* pitch = app.add_option("--camera-pitch-deg", o.cam.mount_pitch_deg, "Camera pitch on the body (up positive) when --calib has no mount")
                    ->check(act::apps::finite_range(-89.0, 89.0, "deg"));
  app.add_option("--model", o.cam.model, "OpenPose network (.onnx, or .caffemodel with --config); default with --cameras sim: the stand-in detector")
      ->check(CLI::ExistingFile);
  app.add_option("--config", o.cam.config, "Caffe .prototxt of --model")->check(CLI::ExistingFile);
  app.add_option("--layout", o.cam.layout, "--model's output layout")->check(act::apps::one_of({"coco", "mpi"}));
  app.add_option("--record", o.cam.record_dir, "Record every pair the perception thread took, the poses used and the calibration into DIR "
                                               "(replay: act_perceive --recording DIR, or --cameras recording:DIR)")
      ->check(act::apps::output_dir());
  // Live cameras' format requests (VideoCaptureParams, camera_backend.hpp): set on V4L2 devices at
  // open and read back; a device that refuses one is an error naming it; files and gst: pipelines
  // ignore them with a warning. Untested on hardware in this project (docs/onboard.md).
  std::string camera_size;
  app.add_option("--camera-size", camera_size, "Live cameras: ask each V4L2 device for WIDTHxHEIGHT px (e.g. 752x480; "
                                               "side-by-side: the full width); default: the device's")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            try {
              act::perception::parse_frame_size(s, "--camera-size");
            } catch (const act::InvalidParameter& e) {  // CLI11 names the option: the message alone
              return std::string(e.what()).substr(e.field().size() + 2);
            }
            return {};
          },
          "WxH", "FRAME_SIZE"));
  app.add_option("--camera-fps", o.cam.fps, "Live cameras: ask each V4L2 device for this frame rate (e.g. 25); default: the device's")
      ->check(act::apps::finite_range(1.0, 1000.0, "fps"));
  app.add_option("--camera-fourcc", o.cam.fourcc, "Live cameras: ask each V4L2 device for this pixel format, 4 characters "
                                                  "(GREY, YUYV, MJPG; v4l2-ctl --list-formats-ext); default: the device's")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            act::perception::VideoCaptureParams v;
            v.fourcc = s;
            try {
              v.validate();
            } catch (const act::InvalidParameter& e) {
              return std::string(e.what()).substr(e.field().size() + 2) + ", got '" + s + "'";
            }
            return {};
          },
          "XXXX", "FOURCC"));
  app.add_option("--camera-rate", o.cam.camera_rate, "Hz of the simulated camera")->check(act::apps::finite_range(1.0, 100.0, "Hz"));
  app.add_option("--render-supersample", o.cam.render_supersample,
                 "The simulated camera's rays per pixel side (1 in real time; act_sim renders with 2 offline)")
      ->check(act::apps::integer_range<int>(1, 4));
  app.add_option("--perception-timeout", o.perception_timeout, "s after the last skeleton with the subject before it counts as not seen")
      ->check(act::apps::finite_range(0.05, 10.0, "s"));
  if (const int rc = act::apps::parse(app, argc, argv); rc >= 0) return rc;
  o.cam.pitch_given = pitch->count() > 0;
  o.cam.seed = o.seed;
  if (!camera_size.empty()) {
    const cv::Size sz = act::perception::parse_frame_size(camera_size, "--camera-size");  // checked at parse
    o.cam.width = sz.width, o.cam.height = sz.height;
  }

  try {
    // ---- validate everything before connecting to anything (the per-option checks ran at parse).
    if (o.takeoff_alt > 0 && !o.arm) throw std::invalid_argument("--takeoff-alt: needs --arm");
    if (o.lost_after <= o.hold_after) throw std::invalid_argument("--subject-lost-after: must be > --subject-hold-after");
    if (o.cam.cameras.empty() && !(o.cam.left.empty() && o.cam.right.empty())) o.cam.cameras = "live";
    const bool cameras = !o.cam.cameras.empty();
    if (o.cam.cameras == "live" && (o.cam.left.empty() || o.cam.right.empty()))
      throw std::invalid_argument("--cameras live: needs --left-camera and --right-camera");
    if (cameras && o.cam.cameras != "live" && !(o.cam.left.empty() && o.cam.right.empty()))
      throw std::invalid_argument("--left-camera/--right-camera: only with --cameras live, not --cameras " + o.cam.cameras);
    if (!cameras) {
      for (const auto& [name, given] : {std::pair<const char*, bool>{"--record", !o.cam.record_dir.empty()}, {"--calib", !o.cam.calib.empty()},
                                        {"--model", !o.cam.model.empty()}, {"--camera-pitch-deg", o.cam.pitch_given}})
        if (given) throw std::invalid_argument(std::string(name) + ": needs --cameras");
    }
    if (partner_opt->count() > 0 && cameras)
      throw std::invalid_argument("--partner-clip: not with --cameras " + o.cam.cameras +
                                  ": the perception thread reconstructs one person (docs/onboard.md); use --perception perfect|stereo");
    if (filming_opt->count() > 0 && partner_opt->count() == 0)
      throw std::invalid_argument("--filming: needs --partner-clip (one subject is filmed by the single loop)");
    if (cameras && o.perception != "perfect")
      throw std::invalid_argument("--perception " + o.perception + ": with --cameras the skeleton comes from the cameras");
    if (!camera_size.empty() || o.cam.fps > 0 || !o.cam.fourcc.empty()) {
      const char* which = !camera_size.empty() ? "--camera-size" : o.cam.fps > 0 ? "--camera-fps" : "--camera-fourcc";
      if (o.cam.cameras != "live" && o.cam.cameras.rfind("sbs:", 0) != 0)
        throw std::invalid_argument(std::string(which) + ": only with live cameras (--cameras live or sbs:CAMERA), not " +
                                    (cameras ? "--cameras " + o.cam.cameras : std::string("without --cameras")) +
                                    (o.cam.cameras == "sim" ? " (the simulated camera's size is its rig's; --camera-rate sets its rate)" : ""));
    }
    if (o.cam.cameras == "sim" && !o.cam.calib.empty())
      throw std::invalid_argument("--calib: the simulated camera has its own rig (docs/onboard.md); drop --calib");
    ob::OffboardParams sp;
    sp.autopilot = o.autopilot == "px4" ? ob::AutopilotKind::px4 : ob::AutopilotKind::ardupilot;
    sp.system_id = static_cast<std::uint8_t>(o.sysid);
    sp.component_id = static_cast<std::uint8_t>(o.compid);
    sp.setpoint_rate_hz = o.setpoint_rate;
    sp.arm = o.arm;
    sp.handover = o.arm || o.handover == "request" ? ob::Handover::request : ob::Handover::pilot;
    sp.takeoff_altitude_m = o.takeoff_alt;
    sp.on_exit = o.on_exit == "land" ? ob::ExitAction::land : ob::ExitAction::hold;
    sp.gimbal = o.gimbal == "auto"       ? ob::GimbalProtocol::automatic
                : o.gimbal == "manager"  ? ob::GimbalProtocol::manager_attitude
                : o.gimbal == "pitchyaw" ? ob::GimbalProtocol::manager_pitchyaw
                : o.gimbal == "mount"    ? ob::GimbalProtocol::mount_control
                                         : ob::GimbalProtocol::none;
    sp.geofence.max_distance_m = o.fence_radius;
    sp.geofence.max_altitude_m = o.fence_max_alt;
    sp.geofence.min_altitude_m = o.fence_min_alt;
    sp.low_battery_fraction = o.low_battery;
    sp.subject_hold_after_s = o.hold_after;
    sp.subject_lost_after_s = o.lost_after;
    ob::OffboardSession session(sp);  // validates (throws act::InvalidParameter naming the field)
    const act::sim::ClipReplay clip(act::mocap::resample(act::apps::load(act::apps::find_clip(o.clip)), 25.0));
    const double film_s = o.duration > 0 ? o.duration : clip.duration();
    std::unique_ptr<act::sim::ClipReplay> partner;
    if (!o.partner_clip.empty()) {  // the same take: at least as many frames at 25 Hz
      auto seq = act::mocap::resample(act::apps::load(act::apps::find_clip(o.partner_clip)), 25.0);
      if (seq.size() < clip.size())
        throw std::invalid_argument("--partner-clip: " + o.partner_clip + " has " + std::to_string(seq.size()) +
                                    " frames at 25 Hz, fewer than --subject-clip's " + std::to_string(clip.size()) + ": not the same take");
      seq.times.resize(clip.size());
      seq.frames.resize(clip.size());
      partner = std::make_unique<act::sim::ClipReplay>(std::move(seq));
    }
    // The cameras before anything connects: a camera that cannot open, a bad calibration or a
    // model that does not load is an error (exit 1) before the vehicle is touched.
    act_onboard::SubjectShared subject;
    act_onboard::SkeletonMail skeleton_mail;
    std::unique_ptr<act_onboard::PerceptionThread> perception;
    if (cameras) {
      perception = std::make_unique<act_onboard::PerceptionThread>(o.cam, clip, subject, session.pose_history(), skeleton_mail, o.log_dir);
      perception->start();  // before SCHED_FIFO: its threads run at normal priority (nice 10)
    }

    // Real time first, so the link's receive thread (created next) inherits it: the control loop
    // then never waits on a lock held by a preempted normal-priority thread.
    const bool realtime = !o.no_realtime && make_realtime(20);
    ob::MavlinkConnectionParams cp;
    cp.url = o.mavlink;
    cp.sysid = sp.system_id;
    cp.compid = sp.component_id;
    std::unique_ptr<ob::MavlinkConnection> connection;
    try {
      connection = std::make_unique<ob::MavlinkConnection>(cp);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("--mavlink ") + o.mavlink + ": " + e.what());
    }
    ob::MavlinkConnection& link = *connection;
    OnboardLog log(o.log_dir, film_s, now_s());  // the directory was checked at parse; created now
    log.set_tracking_allowance(o.tracking_allowance);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    Mailbox mailbox;
    CameraLoop camera(o, clip, mailbox, film_s, subject, cameras ? &skeleton_mail : nullptr, perception.get(), partner.get());
    std::atomic<bool> stop{false};
    std::thread camera_thread([&] {
      sched_param normal{};
      pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);  // the camera loop is not real time
      camera.run(stop);
    });

    const bool tty = o.status == "auto" && isatty(STDOUT_FILENO) != 0;
    const bool status_lines = o.status == "line" || (o.status == "auto" && !tty);
    const double t_start = now_s();
    double next_status = t_start, finished_at = -1;
    std::string exit_reason = "running";
    ob::Outbox box;
    ob::ReceivedFrame rx;
    ob::PlannerFrame pf;
    act::planning::MinSnapSegment<double> segment;
    FrameRow last_row;
    const double period = 1.0 / o.setpoint_rate;
    double next_step = t_start;
    while (true) {
      const double t = now_s();
      while (link.poll(rx)) session.on_message(rx.frame, rx.received_s());
      bool got_frame = false;
      {
        std::unique_lock<std::mutex> lock(mailbox.mutex, std::try_to_lock);
        if (lock.owns_lock()) {
          if (mailbox.frame_ready) {
            pf = mailbox.frame;
            if (mailbox.has_segment) segment = mailbox.segment;
            pf.segment = mailbox.has_segment ? &segment : nullptr;
            mailbox.frame_ready = false;
            got_frame = true;
          }
          last_row = mailbox.last_row;
        }
      }
      if (got_frame) session.on_planner(pf);
      if (t >= next_step) {
        session.step(t, box);
        next_step = std::max(next_step + period, t - period);
        for (const ob::OutMessage& m : box) std::visit([&](const auto& x) { send(link, x, log, t); }, m);
        std::unique_lock<std::mutex> lock(mailbox.mutex, std::try_to_lock);
        if (lock.owns_lock()) mailbox.snapshot = session.plan_snapshot(t);
      }
      if (g_signal.load() != 0 && !session.exit_requested()) {
        session.request_exit(t);
        exit_reason = g_signal.load() == SIGINT ? "sigint" : "sigterm";
      }
      const double fs0 = session.stats().filming_started;
      if (fs0 >= 0 && t - fs0 >= film_s && !session.exit_requested()) {
        session.request_exit(t);
        exit_reason = "duration_elapsed";
      }
      if (session.state() == ob::SessionState::connecting && fs0 < 0 && t - t_start > o.connect_timeout) {
        exit_reason = "no_autopilot";
        break;
      }
      if (t >= next_status && o.status != "none") {
        next_status = t + (status_lines ? 1.0 : 0.25);
        const std::string line = status_line(session, last_row, t);
        if (tty) std::printf("\r%-120s", line.c_str());
        else std::printf("%s\n", line.c_str());
        std::fflush(stdout);
      }
      if (session.finished()) {
        if (exit_reason == "running") exit_reason = std::string(to_string(session.state()));
        if (finished_at < 0) finished_at = t;
        if (t - finished_at > 0.5) break;  // a last heartbeat or two, then leave
      }
      const double wake = std::min(next_step, t + 0.005);
      std::this_thread::sleep_until(Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wake))));
    }
    stop.store(true);
    camera_thread.join();
    if (tty) std::printf("\n");
    if (perception) {
      perception->stop();
      const double fs1 = session.stats().filming_started;
      const nlohmann::json pj = perception->report(fs1 >= 0 ? now_s() - fs1 : 0.0);
      log.set_block("perception", pj);
      const auto ms = [&](const char* k, const char* q) {
        const auto& l = pj.at("latency_s").at(k);
        return l.is_null() ? std::nan("") : 1e3 * double(l.at(q));
      };
      std::printf("act_onboard: perception (%s, %s): %ld pairs taken, %ld processed (%.1f Hz), %zu skeletons used; "
                  "latency capture->skeleton p50 %.1f ms p99 %.1f ms, age at use p50 %.1f ms p99 %.1f ms\n",
                  std::string(pj.at("source")).c_str(), std::string(pj.at("detector")).c_str(), long(pj.at("pairs_taken")),
                  long(pj.at("processed")), double(pj.at("processed_rate_hz")), std::size_t(pj.at("skeletons_used")),
                  ms("total", "p50"), ms("total", "p99"), ms("age_at_use", "p50"), ms("age_at_use", "p99"));
    }
    camera.write_to(log);
    log.finish(session, link.stats(), exit_reason, now_s(), realtime);
    std::printf("act_onboard: %s (state %s); %ld setpoints%s\n", exit_reason.c_str(),
                std::string(to_string(session.state())).c_str(), session.stats().setpoints_sent,
                o.log_dir.empty() ? "" : ("; wrote " + o.log_dir + "/summary.json, frames.csv, setpoints.csv").c_str());
    return exit_reason == "no_autopilot" ? 2 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "act_onboard: %s\n", e.what());
    return 1;
  }
}
