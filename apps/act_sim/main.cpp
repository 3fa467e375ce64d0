// act_sim: the MoCap flight simulator. Replays CMU clips at the camera rate, films each with
// ACT (the paper's loop) and the Active Track baseline from the same start, and writes the
// per-frame CSVs, the flown paths, a JSON summary, the Fig. 11 / Fig. 12 plots (gnuplot) and,
// with --video, the footage of both cameras side by side. Runs without a display.
//
//   act_sim --clip 02_01                       one clip (a file, or a name in $ACT_MOCAP_DIR)
//   act_sim --clips DIR                        every .amc/.bvh in DIR
//   act_sim --set slow --set fast              the paper's slow and fast sets (act::mocap)
//   act_sim --help                             every option, with the paper's values
#include <act/mocap/clip_sets.hpp>
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/refinement/kalman_refiner.hpp>
#include <act/render/footage_renderer.hpp>
#include <act/sim/systems.hpp>
#include <act/sim/writers.hpp>
#include <act/viewpoint/metrics.hpp>

#include "plot_scripts.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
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

struct Options {
  std::vector<std::string> clip_args;
  std::string clips_dir;
  std::vector<std::string> sets;
  std::string systems = "act,activetrack";
  std::string out = "act_sim_out";
  bool video = false;
  bool plots = true;
  bool quiet = false;
  double rate = 25;
  double duration = 0;  // 0 = whole clip
  // Refinement (Sec. III.B)
  std::string refiner = "polynomial";
  int window = 15, order = 5;
  double weight = 200, voter_threshold = 0.5;
  std::string voter_mode = "per-joint";
  // Viewpoint (Sec. IV.A)
  double r0 = 3, k = 0.4, gate = 1.5, pitch_min_deg = -45, pitch_max_deg = 15, min_height = 0.3;
  std::string side = "nearer";
  bool hold_replan = true;
  bool retreat = true;
  bool escape = true;
  std::string heading = "paper";
  double escape_horizon = 2.0, escape_margin = 0.5;
  // Planning (Sec. IV.B)
  double vmax = 1.5, amax = 2.5, max_yaw_rate_deg = 1.5 / kDeg, stretch = 1.2, safety_radius = 2;
  int retries = 5;
  std::string timing = "paper", fallback = "none", end = "rest", yaw_timing = "shared";
  // Simulation
  double start_distance = 4, start_height = 1.5, start_bearing_deg = 0, lag = 0, fov_deg = 94;
  int substeps = 10;
  bool gimbal_pan = false;
  bool replan_from_reference = false;
  std::string perception = "perfect";
  double drop_joints = 0, drop_frames = 0, poison_joints = 0;
  double stereo_mount_pitch_deg = -15;
  act::sim::StereoNoiseParams stereo{};
  unsigned long seed = 1;
  int video_width = 640;
};

fs::path resolve_clip(const std::string& arg) {
  fs::path p(arg);
  if (fs::is_regular_file(p)) return p;
  const char* env = std::getenv("ACT_MOCAP_DIR");
  if (env != nullptr && *env != '\0') {
    const fs::path dir(env);
    for (const char* ext : {"", ".amc", ".bvh"}) {
      const fs::path q = dir / (arg + ext);
      if (fs::is_regular_file(q)) return q;
    }
    throw std::runtime_error("clip '" + arg + "' not found as a file nor in ACT_MOCAP_DIR=" + dir.string());
  }
  throw std::runtime_error("clip '" + arg + "' is not a file, and ACT_MOCAP_DIR is not set to look it up by name");
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string system_label(const std::string& sys) { return sys == "act" ? "ACT" : "Active Track"; }

act::cinematographer::CinematographerParams<double> act_params(const Options& o) {
  act::cinematographer::CinematographerParams<double> p;
  p.camera_rate_hz = o.rate;
  p.refinement.predictor.window = o.window;
  p.refinement.predictor.order = o.order;
  p.refinement.predictor.acceleration_weight = o.weight;
  p.refinement.voter.threshold = o.voter_threshold;
  p.refinement.voter.mode = o.voter_mode == "whole-pose" ? act::VoterMode::WholePose : act::VoterMode::PerJoint;
  p.viewpoint.r0 = o.r0;
  p.viewpoint.k = o.k;
  p.viewpoint.epsilon_threshold = o.gate;
  p.viewpoint.min_pitch = o.pitch_min_deg * kDeg;
  p.viewpoint.max_pitch = o.pitch_max_deg * kDeg;
  p.viewpoint.min_height = o.min_height;
  p.viewpoint.side = o.side == "front" ? act::viewpoint::Side::front : act::viewpoint::Side::nearer_camera;
  p.replan_held_views = o.hold_replan;
  p.retreat_on_rejection = o.retreat;
  p.escape_on_danger = o.escape;
  p.heading = o.heading == "face-subject" ? act::cinematographer::Heading::face_subject : act::cinematographer::Heading::paper;
  p.escape.horizon = o.escape_horizon;
  p.escape.margin = o.escape_margin;
  return p;
}

act::planning::ReplanParameters<double> plan_params(const Options& o) {
  act::planning::ReplanParameters<double> p;
  p.limits.max_speed = o.vmax;
  p.limits.max_acceleration = o.amax;
  p.limits.max_yaw_rate = o.max_yaw_rate_deg * kDeg;
  p.stretch_factor = o.stretch;
  p.max_stretches = o.retries;
  p.safety_radius = o.safety_radius;
  p.timing = o.timing == "minimal" ? act::planning::TimingPolicy::minimal_time : act::planning::TimingPolicy::paper_stretch;
  p.fallback = o.fallback == "natural"  ? act::planning::Fallback::natural_end
               : o.fallback == "brake"  ? act::planning::Fallback::brake
               : o.fallback == "both"   ? act::planning::Fallback::natural_then_brake
                                        : act::planning::Fallback::none;
  p.end = o.end == "natural" ? act::planning::EndCondition::natural : act::planning::EndCondition::rest;
  p.yaw_timing = o.yaw_timing == "own" ? act::planning::YawTiming::own : act::planning::YawTiming::shared;
  return p;
}

// Metrics of the true pose (act::viewpoint's definitions).
bool best_view_axis(const act::SkeletonFrame<double>& f, Eigen::Vector3d& axis) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  axis = d.best_view_axis();
  return true;
}
double g_fov_deg = 94;
double spread(const act::SkeletonFrame<double>& f, const Eigen::Vector3d& c, double yaw, double pitch) {
  const auto K = act::viewpoint::PinholeCamera<double>::from_hfov(1280, 720, g_fov_deg * kDeg);
  act::viewpoint::CameraPose<double> cam;
  cam.position = c;
  cam.yaw = yaw;
  cam.pitch = pitch;
  return act::viewpoint::projected_spread(f, cam, K).image_fraction;
}

struct ClipRun {
  std::string set, name;
  std::map<std::string, ClipResult> by_system;
};

ClipResult run_system(const std::string& sys, const act::sim::ClipReplay& clip, const std::string& name,
                      const Options& o, const act::sim::SimParams& sp) {
  act::sim::PerfectPerception perfect;
  auto sp_stereo = o.stereo;
  sp_stereo.seed = o.seed;
  act::sim::StereoPerception stereo({}, sp_stereo, o.stereo_mount_pitch_deg * kDeg);
  act::sim::PerceptionModel& base =
      o.perception == "stereo" ? static_cast<act::sim::PerceptionModel&>(stereo) : perfect;
  act::sim::FaultInjection faults(base, {o.drop_joints, o.drop_frames, o.poison_joints, o.seed});
  act::sim::PerceptionModel& perception =
      (o.drop_joints > 0 || o.drop_frames > 0 || o.poison_joints > 0) ? static_cast<act::sim::PerceptionModel&>(faults)
                                                                       : base;
  if (sys == "act") {
    auto p = act_params(o);
    p.planning = plan_params(o);
    if (o.refiner == "kalman") {
      act::cinematographer::CinematographerParams<double, act::KalmanRefinerParams> pk;
      pk.camera_rate_hz = p.camera_rate_hz;
      pk.viewpoint = p.viewpoint;
      pk.planning = p.planning;
      pk.replan_held_views = p.replan_held_views;
      pk.retreat_on_rejection = p.retreat_on_rejection;
      pk.escape_on_danger = p.escape_on_danger;
      pk.heading = p.heading;
      pk.escape = p.escape;
      act::sim::ActSystem<act::KalmanRefiner<double>> s(pk);
      return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys);
    }
    act::sim::ActSystem<> s(p);
    return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys);
  }
  act::cinematographer::ActiveTrackParams<double> ap;
  ap.planning = plan_params(o);
  ap.camera_rate_hz = o.rate;
  ap.min_height = o.min_height;
  ap.escape_on_danger = o.escape;
  ap.escape.horizon = o.escape_horizon;
  ap.escape.margin = o.escape_margin;
  act::sim::ActiveTrackSystem s(ap);
  s.set_first_pose(clip.frame(0));
  return act::sim::simulate<act::sim::Segment>(clip, s, perception, sp, name, sys);
}

void render_video(const ClipRun& run, const act::sim::ClipReplay& clip, const std::vector<std::string>& systems,
                  const Options& o, const fs::path& dir) {
  act::render::PinholeCamera cam;
  cam.width = o.video_width;
  cam.height = o.video_width * 9 / 16;
  cam.horizontal_fov_deg = o.fov_deg;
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
      R.render(clip.frame(k), {f.position, f.camera_yaw, f.gimbal_pitch}, ov, views[s]);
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

void run_gnuplot(const fs::path& dir, const std::string& script_name, const char* script, const std::string& vars) {
  {
    std::ofstream s(dir / script_name);
    s << script;
  }
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot -e \"" + vars + "\" " + script_name + " 2>&1";
  if (std::system(cmd.c_str()) != 0) std::cerr << "act_sim: gnuplot failed on " << (dir / script_name) << "\n";
}

std::string pct(double f) {
  if (!std::isfinite(f)) return "  n/a";
  char b[16];
  std::snprintf(b, sizeof b, "%5.1f", 100 * f);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"act_sim: films CMU MoCap clips with ACT and with an Active Track-style follower from the same start,\n"
               "and reports the paper's viewpoint quality (Sec. VI.B, Fig. 11 and 12). Defaults are the paper's values."};
  app.get_formatter()->column_width(42);
  auto* g_in = "Input";
  app.add_option("--clip", o.clip_args, "A clip file (.amc with its .asf beside it, or .bvh), or a clip name looked up in "
                                       "$ACT_MOCAP_DIR (e.g. 02_01). Repeatable.")
      ->group(g_in);
  app.add_option("--clips", o.clips_dir, "Every .amc and .bvh file in this directory (batch).")->group(g_in);
  app.add_option("--set", o.sets, "A named clip set: 'slow' (walks, 135_06, 120_09/11, zombie) or 'fast' (dances, runs), "
                                  "from $ACT_MOCAP_DIR. Repeatable; Fig. 11 gets one panel per set.")
      ->group(g_in);
  app.add_option("--duration", o.duration, "Use only the first SECONDS of each clip (0 = whole clip).")->group(g_in);
  const char* g_out = "Output";
  app.add_option("--systems", o.systems, "Comma-separated systems to compare: act, activetrack.")->capture_default_str()->group(g_out);
  app.add_option("--out", o.out, "Output directory (created).")->capture_default_str()->group(g_out);
  app.add_flag("--video", o.video, "Render footage.avi (MJPG) per clip: each system's camera side by side, and still.png "
                                   "(the frames at 1/4, 1/2 and 3/4 of the clip).")
      ->group(g_out);
  app.add_option("--video-width", o.video_width, "Width in px of each camera view in the video.")->capture_default_str()->group(g_out);
  app.add_flag("!--no-plots", o.plots, "Do not run gnuplot (the data files are still written).")->group(g_out);
  app.add_flag("-q,--quiet", o.quiet, "No progress bar.")->group(g_out);

  const char* g_sim = "Simulation";
  app.add_option("--rate", o.rate, "Camera rate in Hz (the paper's stereo cameras: 25).")->capture_default_str()->group(g_sim);
  app.add_option("--start-distance", o.start_distance, "Initial horizontal distance (m) of the drone in front of the subject.")
      ->capture_default_str()->group(g_sim);
  app.add_option("--start-height", o.start_height, "Initial height (m) of the drone above the subject's centre.")
      ->capture_default_str()->group(g_sim);
  app.add_option("--start-bearing", o.start_bearing_deg, "Initial bearing (deg, CCW) of the drone from the subject's front.")
      ->capture_default_str()->group(g_sim);
  app.add_option("--lag", o.lag, "First-order tracking lag of the autopilot (s); 0 = ideal tracking.")->capture_default_str()->group(g_sim);
  app.add_flag("--replan-from-reference", o.replan_from_reference,
               "With --lag: re-plan from the reference being tracked instead of the flown state.")
      ->group(g_sim);
  app.add_option("--substeps", o.substeps, "Flown-path samples per frame (limit and clearance checks, path CSV).")
      ->capture_default_str()->group(g_sim);
  app.add_flag("--gimbal-pan", o.gimbal_pan, "3-axis gimbal: the camera pans to centre the subject (the Zenmuse X3 can); "
                                             "default: it looks along the drone's body yaw and only pitches.")
      ->group(g_sim);
  app.add_option("--fov", o.fov_deg, "Horizontal field of view (deg) of the filming camera (Zenmuse X3: 94), 16:9.")
      ->capture_default_str()->group(g_sim);
  app.add_option("--perception", o.perception, "Perception model: perfect (the truth, the paper's Sec. VI.B) or stereo "
                                               "(stereo-like noise of a rig fixed to the drone's front, act::sim::StereoNoise).")
      ->capture_default_str()->group(g_sim);
  app.add_option("--stereo-mount-pitch", o.stereo_mount_pitch_deg, "Stereo rig tilt (deg, down negative).")
      ->capture_default_str()->group(g_sim);
  app.add_option("--stereo-pixel-sigma", o.stereo.pixel_sigma, "Stereo: keypoint noise (px).")->capture_default_str()->group(g_sim);
  app.add_option("--stereo-disparity-sigma", o.stereo.disparity_sigma, "Stereo: disparity noise (px).")
      ->capture_default_str()->group(g_sim);
  app.add_option("--stereo-outliers", o.stereo.limb_outlier_probability, "Stereo: gross depth outlier probability per limb joint.")
      ->capture_default_str()->group(g_sim);
  app.add_option("--stereo-drop", o.stereo.drop_probability, "Stereo: probability a joint is not detected.")
      ->capture_default_str()->group(g_sim);
  app.add_option("--drop-joints", o.drop_joints, "Probability that a joint is missing in a frame.")->capture_default_str()->group(g_sim);
  app.add_option("--drop-frames", o.drop_frames, "Probability that a whole frame is lost (all NaN).")->capture_default_str()->group(g_sim);
  app.add_option("--poison-joints", o.poison_joints, "Probability that a joint is NaN but flagged valid (a caller bug).")
      ->capture_default_str()->group(g_sim);
  app.add_option("--seed", o.seed, "Seed of the fault injection.")->capture_default_str()->group(g_sim);

  const char* g_ref = "Refinement (Sec. III.B)";
  app.add_option("--refiner", o.refiner, "polynomial (the paper: predictor + voter) or kalman.")->capture_default_str()->group(g_ref);
  app.add_option("--window,-N", o.window, "N: samples in the polynomial fit window.")->capture_default_str()->group(g_ref);
  app.add_option("--order,-n", o.order, "n: polynomial order.")->capture_default_str()->group(g_ref);
  app.add_option("--weight,-w", o.weight, "w: weight of the integrated squared acceleration (Eq. 3).")->capture_default_str()->group(g_ref);
  app.add_option("--voter-threshold", o.voter_threshold, "Voter: a measurement farther than this (m) from the model is replaced.")
      ->capture_default_str()->group(g_ref);
  app.add_option("--voter-mode", o.voter_mode, "per-joint or whole-pose.")->capture_default_str()->group(g_ref);

  const char* g_vp = "Viewpoint (Sec. IV.A)";
  app.add_option("--r0", o.r0, "Eq. 4: minimum camera distance r0 (m).")->capture_default_str()->group(g_vp);
  app.add_option("--k", o.k, "Eq. 4: radius gain k (per m/s): r = r0 (1 + k v).")->capture_default_str()->group(g_vp);
  app.add_option("--gate", o.gate, "Eq. 6: viewpoint-jump threshold on epsilon = lambda2 / lambda3.")->capture_default_str()->group(g_vp);
  app.add_option("--pitch-min", o.pitch_min_deg, "Lowest camera look pitch (deg, looking down negative).")->capture_default_str()->group(g_vp);
  app.add_option("--pitch-max", o.pitch_max_deg, "Highest camera look pitch (deg).")->capture_default_str()->group(g_vp);
  app.add_option("--min-height", o.min_height, "Minimum flight height (m).")->capture_default_str()->group(g_vp);
  app.add_option("--side", o.side, "Sign of the best-view axis: nearer (to the current camera) or front (of the torso).")
      ->capture_default_str()->group(g_vp);
  app.add_option("--replan-held", o.hold_replan, "Re-plan to a held view (gate/degenerate) that follows the subject; "
                                               "false = the literal 'do not move'.")
      ->capture_default_str()->group(g_vp);
  app.add_option("--retreat", o.retreat, "When the segment to the viewpoint is rejected, try one to the current bearing at the "
                                         "same radius (act's addition); false = keep flying, as the paper.")
      ->capture_default_str()->group(g_vp);

  app.add_option("--escape", o.escape, "Look-ahead safety (act's addition): when the plan to be flown comes within "
                                       "r_s + margin of the subject's predicted centre within the horizon, fly an escape "
                                       "segment instead; false = the paper's per-segment check only.")
      ->capture_default_str()->group(g_vp);
  app.add_option("--heading", o.heading, "ACT's body yaw: paper (to the viewpoint's yaw over the segment's time) or "
                                         "face-subject (to the subject's bearing over the yaw's own time: the body-fixed "
                                         "stereo rig keeps the subject in view).")
      ->check(CLI::IsMember({"paper", "face-subject"}))->capture_default_str()->group(g_vp);
  app.add_option("--escape-horizon", o.escape_horizon, "Look-ahead horizon of --escape (s).")->capture_default_str()->group(g_vp);
  app.add_option("--escape-margin", o.escape_margin, "Margin over r_s that --escape keeps (m).")->capture_default_str()->group(g_vp);

  const char* g_pl = "Planning (Sec. IV.B)";
  app.add_option("--vmax", o.vmax, "Maximum speed (m/s).")->capture_default_str()->group(g_pl);
  app.add_option("--amax", o.amax, "Maximum acceleration (m/s^2).")->capture_default_str()->group(g_pl);
  app.add_option("--max-yaw-rate", o.max_yaw_rate_deg, "Maximum yaw rate (deg/s; act's addition, the paper gives none).")
      ->capture_default_str()->group(g_pl);
  app.add_option("--stretch", o.stretch, "Duration stretch factor per infeasible try.")->capture_default_str()->group(g_pl);
  app.add_option("--retries", o.retries, "Maximum stretches before giving up (then: keep flying the current segment).")
      ->capture_default_str()->group(g_pl);
  app.add_option("--safety-radius", o.safety_radius, "r_s: radius (m) of the safety sphere around the subject.")
      ->capture_default_str()->group(g_pl);
  app.add_option("--timing", o.timing, "paper (trapezoidal T, 1.2x stretches) or minimal (smallest certified T).")
      ->capture_default_str()->group(g_pl);
  app.add_option("--fallback", o.fallback, "When planning fails: none (the paper), natural, brake or both.")
      ->capture_default_str()->group(g_pl);
  app.add_option("--yaw-timing", o.yaw_timing, "shared (the paper: yaw over the segment's T) or own (yaw over its own "
                                               "trapezoidal time, then held: the body-fixed stereo rig keeps facing the subject).")
      ->check(CLI::IsMember({"shared", "own"}))->capture_default_str()->group(g_pl);
  app.add_option("--end", o.end, "End condition of each segment: rest or natural.")->capture_default_str()->group(g_pl);
  CLI11_PARSE(app, argc, argv);

  try {
    g_fov_deg = o.fov_deg;
    if (o.perception != "perfect" && o.perception != "stereo")
      throw std::runtime_error("--perception: 'perfect' or 'stereo', not '" + o.perception + "'");
    o.stereo.validate();
    // Clips, grouped in sets.
    std::vector<std::pair<std::string, fs::path>> clips;  // (set, file)
    for (const auto& a : o.clip_args) clips.emplace_back("clip", resolve_clip(a));
    if (!o.clips_dir.empty()) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(o.clips_dir))
        if (e.is_regular_file() && (e.path().extension() == ".amc" || e.path().extension() == ".bvh")) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) clips.emplace_back(fs::path(o.clips_dir).filename().string(), f);
    }
    for (const auto& s : o.sets) {
      if (s != "slow" && s != "fast") throw std::runtime_error("--set: unknown set '" + s + "' (slow or fast)");
      const auto add = [&](const auto& names) {
        for (std::string_view n : names) clips.emplace_back(s, resolve_clip(std::string(n)));
      };
      if (s == "slow") add(act::mocap::kSlowClips);
      else add(act::mocap::kFastClips);
    }
    if (clips.empty()) throw std::runtime_error("no clip given: use --clip, --clips or --set (see --help)");
    const std::vector<std::string> systems = split(o.systems, ',');
    for (const auto& s : systems)
      if (s != "act" && s != "activetrack") throw std::runtime_error("--systems: unknown system '" + s + "'");
    if (systems.empty()) throw std::runtime_error("--systems: none given");

    act::sim::SimParams sp;
    sp.initial.distance_m = o.start_distance;
    sp.initial.height_m = o.start_height;
    sp.initial.bearing_deg = o.start_bearing_deg;
    sp.tracking.lag_s = o.lag;
    sp.fov.horizontal_deg = o.fov_deg;
    sp.substeps = o.substeps;
    sp.gimbal_pan = o.gimbal_pan;
    sp.replan_from_reference = o.replan_from_reference;
    sp.vmax = o.vmax;
    sp.amax = o.amax;
    sp.best_view_axis = &best_view_axis;
    sp.projected_spread = &spread;
    // Validate every parameter before the first clip runs (InvalidParameter names the field).
    {
      auto p = act_params(o);
      p.planning = plan_params(o);
      act::cinematographer::Cinematographer<double> check(p);
      sp.validate();
    }

    const fs::path out(o.out);
    fs::create_directories(out);
    std::vector<ClipSummary> summaries;
    std::vector<std::string> set_order;
    std::map<std::string, std::map<std::string, act::sim::AngleHistogram>> hist;  // set -> system -> histogram
    std::vector<ClipRun> runs;
    const bool bar = !o.quiet && clips.size() > 1;
    for (std::size_t i = 0; i < clips.size(); ++i) {
      const auto& [set, file] = clips[i];
      if (std::find(set_order.begin(), set_order.end(), set) == set_order.end()) set_order.push_back(set);
      const std::string name = file.stem().string();
      if (bar) {
        const int w = 30, done = static_cast<int>(w * i / clips.size());
        std::cerr << "\r[" << std::string(done, '#') << std::string(w - done, ' ') << "] " << i << "/" << clips.size()
                  << "  " << name << "          " << std::flush;
      }
      auto seq = act::mocap::resample(act::mocap::load_clip(file), o.rate);
      if (o.duration > 0) {
        std::size_t n = 0;
        while (n < seq.size() && seq.times[n] - seq.times.front() <= o.duration + 1e-9) ++n;
        seq.times.resize(n);
        seq.frames.resize(n);
      }
      const act::sim::ClipReplay clip(std::move(seq));
      ClipRun run{set, name, {}};
      const fs::path dir = out / name;
      fs::create_directories(dir);
      for (const auto& sys : systems) {
        ClipResult r = run_system(sys, clip, name, o, sp);
        act::sim::write_frames_csv(dir / (sys + "_frames.csv"), r.frames);
        act::sim::write_path_csv(dir / (sys + "_path.csv"), r.path);
        hist[set][sys].merge(r.summary.angles);
        summaries.push_back(r.summary);
        run.by_system.emplace(sys, std::move(r));
      }
      if (o.video) render_video(run, clip, systems, o, dir);
      if (o.plots && systems.size() == 2 && have_gnuplot())
        run_gnuplot(dir, "fig12.gp", act_sim_plots::kFig12,
                    "act='" + systems[0] + "_frames.csv'; at='" + systems[1] + "_frames.csv'; name='" + name + "'");
      for (auto& [k, v] : run.by_system) {  // keep only the summaries in memory
        v.frames.clear();
        v.frames.shrink_to_fit();
        v.path.clear();
        v.path.shrink_to_fit();
      }
    }
    if (bar) std::cerr << "\r[" << std::string(30, '#') << "] " << clips.size() << "/" << clips.size() << std::string(30, ' ') << "\n";
    act::sim::write_summaries_json(out / "summary.json", summaries);

    // Fig. 11 data, one file per set: bin label, then the fraction per system.
    std::string set_words;
    for (const auto& s : set_order) {
      std::ofstream f(out / ("fig11_" + s + ".dat"));
      f << "# within30";
      for (const auto& sys : systems) f << ' ' << hist[s][sys].fraction_within_30();
      f << "\n";
      for (int b = 0; b < act::sim::AngleHistogram::kBins; ++b) {
        f << b * 15 << "-" << (b + 1) * 15;
        for (const auto& sys : systems) f << ' ' << hist[s][sys].fraction(b);
        f << "\n";
      }
      set_words += (set_words.empty() ? "" : " ") + s;
    }
    if (o.plots && systems.size() == 2 && have_gnuplot()) run_gnuplot(out, "fig11.gp", act_sim_plots::kFig11, "sets='" + set_words + "'");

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
    std::printf("\nFraction of frames within 30 deg of the best view (Fig. 11):\n");
    for (const auto& s : set_order) {
      std::printf("  %-8s", s.c_str());
      for (const auto& sys : systems)
        std::printf("  %s %s%% (%ld frames)", system_label(sys).c_str(), pct(hist[s][sys].fraction_within_30()).c_str(),
                    hist[s][sys].total);
      std::printf("\n");
    }
    std::printf("\nWrote %s/summary.json, per-clip CSVs%s%s\n", out.string().c_str(),
                o.plots && have_gnuplot() ? ", fig11.png, <clip>/fig12.png" : "", o.video ? ", <clip>/footage.avi + still.png" : "");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "act_sim: " << e.what() << "\n";
    return 1;
  }
}
