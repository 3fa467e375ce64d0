// The loop on real CMU clips (ACT_MOCAP_DIR): every invariant the paper's planner promises,
// checked on the flown path (sampled 20 times per frame), for ACT and the Active Track
// baseline; then the same clip with dropped joints, lost frames and NaN joints runs to the
// end with every frame's reason counted.
#include <act/mocap/load.hpp>
#include <act/mocap/resample.hpp>
#include <act/sim/systems.hpp>
#include <act/viewpoint/metrics.hpp>

#include "check.hpp"

namespace sim = act::sim;

namespace {
bool axis_of(const act::SkeletonFrame<double>& f, Eigen::Vector3d& a) {
  const auto d = act::viewpoint::compute_view_descriptor(f);
  if (!d.ok()) return false;
  a = d.best_view_axis();
  return true;
}

void check_invariants(const sim::ClipResult& R, std::size_t frames) {
  const auto& S = R.summary;
  std::printf("%-8s %-12s frames %4ld  within30 %5.1f%%  min distance %.3f m  max v %.3f  max a %.3f  replans %ld  "
              "continuity p %.1e v %.1e a %.1e\n",
              S.clip.c_str(), S.system.c_str(), S.frames, 100 * S.angles.fraction_within_30(), S.min_distance_m,
              S.max_speed, S.max_acceleration, S.replans, S.max_continuity_error_position,
              S.max_continuity_error_velocity, S.max_continuity_error_acceleration);
  ACT_CHECK(R.frames.size() == frames);
  ACT_CHECK(S.min_distance_m >= 2.0);  // the safety sphere, on the flown path, against the true subject
  ACT_CHECK(S.speed_violations == 0);
  ACT_CHECK(S.acceleration_violations == 0);
  ACT_CHECK(S.max_speed <= 1.5 * (1 + 1e-9));
  ACT_CHECK(S.max_acceleration <= 2.5 * (1 + 1e-9));
  ACT_CHECK(S.max_continuity_error_position <= 1e-9);
  ACT_CHECK(S.max_continuity_error_velocity <= 1e-9);
  ACT_CHECK(S.max_continuity_error_acceleration <= 1e-9);
  ACT_CHECK(S.replans > 0);
  long counted = 0;
  for (const auto& [k, v] : S.status_counts) counted += v;
  ACT_CHECK(counted == S.frames);
  // The flown path has no jump between samples either (speed bound x sample interval).
  for (std::size_t i = 1; i < R.path.size(); ++i) {
    const double dt = R.path[i].t - R.path[i - 1].t;
    if ((R.path[i].position - R.path[i - 1].position).norm() > 1.5 * dt * (1 + 1e-9) + 1e-12) {
      ACT_CHECK(!"flown path jumps");
      break;
    }
  }
}
}  // namespace

int main() {
  const auto dir = act::test::data_dir("ACT_MOCAP_DIR");
  sim::SimParams sp;
  sp.best_view_axis = &axis_of;
  sp.substeps = 20;
  sim::PerfectPerception perfect;

  // A plain walk toward the start point of the drone (35_01) and a stylised 10 s walk (120_11).
  for (const char* name : {"35_01.amc", "120_11.amc"}) {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / name), 25.0));
    sim::ActSystem<> act_sys;
    check_invariants(sim::simulate<sim::Segment>(clip, act_sys, perfect, sp, name, "act"), clip.size());
    sim::ActiveTrackSystem at;
    at.set_first_pose(clip.frame(0));
    check_invariants(sim::simulate<sim::Segment>(clip, at, perfect, sp, name, "activetrack"), clip.size());
  }

  // A runner (35_17, 3.2 m/s) coming straight at both drones from 4 m: faster than their
  // 1.5 m/s, so only the look-ahead escape (planning/safety_guard.hpp) keeps the sphere;
  // without it the paper's per-segment check lets the runner through it.
  {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / "35_17.amc"), 25.0));
    sim::ActSystem<> act_sys;
    const auto R = sim::simulate<sim::Segment>(clip, act_sys, perfect, sp, "35_17", "act");
    check_invariants(R, clip.size());
    long escapes = 0;
    for (const auto& [k, v] : R.summary.status_counts) escapes += k.rfind("escape", 0) == 0 ? v : 0;
    ACT_CHECK(escapes >= 1);
    sim::ActiveTrackSystem at;
    at.set_first_pose(clip.frame(0));
    check_invariants(sim::simulate<sim::Segment>(clip, at, perfect, sp, "35_17", "activetrack"), clip.size());
    act::cinematographer::CinematographerParams<double> no_escape;
    no_escape.escape_on_danger = false;
    sim::ActSystem<> paper_only(no_escape);
    const auto P = sim::simulate<sim::Segment>(clip, paper_only, perfect, sp, "35_17", "act without escape");
    std::printf("35_17 without the escape: min distance %.3f m\n", P.summary.min_distance_m);
    ACT_CHECK(P.summary.min_distance_m < 2.0);
  }

  // Heading face_subject (act's: yaw on its own time, at the subject's bearing): every
  // invariant still holds, and the body-fixed camera keeps the walker of 120_09 in frame.
  {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / "120_09.amc"), 25.0));
    sim::ActSystem<> paper_heading;
    const auto P = sim::simulate<sim::Segment>(clip, paper_heading, perfect, sp, "120_09", "act");
    act::cinematographer::CinematographerParams<double> fp;
    fp.heading = act::cinematographer::Heading::face_subject;
    sim::ActSystem<> facing(fp);
    const auto F = sim::simulate<sim::Segment>(clip, facing, perfect, sp, "120_09", "act face_subject");
    check_invariants(F, clip.size());
    std::printf("120_09 in frame: paper heading %.1f%%, face_subject %.1f%%\n", 100 * P.summary.fraction_in_frame,
                100 * F.summary.fraction_in_frame);
    ACT_CHECK(F.summary.fraction_in_frame >= 0.95);
    ACT_CHECK(F.summary.max_continuity_error_yaw_jerk <= 1e-9);
  }

  // Faulty perception: 20% joints missing, 10% frames lost (all NaN), 5% joints NaN but flagged valid.
  {
    const sim::ClipReplay clip(act::mocap::resample(act::mocap::load_clip(dir / "120_11.amc"), 25.0));
    sim::FaultInjection faults(perfect, {0.2, 0.1, 0.05, 7});
    sim::ActSystem<> act_sys;
    const auto R = sim::simulate<sim::Segment>(clip, act_sys, faults, sp, "120_11 faulty", "act");
    check_invariants(R, clip.size());
    long lost = 0;
    for (const auto& f : R.frames) lost += f.measured_joints == 0 ? 1 : 0;
    std::printf("faults: %ld frames lost, %ld joints dropped, %ld joints poisoned; statuses:", faults.frames_dropped(),
                faults.joints_dropped(), faults.joints_poisoned());
    for (const auto& [k, v] : R.summary.status_counts) std::printf(" %s=%ld", k.c_str(), v);
    std::printf("\n");
    ACT_CHECK(faults.frames_dropped() > 10 && faults.joints_poisoned() > 10);
    ACT_CHECK(lost == faults.frames_dropped());
    for (const auto& f : R.frames) {
      if (!f.position.allFinite() || !std::isfinite(f.gimbal_pitch)) {
        ACT_CHECK(!"NaN reached the drone or the gimbal");
        break;
      }
    }
    // The Active Track baseline survives the same input.
    sim::FaultInjection faults2(perfect, {0.2, 0.1, 0.05, 7});
    sim::ActiveTrackSystem at;
    at.set_first_pose(clip.frame(0));
    check_invariants(sim::simulate<sim::Segment>(clip, at, faults2, sp, "120_11 faulty", "activetrack"), clip.size());
  }
  return act::test::finish();
}
