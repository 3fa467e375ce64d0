// act_sim: the MoCap flight simulator. Replays CMU clips at the camera rate, films each with
// ACT (the paper's loop) and the Active Track baseline from the same start, and writes the
// per-frame CSVs, the flown paths, a JSON summary, the Fig. 11 / Fig. 12 plots (gnuplot) and,
// with --video, the footage of both cameras side by side. Runs without a display.
//
//   act_sim --out DIR                          no clip: the built-in synthetic walker and dancer
//   act_sim --clip 02_01                       one clip (a file, or a name in $ACT_MOCAP_DIR)
//   act_sim --clips DIR                        every .amc/.bvh/.c3d in DIR
//   act_sim --set slow --set fast              the paper's slow and fast sets (act::mocap)
//   act_sim --help                             every option, with the paper's values and its bounds
// Every option is checked before anything runs (act_apps/cli.hpp): a bad value exits 1
// naming the option, and the last line lists only the files actually written.
#include <act/mocap/resample.hpp>
#include <act/perception/openpose_detector.hpp>
#include <act/perception/rendered_perception.hpp>
#include <act/refinement/kalman_refiner.hpp>
#include <act/render/footage_renderer.hpp>
#include <act/sim/group_systems.hpp>
#include <act/sim/systems.hpp>
#include <act/sim/view_ceiling.hpp>
#include <act/sim/view_pursuit.hpp>
#include <act/sim/writers.hpp>
#include <act/viewpoint/body_model.hpp>
#include <act/viewpoint/group_view.hpp>
#include <act/viewpoint/metrics.hpp>

#include <act_apps/cli.hpp>
#include <act_apps/clips.hpp>
#include <act_apps/output.hpp>

#include "plot_scripts.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using act::sim::ClipResult;
using act::sim::ClipSummary;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

enum class Refiner { polynomial, kalman };
enum class Perception { perfect, stereo, rendered };

struct Options {
  std::vector<std::string> clip_args;
  std::string partner_arg;  // issue 14: the partner's clip, same take and frame as --clip
  std::vector<double> partner_offset{0, 0};  // m, W: a constructed pair (two clips side by side)
  act::viewpoint::GroupViewMethod group_view = act::viewpoint::GroupViewMethod::pca_union;
  act::viewpoint::GroupViewParams<double> group{};  // its method, camera and viewpoint are set from the other options
  std::string clips_dir;
  std::vector<std::string> sets;
  std::vector<std::string> systems{"act", "activetrack"};
  std::string out = "act_sim_out";
  bool video = false;
  bool plots = true;
  bool quiet = false;
  double rate = 25;
  double duration = 0;  // 0 = whole clip
  // Refinement (Sec. III.B)
  Refiner refiner = Refiner::polynomial;
  int window = 15, order = 5;
  double weight = 200, voter_threshold = 0.5;
  act::refinement::VoterMode voter_mode = act::refinement::VoterMode::per_joint;
  // Viewpoint (Sec. IV.A)
  double r0 = 3, k = 0.4, gate = 1.5, pitch_min_deg = -45, pitch_max_deg = 15, min_height = 0.3;
  act::viewpoint::Side side = act::viewpoint::Side::nearer_camera;
  bool hold_replan = true;
  bool retreat = true;
  bool escape = true;
  act::cinematographer::Heading heading = act::cinematographer::Heading::paper;
  act::cinematographer::PlanningMode planning_mode = act::cinematographer::PlanningMode::paper;
  std::vector<std::string> ideas{"arrival", "hysteresis", "elevation", "carrot", "step"};  // ReachableParams' defaults
  double window_tau = 1, carrot_distance = 2, step_angle_deg = 30, commit_follow_deg = 20, commit_margin = 0.1, near_margin = 1, elevation_step_deg = 12;
  double arrival_horizon = 0.3, gate_release = 2.5;
  double escape_horizon = 2.0, escape_margin = 0.5;
  // Planning (Sec. IV.B)
  double vmax = 1.5, amax = 2.5, max_yaw_rate_deg = 1.5 / kDeg, stretch = 1.2, safety_radius = 2;
  int retries = 5;
  act::planning::TimingPolicy timing = act::planning::TimingPolicy::paper_stretch;
  act::planning::Fallback fallback = act::planning::Fallback::none;
  act::planning::EndCondition end = act::planning::EndCondition::rest;
  act::planning::YawTiming yaw_timing = act::planning::YawTiming::shared;
  // Simulation
  double start_distance = 4, start_height = 1.5, start_bearing_deg = 0, lag = 0, fov_deg = 94;
  bool ceiling = false;  // issue 15: the within-30 ceiling of any camera at vmax (act/sim/view_ceiling.hpp)
  int substeps = 10;
  bool gimbal_pan = false;
  bool replan_from_reference = false;
  Perception perception = Perception::perfect;
  double drop_joints = 0, drop_frames = 0, poison_joints = 0;
  double stereo_mount_pitch_deg = -15;
  act::sim::StereoNoiseParams stereo{};
  // Rendered perception (act::perception::RenderedPerception)
  act::perception::ProjectedKeypointParams detector{};
  int render_supersample = 2;
  std::string model, model_config, layout = "coco";
  std::uint64_t seed = 1;
  int video_width = 640;
};

std::string system_label(const std::string& sys) {
  return sys == "act" ? "ACT" : sys == "act-target" ? "ACT target" : sys == "act-group" ? "ACT group" : "Active Track";
}

act::planning::ReplanParams<double> plan_params(const Options& o);

/// ACT's refiner (the paper's: predictor + voter); --refiner kalman uses the Kalman refiner's defaults.
act::refinement::PolynomialRefinerParams refiner_params(const Options& o) {
  act::refinement::PolynomialRefinerParams p;
  p.predictor.window = o.window;
  p.predictor.order = o.order;
  p.predictor.acceleration_weight = o.weight;
  p.voter.threshold = o.voter_threshold;
  p.voter.mode = o.voter_mode;
  return p;
}

act::cinematographer::CinematographerParams<double> act_params(const Options& o) {
  act::cinematographer::CinematographerParams<double> p;
  p.camera_rate_hz = o.rate;
  p.viewpoint.r0 = o.r0;
  p.viewpoint.k = o.k;
  p.viewpoint.epsilon_threshold = o.gate;
  p.viewpoint.min_pitch = o.pitch_min_deg * kDeg;
  p.viewpoint.max_pitch = o.pitch_max_deg * kDeg;
  p.viewpoint.min_height = o.min_height;
  p.viewpoint.side = o.side;
  p.replan_held_views = o.hold_replan;
  p.retreat_on_rejection = o.retreat;
  p.escape_on_danger = o.escape;
  p.heading = o.heading;
  p.escape.horizon = o.escape_horizon;
  p.escape.margin = o.escape_margin;
  p.planning = plan_params(o);
  p.planning_mode = o.planning_mode;
  auto has = [&](const char* idea) { return std::find(o.ideas.begin(), o.ideas.end(), idea) != o.ideas.end(); };
  p.reachable.arrival = has("arrival");
  p.reachable.sign = has("sign");
  p.reachable.hysteresis = has("hysteresis");
  p.reachable.minimal_time = has("minimal-time") || has("minimal-time-any");
  p.reachable.minimal_time_below_t0 = has("minimal-time-any");
  p.reachable.elevation = has("elevation");
  p.reachable.window = has("window");
  p.reachable.window_tau = o.window_tau;
  p.reachable.carrot = has("carrot");
  p.reachable.step = has("step");
  p.reachable.near_margin = o.near_margin;
  p.reachable.elevation_step = o.elevation_step_deg * kDeg;
  p.reachable.commit = has("commit");
  p.reachable.commit_follow = o.commit_follow_deg * kDeg;
  p.reachable.commit_margin = o.commit_margin;
  p.reachable.step_angle = o.step_angle_deg * kDeg;
  p.reachable.carrot_distance = o.carrot_distance;
  p.reachable.arrival_horizon = o.arrival_horizon;
  p.reachable.gate_release = o.gate_release;
  // --heading face-subject: ACT's yaw to the subject's bearing on the yaw's own time (the
  // body-fixed stereo rig keeps facing the subject), whatever --yaw-timing says for Active Track.
  if (o.heading == act::cinematographer::Heading::face_subject) p.planning.yaw_timing = act::planning::YawTiming::own;
  return p;
}

act::planning::ReplanParams<double> plan_params(const Options& o) {
  act::planning::ReplanParams<double> p;
  p.limits.max_speed = o.vmax;
  p.limits.max_acceleration = o.amax;
  p.limits.max_yaw_rate = o.max_yaw_rate_deg * kDeg;
  p.stretch_factor = o.stretch;
  p.max_stretches = o.retries;
  p.safety_radius = o.safety_radius;
  p.timing = o.timing;
  p.fallback = o.fallback;
  p.end = o.end;
  p.yaw_timing = o.yaw_timing;
  return p;
}

/// The rendered stereo rig: the noise model's camera and mount, the stand-in detector's noise.
act::perception::RenderedPerceptionParams rendered_params(const Options& o) {
  act::perception::RenderedPerceptionParams rp;
  rp.mount_pitch = o.stereo_mount_pitch_deg * kDeg;
  rp.supersample = o.render_supersample;
  rp.detector = o.detector;
  rp.detector.seed = o.seed;
  rp.seed = static_cast<std::uint32_t>(o.seed ^ (o.seed >> 32));
  return rp;
}

/// A usage error found after parsing (a combination of options, a clip's start state):
/// the message names the options.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The cross-checks the library makes, said in options; then the library's own validation,
/// whose field names are mapped back to the options that set them.
void check_combinations(const Options& o) {
  if (!(o.order < o.window)) throw UsageError("--order (" + std::to_string(o.order) + ") must be smaller than --window (" + std::to_string(o.window) + ")");
  if (!(o.pitch_min_deg <= o.pitch_max_deg)) throw UsageError("--pitch-min must be <= --pitch-max");
  if (o.ceiling && !(o.pitch_min_deg < o.pitch_max_deg))
    throw UsageError("--ceiling needs --pitch-min below --pitch-max (its estimate keeps the camera in that pitch interval)");
  if (!(o.r0 > o.safety_radius)) throw UsageError("--r0 must be larger than --safety-radius: every viewpoint would be inside the safety sphere");
  const bool paper_rest = o.timing == act::planning::TimingPolicy::paper_stretch && o.end == act::planning::EndCondition::rest;
  if (o.heading == act::cinematographer::Heading::face_subject && !paper_rest)
    throw UsageError("--heading face-subject needs --timing paper and --end rest");
  if (o.yaw_timing == act::planning::YawTiming::own && !paper_rest)
    throw UsageError("--yaw-timing own needs --timing paper and --end rest");
  if (o.stereo.outlier_depth_min > o.stereo.outlier_depth_max) throw UsageError("stereo outlier depths: min > max");
  if (!o.model.empty() && o.perception != Perception::rendered)
    throw UsageError("--model: the 2D detector runs on rendered images only: add --perception rendered");
  if (!o.model_config.empty() && o.model.empty()) throw UsageError("--config: the Caffe .prototxt goes with --model");
  static const std::vector<std::pair<std::string, std::string>> kOption = {
      {"camera_rate_hz", "--rate"}, {"window", "--window"}, {"order", "--order"}, {"acceleration_weight", "--weight"},
      {"threshold", "--voter-threshold"}, {"r0", "--r0"}, {"k", "--k"}, {"epsilon_threshold", "--gate"},
      {"min_pitch", "--pitch-min"}, {"max_pitch", "--pitch-max"}, {"min_height", "--min-height"},
      {"limits.max_speed", "--vmax"}, {"limits.max_acceleration", "--amax"}, {"limits.max_yaw_rate", "--max-yaw-rate"},
      {"stretch_factor", "--stretch"}, {"max_stretches", "--retries"}, {"safety_radius", "--safety-radius"},
      {"escape.horizon", "--escape-horizon"}, {"escape.margin", "--escape-margin"}, {"heading", "--heading"},
      {"yaw_timing", "--yaw-timing"}, {"end", "--end"}, {"viewpoint.r0", "--r0"}, {"viewpoint.min_pitch", "--pitch-min"},
      {"pixel_sigma", "--stereo-pixel-sigma"}, {"disparity_sigma", "--stereo-disparity-sigma"},
      {"limb_outlier_probability", "--stereo-outliers"}, {"drop_probability", "--stereo-drop"},
      {"SimParams::substeps", "--substeps"}, {"InitialPose::distance_m", "--start-distance"},
      {"InitialPose::height_m", "--start-height"}, {"InitialPose::bearing_deg", "--start-bearing"},
      {"SimParams::tracking", "--lag"}, {"occlusion_weight", "--group-occlusion-weight"},
      {"move_weight", "--group-move-weight"}, {"switch_ratio", "--group-switch"}, {"max_step", "--group-max-step"},
      {"frame_margin", "--group-margin"}, {"reachable.gate_release", "--gate-release"},
      {"reachable.arrival_horizon", "--arrival-horizon"}};
  try {
    const auto p = act_params(o);
    act::cinematographer::Cinematographer<double> check(p, refiner_params(o));
    act::cinematographer::ActiveTrackParams<double> ap;
    ap.planning = plan_params(o);
    ap.camera_rate_hz = o.rate;
    ap.min_height = o.min_height;
    ap.validate();
    o.stereo.validate();
    rendered_params(o).validate();
    if (!o.partner_arg.empty()) {
      act::cinematographer::GroupCinematographerParams<double> gp;
      gp.loop = p;
      gp.view = o.group;
      gp.view.method = o.group_view;
      gp.validate(4);
    }
  } catch (const act::InvalidParameter& e) {
    for (const auto& [field, option] : kOption)
      if (e.field() == field) throw UsageError(option + ": " + e.what());
    throw;
  }
}

// Metrics of the true pose (act::viewpoint's definitions).
bool best_view_axis(const act::SkeletonFrame<double>& f, Eigen::Vector3d& axis) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  axis = d.best_view_axis();
  return true;
}
act::PinholeCamera<double> g_camera;  // SimParams::camera (--fov), for the spread metric
double spread(const act::SkeletonFrame<double>& f, const Eigen::Vector3d& c, double yaw, double pitch) {
  return act::viewpoint::projected_spread(f, act::CameraPose<double>{c, yaw, pitch}, g_camera).image_fraction;
}

// The pair's metrics (issue 14): the group's best view of the true poses (Eq. 5 on the union
// of both people's joints, whichever view act-group flies: one reference for every system)
// and the mutual occlusion (body_model.hpp).
act::viewpoint::GroupViewParams<double> g_group_params;
bool group_best_view(const act::SkeletonFrame<double>& a, const act::SkeletonFrame<double>& b, Eigen::Vector3d& centre,
                     Eigen::Vector3d& direction) {
  act::viewpoint::GroupViewParams<double> gp = g_group_params;
  gp.method = act::viewpoint::GroupViewMethod::pca_union;
  gp.camera = g_camera;
  gp.move_weight = 0;
  gp.max_turn = act::frames::pi<double>();
  gp.max_step = act::frames::pi<double>();
  act::viewpoint::GroupViewSelector<double, 2> sel(gp);
  act::viewpoint::GroupPoses<double, 2> P;
  P.pose = {&a, &b};
  P.count = 2;
  Eigen::Vector3d c;
  if (!act::centroid(a, c)) return false;
  const auto g = sel.update(P, 0.0, act::CameraPose<double>{Eigen::Vector3d(c + Eigen::Vector3d(5, 0, 1)), 0, 0});
  if (g.subjects < 2 || g.view.descriptor_status != act::viewpoint::DescriptorStatus::ok) return false;
  centre = g.view.subject_centre;
  direction = g.view.best_view;
  return true;
}
double mutual_occlusion(const act::SkeletonFrame<double>& a, const act::SkeletonFrame<double>& b, const Eigen::Vector3d& eye) {
  return act::viewpoint::mutual_occlusion(a, b, eye);
}

double g_mount_pitch = -15 * kDeg;
/// Valid true joints inside the stereo rig's left image (act::sim::StereoNoise's geometry).
int stereo_joints_in_view(const act::SkeletonFrame<double>& f, const Eigen::Vector3d& pos, double yaw) {
  act::CameraPose<double> pose;
  pose.position = pos;
  pose.yaw = yaw;
  pose.pitch = g_mount_pitch;
  return act::sim::joints_in_view(act::sim::StereoCameraModel{}, pose, f);
}

struct ClipRun {
  std::string set, name;
  std::map<std::string, ClipResult> by_system;
};

ClipResult run_system(const std::string& sys, const act::sim::ClipReplay& clip, const std::string& name,
                      const Options& o, const act::sim::SimParams& sp, const act::sim::ClipReplay* partner_clip = nullptr) {
  act::sim::PerfectPerception perfect;
  auto sp_stereo = o.stereo;
  sp_stereo.seed = o.seed;
  act::sim::StereoPerception stereo({}, sp_stereo, o.stereo_mount_pitch_deg * kDeg);
  // The partner's own perception (same model, its own noise stream: seed + 1).
  act::sim::PerfectPerception partner_perfect;
  auto sp_stereo2 = sp_stereo;
  sp_stereo2.seed = o.seed + 1;
  act::sim::StereoPerception partner_stereo({}, sp_stereo2, o.stereo_mount_pitch_deg * kDeg);
  act::sim::Partner partner;
  if (partner_clip != nullptr) {
    partner.clip = partner_clip;
    partner.perception = o.perception == Perception::stereo ? static_cast<act::sim::PerceptionModel*>(&partner_stereo)
                                                            : static_cast<act::sim::PerceptionModel*>(&partner_perfect);
  }
  std::unique_ptr<act::perception::OpenPoseDetector> openpose;
  std::unique_ptr<act::perception::RenderedPerception> rendered;
  if (o.perception == Perception::rendered) {
    const auto rp = rendered_params(o);
    if (!o.model.empty()) {
      act::perception::OpenPoseParams op;
      op.layout = o.layout == "mpi" ? act::perception::OpenPoseLayout::mpi15 : act::perception::OpenPoseLayout::coco18;
      openpose = std::make_unique<act::perception::OpenPoseDetector>(o.model, o.model_config, op,
                                                                     cv::Size(rp.camera.width_px, rp.camera.height_px));
    }
    rendered = std::make_unique<act::perception::RenderedPerception>(rp, openpose.get());
  }
  act::sim::PerceptionModel& base = o.perception == Perception::stereo     ? static_cast<act::sim::PerceptionModel&>(stereo)
                                    : o.perception == Perception::rendered ? static_cast<act::sim::PerceptionModel&>(*rendered)
                                                                           : perfect;
  act::sim::FaultInjection faults(base, {o.drop_joints, o.drop_frames, o.poison_joints, o.seed});
  act::sim::PerceptionModel& perception =
      (o.drop_joints > 0 || o.drop_frames > 0 || o.poison_joints > 0) ? static_cast<act::sim::PerceptionModel&>(faults)
                                                                       : base;
  if (sys == "act") {
    const auto p = act_params(o);
    if (o.refiner == Refiner::kalman) {
      act::sim::ActSystem<act::refinement::KalmanRefiner<double>> s(p);
      return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys, partner);
    }
    act::sim::ActSystem<> s(p, refiner_params(o));
    return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys, partner);
  }
  if (sys == "act-target" || sys == "act-group") {  // the partner known (checked: --partner given, polynomial refiner)
    act::sim::GroupActSystem::Core::Params gp;
    gp.loop = act_params(o);
    gp.view = o.group;
    gp.view.method = o.group_view;
    gp.view.camera = sp.camera;
    gp.mode = sys == "act-group" ? act::cinematographer::GroupMode::group : act::cinematographer::GroupMode::target;
    gp.target = 0;
    if (o.perception == Perception::stereo) {
      // Identity from the tracker, not the clips: both measured skeletons unlabelled, shuffled
      // per frame (--seed), through SubjectTracker; the filmed person is the one the start faces.
      act::sim::TrackedGroupActSystem s(gp, refiner_params(o), o.seed);
      return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys, partner);
    }
    act::sim::GroupActSystem s(gp, refiner_params(o));
    return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys, partner);
  }
  act::cinematographer::ActiveTrackParams<double> ap;
  ap.planning = plan_params(o);
  ap.camera_rate_hz = o.rate;
  ap.min_height = o.min_height;
  ap.escape_on_danger = o.escape;
  ap.escape.horizon = o.escape_horizon;
  ap.escape.margin = o.escape_margin;
  if (partner_clip != nullptr) {  // the pair's centroid (a tracker's box around both)
    act::sim::PairActiveTrackSystem s(ap);
    s.set_first_poses(clip.frame(0), partner_clip->frame(0));
    return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys, partner);
  }
  act::sim::ActiveTrackSystem s(ap);
  s.set_first_pose(clip.frame(0));
  return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys);
}

void render_video(const ClipRun& run, const act::sim::ClipReplay& clip, const std::vector<std::string>& systems,
                  const Options& o, const fs::path& dir, const act::sim::ClipReplay* partner = nullptr) {
  act::PinholeCamera<double> cam;  // the filming camera at the footage's resolution
  cam.width = o.video_width;
  cam.height = o.video_width * 9 / 16;
  cam.horizontal_fov = o.fov_deg * kDeg;
  const act::render::FootageRenderer R(cam);
  std::vector<cv::Mat> views(systems.size());
  cv::Mat both;
  std::unique_ptr<act::render::FootageWriter> w;
  // still.png: the frames at 1/4, 1/2 and 3/4 of the clip, stacked (one fixed choice, not the best frames).
  std::vector<std::size_t> stills;
  for (double f : {0.25, 0.5, 0.75}) stills.push_back(static_cast<std::size_t>(f * double(clip.size() - 1)));
  std::vector<cv::Mat> still_rows;
  for (std::size_t k = 0; k < clip.size(); ++k) {
    for (std::size_t s = 0; s < systems.size(); ++s) {
      const auto& f = run.by_system.at(systems[s]).frames[k];
      char l2[160];
      std::snprintf(l2, sizeof l2, "t = %5.2f s   angle to best view %s", f.t,
                    std::isfinite(f.angle_to_best_view_deg)
                        ? (std::to_string(static_cast<int>(std::lround(f.angle_to_best_view_deg))) + " deg").c_str()
                        : "n/a");
      act::render::Overlay ov{system_label(systems[s]) + "   " + run.name, l2, act::sim::to_string(f.status)};
      if (partner != nullptr) {
        char l3[160];
        std::snprintf(l3, sizeof l3, "%s   both in frame %s   occlusion %d%%", act::sim::to_string(f.status).c_str(),
                      f.pair.both_in_frame ? "yes" : "no",
                      std::isfinite(f.pair.occlusion) ? static_cast<int>(std::lround(100 * f.pair.occlusion)) : 0);
        ov.line3 = l3;
        R.render_pair(clip.frame(k), partner->frame(k), {f.position, f.camera_yaw, f.gimbal_pitch}, ov, views[s]);
      } else {
        R.render(clip.frame(k), {f.position, f.camera_yaw, f.gimbal_pitch}, ov, views[s]);
      }
    }
    act::render::compose_side_by_side(views, both);
    if (!w) w = std::make_unique<act::render::FootageWriter>(dir / "footage.avi", o.rate, both.size());
    w->write(both);
    if (std::find(stills.begin(), stills.end(), k) != stills.end()) still_rows.push_back(both.clone());
  }
  if (!still_rows.empty()) {
    cv::Mat stacked;
    cv::vconcat(still_rows, stacked);
    cv::imwrite((dir / "still.png").string(), stacked);
  }
}

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

/// `s` in single quotes for the shell.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A word gnuplot can take in single quotes inside the shell's double quotes: letters,
/// digits and . _ - kept, anything else made '_'.
std::string plot_word(const std::string& s) {
  std::string w = s;
  for (char& c : w)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  return w;
}

void run_gnuplot(const fs::path& dir, const std::string& script_name, const char* script, const std::string& vars) {
  {
    std::ofstream s(dir / script_name);
    s << script;
  }
  const std::string cmd = "cd " + shell_quote(dir.string()) + " && gnuplot -e \"" + vars + "\" " + script_name + " 2>&1";
  if (std::system(cmd.c_str()) != 0) std::cerr << "act_sim: gnuplot failed on " << (dir / script_name) << "\n";
}

// --ceiling, one clip (issue 15; act/sim/view_ceiling.hpp, view_pursuit.hpp): the bound and the
// estimate of what any camera at --vmax could film from `start`, and the ideal follower of the
// current view with and without --amax.
struct ClipCeiling {
  act::sim::ViewCeilingResult bound, estimate;
  act::sim::ViewCeilingResult follower, follower_unlimited;  // view_pursuit's result type
};
ClipCeiling clip_ceiling(const act::sim::ClipReplay& clip, const Eigen::Vector3d& start, const Options& o) {
  std::vector<act::sim::ViewCeilingFrame> cf(clip.size());
  for (std::size_t k = 0; k < clip.size(); ++k) {
    cf[k].t = clip.time(k);
    cf[k].valid = act::centroid(clip.frame(k), cf[k].centre) && best_view_axis(clip.frame(k), cf[k].axis);
  }
  ClipCeiling c;
  act::sim::ViewCeilingParams cp;
  cp.max_speed = o.vmax;
  cp.safety_radius = o.safety_radius;
  cp.min_elevation = -o.pitch_max_deg * kDeg;
  cp.max_elevation = -o.pitch_min_deg * kDeg;
  cp.mode = act::sim::ViewCeilingMode::bound;
  c.bound = act::sim::view_ceiling(cf, start, cp);
  cp.mode = act::sim::ViewCeilingMode::estimate;
  c.estimate = act::sim::view_ceiling(cf, start, cp);
  act::sim::ViewPursuitParams fp;
  fp.max_speed = o.vmax;
  fp.max_acceleration = o.amax;
  fp.radius = o.r0;
  fp.safety_radius = o.safety_radius;
  fp.min_elevation = cp.min_elevation;
  fp.max_elevation = cp.max_elevation;
  c.follower = act::sim::view_pursuit(cf, start, fp);
  fp.max_acceleration = std::numeric_limits<double>::infinity();
  c.follower_unlimited = act::sim::view_pursuit(cf, start, fp);
  return c;
}

std::string pct(double f) {
  if (!std::isfinite(f)) return "  n/a";
  char b[16];
  std::snprintf(b, sizeof b, "%5.1f", 100 * f);
  return b;
}

}  // namespace


int main(int argc, char** argv) {
  using act::apps::add_choice;
  using act::apps::finite_range;
  using act::apps::integer_range;
  Options o;
  CLI::App app{"act_sim: films MoCap clips with ACT and with an Active Track-style follower from the same start,\n"
               "and reports the paper's viewpoint quality (Sec. VI.B, Fig. 11 and 12). Defaults are the paper's values.\n"
               "Without a clip it films the built-in synthetic walker and dancer (act/mocap/synthetic.hpp)."};
  app.get_formatter()->column_width(42);
  auto* g_in = "Input";
  app.add_option("--clip", o.clip_args, "A clip file (.amc with its .asf beside it, .bvh or .c3d), a clip name looked up in "
                                       "$ACT_MOCAP_DIR (e.g. 02_01), or synthetic:walker / synthetic:dancer. Repeatable.")
      ->check(act::apps::clip_exists())->group(g_in);
  app.add_option("--partner", o.partner_arg, "The partner's clip, recorded in the same take and capture frame as the one "
                                            "--clip (e.g. --clip 60_01 --partner 61_01, the CMU salsa couple): both are replayed, "
                                            "every system is also scored on the pair (both in frame, mutual occlusion, the group's "
                                            "best view, distance to each), and the systems act-target / act-group know the partner.")
      ->check(act::apps::clip_exists())->group(g_in);
  app.add_option("--partner-offset", o.partner_offset, "X,Y (m, world): moves the partner's clip by this much, for a pair "
                                                     "constructed from two separate recordings (say so when reporting it); "
                                                     "0,0 for a real take.")
      ->delimiter(',')->expected(2)->check(finite_range(-100, 100, "m"))->capture_default_str()->group(g_in);
  add_choice(app, "--group-view", o.group_view,
             {{"spread", act::viewpoint::GroupViewMethod::visible_spread}, {"pca", act::viewpoint::GroupViewMethod::pca_union}},
             "With --partner: the view act-group flies: pca (Eq. 5 on the union of the joints) or spread (the visible "
             "projected area of both bodies, sampled); the metric angle_to_group_view is always against pca's view of the truth.")
      ->group(g_in);
  app.add_option("--group-occlusion-weight", o.group.occlusion_weight, "With --partner, spread view: w in J = sum_i A_i (1 - w O_i).")
      ->check(finite_range(0, 100))->capture_default_str()->group(g_in);
  app.add_option("--group-move-weight", o.group.move_weight, "With --partner, spread view: cost of moving, J (1 - m angle / pi).")
      ->check(finite_range(0, 0.99))->capture_default_str()->group(g_in);
  app.add_option("--group-switch", o.group.switch_ratio, "With --partner, spread view: the gate, J(best) / J(held) below this keeps the held view.")
      ->check(finite_range(1, 100))->capture_default_str()->group(g_in);
  app.add_option("--group-max-step", o.group.max_step, "With --partner: the group view turns at most this far (rad) from the camera's direction per frame.")
      ->check(finite_range(0.01, 3.14159))->capture_default_str()->group(g_in);
  app.add_option("--group-margin", o.group.frame_margin, "With --partner: fraction of the half-width kept free around the group when sizing the radius.")
      ->check(finite_range(0, 0.9))->capture_default_str()->group(g_in);
  app.add_option("--clips", o.clips_dir, "Every .amc, .bvh and .c3d file in this directory (batch).")->check(CLI::ExistingDirectory)->group(g_in);
  app.add_option("--set", o.sets, "A named clip set: 'slow' (walks, 135_06, 120_09/11, zombie), 'fast' (dances, runs) or "
                                  "'heldout' (131_01, backflip, 135_02, 85_02: in neither) from "
                                  "$ACT_MOCAP_DIR, or 'synthetic' (the built-in walker and dancer, the default without a clip). "
                                  "Repeatable; Fig. 11 gets one panel per set.")
      ->check(act::apps::one_of(act::apps::clip_set_names()))->group(g_in);
  app.add_option("--duration", o.duration, "Use only the first SECONDS of each clip (0 = whole clip).")
      ->check(finite_range(0, 3600, "s"))->group(g_in);
  const char* g_out = "Output";
  auto* systems_opt =
      app.add_option("--systems", o.systems, "Comma-separated systems to compare: act, activetrack (the plots need exactly these two); "
                                          "with --partner also act-target (ACT aimed at the --clip subject, the partner an obstacle) and "
                                          "act-group (ACT filming the pair); with --partner the default is all four, activetrack "
                                          "following the pair's centroid and act not knowing the partner.")
          ->delimiter(',')->check(act::apps::one_of({"act", "act-target", "act-group", "activetrack"}))->capture_default_str()->group(g_out);
  app.add_option("--out", o.out, "Output directory (created).")->check(act::apps::output_dir())->capture_default_str()->group(g_out);
  app.add_flag("--video", o.video, "Render footage.avi (MJPG) per clip: each system's camera side by side, and still.png "
                                   "(the frames at 1/4, 1/2 and 3/4 of the clip).")
      ->group(g_out);
  app.add_option("--video-width", o.video_width, "Width in px of each camera view in the video.")
      ->check(integer_range(64, 3840))->capture_default_str()->group(g_out);
  app.add_flag("!--no-plots", o.plots, "Do not run gnuplot (the data files are still written).")->group(g_out);
  app.add_flag("-q,--quiet", o.quiet, "No progress bar.")->group(g_out);
  app.add_flag("--ceiling", o.ceiling, "Also compute, per clip and set, the ceiling of the within-30 fraction: what any camera "
               "knowing the whole clip could film at --vmax from the same start (an upper bound and a flown estimate, "
               "act/sim/view_ceiling.hpp); printed and written to ceiling.csv.")->group(g_out);

  const char* g_sim = "Simulation";
  app.add_option("--rate", o.rate, "Camera rate in Hz (the paper's stereo cameras: 25).")
      ->check(finite_range(1, 240, "Hz"))->capture_default_str()->group(g_sim);
  app.add_option("--start-distance", o.start_distance, "Initial horizontal distance (m) of the drone in front of the subject "
                                                       "(the start must be outside --safety-radius).")
      ->check(finite_range(0.1, 100, "m"))->capture_default_str()->group(g_sim);
  app.add_option("--start-height", o.start_height, "Initial height (m) of the drone above the subject's centre (the start must "
                                                   "be at least --min-height above the ground).")
      ->check(finite_range(-100, 100, "m"))->capture_default_str()->group(g_sim);
  app.add_option("--start-bearing", o.start_bearing_deg, "Initial bearing (deg, CCW) of the drone from the subject's front.")
      ->check(finite_range(-360, 360, "deg"))->capture_default_str()->group(g_sim);
  app.add_option("--lag", o.lag, "First-order tracking lag of the autopilot (s); 0 = ideal tracking.")
      ->check(finite_range(0, 5, "s"))->capture_default_str()->group(g_sim);
  app.add_flag("--replan-from-reference", o.replan_from_reference,
               "With --lag: re-plan from the reference being tracked instead of the flown state.")
      ->group(g_sim);
  app.add_option("--substeps", o.substeps, "Flown-path samples per frame (limit and clearance checks, path CSV).")
      ->check(integer_range(1, 1000))->capture_default_str()->group(g_sim);
  app.add_flag("--gimbal-pan", o.gimbal_pan, "3-axis gimbal: the camera pans to centre the subject (the Zenmuse X3 can); "
                                             "default: it looks along the drone's body yaw and only pitches.")
      ->group(g_sim);
  app.add_option("--fov", o.fov_deg, "Horizontal field of view (deg) of the filming camera (Zenmuse X3: 94), 16:9.")
      ->check(finite_range(1, 179, "deg"))->capture_default_str()->group(g_sim);
  add_choice(app, "--perception", o.perception,
             {{"perfect", Perception::perfect}, {"stereo", Perception::stereo}, {"rendered", Perception::rendered}},
             "Perception model: perfect (the truth, the paper's Sec. VI.B), stereo (stereo-like noise of a rig fixed to the "
             "drone's front, act::sim::StereoNoise) or rendered (the same rig's pair rendered at every frame and run through "
             "the perception pipeline: 2D detector, SGBM depth, Eq. 1; act::perception::RenderedPerception).")
      ->group(g_sim);
  app.add_option("--stereo-mount-pitch", o.stereo_mount_pitch_deg, "Stereo rig tilt (deg, down negative).")
      ->check(finite_range(-90, 90, "deg"))->capture_default_str()->group(g_sim);
  app.add_option("--stereo-pixel-sigma", o.stereo.pixel_sigma, "Stereo: keypoint noise (px).")
      ->check(finite_range(0, 100, "px"))->capture_default_str()->group(g_sim);
  app.add_option("--stereo-disparity-sigma", o.stereo.disparity_sigma, "Stereo: disparity noise (px).")
      ->check(finite_range(0, 100, "px"))->capture_default_str()->group(g_sim);
  app.add_option("--stereo-outliers", o.stereo.limb_outlier_probability, "Stereo: gross depth outlier probability per limb joint.")
      ->check(finite_range(0, 1))->capture_default_str()->group(g_sim);
  app.add_option("--stereo-drop", o.stereo.drop_probability, "Stereo: probability a joint is not detected.")
      ->check(finite_range(0, 1))->capture_default_str()->group(g_sim);
  app.add_option("--detector-pixel-sigma", o.detector.pixel_sigma, "Rendered: the stand-in 2D detector's keypoint noise (px).")
      ->check(finite_range(0, 100, "px"))->capture_default_str()->group(g_sim);
  app.add_option("--detector-miss", o.detector.miss_probability, "Rendered: probability the stand-in detector misses a visible joint.")
      ->check(finite_range(0, 1))->capture_default_str()->group(g_sim);
  add_choice(app, "--occluded", o.detector.occlusion,
             {{"missed", act::perception::ProjectedKeypointParams::Occlusion::missed},
              {"low-confidence", act::perception::ProjectedKeypointParams::Occlusion::low_confidence}},
             "Rendered: a joint hidden by the body is missed, or reported with low confidence (0.05, under the pipeline's 0.1).")
      ->group(g_sim);
  app.add_option("--render-supersample", o.render_supersample, "Rendered: SxS rays per pixel.")
      ->check(integer_range(1, 4))->capture_default_str()->group(g_sim);
  app.add_option("--model", o.model, "Rendered: an OpenPose network (.onnx, or .caffemodel with --config) instead of the "
                                     "stand-in detector (no weights are shipped: docs/perception.md).")
      ->check(CLI::ExistingFile)->group(g_sim);
  app.add_option("--config", o.model_config, "Rendered: the Caffe .prototxt of --model.")->check(CLI::ExistingFile)->group(g_sim);
  app.add_option("--layout", o.layout, "Rendered: --model's output layout.")
      ->check(act::apps::one_of({"coco", "mpi"}))->capture_default_str()->group(g_sim);
  app.add_option("--drop-joints", o.drop_joints, "Probability that a joint is missing in a frame.")
      ->check(finite_range(0, 1))->capture_default_str()->group(g_sim);
  app.add_option("--drop-frames", o.drop_frames, "Probability that a whole frame is lost (all NaN).")
      ->check(finite_range(0, 1))->capture_default_str()->group(g_sim);
  app.add_option("--poison-joints", o.poison_joints, "Probability that a joint is NaN but flagged valid (a caller bug).")
      ->check(finite_range(0, 1))->capture_default_str()->group(g_sim);
  app.add_option("--seed", o.seed, "Seed of the fault injection, the stereo noise and the rendered perception (sensor noise, stand-in detector).")
      ->check(integer_range<std::uint64_t>(0, UINT64_MAX))->capture_default_str()->group(g_sim);

  const char* g_ref = "Refinement (Sec. III.B)";
  add_choice(app, "--refiner", o.refiner, {{"polynomial", Refiner::polynomial}, {"kalman", Refiner::kalman}},
             "polynomial (the paper: predictor + voter) or kalman.")
      ->group(g_ref);
  app.add_option("--window,-N", o.window, "N: samples in the polynomial fit window.")
      ->check(integer_range(1, 32))->capture_default_str()->group(g_ref);
  app.add_option("--order,-n", o.order, "n: polynomial order (< N).")->check(integer_range(0, 7))->capture_default_str()->group(g_ref);
  app.add_option("--weight,-w", o.weight, "w: weight of the integrated squared acceleration (Eq. 3).")
      ->check(finite_range(0, 1e6))->capture_default_str()->group(g_ref);
  app.add_option("--voter-threshold", o.voter_threshold, "Voter: a measurement farther than this (m) from the model is replaced.")
      ->check(finite_range(0.001, 10, "m"))->capture_default_str()->group(g_ref);
  add_choice(app, "--voter-mode", o.voter_mode, {{"per-joint", act::refinement::VoterMode::per_joint}, {"whole-pose", act::refinement::VoterMode::whole_pose}},
             "per-joint or whole-pose.")
      ->group(g_ref);

  const char* g_vp = "Viewpoint (Sec. IV.A)";
  app.add_option("--r0", o.r0, "Eq. 4: minimum camera distance r0 (m), > --safety-radius.")
      ->check(finite_range(0.1, 100, "m"))->capture_default_str()->group(g_vp);
  app.add_option("--k", o.k, "Eq. 4: radius gain k (per m/s): r = r0 (1 + k v).")->check(finite_range(0, 10))->capture_default_str()->group(g_vp);
  app.add_option("--gate", o.gate, "Eq. 6: viewpoint-jump threshold on epsilon = lambda2 / lambda3.")
      ->check(finite_range(1, 1000))->capture_default_str()->group(g_vp);
  app.add_option("--pitch-min", o.pitch_min_deg, "Lowest camera look pitch (deg, looking down negative; the gimbal: -90 to 30).")
      ->check(finite_range(-89, 30, "deg"))->capture_default_str()->group(g_vp);
  app.add_option("--pitch-max", o.pitch_max_deg, "Highest camera look pitch (deg).")
      ->check(finite_range(-89, 30, "deg"))->capture_default_str()->group(g_vp);
  app.add_option("--min-height", o.min_height, "Minimum flight height (m) above the ground.")
      ->check(finite_range(0, 100, "m"))->capture_default_str()->group(g_vp);
  add_choice(app, "--side", o.side, {{"nearer", act::viewpoint::Side::nearer_camera}, {"front", act::viewpoint::Side::front}},
             "Sign of the best-view axis: nearer (to the current camera) or front (of the torso).")
      ->group(g_vp);
  app.add_option("--replan-held", o.hold_replan, "Re-plan to a held view (gate/degenerate) that follows the subject; "
                                               "false = the literal 'do not move'.")
      ->check(act::apps::boolean())->capture_default_str()->group(g_vp);
  app.add_option("--retreat", o.retreat, "When the segment to the viewpoint is rejected, try one to the current bearing at the "
                                         "same radius (act's addition); false = keep flying, as the paper.")
      ->check(act::apps::boolean())->capture_default_str()->group(g_vp);
  app.add_option("--escape", o.escape, "Look-ahead safety (act's addition): when the plan to be flown comes within "
                                       "r_s + margin of the subject's predicted centre within the horizon, fly an escape "
                                       "segment instead; false = the paper's per-segment check only.")
      ->check(act::apps::boolean())->capture_default_str()->group(g_vp);
  add_choice(app, "--heading", o.heading,
             {{"paper", act::cinematographer::Heading::paper}, {"face-subject", act::cinematographer::Heading::face_subject}},
             "ACT's body yaw: paper (to the viewpoint's yaw over the segment's time) or face-subject (to the subject's bearing "
             "over the yaw's own time: the body-fixed stereo rig keeps the subject in view).")
      ->group(g_vp);
  add_choice(app, "--planning-mode", o.planning_mode,
             {{"paper", act::cinematographer::PlanningMode::paper}, {"reachable", act::cinematographer::PlanningMode::reachable}},
             "ACT's camera planning: paper (Sec. IV: the view of the pose one frame ahead, gate and side per frame, 1.2x "
             "stretches) or reachable (act's: the view the drone can reach, act/cinematographer/planning_mode.hpp).")
      ->group(g_vp);
  app.add_option("--ideas", o.ideas, "With --planning-mode reachable: its ideas to use, comma-separated, from arrival, sign, "
                                     "hysteresis, minimal-time, elevation, carrot, window ('none' for none; the default is "
                                     "what measured a gain on both sets, docs/results.md).")
      ->delimiter(',')->check(act::apps::one_of({"arrival", "sign", "hysteresis", "minimal-time", "elevation", "window", "carrot", "step", "commit", "minimal-time-any", "none"}))
      ->capture_default_str()->group(g_vp);
  app.add_option("--carrot-distance", o.carrot_distance, "Reachable mode (carrot): distance (m) along the way to the view "
                                                         "that each segment goes (at least the braking distance).")
      ->check(finite_range(0.05, 100, "m"))->capture_default_str()->group(g_vp);
  app.add_option("--step-angle", o.step_angle_deg, "Reachable mode (step): largest turn (deg) around the subject of the "
                                                   "step toward a view out of reach.")
      ->check(finite_range(1, 180, "deg"))->capture_default_str()->group(g_vp);
  app.add_option("--commit-follow", o.commit_follow_deg, "Reachable mode (commit): a new view within this angle (deg) of "
                                                         "the committed one is followed at once.")
      ->check(finite_range(1, 89, "deg"))->capture_default_str()->group(g_vp);
  app.add_option("--commit-margin", o.commit_margin, "Reachable mode (commit): share of the recent frames (window-tau) by "
                                                     "which a farther new view must beat the committed one.")
      ->check(finite_range(0, 0.99))->capture_default_str()->group(g_vp);
  app.add_option("--near-margin", o.near_margin, "Reachable mode: nearer than r_s + escape margin + this (m) the step and "
                                                 "carrot give way to the paper's retreat (0: never).")
      ->check(finite_range(0, 100, "m"))->capture_default_str()->group(g_vp);
  app.add_option("--elevation-step", o.elevation_step_deg, "Reachable mode (elevation): largest change (deg) of a retreat's "
                                                            "elevation toward the view's (180: all the way).")
      ->check(finite_range(1, 180, "deg"))->capture_default_str()->group(g_vp);
  app.add_option("--window-tau", o.window_tau, "Reachable mode (window): time constant of the best-view window (s).")
      ->check(finite_range(0.01, 100, "s"))->capture_default_str()->group(g_vp);
  app.add_option("--arrival-horizon", o.arrival_horizon, "Reachable mode (arrival): longest lead of the subject centre (s).")
      ->check(finite_range(0.01, 10, "s"))->capture_default_str()->group(g_vp);
  app.add_option("--gate-release", o.gate_release, "Reachable mode (hysteresis): epsilon above which a held view is released "
                                                   "(>= --gate).")
      ->check(finite_range(1, 1000))->capture_default_str()->group(g_vp);
  app.add_option("--escape-horizon", o.escape_horizon, "Look-ahead horizon of --escape (s).")
      ->check(finite_range(0.1, 10, "s"))->capture_default_str()->group(g_vp);
  app.add_option("--escape-margin", o.escape_margin, "Margin over r_s that --escape keeps (m).")
      ->check(finite_range(0, 10, "m"))->capture_default_str()->group(g_vp);

  const char* g_pl = "Planning (Sec. IV.B)";
  app.add_option("--vmax", o.vmax, "Maximum speed (m/s).")->check(finite_range(0.1, 30, "m/s"))->capture_default_str()->group(g_pl);
  app.add_option("--amax", o.amax, "Maximum acceleration (m/s^2).")->check(finite_range(0.1, 50, "m/s^2"))->capture_default_str()->group(g_pl);
  app.add_option("--max-yaw-rate", o.max_yaw_rate_deg, "Maximum yaw rate (deg/s; act's addition, the paper gives none).")
      ->check(finite_range(1, 1000, "deg/s"))->capture_default_str()->group(g_pl);
  app.add_option("--stretch", o.stretch, "Duration stretch factor per infeasible try.")
      ->check(finite_range(1.01, 10))->capture_default_str()->group(g_pl);
  app.add_option("--retries", o.retries, "Maximum stretches before giving up (then: keep flying the current segment).")
      ->check(integer_range(0, 100))->capture_default_str()->group(g_pl);
  app.add_option("--safety-radius", o.safety_radius, "r_s: radius (m) of the safety sphere around the subject.")
      ->check(finite_range(0, 20, "m"))->capture_default_str()->group(g_pl);
  add_choice(app, "--timing", o.timing,
             {{"paper", act::planning::TimingPolicy::paper_stretch}, {"minimal", act::planning::TimingPolicy::minimal_time}},
             "paper (trapezoidal T, 1.2x stretches) or minimal (smallest certified T).")
      ->group(g_pl);
  add_choice(app, "--fallback", o.fallback,
             {{"none", act::planning::Fallback::none}, {"natural", act::planning::Fallback::natural_end},
              {"brake", act::planning::Fallback::brake}, {"both", act::planning::Fallback::natural_then_brake}},
             "When planning fails: none (the paper), natural, brake or both.")
      ->group(g_pl);
  add_choice(app, "--yaw-timing", o.yaw_timing,
             {{"shared", act::planning::YawTiming::shared}, {"own", act::planning::YawTiming::own}},
             "shared (the paper: yaw over the segment's T) or own (yaw over its own trapezoidal time, then held: the "
             "body-fixed stereo rig keeps facing the subject).")
      ->group(g_pl);
  add_choice(app, "--end", o.end, {{"rest", act::planning::EndCondition::rest}, {"natural", act::planning::EndCondition::natural}},
             "End condition of each segment: rest or natural.")
      ->group(g_pl);
  ACT_APP_PARSE(app, argc, argv);

  try {
    // 1. Every combination of options, before anything is loaded or written.
    const bool with_partner = !o.partner_arg.empty();
    if (with_partner && systems_opt->count() == 0) o.systems = {"act", "act-target", "act-group", "activetrack"};
    std::vector<std::string> systems;
    for (const char* sys : {"act", "act-target", "act-group", "activetrack"})  // one order for every table and plot (ACT first)
      if (std::find(o.systems.begin(), o.systems.end(), sys) != o.systems.end()) systems.push_back(sys);
    if (systems.empty()) throw UsageError("--systems: none given (act, activetrack)");
    if (systems.size() != o.systems.size()) throw UsageError("--systems: a system is named twice");
    for (const auto& sys : systems)
      if ((sys == "act-target" || sys == "act-group") && !with_partner)
        throw UsageError("--systems " + sys + ": needs --partner (the second subject it knows)");
    if (with_partner) {
      if (o.clip_args.size() != 1 || !o.clips_dir.empty() || !o.sets.empty())
        throw UsageError("--partner: give exactly one --clip (the subject), no --clips or --set");
      if (o.perception == Perception::rendered) throw UsageError("--partner: --perception perfect or stereo (the renderer draws one person)");
      if (o.refiner == Refiner::kalman && (std::find(systems.begin(), systems.end(), "act-target") != systems.end() ||
                                           std::find(systems.begin(), systems.end(), "act-group") != systems.end()))
        throw UsageError("--partner: act-target and act-group use the polynomial refiner (--refiner polynomial)");
    }
    g_group_params = o.group;
    check_combinations(o);
    if (!o.model.empty()) {  // load the network once now: a bad file is a usage error, before anything is written
      try {
        act::perception::OpenPoseParams op;
        op.layout = o.layout == "mpi" ? act::perception::OpenPoseLayout::mpi15 : act::perception::OpenPoseLayout::coco18;
        const auto rp = rendered_params(o);
        act::perception::OpenPoseDetector probe(o.model, o.model_config, op, cv::Size(rp.camera.width_px, rp.camera.height_px));
      } catch (const std::exception& e) {
        throw UsageError(std::string("--model: ") + e.what());
      }
    }

    // 2. The clips, grouped in sets; without any, the synthetic subject.
    std::vector<std::pair<std::string, act::apps::ClipSource>> sources;  // (set, clip)
    for (const auto& a : o.clip_args) sources.emplace_back("clip", act::apps::find_clip(a));
    if (!o.clips_dir.empty()) {
      const auto in_dir = act::apps::clips_in(o.clips_dir);
      if (in_dir.empty()) throw UsageError("--clips: no .amc, .bvh or .c3d file in " + o.clips_dir);
      for (const auto& c : in_dir) sources.emplace_back(fs::path(o.clips_dir).filename().string(), c);
    }
    for (const auto& s : o.sets) {
      std::vector<act::apps::ClipSource> in_set;
      try {
        in_set = act::apps::clip_set(s);
      } catch (const std::exception& e) {
        throw UsageError(std::string("--set: ") + e.what());
      }
      for (const auto& c : in_set) sources.emplace_back(s, c);
    }
    const bool no_clip = sources.empty();
    if (no_clip)
      for (const auto& c : act::apps::clip_set("synthetic")) sources.emplace_back("synthetic", c);
    for (std::size_t i = 0; i < sources.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (sources[i].second.name == sources[j].second.name)
          throw UsageError("clip '" + sources[i].second.name + "' is given twice (its output directory would be shared)");

    act::sim::SimParams sp;
    sp.initial.distance_m = o.start_distance;
    sp.initial.height_m = o.start_height;
    sp.initial.bearing_deg = o.start_bearing_deg;
    sp.tracking.lag_s = o.lag;
    sp.camera.horizontal_fov = o.fov_deg * kDeg;
    sp.substeps = o.substeps;
    sp.gimbal_pan = o.gimbal_pan;
    sp.replan_from_reference = o.replan_from_reference;
    sp.best_view_axis = &best_view_axis;
    sp.projected_spread = &spread;
    g_mount_pitch = o.stereo_mount_pitch_deg * kDeg;
    sp.stereo_joints_in_view = &stereo_joints_in_view;
    if (with_partner) {
      sp.group_best_view = &group_best_view;
      sp.mutual_occlusion = &mutual_occlusion;
      sp.pair_radius_m = o.safety_radius;
    }
    sp.validate();
    // SGBM splits its work by OpenCV's thread count: one thread keeps rendered runs
    // identical on every machine (and the sets run as parallel processes instead).
    if (o.perception == Perception::rendered) cv::setNumThreads(1);
    g_camera = sp.camera;

    // 3. Load every clip and check its start against the flight's limits: the drone starts
    //    at least min_height above the ground and outside the safety sphere.
    const double floor_z = act::viewpoint::ViewpointParams<double>{}.ground_z + o.min_height;
    std::vector<act::sim::ClipReplay> replays;
    replays.reserve(sources.size());
    for (const auto& [set, src] : sources) {
      auto seq = act::mocap::resample(act::apps::load(src), o.rate);
      if (o.duration > 0) {
        std::size_t n = 0;
        while (n < seq.size() && seq.times[n] - seq.times.front() <= o.duration + 1e-9) ++n;
        seq.times.resize(n);
        seq.frames.resize(n);
      }
      replays.emplace_back(std::move(seq));
      double pitch = 0;
      const act::sim::DroneState start = act::sim::initial_state(replays.back().frame(0), sp.initial, pitch);
      Eigen::Vector3d c;
      act::centroid(replays.back().frame(0), c);
      char b[256];
      if (start.position.z() < floor_z) {
        std::snprintf(b, sizeof b, "--start-height: %g m above the centre of '%s' starts the drone at z = %.2f m, below the "
                      "minimum flight height %.2f m (--min-height)", o.start_height, src.name.c_str(), start.position.z(), floor_z);
        throw UsageError(b);
      }
      if ((start.position - c).norm() < o.safety_radius) {
        std::snprintf(b, sizeof b, "--start-distance / --start-height: the drone would start %.2f m from the centre of '%s', "
                      "inside the %.2f m safety sphere (--safety-radius)", (start.position - c).norm(), src.name.c_str(), o.safety_radius);
        throw UsageError(b);
      }
    }

    // 3b. The partner: the same take, in the same capture frame, at the same rate and length.
    std::unique_ptr<act::sim::ClipReplay> partner;
    std::string partner_name;
    if (with_partner) {
      const auto src = act::apps::find_clip(o.partner_arg);
      partner_name = src.name;
      auto seq = act::mocap::resample(act::apps::load(src), o.rate);
      const std::size_t n = replays.front().size();
      if (seq.size() < n) {
        char b[256];
        std::snprintf(b, sizeof b, "--partner: '%s' has %zu frames at %g Hz, fewer than the subject's %zu: not the same take",
                      src.name.c_str(), seq.size(), o.rate, n);
        throw UsageError(b);
      }
      seq.times.resize(n);
      seq.frames.resize(n);
      const Eigen::Vector3d shift(o.partner_offset[0], o.partner_offset[1], 0);
      for (auto& f : seq.frames)
        for (int j = 0; j < act::kJointCount; ++j) f.positions.col(j) += shift;
      partner = std::make_unique<act::sim::ClipReplay>(std::move(seq));
      double pitch = 0;
      const act::sim::DroneState start = act::sim::initial_state(replays.front().frame(0), sp.initial, pitch);
      Eigen::Vector3d c;
      act::centroid(partner->frame(0), c);
      if ((start.position - c).norm() < o.safety_radius) {
        char b[256];
        std::snprintf(b, sizeof b, "--start-distance / --start-bearing: the drone would start %.2f m from the partner's centre, "
                      "inside the %.2f m safety sphere (--safety-radius)", (start.position - c).norm(), o.safety_radius);
        throw UsageError(b);
      }
    }

    // 4. Run and write.
    if (no_clip)
      std::cerr << "act_sim: no clip given: filming the built-in synthetic walker and dancer "
                   "(--clip or --set for CMU clips; see --help)\n";
    const fs::path out(o.out);
    fs::create_directories(out);
    act::apps::WrittenFiles written;
    std::vector<ClipSummary> summaries;
    std::vector<std::string> set_order;
    std::map<std::string, std::map<std::string, act::sim::AngleHistogram>> hist;  // set -> system -> histogram
    // --ceiling: what the bound assumes of a camera path, checked on this run's flights: the
    // smallest distance to the subject centre and the largest horizontal one (set -> min, max).
    std::map<std::string, std::pair<double, double>> flown;
    const bool bar = !o.quiet && sources.size() > 1;
    const bool plots = o.plots && systems.size() == 2 && systems[0] == "act" && systems[1] == "activetrack" && have_gnuplot();
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const std::string& set = sources[i].first;
      const std::string& name = sources[i].second.name;
      const act::sim::ClipReplay& clip = replays[i];
      if (std::find(set_order.begin(), set_order.end(), set) == set_order.end()) set_order.push_back(set);
      if (bar) {
        const int w = 30, done = static_cast<int>(w * i / sources.size());
        std::cerr << "\r[" << std::string(done, '#') << std::string(w - done, ' ') << "] " << i << "/" << sources.size()
                  << "  " << name << "          " << std::flush;
      }
      ClipRun run{set, name, {}};
      const fs::path dir = out / name;
      fs::create_directories(dir);
      for (const auto& sys : systems) {
        ClipResult r = run_system(sys, clip, name, o, sp, partner.get());
        act::sim::write_frames_csv(dir / (sys + "_frames.csv"), r.frames, with_partner, r.summary.pair.tracked);
        act::sim::write_path_csv(dir / (sys + "_path.csv"), r.path, with_partner);
        written.add(dir / (sys + "_frames.csv"));
        written.add(dir / (sys + "_path.csv"));
        hist[set][sys].merge(r.summary.angles);
        if (o.ceiling) {
          auto& fl = flown.try_emplace(set, std::numeric_limits<double>::infinity(), 0.0).first->second;
          for (const auto& fr : r.frames)
            if (fr.subject_centre.allFinite()) {
              fl.first = std::min(fl.first, (fr.position - fr.subject_centre).norm());
              fl.second = std::max(fl.second, (fr.position - fr.subject_centre).head<2>().norm());
            }
        }
        summaries.push_back(r.summary);
        run.by_system.emplace(sys, std::move(r));
      }
      if (o.video) {
        render_video(run, clip, systems, o, dir, partner.get());
        written.add(dir / "footage.avi");
        written.add(dir / "still.png");
      }
      if (plots) {
        run_gnuplot(dir, "fig12.gp", act_sim_plots::kFig12,
                    "act='" + systems[0] + "_frames.csv'; at='" + systems[1] + "_frames.csv'; name='" + plot_word(name) + "'");
        written.add(dir / "fig12.gp");
        written.add(dir / "fig12.png");
      }
      for (auto& [k, v] : run.by_system) {  // keep only the summaries in memory
        v.frames.clear();
        v.frames.shrink_to_fit();
        v.path.clear();
        v.path.shrink_to_fit();
      }
    }
    if (bar) std::cerr << "\r[" << std::string(30, '#') << "] " << sources.size() << "/" << sources.size() << std::string(30, ' ') << "\n";
    act::sim::write_summaries_json(out / "summary.json", summaries);
    written.add(out / "summary.json");

    // The ceiling (issue 15): what any camera could do on these clips at this speed limit.
    std::map<std::string, std::array<long, 5>> ceiling;  // set -> frames, bound, estimate, follower, follower without amax
    if (o.ceiling) {
      const fs::path file = out / "ceiling.csv";
      {  // closed before WrittenFiles::add, which counts only what is on disk
        auto cs = act::sim::detail::open_out(file);  // the writers' open: its error names the file
        cs << "set,clip,frames,bound_within,estimate_within,follower_within,follower_unlimited_within,bound_fraction,estimate_fraction,"
              "follower_fraction,follower_unlimited_fraction\n";
        for (std::size_t i = 0; i < sources.size(); ++i) {
          double pitch = 0;
          const Eigen::Vector3d start = act::sim::initial_state(replays[i].frame(0), sp.initial, pitch).position;
          const ClipCeiling c = clip_ceiling(replays[i], start, o);
          const auto &B = c.bound, &E = c.estimate;
          const auto &P = c.follower, &U = c.follower_unlimited;
          auto& acc = ceiling[sources[i].first];
          acc[0] += B.frames;
          acc[1] += B.within;
          acc[2] += E.within;
          acc[3] += P.within;
          acc[4] += U.within;
          cs << sources[i].first << ',' << sources[i].second.name << ',' << B.frames << ',' << B.within << ',' << E.within << ','
             << P.within << ',' << U.within << ',' << B.fraction() << ',' << E.fraction() << ',' << P.fraction() << ','
             << U.fraction() << '\n';
        }
      }
      written.add(file);
    }

    // Fig. 11 data, one file per set: bin label, then the fraction per system.
    std::string set_words;
    for (const auto& s : set_order) {
      {
        std::ofstream f(out / ("fig11_" + s + ".dat"));
        f << "# within30";
        for (const auto& sys : systems) f << ' ' << hist[s][sys].fraction_within_30();
        f << "\n";
        for (int b = 0; b < act::sim::AngleHistogram::kBins; ++b) {
          f << b * 15 << "-" << (b + 1) * 15;
          for (const auto& sys : systems) f << ' ' << hist[s][sys].fraction(b);
          f << "\n";
        }
      }
      written.add(out / ("fig11_" + s + ".dat"));
      set_words += (set_words.empty() ? "" : " ") + plot_word(s);
    }
    if (plots) {
      run_gnuplot(out, "fig11.gp", act_sim_plots::kFig11, "sets='" + set_words + "'");
      written.add(out / "fig11.gp");
      written.add(out / "fig11.png");
    }

    // The summary table.
    std::printf("\n%-12s %-12s %6s %8s %8s %8s %8s %8s %6s %6s %7s  %s\n", "clip", "system", "frames", "within30", "mean_deg",
                "inframe%", "min_d_m", "max_v", "v_viol", "a_viol", "replans", "statuses");
    for (const auto& s : summaries) {
      std::string st;
      for (const auto& [k, v] : s.status_counts) st += k + "=" + std::to_string(v) + " ";
      std::printf("%-12s %-12s %6ld %7s%% %8.1f %7s%% %8.2f %8.2f %6ld %6ld %7ld  %s\n", s.clip.c_str(), s.system.c_str(),
                  s.frames, pct(s.angles.fraction_within_30()).c_str(), s.mean_angle_deg, pct(s.fraction_in_frame).c_str(),
                  s.min_distance_m, s.max_speed, s.speed_violations, s.acceleration_violations, s.replans, st.c_str());
    }
    if (with_partner) {
      std::printf("\nThe pair (%s with partner %s): both = every joint of both in frame; occlusion = mean fraction of both "
                  "bodies' joints hidden by the other (capsules per bone); group30 = within 30 deg of the group's best view (PCA of the union); act-group flies %s\n",
                  sources.front().second.name.c_str(), partner_name.c_str(), std::string(act::viewpoint::to_string(o.group_view)).c_str());
      std::printf("%-12s %-12s %7s %9s %9s %8s %9s %9s %9s %9s\n", "clip", "system", "both%", "occl_mean", "occl_frm%", "group30",
                  "min_d_sub", "min_d_par", "frm<r_sub", "frm<r_par");
      for (const auto& s : summaries) {
        const auto& P = s.pair;
        std::printf("%-12s %-12s %6s%% %9.3f %8s%% %7s%% %9.2f %9.2f %9ld %9ld\n", s.clip.c_str(), s.system.c_str(),
                    pct(P.fraction_both_in_frame).c_str(), P.mean_occlusion, pct(P.fraction_occluded).c_str(),
                    pct(P.group_angles.fraction_within_30()).c_str(), s.min_distance_m, P.min_partner_distance_m,
                    P.frames_lead_within_radius, P.frames_partner_within_radius);
      }
      // --perception stereo: act-target and act-group tell the two apart through SubjectTracker.
      bool any = false;
      for (const auto& s : summaries) any = any || s.pair.tracked;
      if (any) {
        std::printf("\nIdentity (SubjectTracker on the unlabelled, per-frame shuffled skeletons; frames CSV: subject_track_id, "
                    "partner_track_id, identity_switch): frames where a person's id differs from its first, and whether the "
                    "filmed person (the one the start faces) is %s\n", sources.front().second.name.c_str());
        for (const auto& s : summaries)
          if (s.pair.tracked)
            std::printf("%-12s %-12s identity_switches %ld  target_is_subject %s\n", s.clip.c_str(), s.system.c_str(),
                        s.pair.identity_switches, s.pair.target_is_subject ? "yes" : "no");
      }
    }
    if (o.perception == Perception::rendered) {
      // What the rendered perception delivered (ClipSummary::perception; see docs/perception.md).
      std::printf("\nRendered perception: 3D error of the measured joints against the MoCap truth, and what was lost\n");
      std::printf("%-12s %-12s %8s %8s %8s %8s %8s %8s %8s %8s %8s\n", "clip", "system", "joints", "err_med", "err_p95",
                  "out_view", "part_out", "no_skel", "occluded", "missed", "depth_fail");
      for (const auto& s : summaries) {
        const auto& P = s.perception;
        auto count = [&](const std::string& k) {
          auto it = P.counts.find(k);
          return it == P.counts.end() ? 0L : it->second;
        };
        long depth_fail = 0;
        for (const auto& [k, v] : P.counts)
          if (k.rfind("depth_", 0) == 0 && k != "depth_ok") depth_fail += v;
        std::printf("%-12s %-12s %8ld %8.3f %8.3f %8ld %8ld %8ld %8ld %8ld %8ld\n", s.clip.c_str(), s.system.c_str(),
                    P.joints_measured, P.error_median_m, P.error_p95_m, P.frames_out_of_stereo_view,
                    P.frames_partly_out_of_stereo_view, count("frames_no_skeleton"), count("detector_occluded"),
                    count("detector_missed"), depth_fail);
      }
    }
    std::printf("\nFraction of frames within 30 deg of the best view (Fig. 11):\n");
    for (const auto& s : set_order) {
      std::printf("  %-8s", s.c_str());
      for (const auto& sys : systems)
        std::printf("  %s %s%% (%ld frames)", system_label(sys).c_str(), pct(hist[s][sys].fraction_within_30()).c_str(),
                    hist[s][sys].total);
      if (const auto it = ceiling.find(s); it != ceiling.end() && it->second[0] > 0)
        std::printf("\n            ceiling at --vmax: estimate %s%%, bound %s%%; ideal follower of the current view %s%% (%s%% "
                    "without --amax)",
                    pct(double(it->second[2]) / double(it->second[0])).c_str(), pct(double(it->second[1]) / double(it->second[0])).c_str(),
                    pct(double(it->second[3]) / double(it->second[0])).c_str(), pct(double(it->second[4]) / double(it->second[0])).c_str());
      if (const auto it = flown.find(s); it != flown.end() && it->second.second > 0)
        std::printf("\n            (the bound covers camera paths at most --vmax horizontally, >= %g m from the subject centre and "
                    "within %g m of it horizontally; this run's flights: >= %.2f m, within %.2f m)",
                    o.safety_radius, act::sim::ViewCeilingParams{}.max_distance, it->second.first, it->second.second);
      std::printf("\n");
    }
    std::printf("\nWrote %s\n", written.summary(out).c_str());
    if (o.plots && !plots)
      std::printf("(no plots: %s)\n", systems.size() != 2 ? "they compare both systems (--systems act,activetrack)" : "gnuplot not found");
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "act_sim: " << e.what() << "\nRun with --help for more information.\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "act_sim: " << e.what() << "\n";
    return 1;
  }
}
